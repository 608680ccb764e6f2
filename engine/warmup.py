"""`jetsph warmup`: compile the engine's Numba kernels once (into the on-disk cache) by running a few steps
of two tiny scenarios, a custom tank and a coarse waterjet, which between them call every kernel. Later
runs then load the kernels instead of compiling them (about 11 minutes on this project's 2-core machine).
Shows a progress line while it compiles; a warm cache makes it a few seconds."""
from __future__ import annotations

import os
import sys
import tempfile
import threading
import time
from pathlib import Path

from engine.spec import apply_overrides, parse_spec, read_spec_file
from engine.spec.examples import example_path

TICK_S = 5.0  # progress lines this often while compiling (off a terminal) [s]
WARMUP_RUNS = (  # (example, overrides): a few steps each, the smallest that reach every kernel
    ("tiny_tank_2d", ["end_time=0.002", "output_interval=0.002"]),
    ("waterjet_2d", ["particle_spacing=2.5e-4", "end_time=2e-7", "output_interval=2e-7", "rock_width=4e-3",
                     "rock_depth=2e-3", "absorbing_thickness=5e-4"]),
)


class _Ticker:
    """Writes "compiling kernels ... N s" to `stream` while a compilation is under way."""

    def __init__(self, stream):
        self.stream, self.started = stream, time.monotonic()
        self.compiling = threading.Event()
        self.done = threading.Event()
        self.tty = stream.isatty()
        self.thread = threading.Thread(target=self._run, name="warmup-ticker", daemon=True)

    def _run(self) -> None:
        while not self.done.is_set():
            if self.compiling.wait(0.5) and not self.done.wait(1.0 if self.tty else TICK_S):
                end = "\r" if self.tty else "\n"
                self.stream.write(f"compiling kernels (first run only, several minutes) ... "
                                  f"{time.monotonic() - self.started:.0f} s{end}")
                self.stream.flush()

    def __call__(self, progress) -> None:  # an engine.runner.Progress
        if progress.phase == "compiling":
            self.compiling.set()
        else:
            self.compiling.clear()


def warmup(stream=sys.stderr) -> float:
    """Compile (or load) every kernel; returns the compile time [s] (0 when all were cached)."""
    from engine.runner import run_scenario

    ticker = _Ticker(stream)
    ticker.thread.start()
    compiled = 0.0
    try:
        with tempfile.TemporaryDirectory(prefix="jetsph-warmup-") as tmp:
            for name, overrides in WARMUP_RUNS:
                spec = parse_spec(apply_overrides(read_spec_file(example_path(name)), overrides))
                result = run_scenario(spec, Path(tmp) / name, progress=ticker)
                compiled += result.metrics["run"]["compile_s"]
    finally:
        ticker.done.set()
        ticker.thread.join()
    return compiled


def main(stream=sys.stderr) -> int:
    """Entry point of `jetsph warmup`; 0 once the kernels are in the cache."""
    started = time.monotonic()
    compiled = warmup(stream)
    where = os.environ.get("NUMBA_CACHE_DIR", "the Numba cache")
    how = f"compiled in {compiled:.1f} s" if compiled > 0 else "all loaded from the cache"
    print(f"kernels ready in {time.monotonic() - started:.1f} s ({how}; cache: {where})", file=stream, flush=True)
    return 0
