"""Entry point of a job's child process (`python -m jobs.child JOB_ID`): read the task from stdin, run the
scenario with the engine, report progress and the result as JSON lines on stdout.

It dies with its parent: the kernel sends SIGKILL when the supervisor's thread that started it ends
(Linux prctl PR_SET_PDEATHSIG), and a watchdog covers other systems. SIGTERM asks the run to stop.
It holds an exclusive lock on the job folder while it runs, so an attempt started after a stalled
worker lost its lease waits for the stale attempt to end instead of writing the same files at once.
A SIGTERM during start-up ends it cleanly at once, as interrupted: before the run has started (imports,
the folder lock) nothing was written, so it just exits; while Numba compiles (minutes, with no stop
check in between) it interrupts the compilation, and the engine closes what it wrote as for Ctrl-C.

An engine exception is reported to the user as its type and message only (job error and log.txt); the
traceback, with server paths, is for the operator: it goes to TRACEBACK, a file of the job folder the API
does not serve, and the supervisor copies it into the service log.
"""
from __future__ import annotations

import ctypes
import fcntl
import json
import os
import signal
import sys
import threading
import time
import traceback
from pathlib import Path
from typing import Any

from jobs.executor import Outcome, Progress
from jobs.local import PARENT_PID_ENV, progress_message, result_message

_PR_SET_PDEATHSIG = 1
_REPORT_EVERY_S = 0.2  # progress lines at most this often [s]
LOCK = ".attempt.lock"
TRACEBACK = ".traceback.txt"


def _die_with_parent() -> None:
    parent = int(os.environ.get(PARENT_PID_ENV, os.getppid()))
    if sys.platform.startswith("linux"):
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() != parent:  # the parent died before prctl took effect
        os._exit(1)

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(1)

    threading.Thread(target=watch, name="parent-watchdog", daemon=True).start()


def _lock_folder(out_dir: Path) -> None:
    """Take the job folder's lock for the life of this process (waiting while an older attempt holds it)."""
    fd = os.open(out_dir / LOCK, os.O_CREAT | os.O_RDWR, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        print("waiting for an earlier attempt to release the job folder", file=sys.stderr, flush=True)
        fcntl.flock(fd, fcntl.LOCK_EX)


def main() -> int:
    """Run the task; exit 0 once a result line was written (the supervisor reads the outcome from it)."""
    _die_with_parent()
    channel = os.fdopen(os.dup(1), "w", buffering=1)
    os.dup2(2, 1)  # anything the engine prints goes to the log, not the message channel
    stop = threading.Event()
    started = threading.Event()
    phase = "starting"

    def on_term(*_: object) -> None:
        if not started.is_set():  # still starting: nothing written, nothing to keep
            channel.write(result_message(Outcome("interrupted", "stopped during start-up")) + "\n")
            channel.flush()
            os._exit(0)
        stop.set()
        if phase == "compiling":  # no stop check until the kernels are compiled: interrupt the compiler
            raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_term)
    task = json.loads(sys.stdin.read())
    out_dir = Path(task["out_dir"])
    _lock_folder(out_dir)
    last = 0.0

    def report(p: Any) -> None:  # an engine.runner.Progress
        nonlocal last, phase
        phase = p.phase
        now = time.monotonic()
        if now - last >= _REPORT_EVERY_S or p.fraction >= 1.0 or p.phase != "stepping":
            last = now
            channel.write(progress_message(Progress(p.fraction, p.time, p.step, p.wall_s, p.phase)) + "\n")

    report(Progress(0.0, 0.0, 0, 0.0, "starting"))
    try:
        from engine.errors import SimulationError
        from engine.runner import run_scenario
        from engine.spec import parse_spec

        spec = parse_spec(task["spec"])
        started.set()
        try:
            result = run_scenario(spec, out_dir, progress=report, should_stop=stop.is_set,
                                  resume=task["resume"], render=task["render"],
                                  animation=task.get("animation", False))
            outcome = Outcome(result.status, result.reason)
        except SimulationError as err:
            outcome = Outcome("unstable", str(err))
    except KeyboardInterrupt:  # SIGTERM while compiling outside the engine's own handling
        outcome = Outcome("interrupted", "stopped while compiling")
    except Exception as err:  # noqa: BLE001 - any engine error is reported (and not retried)
        (out_dir / TRACEBACK).write_text(traceback.format_exc())
        print(f"engine error: {type(err).__name__} (traceback for the operator in {TRACEBACK})", flush=True)
        outcome = Outcome("error", user_message(err, out_dir))
    channel.write(result_message(outcome) + "\n")
    channel.flush()
    return 0


def user_message(err: Exception, out_dir: Path) -> str:
    """The error as a user sees it: type and message, a validation error as one sentence per field,
    without server paths (the job folder and the source tree become relative names)."""
    from engine.spec import ValidationError, describe_validation_error

    if isinstance(err, ValidationError):
        text = describe_validation_error(err)
    else:
        text = f"{type(err).__name__}: {err}"
    for root, name in ((str(out_dir), "."), (str(Path(__file__).resolve().parent.parent), "<jetsph>")):
        text = text.replace(root, name)
    return " ".join(text.split())


if __name__ == "__main__":
    sys.exit(main())
