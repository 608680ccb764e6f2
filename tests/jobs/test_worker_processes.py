"""Real worker processes on the real engine (tiny specs): a killed child is retried from its checkpoint,
a killed supervisor takes its child down and, restarted, completes the job exactly once, and an attempt
never writes a job folder while an older attempt still holds it."""
from __future__ import annotations

import fcntl
import os
import signal
import subprocess
import sys
from pathlib import Path

import h5py
import psutil
import pytest

from jobs.child import LOCK
from jobs.config import WorkerSettings
from jobs.executor import Outcome, Task
from jobs.local import LocalExecutor
from jobs.models import JobState
from jobs.queue import JobQueue
from jobs.store import JobStore
from jobs.supervisor import Supervisor
from tests.conftest import JOB_TIMEOUT, ROOT, poll

FAST = {"JETSPH_LEASE_S": "3", "JETSPH_POLL_S": "0.1", "JETSPH_THREADS_PER_JOB": "1", "JETSPH_RENDER": "false"}
LONG = ("end_time=0.4", "output_interval=0.02")  # a few seconds of a warm engine, a checkpoint every few 100 ms


def _child_pid(queue: JobQueue, job_id: str, attempt: int) -> int:
    """The pid of the attempt's child once it has written a checkpoint and made progress."""
    def ready():
        job = queue.get(job_id)
        return (job.attempts == attempt and job.child and job.progress > 0.1
                and JobStore(queue.path.parent / "jobs").has_checkpoint(job_id) and int(job.child.split()[1]))
    return poll(ready, JOB_TIMEOUT, f"attempt {attempt} to run past a checkpoint")


def _finished(queue: JobQueue, job_id: str, timeout: float = JOB_TIMEOUT):
    return poll(lambda: (j := queue.get(job_id)).terminal and j, timeout, "the job to finish")


def _gone(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() == psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return True


@pytest.fixture
def procs():
    """Started subprocesses, killed (by pid) at the end."""
    started: list[subprocess.Popen] = []
    yield started
    for p in started:
        if p.poll() is None:
            p.kill()
            p.wait(timeout=10)


def test_sigkilled_child_is_retried_from_its_checkpoint_and_succeeds(warm_engine, tmp_path: Path, tiny_spec):
    settings = WorkerSettings(data_dir=tmp_path, workers=1, threads_per_job=1, lease_s=3, poll_s=0.1, render=False)
    sup = Supervisor.from_settings(settings)
    job, _ = sup.queue.submit(tiny_spec(*LONG), scenario="custom", max_attempts=3)
    sup.start()
    try:
        os.kill(_child_pid(sup.queue, job.id, 1), signal.SIGKILL)
        done = _finished(sup.queue, job.id)
    finally:
        sup.stop()
    assert done.state is JobState.SUCCEEDED and done.attempts == 2
    log = (tmp_path / "jobs" / job.id / "log.txt").read_text()
    assert "attempt 1 ended: died: child process killed by SIGKILL" in log and "resuming from checkpoint" in log
    with h5py.File(tmp_path / "jobs" / job.id / "result.h5") as f:
        assert len(f.keys()) > 0


def test_killed_supervisor_restarted_completes_the_job_exactly_once(warm_engine, tmp_path: Path, tiny_spec, procs):
    queue = JobQueue(tmp_path / "jobs.db")
    job, _ = queue.submit(tiny_spec(*LONG), scenario="custom", max_attempts=3)
    worker = [sys.executable, "-m", "jobs.cli", "--data-dir", str(tmp_path), "--workers", "1"]
    env = {**os.environ, **FAST}
    procs.append(subprocess.Popen(worker, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    child = _child_pid(queue, job.id, 1)
    procs[0].send_signal(signal.SIGKILL)
    procs[0].wait(timeout=10)
    poll(lambda: _gone(child), 5, "the orphaned child to be killed by the kernel")
    assert queue.get(job.id).state is JobState.RUNNING  # its lease is still held by the dead supervisor
    procs.append(subprocess.Popen(worker, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    done = _finished(queue, job.id)
    assert done.state is JobState.SUCCEEDED and done.attempts == 2
    log = (tmp_path / "jobs" / job.id / "log.txt").read_text()
    assert log.count("started on") == 2 and log.count("ended: done") == 1


def test_an_attempt_waits_while_a_stale_one_holds_the_folder(warm_engine, tmp_path: Path, tiny_spec):
    store = JobStore(tmp_path)
    folder = store.prepare("j1", tiny_spec())
    stale = os.open(folder / LOCK, os.O_CREAT | os.O_RDWR)
    fcntl.flock(stale, fcntl.LOCK_EX)  # a stale attempt of a worker that lost its lease still runs
    task = Task("j1", 2, tiny_spec(), folder, resume=False, render=False, threads=1)
    execution = LocalExecutor(tmp_path / "cache").start(task)
    try:
        poll(lambda: "waiting for an earlier attempt" in (folder / "log.txt").read_text(), 30, "the attempt to wait")
        assert execution.wait(1.0) is None and not (folder / "metrics.json").exists()
        os.close(stale)  # the stale attempt ends
        assert poll(lambda: execution.wait(0.5), JOB_TIMEOUT, "the attempt to finish") == Outcome("done", "")
    finally:
        execution.kill()
