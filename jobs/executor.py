"""The executor interface: where and how one attempt of a job runs. The supervisor only talks to this,
so a cluster executor (e.g. Dask) can replace the local child processes."""
from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

OutcomeStatus = Literal["done", "unstable", "interrupted", "error", "died"]


@dataclass(frozen=True)
class Task:
    """One attempt of a job, as handed to an executor."""

    job_id: str
    attempt: int
    spec: dict[str, Any]  # resolved spec
    out_dir: Path  # the job folder the engine writes into
    resume: bool  # continue from out_dir's last checkpoint
    render: bool  # write images/*.png
    threads: int  # NUMBA_NUM_THREADS for the run [-]
    animation: bool = False  # also write images/animation.gif (implies render)


@dataclass(frozen=True)
class Progress:
    """The latest progress an attempt reported."""

    fraction: float  # simulated time / end time [-]
    time: float  # simulated time [s]
    step: int  # time steps [-]
    wall_s: float  # wall time of the attempt [s]
    phase: str = "stepping"  # starting (process start-up), compiling (Numba kernels), stepping


@dataclass(frozen=True)
class Outcome:
    """How an attempt ended.

    done / unstable / interrupted are the engine's own endings; error is an engine exception (a bad spec
    or a bug, not worth retrying); died means the run vanished without reporting (killed, out of memory).
    """

    status: OutcomeStatus
    reason: str = ""


class Execution(ABC):
    """A started attempt."""

    ident: str  # where it runs, for logs (e.g. "pid 1234")

    @abstractmethod
    def wait(self, timeout: float) -> Outcome | None:
        """Block up to `timeout` seconds; the outcome once it has ended, else None."""

    @abstractmethod
    def progress(self) -> Progress | None:
        """The latest progress reported, if any."""

    @abstractmethod
    def stop(self) -> None:
        """Ask the run to stop soon, keeping what it wrote (it then ends as interrupted)."""

    @abstractmethod
    def kill(self) -> None:
        """End the run now."""


class Executor(ABC):
    """Starts attempts."""

    @abstractmethod
    def start(self, task: Task) -> Execution:
        """Start `task`; raises OSError if it cannot be started."""
