"""Run one scenario end to end: spec -> particle set -> time loop -> snapshots, time series and metrics.

Files written into the run folder (all small files atomically, result.h5 appended step by step):
spec.json (the resolved spec), result.h5 (VTKHDF, with a hard link result.vtkhdf for readers that pick
by suffix), timeseries.csv, metrics.json, checkpoint.npz (the last snapshot's full state), images/.
"""
from __future__ import annotations

import os
import resource
import time as wallclock
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable

import numpy as np

from engine import errors
from engine._jit import thread_count
from engine.analysis.stress import stress_invariants
from engine.compiling import CompileWatch
from engine.integrate.simulation import Simulation
from engine.io.files import read_csv_rows, write_csv, write_json
from engine.io.vtkhdf import VTKHDFWriter
from engine.particles.fields import OUTFLOW
from engine.particles.particle_set import output_fields
from engine.scenarios import build, scenario_metrics
from engine.spec.models import ScenarioBase

RESULT = "result.h5"


@dataclass(frozen=True)
class Progress:
    """Where a running simulation is."""

    fraction: float  # simulated time / end time [-], 0..1
    time: float  # simulated time [s]
    step: int  # time steps taken
    wall_s: float  # wall time since start [s]
    phase: str = "stepping"  # "compiling" while Numba compiles kernels (time and step then stand still)


@dataclass(frozen=True)
class RunResult:
    """How a run ended and what it measured."""

    status: str  # "done" | "unstable" | "interrupted"
    reason: str  # "" when done; the named instability ("nan", "escaped", ...) or "interrupted"
    metrics: dict
    out_dir: Path

    @property
    def exit_code(self) -> int:
        """CLI exit code: 0 done, 3 unstable, 130 interrupted."""
        return {"done": 0, "unstable": 3, "interrupted": 130}[self.status]


ProgressCallback = Callable[[Progress], None]
StopCallback = Callable[[], bool]


