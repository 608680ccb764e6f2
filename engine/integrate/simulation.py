"""A running simulation: the compiled time loop driven in chunks, with progress, cancel and checkpoints."""
from __future__ import annotations

import time as wallclock
from collections.abc import Callable
from pathlib import Path

import numpy as np

from engine import errors
from engine.analysis.diagnostics import N_PROBE_QUANTITIES, PROBE_QUANTITIES, TOTAL_COLUMNS
from engine.integrate import loop
from engine.integrate.timestep import LIMIT_NAMES
from engine.io.files import atomic_file
from engine.particles.fields import GPLANE
from engine.particles.particle_set import checkpoint_fields, field_view, set_field
from engine.scenarios.state import InitialState
from engine.sph.pairs import pair_class_matrix

CHUNK_WALL_S = 0.3  # target wall time of one compiled chunk (sets how often progress and cancel are seen)


class Simulation:
    """Owns the state of one run and advances it to requested times."""

    def __init__(self, state: InitialState):
        self.state = state
        self.pair_classes = pair_class_matrix(state.materials.table)
        self.clock = np.zeros(3)
        self.counters = np.zeros(loop.N_COUNTERS, dtype=np.int64)
        self.counters[loop.COUNT] = state.n
        spec = state.spec
        self.sample_interval = spec.resolved_sample_interval
        n_rows = int(np.ceil(spec.end_time / self.sample_interval)) + 8
        self.diag = np.full((n_rows, 8 + N_PROBE_QUANTITIES * len(state.probe_names)), np.nan)
        self.rows_taken = 0
        self._steps_per_chunk = 16
        self._device = None  # the CUDA loop's device state (numerics.backend = "cuda"), else the CPU loop runs
        if spec.numerics.backend == "cuda":
            from engine.integrate.cuda_loop import CudaLoop

            self._device = CudaLoop()
        self._advance = loop.advance if self._device is None else self._device.advance

    # ------------------------------------------------------------------ state
    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return float(self.clock[loop.T])

    @property
    def steps(self) -> int:
        """Time steps taken."""
        return int(self.counters[loop.STEPS])

    @property
    def pairs(self) -> int:
        """Pair interactions evaluated so far."""
        return int(self.counters[loop.PAIRS])

    @property
    def sorts(self) -> int:
        """Cell sorts so far (one per step without a skin; engine.sph.neighbours)."""
        return int(self.counters[loop.SORTS])

    @property
    def binding_limit(self) -> str:
        """Name of the dt limit that bound the last step (cfl, force, viscous)."""
        return LIMIT_NAMES[int(self.counters[loop.BINDING])]

    @property
    def count(self) -> int:
        """Particles in the buffers, ghosts included."""
        return int(self.counters[loop.COUNT])

    def _args(self):
        s = self.state
        return s.buffers, s.grid, s.materials.table, self.pair_classes, s.params, s.geometry

    def initialise(self) -> None:
        """Neighbours, rates and the first dt (call once, after building or restoring)."""
        self.clock[loop.NEXT_SAMPLE] = self.time + self.sample_interval
        self._advance(*self._args(), self.time, 0, self.sample_interval, self.clock, self.counters, self.diag, True)
        self._to_host()
        errors.raise_flags(self.state.buffers.flags)

    def advance_to(self, t_stop: float, should_stop: Callable[[], bool] | None = None,
                   on_chunk: Callable[[], None] | None = None, max_steps: int | None = None) -> bool:
        """Advance to t_stop [s] (or by max_steps); returns False when should_stop() asked to stop first.

        Raises SimulationError on an instability, with the state as it was at that step.
        """
        last_step = self.steps + max_steps if max_steps is not None else None
        while self.time < t_stop * (1.0 - 1e-12) and (last_step is None or self.steps < last_step):
            if should_stop is not None and should_stop():
                self._to_host()
                return False
            leg_stop = self._end_relaxation(t_stop)
            started, steps_before = wallclock.perf_counter(), self.steps
            chunk = self._steps_per_chunk if last_step is None else min(self._steps_per_chunk,
                                                                        last_step - self.steps)
            self._advance(*self._args(), leg_stop, chunk, self.sample_interval, self.clock,
                          self.counters, self.diag, False)
            self._tune_chunk(wallclock.perf_counter() - started, self.steps - steps_before)
            errors.raise_flags(self.state.buffers.flags)
            if on_chunk is not None:
                on_chunk()
        self._to_host()
        return True

    def _to_host(self) -> None:
        """The CUDA loop's state copied into the host buffers the read-outs use (nothing on the CPU backend)."""
        if self._device is not None:
            self._device.to_host(self.state.buffers, self.state.grid)

    def _end_relaxation(self, t_stop: float) -> float:
        """Where a scenario relaxes only at first (InitialState.relaxation_until), switch the damping off once
        that time is reached; returns the time this leg may run to (t_stop, or the relaxation's end)."""
        until = self.state.relaxation_until
        if until is None or self.state.params.damping_rate == 0.0:
            return t_stop
        if self.time >= until * (1.0 - 1e-12):
            self.state.params = self.state.params._replace(damping_rate=0.0)
            return t_stop
        return min(t_stop, until)

    def _tune_chunk(self, elapsed: float, steps: int) -> None:
        if steps > 0 and elapsed > 0:
            per_step = elapsed / steps
            self._steps_per_chunk = int(min(max(CHUNK_WALL_S / per_step, 1), 100_000))

    # ------------------------------------------------------------ read-outs
    def owned_mask(self) -> np.ndarray:
        """Mask of the particles that are not symmetry ghosts or periodic images."""
        return self.state.buffers.ints[GPLANE, : self.count] < 0

    def field(self, name: str) -> np.ndarray:
        """A field of the non-ghost particles."""
        b = self.state.buffers
        return field_view(b.real, b.ints, name, self.count)[self.owned_mask()]

    def new_rows(self) -> list[list[float]]:
        """Time-series rows sampled since the last call."""
        taken = int(self.counters[loop.ROWS])
        rows = self.diag[self.rows_taken: taken].tolist()
        self.rows_taken = taken
        return rows

    def timeseries_columns(self) -> list[str]:
        """Column names of the time-series rows."""
        probes = [f"{name}_{q}" for name in self.state.probe_names for q in PROBE_QUANTITIES]
        return ["time", "dt", *TOTAL_COLUMNS, *probes]

    # ------------------------------------------------------------ checkpoint
    def save_checkpoint(self, path: Path) -> None:
        """Write the restartable state atomically (engine.io.files.atomic_file)."""
        arrays = {name: self.field(name) for name in checkpoint_fields()}
        with atomic_file(path) as f:
            np.savez(f, clock=self.clock, counters=self.counters, **arrays)

    def load_checkpoint(self, path: Path) -> None:
        """Restore a state saved by save_checkpoint (ghosts are rebuilt by initialise)."""
        data = np.load(path)
        b = self.state.buffers
        n = len(data["position"])
        if n > b.real.shape[1]:
            raise ValueError(f"checkpoint has {n} particles, more than the capacity {b.real.shape[1]}")
        for name in checkpoint_fields():
            set_field(b.real, b.ints, name, data[name])
        self.clock[:] = data["clock"]
        saved = data["counters"]
        self.counters[:] = 0
        self.counters[: len(saved)] = saved[: len(self.counters)]
        self.counters[loop.COUNT] = n
        self.counters[loop.ROWS] = 0
        self.rows_taken = 0
