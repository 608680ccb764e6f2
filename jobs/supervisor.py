"""The worker supervisor: `slots` threads each claim a queued job and watch one attempt of it through the
executor (heartbeat, progress, cancellation), then settle its state; a housekeeping thread recovers
jobs of vanished workers. Used by `jetsph worker` and, in-process, by `jetsph serve`."""
from __future__ import annotations

import logging
import threading
import time
from dataclasses import dataclass

from jobs.child import TRACEBACK
from jobs.config import WorkerSettings
from jobs.executor import Execution, Executor, Outcome, Task
from jobs.identity import is_dead_here, new_owner
from jobs.local import LocalExecutor
from jobs.models import Job, JobState, Lease
from jobs.queue import JobQueue
from jobs.store import JobStore
from jobs.warmup import warm_kernels

log = logging.getLogger("jetsph.worker")


@dataclass(frozen=True)
class _Ending:
    """How the watch of an attempt ended."""

    outcome: Outcome | None  # None: the lease was lost and the attempt abandoned
    cancelled: bool  # the job was being cancelled


class Supervisor:
    """Runs queued jobs, `settings.workers` at a time, each through `executor`."""

    def __init__(self, queue: JobQueue, store: JobStore, executor: Executor, settings: WorkerSettings):
        self.queue, self.store, self.executor, self.settings = queue, store, executor, settings
        self.owner = new_owner()
        self._stopping = threading.Event()
        self._threads: list[threading.Thread] = []
        self._busy = 0
        self._lock = threading.Lock()
        self._ready = threading.Event()
        self.kernels = "unknown"
        """Engine kernels for this supervisor's jobs: compiling (warm-up running), ready, failed (jobs
        compile them themselves) or unknown (no warm-up: it is off, or jobs run on Dask)."""

    @classmethod
    def from_settings(cls, settings: WorkerSettings) -> Supervisor:
        """A supervisor over the settings' data dir with the local child-process executor."""
        from jobs.dask_executor import executor_from_settings  # Dask when settings.dask_scheduler is set
        return cls(JobQueue(settings.db_path), JobStore(settings.jobs_dir), executor_from_settings(settings), settings)

    @property
    def busy(self) -> int:
        """Slots running a job now."""
        return self._busy

    def start(self) -> None:
        """Recover what vanished workers left, then start the slot and housekeeping threads; with
        settings.warmup and local child processes, the slots claim jobs once the kernels are compiled."""
        self._housekeep_once()
        self._threads = [threading.Thread(target=self._slot, name=f"jetsph-slot-{k}", daemon=True)
                         for k in range(self.settings.workers)]
        self._threads.append(threading.Thread(target=self._housekeep, name="jetsph-housekeeping", daemon=True))
        if self.settings.warmup and isinstance(self.executor, LocalExecutor):
            self.kernels = "compiling"
            self._threads.append(threading.Thread(target=self._warm, name="jetsph-warmup", daemon=True))
        else:
            self._ready.set()
        for t in self._threads:
            t.start()
        log.info("worker %s started with %d slot(s)", self.owner, self.settings.workers)

    def stop(self) -> None:
        """Stop running jobs gracefully (each hands its job back to the queue) and wait for the threads."""
        self._stopping.set()
        deadline = time.monotonic() + self.settings.cancel_grace_s + 10.0
        for t in self._threads:
            t.join(timeout=max(0.0, deadline - time.monotonic()))
        self.queue.forget_worker(self.owner)
        log.info("worker %s stopped", self.owner)

    # ---------------------------------------------------------------------------------- housekeeping
    def _housekeep(self) -> None:
        while not self._stopping.wait(min(self.settings.lease_s / 3, 5.0)):
            try:
                self._housekeep_once()
            except Exception:
                log.exception("housekeeping failed; retrying")

    def _housekeep_once(self) -> None:
        self.queue.beat_worker(self.owner, self.settings.workers, self._busy)
        for owner in self.queue.lease_owners():
            if owner != self.owner and is_dead_here(owner):
                self.queue.expire_owner(owner)
        for job_id in self.queue.recover():
            log.warning("recovered job %s from a lost worker", job_id)

    def _warm(self) -> None:
        try:
            self.kernels = "ready" if warm_kernels(self.executor, self.settings.job_threads, self._stopping) else "failed"
        finally:
            self._ready.set()

    # ------------------------------------------------------------------------------------------ slots
    def _slot(self) -> None:
        while not self._stopping.is_set() and not self._ready.wait(self.settings.poll_s):
            pass
        while not self._stopping.is_set():
            try:
                job = self.queue.claim(self.owner, self.settings.lease_s)
            except Exception:
                log.exception("claim failed; retrying")
                job = None
            if job is None:
                self._stopping.wait(self.settings.poll_s)
                continue
            with self._lock:
                self._busy += 1
            try:
                self._run(job)
            except Exception:
                log.exception("job %s: supervisor error; its lease will expire and it will be recovered", job.id)
            finally:
                with self._lock:
                    self._busy -= 1

    def _run(self, job: Job) -> None:
        lease = Lease(job.id, self.owner, job.attempts)
        out_dir = self.store.prepare(job.id, job.spec)
        resume = self.store.has_checkpoint(job.id)
        task = Task(job.id, job.attempts, job.spec, out_dir, resume=resume, render=self.settings.render,
                    threads=self.settings.job_threads, animation=job.animation or self.settings.animation)
        try:
            execution = self.executor.start(task)
        except OSError as err:
            self._settle(job, lease, _Ending(Outcome("died", f"could not start: {err}"), cancelled=False))
            return
        self.store.log(job.id, f"attempt {job.attempts}/{job.max_attempts} started on {execution.ident} "
                               f"by worker {self.owner}{' (resuming from checkpoint)' if resume else ''}")
        self.queue.heartbeat(lease, self.settings.lease_s, child=execution.ident)
        self._settle(job, lease, self._watch(execution, lease))

    def _watch(self, execution: Execution, lease: Lease) -> _Ending:
        """Heartbeat while the attempt runs; ask it to stop on cancel or shutdown, kill it after the grace."""
        cancelled = False
        stop_asked: float | None = None
        while True:
            outcome = execution.wait(self.settings.poll_s)
            if outcome is not None:
                return _Ending(outcome, cancelled)
            p = execution.progress()
            try:
                state = self.queue.heartbeat(lease, self.settings.lease_s,
                                             progress=None if p is None else (p.fraction, p.time, p.step, p.wall_s),
                                             phase=None if p is None else p.phase)
            except Exception:
                log.exception("job %s: heartbeat failed; retrying", lease.job_id)
                continue
            if state is None:
                log.warning("job %s: lease lost to another worker; abandoning %s", lease.job_id, execution.ident)
                execution.kill()
                execution.wait(self.settings.cancel_grace_s)
                return _Ending(None, cancelled)
            cancelled = state is JobState.CANCELLING
            if stop_asked is None and (cancelled or self._stopping.is_set()):
                execution.stop()
                stop_asked = time.monotonic()
            elif stop_asked is not None and time.monotonic() - stop_asked > self.settings.cancel_grace_s:
                execution.kill()

    def _settle(self, job: Job, lease: Lease, ending: _Ending) -> None:
        """Turn the attempt's ending into the job's next state."""
        outcome = ending.outcome
        if outcome is None:
            return
        self.store.log(job.id, f"attempt {lease.attempt} ended: {outcome.status}"
                               f"{': ' + outcome.reason if outcome.reason else ''}")
        if outcome.status == "done":
            kept = self.queue.finish(lease, JobState.SUCCEEDED)
        elif outcome.status == "unstable":
            kept = self.queue.finish(lease, JobState.FAILED, f"unstable: {outcome.reason}")
        elif outcome.status == "error":
            self._log_traceback(job.id)
            kept = self.queue.finish(lease, JobState.FAILED, outcome.reason)
        elif ending.cancelled or self._cancel_requested(lease):
            kept = self.queue.finish(lease, JobState.CANCELLED)
        elif self._stopping.is_set():
            kept = self.queue.release(lease, "handed back at worker shutdown", count_attempt=False)
        elif lease.attempt < job.max_attempts:
            kept = self.queue.release(lease, f"attempt {lease.attempt}: {outcome.reason}; retrying from checkpoint",
                                      count_attempt=True)
        else:
            kept = self.queue.finish(lease, JobState.FAILED,
                                     f"{outcome.reason} on attempt {lease.attempt} of {job.max_attempts}; giving up")
        if not kept:
            log.warning("job %s: attempt %d ended (%s) after its lease was lost or its state changed; left as is",
                        job.id, lease.attempt, outcome.status)

    def _log_traceback(self, job_id: str) -> None:
        """Copy the traceback the child left (not served to users) into this process's log."""
        path = self.store.folder(job_id) / TRACEBACK
        if path.is_file():
            log.error("job %s: engine error\n%s", job_id, path.read_text().rstrip())

    def _cancel_requested(self, lease: Lease) -> bool:
        """True when a cancel arrived after the last heartbeat."""
        return self.queue.get(lease.job_id).state is JobState.CANCELLING
