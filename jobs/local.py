"""Local executor: each attempt runs `python -m jobs.child` in its own process group, reporting progress
as JSON lines on its stdout; its other output goes to the job's log.txt."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
from dataclasses import asdict
from pathlib import Path

import jobs
from jobs.executor import Execution, Executor, Outcome, Progress, Task

PARENT_PID_ENV = "JETSPH_SUPERVISOR_PID"  # the child exits at once if its parent is not this process
_SOURCE_ROOT = str(Path(jobs.__file__).resolve().parent.parent)


class LocalExecutor(Executor):
    """Runs attempts as child processes of this one; they die with it (see jobs.child)."""

    def __init__(self, numba_cache_dir: Path):
        self.numba_cache_dir = Path(numba_cache_dir)

    def child_env(self, threads: int) -> dict[str, str]:
        """The child's environment: this one plus the Numba thread count and cache folder
        (an explicit NUMBA_CACHE_DIR in the environment wins)."""
        env = dict(os.environ)
        env["NUMBA_NUM_THREADS"] = str(threads)
        env.setdefault("NUMBA_CACHE_DIR", str(self.numba_cache_dir))
        env["PYTHONPATH"] = os.pathsep.join(p for p in (_SOURCE_ROOT, env.get("PYTHONPATH")) if p)
        env["PYTHONUNBUFFERED"] = "1"
        env[PARENT_PID_ENV] = str(os.getpid())
        return env

    def start(self, task: Task) -> ChildExecution:
        Path(self.numba_cache_dir).mkdir(parents=True, exist_ok=True)
        payload = {"spec": task.spec, "out_dir": str(task.out_dir), "resume": task.resume, "render": task.render,
                   "animation": task.animation}
        with open(task.out_dir / "log.txt", "ab") as log:
            proc = subprocess.Popen([sys.executable, "-m", "jobs.child", task.job_id], stdin=subprocess.PIPE,
                                    stdout=subprocess.PIPE, stderr=log, env=self.child_env(task.threads),
                                    cwd=task.out_dir, start_new_session=True, close_fds=True)
        try:
            proc.stdin.write(json.dumps(payload).encode())
            proc.stdin.close()
        except BrokenPipeError:
            pass  # the child already died; wait() reports it
        return ChildExecution(proc)


class ChildExecution(Execution):
    """One child process; a reader thread keeps its latest progress and final result message."""

    def __init__(self, proc: subprocess.Popen):
        self.proc = proc
        self.ident = f"pid {proc.pid}"
        self._progress: Progress | None = None
        self._result: Outcome | None = None
        self._reader = threading.Thread(target=self._read, name=f"child-{proc.pid}-reader", daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            try:
                message = json.loads(line)
            except ValueError:
                continue
            if "progress" in message:
                self._progress = Progress(**message["progress"])
            elif "result" in message:
                self._result = Outcome(**message["result"])
        self.proc.stdout.close()

    def wait(self, timeout: float) -> Outcome | None:
        try:
            code = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            return None
        self._reader.join(timeout=5.0)
        if self._result is not None:
            return self._result
        if code < 0:
            return Outcome("died", f"child process killed by {signal.Signals(-code).name}")
        return Outcome("died", f"child process exited with code {code} without a result")

    def progress(self) -> Progress | None:
        return self._progress

    def stop(self) -> None:
        self._signal(signal.SIGTERM)

    def kill(self) -> None:
        self._signal(signal.SIGKILL)

    def _signal(self, sig: signal.Signals) -> None:
        """Signal the child's whole process group (it leads its own session)."""
        if self.proc.poll() is None:
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                pass


def progress_message(progress: Progress) -> str:
    """The JSON line a child writes to report progress."""
    return json.dumps({"progress": asdict(progress)})


def result_message(outcome: Outcome) -> str:
    """The JSON line a child writes as its last word."""
    return json.dumps({"result": asdict(outcome)})
