"""Random numbers keyed by identity rather than drawn from a running sequence.

A stroke's random choices (its colour jitter, its place in the drawing order) are a hash of the
seed, the layer, the stroke's identity and the purpose of the number. The same stroke therefore
gets the same choices wherever and whenever it is painted, which keeps video frames coherent,
and a whole layer's numbers come from one vectorized step.
"""

from __future__ import annotations

from typing import Any

import numpy as np

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)

SEED_RANGE = (0, 2**64 - 1)

# Purposes: one independent stream each.
ORDER = 1
JITTER = 2


def _splitmix(x: Any) -> Any:  # a uint64 scalar or array
    x = x + _GOLDEN
    # In place on arrays (a layer's worth of uint64s each), rebinding on scalars.
    x ^= x >> np.uint64(30)
    x *= _MIX1
    x ^= x >> np.uint64(27)
    x *= _MIX2
    x ^= x >> np.uint64(31)
    return x


def keyed_uniform(seed: int, layer: int, ids: np.ndarray, purpose: int,
                  count: int = 1) -> np.ndarray:
    """Uniform numbers in [0, 1), shape (len(ids), count), fixed by (seed, layer, id, purpose)."""
    ids = np.asarray(ids, dtype=np.int64).astype(np.uint64)
    with np.errstate(over="ignore"):
        key = _splitmix(np.uint64(seed & 0xFFFFFFFFFFFFFFFF) ^ _splitmix(np.uint64(layer)))
        key = _splitmix(key ^ np.uint64(purpose))
        base = _splitmix(key ^ ids)[:, None]
        words = _splitmix(base + np.arange(count, dtype=np.uint64)[None, :])
    words >>= np.uint64(11)
    uniform = words.astype(np.float64)
    uniform *= 1.0 / (1 << 53)
    return uniform


def keyed_order(seed: int, layer: int, ids: np.ndarray) -> np.ndarray:
    """A random drawing order of a layer's strokes: indices sorted by each stroke's key."""
    keys = keyed_uniform(seed, layer, ids, ORDER)[:, 0]
    return np.lexsort((np.asarray(ids), keys))


def parse_seed(text: str) -> int:
    """A seed from the command line: a whole number in 0 .. 2^64 - 1.

    Keys use the seed's 64 bits, so seeds outside that range would repeat ones inside it
    (-1 would be 2^64 - 1); they are refused instead.
    """
    from ..errors import OptionError, shown

    try:
        seed = int(text.strip().replace("_", ""))
    except ValueError:
        raise OptionError(f"{shown(text)} is not a whole number") from None
    low, high = SEED_RANGE
    if not low <= seed <= high:
        raise OptionError(f"{shown(text)} is outside 0 .. 2^64 - 1 = {high}")
    return seed
