"""A real, small file system to fill: a tmpfs mounted for one test (root only)."""

from __future__ import annotations

import os
import subprocess
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest


def _mount(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["mount", *args], capture_output=True, text=True, timeout=30,
                          check=False)


@contextmanager
def small_disk(folder: Path, size: str) -> Iterator[Path]:
    """``folder``, a tmpfs of ``size`` (as mount takes it: "60k") until the block ends; the
    test is skipped where it cannot be mounted."""
    if not hasattr(os, "geteuid") or os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs to fill takes root")
    folder.mkdir(parents=True, exist_ok=True)
    try:
        done = _mount("-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(folder))
    except (OSError, subprocess.TimeoutExpired) as error:
        pytest.skip(f"cannot mount a tmpfs: {error}")
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs: {done.stderr.strip() or done.returncode}")
    try:
        yield folder
    finally:
        if subprocess.run(["umount", str(folder)], capture_output=True, timeout=30,
                          check=False).returncode != 0:
            subprocess.run(["umount", "-l", str(folder)], capture_output=True, timeout=30,
                           check=False)


def resize_disk(folder: Path, size: str) -> None:
    """Give the tmpfs at ``folder`` room: as freeing space on a full disk does."""
    done = _mount("-o", f"remount,size={size}", str(folder))
    assert done.returncode == 0, done.stderr
