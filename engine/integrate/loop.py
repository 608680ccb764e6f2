"""The time loop, compiled: steps run inside Numba between outputs, with no Python per step.

One step of velocity Verlet with an Euler predictor and trapezoidal corrector for the velocity-dependent
rates (one force evaluation per step):
  1. predict v, rho, s to n+1 by Euler; strain, e += dt/2 * rates(n). Evaluating the rates with the
             half-step v and rho beside x(n+1) lags pressure behind compression by dt/2 and feeds
             energy into acoustic modes, so every variable is brought to the same time level.
  2. drift   x += dt (v + XSPH) + dt^2/2 a  (velocity Verlet); nozzle buffer advanced and refilled
  3. neighbours: periodic wrap, counting sort by cell (ghosts dropped), symmetry ghosts and periodic
     images appended, sorted again
  4. pressure and sound speed from the state (each material's law, engine.materials.dispatch), what a
     failed solid carries, artificial stress; wall pressure and velocity extrapolated
  5. rates(n+1): continuity, momentum, energy, stress rate
  6. correct v, rho, s to the trapezoidal rule; strain, e += dt/2 * rates(n+1); absorbing layers damp v
  7. constitutive update: each solid law's return map, then the failure criteria
     (engine.materials.update)
  8. dt for the next step from the CFL (sound speed at the current state), force and viscous limits;
     stability flags
  9. diagnostics and probes sampled every `sample_interval` of simulated time
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from engine._jit import parallel_kernel, prange, serial
from engine.analysis.diagnostics import N_PROBE_QUANTITIES, interpolate_probes, reduce_totals
from engine.boundaries.absorbing import damp_absorbing_layers
from engine.boundaries.inflow import advance_inflow
from engine.boundaries.periodic import add_periodic_images, wrap_periodic
from engine.boundaries.symmetry import add_symmetry_ghosts
from engine.boundaries.walls import extrapolate_walls_pairwise
from engine.integrate.scheme import kick_drift_pointwise, kick_pointwise, update_pressure_pointwise
from engine.integrate.timestep import stable_dt
from engine.materials.update import update_material_state_pointwise
from engine.sph.neighbours import sort_by_cell
from engine.sph.rates import compute_rates_pairwise

# clock: float64 [time, dt, next_sample]; counters: int64 [steps, particles, binding_limit, pairs, rows]
T, DT, NEXT_SAMPLE = 0, 1, 2
STEPS, COUNT, BINDING, PAIRS, ROWS = 0, 1, 2, 3, 4


class Buffers(NamedTuple):
    """Particle storage (two copies for the reorder) and scratch arrays of one run."""

    real: np.ndarray  # (N_REAL_ROWS, capacity) float64
    ints: np.ndarray  # (N_INT_ROWS, capacity) int32
    real_alt: np.ndarray
    ints_alt: np.ndarray
    art_stress: np.ndarray  # (6, capacity) artificial stress of solids
    cells: np.ndarray  # (capacity,) int64
    order: np.ndarray  # (capacity,) int64
    counts: np.ndarray  # (n_cells + 2,) int64
    flags: np.ndarray  # (errors.N_FLAGS,) int64


@parallel_kernel
def _copy(src, dst, n):
    for k in prange(n):
        for r in range(src.shape[0]):
            dst[r, k] = src[r, k]


@serial
def _evaluate(real, ints, alt_r, alt_i, n, bufs, grid, table, classes, prm, geo):
    """Steps 3–5: neighbours, pressure, walls, rates. Returns (particles, pairs, data_in_alt)."""
    if geo.periodic.axis.size > 0:
        wrap_periodic(real, ints, n, geo.periodic)
    n = sort_by_cell(real, ints, alt_r, alt_i, n, grid, True, prm.outflow, bufs.cells, bufs.order, bufs.counts,
                     bufs.flags)
    in_alt = True
    if geo.symmetry.axis.size > 0 or geo.periodic.axis.size > 0:
        n = add_symmetry_ghosts(alt_r, alt_i, n, geo.symmetry, prm.support, bufs.flags)
        n = add_periodic_images(alt_r, alt_i, n, geo.periodic, prm.support, geo.symmetry.axis.size, bufs.flags)
        n = sort_by_cell(alt_r, alt_i, real, ints, n, grid, False, prm.outflow, bufs.cells, bufs.order, bufs.counts,
                         bufs.flags)
        in_alt = False
    cur_r = alt_r if in_alt else real
    cur_i = alt_i if in_alt else ints
    update_pressure_pointwise(cur_r, cur_i, n, table, bufs.art_stress)
    extrapolate_walls_pairwise(cur_r, cur_i, n, grid, table, prm)
    pairs = compute_rates_pairwise(cur_r, cur_i, n, grid, table, classes, bufs.art_stress, prm)
    return n, pairs, in_alt


@serial
def _sample(real, ints, n, grid, table, prm, geo, clock, counters, diag):
    row = counters[ROWS]
    if row >= diag.shape[0]:
        return
    diag[row, 0] = clock[T]
    diag[row, 1] = clock[DT]
    totals = np.empty(6)
    reduce_totals(real, ints, n, totals)
    diag[row, 2:8] = totals
    n_probes = geo.probes.shape[0]
    if n_probes > 0:
        values = np.empty((n_probes, N_PROBE_QUANTITIES))
        interpolate_probes(real, ints, grid, geo.probes, table, prm, values)
        for k in range(n_probes):
            diag[row, 8 + N_PROBE_QUANTITIES * k: 8 + N_PROBE_QUANTITIES * (k + 1)] = values[k]
    counters[ROWS] = row + 1


@serial
def initialise(bufs, grid, table, classes, prm, geo, clock, counters, diag):
    """Neighbours, rates, the first dt and the first diagnostics row of a fresh or resumed state."""
    n, pairs, in_alt = _evaluate(bufs.real, bufs.ints, bufs.real_alt, bufs.ints_alt, counters[COUNT], bufs,
                                 grid, table, classes, prm, geo)
    if in_alt:
        _copy(bufs.real_alt, bufs.real, n)
        _copy(bufs.ints_alt, bufs.ints, n)
    counters[COUNT] = n
    dt, limit = stable_dt(bufs.real, bufs.ints, n, table, prm, bufs.flags)
    clock[DT] = dt
    counters[BINDING] = limit
    _sample(bufs.real, bufs.ints, n, grid, table, prm, geo, clock, counters, diag)


@serial
def advance(bufs, grid, table, classes, prm, geo, t_stop, max_steps, sample_interval, clock, counters, diag):
    """Run steps until t_stop [s], max_steps or a stability flag; state stays in bufs.real/ints."""
    cur_r, cur_i, alt_r, alt_i = bufs.real, bufs.ints, bufs.real_alt, bufs.ints_alt
    n = counters[COUNT]
    swapped = False
    for _ in range(max_steps):
        if clock[T] >= t_stop * (1.0 - 1e-12) or bufs.flags.any():
            break
        dt = min(clock[DT], t_stop - clock[T])
        kick_drift_pointwise(cur_r, cur_i, n, dt)
        n = advance_inflow(cur_r, cur_i, n, geo.inflow, dt, clock[T], bufs.flags)
        n, pairs, in_alt = _evaluate(cur_r, cur_i, alt_r, alt_i, n, bufs, grid, table, classes, prm, geo)
        if in_alt:
            cur_r, alt_r = alt_r, cur_r
            cur_i, alt_i = alt_i, cur_i
            swapped = not swapped
        kick_pointwise(cur_r, cur_i, n, dt)
        damp_absorbing_layers(cur_r, cur_i, n, table, geo.absorbing, dt)
        clock[T] += dt
        update_material_state_pointwise(cur_r, cur_i, n, table, clock[T], dt)
        counters[STEPS] += 1
        counters[PAIRS] += pairs
        new_dt, limit = stable_dt(cur_r, cur_i, n, table, prm, bufs.flags)
        clock[DT] = new_dt
        counters[BINDING] = limit
        if clock[T] >= clock[NEXT_SAMPLE] * (1.0 - 1e-12):
            _sample(cur_r, cur_i, n, grid, table, prm, geo, clock, counters, diag)
            clock[NEXT_SAMPLE] += sample_interval
    if swapped:
        _copy(cur_r, bufs.real, n)
        _copy(cur_i, bufs.ints, n)
    counters[COUNT] = n
