"""Supervisor decisions with a scripted executor: retries, engine errors, cancellation, shutdown, lost leases."""
from __future__ import annotations

import sqlite3
import threading
import time
from pathlib import Path

import pytest

from jobs.config import WorkerSettings
from jobs.executor import Execution, Executor, Outcome, Progress, Task
from jobs.models import JobState
from jobs.queue import JobQueue
from jobs.store import CHECKPOINT, JobStore
from jobs.supervisor import Supervisor
from tests.conftest import poll


class Scripted(Execution):
    """An attempt that ends with `outcome` after `run_s`, or as interrupted once stopped (unless stubborn)."""

    def __init__(self, outcome: Outcome, run_s: float, stubborn: bool):
        self.ident, self.outcome, self.stubborn = "scripted", outcome, stubborn
        self.end = time.monotonic() + run_s
        self.stopped = self.killed = False

    def wait(self, timeout: float) -> Outcome | None:
        if self.killed:
            return Outcome("died", "killed")
        if self.stopped and not self.stubborn:
            return Outcome("interrupted", "interrupted")
        if time.monotonic() >= self.end:
            return self.outcome
        time.sleep(min(timeout, 0.01))
        return None

    def progress(self) -> Progress | None:
        return Progress(0.5, 0.01, 3, 0.1)

    def stop(self) -> None:
        self.stopped = True

    def kill(self) -> None:
        self.killed = True


class ScriptedExecutor(Executor):
    """Plays one scripted attempt per start; the first attempt leaves a checkpoint."""

    def __init__(self, *outcomes: Outcome, run_s: float = 0.05, stubborn: bool = False):
        self.outcomes, self.run_s, self.stubborn = list(outcomes), run_s, stubborn
        self.tasks: list[Task] = []
        self.executions: list[Scripted] = []

    def start(self, task: Task) -> Execution:
        self.tasks.append(task)
        (task.out_dir / CHECKPOINT).write_bytes(b"state")
        self.executions.append(Scripted(self.outcomes.pop(0), self.run_s, self.stubborn))
        return self.executions[-1]


@pytest.fixture
def make(tmp_path: Path):
    """make(executor) -> (supervisor, queue, job id) with one job queued; supervisors are stopped at the end."""
    made: list[Supervisor] = []
    settings = WorkerSettings(data_dir=tmp_path, workers=1, poll_s=0.02, lease_s=5, cancel_grace_s=0.3,
                              max_attempts=3, render=False)

    def build(executor: Executor):
        queue = JobQueue(settings.db_path)
        job, _ = queue.submit({"end_time": 1.0}, scenario="custom", max_attempts=settings.max_attempts)
        sup = Supervisor(queue, JobStore(settings.jobs_dir), executor, settings)
        made.append(sup)
        sup.start()
        return sup, queue, job.id

    yield build
    for sup in made:
        sup.stop()


def _ended(queue: JobQueue, job_id: str):
    return poll(lambda: (j := queue.get(job_id)).terminal and j, 10, "the job to finish")


def test_a_dead_child_is_retried_from_its_checkpoint(make):
    ex = ScriptedExecutor(Outcome("died", "child process killed by SIGKILL"), Outcome("done"))
    _, queue, job_id = make(ex)
    job = _ended(queue, job_id)
    assert job.state is JobState.SUCCEEDED and job.attempts == 2 and job.error is None
    assert [t.resume for t in ex.tasks] == [False, True]


def test_a_child_dying_every_time_fails_with_the_reason(make):
    ex = ScriptedExecutor(*[Outcome("died", "child process killed by SIGKILL")] * 3)
    _, queue, job_id = make(ex)
    job = _ended(queue, job_id)
    assert job.state is JobState.FAILED and job.attempts == 3
    assert job.error == "child process killed by SIGKILL on attempt 3 of 3; giving up"


@pytest.mark.parametrize("outcome, error", [(Outcome("unstable", "nan: a value became NaN"),
                                             "unstable: nan: a value became NaN"),
                                            (Outcome("error", "ValueError: bad"), "ValueError: bad")])
def test_engine_errors_are_not_retried(make, outcome, error):
    ex = ScriptedExecutor(outcome)
    _, queue, job_id = make(ex)
    job = _ended(queue, job_id)
    assert job.state is JobState.FAILED and job.attempts == 1 and job.error == error


@pytest.mark.parametrize("stubborn", [False, True])
def test_cancel_stops_the_attempt(make, stubborn):
    ex = ScriptedExecutor(Outcome("done"), run_s=60, stubborn=stubborn)
    sup, queue, job_id = make(ex)
    poll(lambda: ex.executions, 5, "the attempt to start")
    queue.request_cancel(job_id)
    assert _ended(queue, job_id).state is JobState.CANCELLED
    assert ex.executions[0].stopped and ex.executions[0].killed == stubborn  # killed only after the grace
    poll(lambda: sup.busy == 0, 5, "the slot to be free")


def test_shutdown_hands_the_job_back_without_using_an_attempt(make):
    ex = ScriptedExecutor(Outcome("done"), run_s=60)
    sup, queue, job_id = make(ex)
    poll(lambda: queue.get(job_id).step == 3, 5, "progress to be recorded")
    sup.stop()
    job = queue.get(job_id)
    assert job.state is JobState.QUEUED and job.attempts == 0 and ex.executions[0].stopped


def test_a_lost_lease_abandons_the_attempt(make):
    ex = ScriptedExecutor(Outcome("done"), run_s=60)
    _, queue, job_id = make(ex)
    poll(lambda: ex.executions, 5, "the attempt to start")
    with sqlite3.connect(queue.path) as db:  # another worker recovered and claimed it (as after a long stall)
        db.execute("UPDATE jobs SET lease_owner = 'other', attempts = attempts + 1 WHERE id = ?", (job_id,))
    poll(lambda: ex.executions[0].killed, 5, "the abandoned attempt to be killed")
    assert queue.get(job_id).lease_owner == "other"


def test_two_supervisors_never_run_a_job_twice(tmp_path: Path):
    settings = WorkerSettings(data_dir=tmp_path, workers=2, poll_s=0.01, lease_s=5, render=False)
    queue = JobQueue(settings.db_path)
    ids = [queue.submit({"n": k}, scenario="custom")[0].id for k in range(30)]
    runs: list[str] = []
    lock = threading.Lock()

    class Counting(ScriptedExecutor):
        def start(self, task: Task) -> Execution:
            with lock:
                runs.append(task.job_id)
            return Scripted(Outcome("done"), 0.0, False)

    sups = [Supervisor(queue, JobStore(settings.jobs_dir), Counting(), settings) for _ in range(2)]
    for s in sups:
        s.start()
    try:
        poll(lambda: queue.counts()["succeeded"] == 30, 20, "all jobs to succeed")
    finally:
        for s in sups:
            s.stop()
    assert sorted(runs) == sorted(ids)
