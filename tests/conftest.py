"""Shared fixtures of the job and service tests: a warm Numba cache for job processes, tiny specs, polling."""
from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from engine.spec import apply_overrides, read_spec_file
from engine.spec.examples import example_path

ROOT = Path(__file__).resolve().parent.parent
JOB_TIMEOUT = 300.0  # [s] longest wait for a tiny job: a run of seconds, or a recompile of the engine
# (1-2 min on 2 cores) when its sources changed after the warm-up
_WARM = ("from pathlib import Path; import sys; from engine.spec import parse_spec, read_spec_file;"
         "from engine.spec.examples import example_path; from engine.runner import run_scenario;"
         "run_scenario(parse_spec(read_spec_file(example_path('tiny_tank_2d'))), Path(sys.argv[1]))")


@pytest.fixture(scope="session")
def warm_engine(tmp_path_factory: pytest.TempPathFactory) -> None:
    """Point every job process at one Numba cache (JETSPH_NUMBA_CACHE_ROOT, kept across sessions in
    .numba_cache/) and compile the engine once, so timed tests see warm jobs of a few seconds."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("JETSPH_NUMBA_CACHE_ROOT", os.environ.get("JETSPH_NUMBA_CACHE_ROOT",
                                                            str(ROOT / ".numba_cache" / "tests")))
        subprocess.run([sys.executable, "-c", _WARM, str(tmp_path_factory.mktemp("warm"))], check=True,
                       timeout=600, cwd=ROOT, stdout=subprocess.DEVNULL)
        yield


@pytest.fixture
def tiny_spec() -> Callable[..., dict[str, Any]]:
    """The tiny_tank_2d example as a mapping, with `a.b=value` overrides applied."""
    def make(*overrides: str) -> dict[str, Any]:
        return apply_overrides(read_spec_file(example_path("tiny_tank_2d")), list(overrides))
    return make


def poll(check: Callable[[], Any], timeout: float, what: str, interval: float = 0.05) -> Any:
    """Call `check` until it returns something truthy (returned) or `timeout` seconds pass (AssertionError)."""
    deadline = time.monotonic() + timeout
    while True:
        value = check()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(interval)


@pytest.fixture
def wait_for() -> Callable[..., Any]:
    """`poll` as a fixture: wait_for(check, timeout, what)."""
    return poll
