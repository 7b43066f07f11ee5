"""Running the command in a child process under memory and CPU limits.

A regression in a budget check must fail a test, not take the machine's memory: each batch of
command lines runs in one child with ``RLIMIT_AS`` and ``RLIMIT_CPU`` set, calling ``main()``
in-process for each and reporting its exit code, its stderr and its time. A command given
``budget`` seconds that runs longer is stopped by an alarm and reported as over it, so a check
that must be quick fails as a timeout, not as a comparison of times afterwards.
"""

from __future__ import annotations

import contextlib
import json
import os
import resource
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

MEMORY = 2 << 30  # address space: numpy, OpenCV and cairo need about 0.7 GB of it mapped
CPU_SECONDS = 60

_CHILD = """
import contextlib, io, json, signal, sys, time
from painterly_vec.cli import main

class OverBudget(BaseException):  # not an OSError, which main() would turn into exit 1
    pass

def over(signum, frame):
    raise OverBudget

signal.signal(signal.SIGALRM, over)
REPEAT = 0.25
results = []
for argv, budget in zip(json.loads(sys.argv[1]), json.loads(sys.argv[3])):
    err = io.StringIO()
    started = time.perf_counter()
    with contextlib.redirect_stderr(err):
        try:
            # Again every REPEAT seconds: a raise that lands in a finalizer is swallowed there.
            signal.setitimer(signal.ITIMER_REAL, budget, REPEAT if budget else 0)
            code = main(argv)
        except OverBudget:
            signal.setitimer(signal.ITIMER_REAL, 0)
            code = f"over its budget of {budget:g} s"
        except BaseException as error:  # what main() let through
            signal.setitimer(signal.ITIMER_REAL, 0)
            code = f"raised {type(error).__name__}: {error}"
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
    results.append({"code": code, "stderr": err.getvalue(),
                    "seconds": time.perf_counter() - started})
with open(sys.argv[2], "w") as out:
    json.dump(results, out)
"""


def _limits() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))
    resource.setrlimit(resource.RLIMIT_CPU, (CPU_SECONDS, CPU_SECONDS))


def run_limited(commands: list[list[str]], tmp_path: Path, timeout: float = 120,
                budget: float | list[float] = 0) -> list[dict]:
    """Each command line's {"code", "stderr", "seconds"}, run in one limited child process
    (killed after ``timeout`` seconds: a read that blocks must fail the test, not hang it);
    with ``budget`` (seconds, for every command or one each), a command stopped after that
    long reports the code "over its budget of N s"."""
    budgets = budget if isinstance(budget, list) else [budget] * len(commands)
    report = tmp_path / "report.json"
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    done = subprocess.run([sys.executable, "-c", _CHILD, json.dumps(commands), str(report),
                           json.dumps(budgets)],
                          capture_output=True, text=True, preexec_fn=_limits, timeout=timeout,
                          env=env, check=False, stdin=subprocess.DEVNULL)
    assert done.returncode == 0, f"the child died ({done.returncode}): {done.stderr[-2000:]}"
    return json.loads(report.read_text())


def assert_one_line_error(result: dict, code: int, *words: str) -> None:
    """An exit ``code`` with one line on stderr that holds every one of ``words``."""
    err = result["stderr"]
    assert result["code"] == code, result
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for word in words:
        assert word in err, (word, err)


@contextlib.contextmanager
def within(seconds: float) -> Iterator[None]:
    """Fail the test (AssertionError) when the block runs longer than ``seconds``: a timeout by
    the process's alarm, in the main thread, rather than a comparison of times afterwards."""
    def over(signum, frame):
        raise AssertionError(f"took longer than {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, over)
    # Again every quarter second: a raise that lands in a finalizer is swallowed there.
    signal.setitimer(signal.ITIMER_REAL, seconds, 0.25)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
