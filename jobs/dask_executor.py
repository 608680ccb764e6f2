"""Dask executor: each attempt runs as one Dask task, and that task runs the same `python -m jobs.child`
process as the local executor (so a stop really stops the run and a kill really ends it).

- Cancellation: the supervisor sets the Dask Events `jetsph-stop-<job>-<attempt>` (SIGTERM: the run stops
  and keeps what it wrote) or `jetsph-kill-<job>-<attempt>` (SIGKILL); the task polls them every 0.2 s.
- Progress: the task writes `progress.json` into the job folder (the shared job store), atomically, at most
  every 0.2 s; the supervisor side reads it from there and heartbeats it into the job table.
- A lost Dask worker: the child dies with its worker process (PDEATHSIG); the scheduler reruns the task on
  another worker, and the task resumes from the job folder's checkpoint when one exists. Once Dask gives up
  (KilledWorker) the attempt ends as `died` and the supervisor retries it like a dead local child.
- The job table stays the record of truth: Dask holds no state that a scheduler restart would lose other
  than the running futures, whose loss ends the attempt as `died` (retried from the checkpoint).
"""
from __future__ import annotations

import asyncio
import json
import logging
import os
import socket
import time
from concurrent.futures import CancelledError
from dataclasses import asdict
from pathlib import Path
from typing import Any

from jobs.executor import Execution, Executor, Outcome, Progress, Task
from jobs.store import CHECKPOINT, write_json_atomic

log = logging.getLogger("jetsph.dask")
PROGRESS_FILE = "progress.json"
_POLL_S = 0.2
CONNECT_TIMEOUT_S = 20.0
RESULT_FETCH_TIMEOUT_S = 120.0  # fetching a finished task's small result dict; beyond this the attempt died


def _event_names(job_id: str, attempt: int) -> tuple[str, str]:
    return f"jetsph-stop-{job_id}-{attempt}", f"jetsph-kill-{job_id}-{attempt}"


def run_attempt(payload: dict[str, Any]) -> dict[str, Any]:
    """The Dask task: run one attempt in a child process on this worker, watching the stop/kill events.
    Returns the outcome as a dict (plus where it ran), the only data sent back to the client."""
    from distributed import get_worker

    from jobs.local import LocalExecutor

    out_dir = Path(payload["out_dir"])
    out_dir.mkdir(parents=True, exist_ok=True)
    worker = get_worker()
    resume = payload["resume"] or (out_dir / CHECKPOINT).is_file()  # a rerun after a lost worker resumes
    task = Task(payload["job_id"], payload["attempt"], payload["spec"], out_dir, resume=resume,
                render=payload["render"], threads=payload["threads"], animation=payload["animation"])
    started = time.monotonic()
    execution = LocalExecutor(Path(payload["numba_cache_dir"])).start(task)
    where = {"worker": worker.address, "worker_pid": os.getpid(), "host": socket.gethostname(),
             "child_pid": execution.proc.pid}
    try:
        outcome = _watch(execution, task, out_dir, where, payload["key"], resume)
    except BaseException:
        execution.kill()  # never leave the child running when the task itself fails
        raise
    return {"outcome": asdict(outcome), **where, "task_wall_s": time.monotonic() - started}


def _watch(execution: Any, task: Task, out_dir: Path, where: dict[str, Any], key: str, resume: bool) -> Outcome:
    """Relay the stop/kill events to the child and its progress to the job folder until it ends."""
    from distributed import Event

    stamp = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    with open(out_dir / "log.txt", "a") as f:
        f.write(f"[{stamp}] dask task {key} on {where['worker']} (pid {where['worker_pid']}) started child pid "
                f"{where['child_pid']}{' resuming from checkpoint' if resume else ''}\n")
    stop_event, kill_event = (Event(n) for n in _event_names(task.job_id, task.attempt))
    stopped = killed = False
    last: Progress | None = None

    def write_progress() -> None:
        write_json_atomic(out_dir / PROGRESS_FILE, {"attempt": task.attempt, "progress": None if last is None
                                                    else asdict(last), **where})

    write_progress()
    while True:
        outcome = execution.wait(_POLL_S)
        p = execution.progress()
        if p is not None and p != last:
            last = p
            write_progress()
        if outcome is not None:
            return outcome
        try:
            if not killed and kill_event.is_set():
                execution.kill()
                killed = True
            elif not stopped and stop_event.is_set():
                execution.stop()
                stopped = True
        except Exception:
            log.exception("job %s: cannot read the stop events", task.job_id)