def peak_memory_mb() -> float:
    """Peak resident memory of this process [MB]."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


class _Outputs:
    """Snapshots, time series and checkpoints of one run folder."""

    def __init__(self, out_dir: Path, sim: Simulation, resume_time: float | None):
        self.out_dir, self.sim = out_dir, sim
        self.columns = sim.timeseries_columns()
        self.rows: list[list[float]] = []
        if resume_time is not None and (out_dir / "timeseries.csv").exists():
            _, rows = read_csv_rows(out_dir / "timeseries.csv")
            self.rows = [r for r in rows if r[0] < resume_time * (1 - 1e-12)]
        self.writer = VTKHDFWriter(out_dir / RESULT, resume_after_time=resume_time)
        self.fields = output_fields()

    def snapshot(self, checkpoint: bool = True) -> None:
        """Write a result.h5 step, the time series so far and, optionally, a checkpoint."""
        sim = self.sim
        data = {name: sim.field(name) for name in self.fields}
        data.update(stress_invariants(data["deviatoric_stress"], data["pressure"]))
        self.writer.write_step(sim.time, sim.field("position"), data)
        self.flush_rows()
        if checkpoint:
            sim.save_checkpoint(self.out_dir / "checkpoint.npz")

    def flush_rows(self) -> None:
        """Rewrite timeseries.csv with every row sampled so far."""
        self.rows.extend(self.sim.new_rows())
        write_csv(self.out_dir / "timeseries.csv", self.columns, self.rows)

    def close(self) -> None:
        self.writer.close()
        link = self.out_dir / "result.vtkhdf"
        link.unlink(missing_ok=True)
        try:
            os.link(self.out_dir / RESULT, link)
        except OSError:
            pass


def run_scenario(spec: ScenarioBase, out_dir: Path, *, progress: ProgressCallback | None = None,
                 should_stop: StopCallback | None = None, resume: bool = False,
                 render: bool = False, animation: bool = False) -> RunResult:
    """Simulate `spec` into `out_dir`; never raises for instability (status "unstable" instead).
    Progress reports phase "compiling" while Numba compiles kernels; metrics.json's run.compile_s is that
    time, and particle_steps_per_s counts the rest (stepping and writing) only. `render` writes
    images/*.png after the run; `animation` also images/animation.gif (one frame per snapshot; implies
    `render`)."""
    started = wallclock.perf_counter()
    last = Progress(fraction=0.0, time=0.0, step=0, wall_s=0.0)

    def emit(p: Progress) -> None:
        nonlocal last
        last = p
        if progress is not None:
            progress(p)

    def on_compile(compiling: bool) -> None:
        emit(replace(last, wall_s=wallclock.perf_counter() - started,
                     phase="compiling" if compiling else "stepping"))

    with CompileWatch(on_compile) as watch:
        return _simulate(spec, Path(out_dir), started, watch, emit, should_stop, resume, render, animation)


def _simulate(spec: ScenarioBase, out_dir: Path, started: float, watch: CompileWatch, emit: ProgressCallback,
              should_stop: StopCallback | None, resume: bool, render: bool, animation: bool) -> RunResult:
    out_dir.mkdir(parents=True, exist_ok=True)
    write_json(out_dir / "spec.json", spec.model_dump(mode="json"))
    state = build(spec)
    sim = Simulation(state)
    checkpoint = out_dir / "checkpoint.npz"
    resume_time = None
    if resume and checkpoint.exists():
        sim.load_checkpoint(checkpoint)
        resume_time = sim.time
    outputs = _Outputs(out_dir, sim, resume_time)
    status, reason = "done", ""

    def report() -> None:
        emit(Progress(fraction=min(sim.time / spec.end_time, 1.0), time=sim.time, step=sim.steps,
                      wall_s=wallclock.perf_counter() - started))

    try:
        sim.initialise()
        if resume_time is None:
            outputs.snapshot()
        n_out = int(round(spec.end_time / spec.output_interval))
        first = int(np.floor(sim.time / spec.output_interval + 1e-9)) + 1
        for k in range(first, n_out + 2):
            t_out = min(k * spec.output_interval, spec.end_time)
            if t_out <= sim.time * (1 + 1e-12):
                continue
            if not sim.advance_to(t_out, should_stop, on_chunk=report):
                status, reason = "interrupted", "interrupted"
                break
            outputs.snapshot()
            report()
    except errors.SimulationError as exc:
        status, reason = "unstable", str(exc)
        outputs.snapshot(checkpoint=False)
    except KeyboardInterrupt:
        status, reason = "interrupted", "interrupted"
    finally:
        outputs.flush_rows()
        outputs.close()
    wall = wallclock.perf_counter() - started
    stepping = wall - watch.compile_s
    metrics = {
        "run": {
            "status": status, "reason": reason, "exit_code": RunResult(status, reason, {}, out_dir).exit_code,
            "particles": state.n, "outflow_particles": int((sim.field("kind") == OUTFLOW).sum()),
            "steps": sim.steps, "simulated_time_s": sim.time, "wall_time_s": wall,
            "compile_s": watch.compile_s,
            "particle_steps_per_s": state.n * sim.steps / stepping if stepping > 0 else 0.0,
            "pair_interactions": sim.pairs, "cell_sorts": sim.sorts, "peak_rss_mb": peak_memory_mb(),
            "binding_dt_limit": sim.binding_limit, "last_dt_s": float(sim.clock[1]),
            "threads": thread_count(),
        },
        "resolved": state.resolved,
        "scenario": scenario_metrics(spec, sim, outputs.rows, outputs.columns, out_dir),
    }
    if render or animation:
        metrics["images"] = _render(out_dir, spec, state.materials.names, animation)
    write_json(out_dir / "metrics.json", metrics)
    return RunResult(status=status, reason=reason, metrics=metrics, out_dir=out_dir)


def _render(out_dir: Path, spec: ScenarioBase, material_names: tuple[str, ...], animation: bool) -> dict:
    from engine.io.render import RenderError, mirror_planes, render_images

    try:
        paths = render_images(out_dir / RESULT, out_dir / "images", dimension=spec.space_dimension,
                              material_names=material_names, mirror=mirror_planes(spec), animation=animation,
                              revolve=spec.axisymmetric)
        return {"files": [p.name for p in paths]}
    except RenderError as exc:
        return {"error": str(exc)}
