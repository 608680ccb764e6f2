"""Compile the engine's kernels before the first job: `jetsph warmup` in a child process with the job
processes' environment (so it fills the Numba cache they read), its progress lines copied to the log."""
from __future__ import annotations

import logging
import subprocess
import sys
import threading
import time

from jobs.local import LocalExecutor

log = logging.getLogger("jetsph.worker")
TIMEOUT_S = 1800.0  # a compile on a loaded machine took 8 minutes; give up (jobs then compile) after this [s]


def _copy_to_log(stream) -> None:
    for line in stream:
        log.info("warmup: %s", line.strip())


def warm_kernels(executor: LocalExecutor, threads: int, stopping: threading.Event) -> bool:
    """Run `jetsph warmup` for `executor`'s jobs; True once the kernels are compiled (or were cached).
    Setting `stopping` ends it (SIGTERM) and returns False."""
    log.info("compiling the engine's kernels before the first job (jetsph warmup)")
    try:
        proc = subprocess.Popen([sys.executable, "-m", "engine.cli", "warmup"], env=executor.child_env(threads),
                                stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                text=True)
    except OSError as err:
        log.warning("warm-up could not start (%s); the first job compiles the kernels", err)
        return False
    reader = threading.Thread(target=_copy_to_log, args=(proc.stderr,), name="warmup-log", daemon=True)
    reader.start()
    deadline = time.monotonic() + TIMEOUT_S
    while proc.poll() is None:
        if stopping.wait(0.5) or time.monotonic() > deadline:
            proc.terminate()
            proc.wait()
    reader.join(timeout=5.0)
    code = proc.returncode
    if code != 0:
        log.warning("warm-up failed (exit code %s); the first job compiles the kernels", code)
    return code == 0