class DaskExecutor(Executor):
    """Starts attempts as tasks on the Dask scheduler at `address` (e.g. tcp://10.0.0.5:8786)."""

    def __init__(self, address: str | Any, numba_cache_dir: Path, *, timeout_s: float = CONNECT_TIMEOUT_S):
        from distributed import Client

        self.numba_cache_dir = Path(numba_cache_dir).resolve()
        self.client = address if isinstance(address, Client) else Client(address, timeout=timeout_s,
                                                                         set_as_default=False)
        self._own_client = not isinstance(address, Client)

    def start(self, task: Task) -> DaskExecution:
        key = f"jetsph-{task.job_id}-{task.attempt}-{time.monotonic_ns()}"
        out_dir = Path(task.out_dir).resolve()
        (out_dir / PROGRESS_FILE).unlink(missing_ok=True)
        payload = {"job_id": task.job_id, "attempt": task.attempt, "spec": task.spec, "out_dir": str(out_dir),
                   "resume": task.resume, "render": task.render, "animation": task.animation, "threads": task.threads,
                   "numba_cache_dir": str(self.numba_cache_dir), "key": key}
        try:
            future = self.client.submit(run_attempt, payload, key=key, pure=False)
        except Exception as err:
            raise OSError(f"cannot submit to Dask: {err}") from err
        return DaskExecution(self.client, future, task, out_dir)

    def close(self) -> None:
        """Close the client this executor opened."""
        if self._own_client:
            self.client.close(timeout=10)


class DaskExecution(Execution):
    """One attempt running as a Dask task."""

    def __init__(self, client: Any, future: Any, task: Task, out_dir: Path):
        from distributed import Event

        self.client, self.future, self.task, self.out_dir = client, future, task, out_dir
        self.ident = f"dask {future.key}"
        self._stop, self._kill = (Event(n, client=client) for n in _event_names(task.job_id, task.attempt))
        self.info: dict[str, Any] = {}
        self._outcome: Outcome | None = None

    def wait(self, timeout: float) -> Outcome | None:
        """The outcome once the task has ended, else None after `timeout` seconds.

        Polls the future's local state and fetches the result only once it is done: a short timeout on
        `future.result` races with the fetch of a finished task's result under load (distributed cancels
        the fetch, and its sync() then raises UnboundLocalError for a task that succeeded)."""
        if self._outcome is not None:
            return self._outcome
        deadline = time.monotonic() + timeout
        while not self.future.done():
            if time.monotonic() >= deadline:
                return None
            time.sleep(min(_POLL_S / 4, max(deadline - time.monotonic(), 0.0)))
        try:
            result = self.future.result(timeout=RESULT_FETCH_TIMEOUT_S)
        except (Exception, asyncio.CancelledError, CancelledError) as err:  # noqa: BLE001 - KilledWorker, a lost
            # scheduler, a cancelled future; the events stay set in case the task still runs somewhere
            self._outcome = Outcome("died", f"dask task failed: {type(err).__name__}: {err}")
        else:
            self.info = {k: v for k, v in result.items() if k != "outcome"}
            self._outcome = Outcome(**result["outcome"])
            self._cleanup()
        return self._outcome

    def progress(self) -> Progress | None:
        try:
            data = json.loads((self.out_dir / PROGRESS_FILE).read_text())
        except (OSError, ValueError):
            return None
        if data.get("attempt") != self.task.attempt or not data.get("progress"):
            return None
        return Progress(**data["progress"])

    def where(self) -> dict[str, Any]:
        """Where the task runs now (worker address and pid, child pid), from the job folder."""
        try:
            return json.loads((self.out_dir / PROGRESS_FILE).read_text())
        except (OSError, ValueError):
            return {}

    def stop(self) -> None:
        self._set(self._stop)

    def kill(self) -> None:
        self._set(self._kill)
        if self.future.status == "pending" and not self.where():  # not started yet: it never starts
            try:
                self.future.cancel()
            except Exception:
                log.debug("job %s: cannot cancel the future", self.task.job_id, exc_info=True)

    def _set(self, event: Any) -> None:
        try:
            event.set()
        except Exception:
            log.exception("job %s: cannot set %s", self.task.job_id, event.name)

    def _cleanup(self) -> None:
        for event in (self._stop, self._kill):
            try:
                event.clear()
            except Exception:
                log.debug("job %s: cannot clear %s", self.task.job_id, event.name, exc_info=True)
        self.future.release()


def executor_from_settings(settings: Any) -> Executor:
    """The settings' executor: Dask when `dask_scheduler` is set, else local child processes."""
    from jobs.local import LocalExecutor

    address = getattr(settings, "dask_scheduler", None)
    if address:
        return DaskExecutor(address, settings.numba_cache_dir)
    return LocalExecutor(settings.numba_cache_dir)


def run_dask_worker(address: str, nworkers: int, *, host: str | None = None, threads_per_job: int = 0,
                    data_dir: Path | None = None) -> int:
    """`jetsph worker --dask ADDR`: run `nworkers` Dask worker processes (one job each at a time) for the
    scheduler at `address`, in the foreground, until SIGINT/SIGTERM."""
    import subprocess
    import sys

    cmd = [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nworkers", str(nworkers),
           "--nthreads", "1", "--no-dashboard", "--death-timeout", "60"]
    if host:
        cmd += ["--host", host]
    env = dict(os.environ)
    if threads_per_job:
        env["JETSPH_THREADS_PER_JOB"] = str(threads_per_job)
    if data_dir is not None:
        env["JETSPH_DATA_DIR"] = str(data_dir)
    proc = subprocess.Popen(cmd, env=env)
    try:
        return proc.wait()
    except KeyboardInterrupt:
        proc.terminate()
        return proc.wait(timeout=30)
