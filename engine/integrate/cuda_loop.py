"""The time loop on an NVIDIA GPU (spec `numerics.backend = "cuda"`, numba-cuda).

The steps of the CPU loop (engine.integrate.loop, whose docstring lists them), each a CUDA kernel of one thread
per particle that calls the CPU loop's own per-particle functions (kick_drift_at, rates_of, extrapolate_wall,
update_material_state_at, ...): the physics is written once, and numba-cuda compiles those Numba functions for
the device. The state stays on the device between calls; the host drives the steps and makes four small
reads per step (the skin's re-sort trigger; the tally, maxima and flags that set dt,
engine.integrate.timestep.dt_from_maxima).
The cell sort bins on the device with atomics, takes the bins' prefix sum on the host, scatters with atomics
and restores each bin's particle order with a pass per bin, so particles end in the CPU sort's order and the
pair sums run in the same order. Samples and outputs copy the state back to the host.

Serial steps of the CPU loop (symmetry ghosts, periodic images, the nozzle's refills) are a marking pass, a
prefix sum of the marks on the host, and a writing pass, so appended particles take the CPU's slots too.
Scratch arrays are the kernels' local arrays, passed down: no function of a step allocates, so the kernels
compile without numba-cuda's device heap (NRT).

Under numba-cuda's simulator (NUMBA_ENABLE_CUDASIM=1) the kernels run as Python on the CPU, and so does the
rest of the engine (engine._jit): that is how the tests compare this loop with the CPU's.
"""
from __future__ import annotations

import numpy as np

from engine import errors
from engine._jit import CUDA_SIMULATOR, cuda_target
from engine.boundaries.absorbing import damp_in_layers
from engine.boundaries.ghosts import refresh_image
from engine.boundaries.inflow import move_buffer_particle, refill_behind, scheduled_speed
from engine.boundaries.periodic import images_wanted, shift_into, wrap_at
from engine.boundaries.symmetry import mirror_into, mirror_wanted
from engine.boundaries.walls import extrapolate_wall
from engine.errors import BackendUnavailable
from engine.integrate import loop
from engine.integrate.scheme import kick_at, kick_drift_at, update_pressure_at
from engine.integrate.timestep import NONPOSITIVE_DENSITY, NOT_FINITE, dt_from_maxima, stability_terms
from engine.materials.table import IS_SOLID
from engine.materials.update import update_material_state_at
from engine.particles.fields import DYNAMIC, GPLANE, KIND, POS, WALL
from engine.sph import hourglass, pairs
from engine.sph.axisymmetric import planar_mass_at, reflect_at
from engine.sph.neighbours import moved_from, sort_bin
from engine.sph.rates import rates_of

try:
    cuda = cuda_target()
except ImportError as exc:  # numba-cuda not installed
    raise BackendUnavailable("numerics.backend = 'cuda' needs numba-cuda: pip install 'jetsph[cuda]' "
                             "(numba-cuda[cu12])") from exc

THREADS = 128  # threads per block
SIMULATOR_THREADS = 4
N_HOURGLASS_SUMS = hourglass.N_SUMS  # module constants: CUDA local arrays need compile-time shapes
N_PAIR_SUMS = pairs.N_SUMS
# tally slots (int64): pairs, particles beyond the skin, non-finite states, non-positive densities
PAIRS, BEYOND, NOT_FINITE_STATES, NONPOSITIVE_STATES = 0, 1, 2, 3
N_TALLY = 4
# maxima slots (float64): c + |v|, |a|, nu, |v|
SIGNAL, ACCELERATION, VISCOSITY, SPEED = 0, 1, 2, 3



# ---------------------------------------------------------------------------------------------- kernels
# Grid-stride loops: a launch of any size covers every particle (the simulator runs one small block).
@cuda.jit(cache=True)
def _kick_drift(real, ints, n, dt):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        if ints[KIND, i] == DYNAMIC and ints[GPLANE, i] < 0:
            kick_drift_at(real, ints, i, dt)


@cuda.jit(cache=True)
def _kick(real, ints, n, dt):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        if ints[KIND, i] == DYNAMIC and ints[GPLANE, i] < 0:
            kick_at(real, ints, i, dt)


@cuda.jit(cache=True)
def _damp(real, ints, n, table, layers, dt):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        if ints[KIND, i] == DYNAMIC and ints[GPLANE, i] < 0:
            damp_in_layers(real, ints, i, table, layers, dt)


@cuda.jit(cache=True)
def _update_pressure(real, ints, n, table, art_stress, ambient):
    mats = cuda.local.array((3, 3, 3), np.float64)
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        if ints[KIND, i] == DYNAMIC:
            update_pressure_at(real, ints, i, table, art_stress, ambient, mats)


@cuda.jit(cache=True)
def _walls(real, ints, n, grid, table, prm, any_solid, dynamic_before):
    ranges = cuda.local.array((2, 25), np.int64)
    s_sum = cuda.local.array(6, np.float64)
    u_sum = cuda.local.array(3, np.float64)
    for w in range(cuda.grid(1), n, cuda.gridsize(1)):
        if ints[KIND, w] == WALL and ints[GPLANE, w] < 0:
            extrapolate_wall(real, ints, w, grid, table, prm, ranges, s_sum, u_sum, any_solid, dynamic_before)


@cuda.jit(cache=True)
def _rates(real, ints, n, grid, table, classes, art_stress, prm, tally):
    ranges = cuda.local.array((2, 25), np.int64)
    s_i = cuda.local.array(6, np.float64)
    grad_v = cuda.local.array((3, 3), np.float64)
    moment = cuda.local.array((3, 3), np.float64)
    hg = cuda.local.array(N_HOURGLASS_SUMS, np.float64)
    hg_mats = cuda.local.array((3, 3, 3), np.float64)
    s_full = cuda.local.array((3, 3), np.float64)
    ds = cuda.local.array(6, np.float64)
    sums = cuda.local.array(N_PAIR_SUMS, np.float64)
    found = 0
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        if ints[KIND, i] == DYNAMIC and ints[GPLANE, i] < 0:
            found += rates_of(real, ints, i, grid, table, classes, art_stress, prm, ranges, s_i, grad_v, moment,
                              hg, hg_mats, s_full, ds, sums)
    cuda.atomic.add(tally, PAIRS, found)


@cuda.jit(cache=True)
def _update_material(real, ints, n, table, layers, time, dt):
    mats = cuda.local.array((3, 3, 3), np.float64)
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        if ints[KIND, i] == DYNAMIC and ints[GPLANE, i] < 0:
            update_material_state_at(real, ints, i, table, layers, time, dt, mats)


@cuda.jit(cache=True)
def _stability(real, ints, n, table, maxima, tally):
    signal = acc = nu = speed = 0.0
    not_finite = nonpositive = 0
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        state, signal_i, speed_i, acc_i, nu_i = stability_terms(real, ints, i, table)
        not_finite += state == NOT_FINITE
        nonpositive += state == NONPOSITIVE_DENSITY
        signal = max(signal, signal_i)
        speed = max(speed, speed_i)
        acc = max(acc, acc_i)
        nu = max(nu, nu_i)
    cuda.atomic.add(tally, NOT_FINITE_STATES, not_finite)
    cuda.atomic.add(tally, NONPOSITIVE_STATES, nonpositive)
    cuda.atomic.max(maxima, SIGNAL, signal)
    cuda.atomic.max(maxima, ACCELERATION, acc)
    cuda.atomic.max(maxima, VISCOSITY, nu)
    cuda.atomic.max(maxima, SPEED, speed)


@cuda.jit(cache=True)
def _moved(real, reference, n, limit, tally):
    beyond = 0
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        beyond += moved_from(real, reference, i, limit)
    if beyond > 0:
        cuda.atomic.add(tally, BEYOND, beyond)


@cuda.jit(cache=True)
def _remember(real, reference, n):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        for a in range(3):
            reference[a, i] = real[POS + a, i]


@cuda.jit(cache=True)
def _bin(real, ints, n, grid, drop_ghosts, outflow, flags, cells, counts):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        c = sort_bin(real, ints, i, grid, drop_ghosts, outflow, flags)
        cells[i] = c
        cuda.atomic.add(counts, c, 1)


@cuda.jit(cache=True)
def _scatter(cells, n, cursor, order):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        order[cuda.atomic.add(cursor, cells[i], 1)] = i


@cuda.jit(cache=True)
def _order_bins(bounds, order, n_bins):
    """Each bin's particles back in index order (insertion sort; a bin holds a few): the CPU's stable order."""
    for c in range(cuda.grid(1), n_bins, cuda.gridsize(1)):
        for k in range(bounds[c] + 1, bounds[c + 1]):
            value = order[k]
            m = k - 1
            while m >= bounds[c] and order[m] > value:
                order[m + 1] = order[m]
                m -= 1
            order[m + 1] = value


@cuda.jit(cache=True)
def _gather(data, order, n, out):
    """out[:, k] <- data[:, order[k]] for k < n (the sort's reorder, into the spare buffer)."""
    for k in range(cuda.grid(1), n, cuda.gridsize(1)):
        for row in range(data.shape[0]):
            out[row, k] = data[row, order[k]]


@cuda.jit(cache=True)
def _wrap(real, ints, n, periodic):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        wrap_at(real, ints, i, periodic)


@cuda.jit(cache=True)
def _mirror_marks(real, ints, n, a, c, reach, marks):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        marks[i] = 1 if mirror_wanted(real, ints, i, a, c, reach) else 0


@cuda.jit(cache=True)
def _mirror_images(real, ints, n, total, index, a, c, marks, offsets, sources):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        if marks[i] != 0:
            slot = total + offsets[i]
            mirror_into(real, ints, i, slot, index, a, c)
            sources[slot] = i


@cuda.jit(cache=True)
def _periodic_marks(real, ints, n, a, lower, upper, reach, marks):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        marks[i] = images_wanted(real, ints, i, a, lower, upper, reach)


@cuda.jit(cache=True)
def _periodic_images(real, ints, n, total, index, a, period, marks, offsets, sources):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        slot = total + offsets[i]
        for side in range(2):  # as engine.boundaries.periodic.add_periodic_images: lower face first
            if marks[i] & (1 << side):
                shift_into(real, ints, i, slot, index, a, period if side == 0 else -period)
                sources[slot] = i
                slot += 1


@cuda.jit(cache=True)
def _invert_order(order, n, inverse):
    for k in range(cuda.grid(1), n, cuda.gridsize(1)):
        inverse[order[k]] = k


@cuda.jit(cache=True)
def _list_ghosts(owned, n, sources, inverse, ghost_list):
    """engine.boundaries.ghosts.index_ghosts after _invert_order."""
    for g in range(owned + cuda.grid(1), n, cuda.gridsize(1)):
        ghost_list[0, g - owned] = inverse[g]
        ghost_list[1, g - owned] = inverse[sources[g]]


@cuda.jit(cache=True)
def _refresh(real, ints, ghost_list, count, index, planes, periodic, walls_only):
    for k in range(cuda.grid(1), count, cuda.gridsize(1)):
        g, src = ghost_list[0, k], ghost_list[1, k]
        if ints[GPLANE, g] == index and (not walls_only or ints[KIND, g] == WALL):
            refresh_image(real, ints, g, src, index, planes, periodic)


@cuda.jit(cache=True)
def _move_buffer(real, ints, n, inflow, speed, dt, marks):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        marks[i] = 1 if move_buffer_particle(real, ints, i, inflow, speed, dt) else 0


@cuda.jit(cache=True)
def _refill_buffer(real, ints, n, total, inflow, marks, offsets):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        if marks[i] != 0:
            refill_behind(real, ints, i, total + offsets[i], inflow)


@cuda.jit(cache=True)
def _reflect(real, ints, n):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        reflect_at(real, ints, i)


@cuda.jit(cache=True)
def _planar_masses(real, ints, n, floor):
    for i in range(cuda.grid(1), n, cuda.gridsize(1)):
        planar_mass_at(real, ints, i, floor)


def _launch(kernel, count, *args) -> None:
    """kernel over `count` items: a thread each on a GPU, SIMULATOR_THREADS in all under the simulator (which
    runs a Python thread per CUDA thread)."""
    if count > 0:
        blocks, threads = (1, SIMULATOR_THREADS) if CUDA_SIMULATOR else ((count + THREADS - 1) // THREADS, THREADS)
        kernel[blocks, threads](*args)


def _on_device(arrays):
    """A NamedTuple with its arrays copied to the device (its scalars as they are)."""
    return type(arrays)(*[cuda.to_device(np.ascontiguousarray(a)) if isinstance(a, np.ndarray) else a
                          for a in arrays])


# ------------------------------------------------------------------------------------------------- loop
class CudaLoop:
    """The device copy of one run's state, and `advance`, the CPU loop's `advance` (same arguments) on it."""

    def __init__(self):
        if not cuda.is_available():
            raise BackendUnavailable("numerics.backend = 'cuda' but no CUDA GPU was found (numba-cuda's "
                                     "cuda.is_available() is False); use numerics.backend = 'cpu'")
        self.device = None

    def _upload(self, bufs, grid, table, classes, geo) -> None:
        d = {name: cuda.to_device(getattr(bufs, name)) for name in
             ("real", "ints", "art_stress", "cells", "order", "flags", "sorted_position", "dynamic_before",
              "ghost_source", "ghost_list")}
        d["grid"] = _on_device(grid)
        d["table"], d["classes"] = cuda.to_device(table), cuda.to_device(classes)
        for name in ("absorbing", "symmetry", "periodic", "inflow"):
            d[name] = _on_device(getattr(geo, name))
        d["counts"] = cuda.device_array(grid.start.size + 1, dtype=np.int64)  # every cell, overflow, discarded
        d["cursor"] = cuda.device_array(grid.start.size + 1, dtype=np.int64)
        d["bounds"] = cuda.device_array(grid.start.size + 2, dtype=np.int64)
        d["real_spare"] = cuda.device_array_like(bufs.real)  # the sort's reorder target (device memory: 2x state)
        d["ints_spare"] = cuda.device_array_like(bufs.ints)
        d["marks"] = cuda.device_array(bufs.real.shape[1], dtype=np.int64)  # per particle: images or refills
        d["offsets"] = cuda.device_array(bufs.real.shape[1], dtype=np.int64)
        d["tally"] = cuda.device_array(N_TALLY, dtype=np.int64)
        d["maxima"] = cuda.device_array(4, dtype=np.float64)
        self.device = d
        self.any_solid = bool(table[:, IS_SOLID].max() > 0.0)

    def to_host(self, bufs, grid) -> None:
        """Copy the device state into the host buffers (for outputs, samples and checkpoints)."""
        if self.device is None:
            return
        d = self.device
        for name in ("real", "ints", "art_stress", "sorted_position"):
            d[name].copy_to_host(getattr(bufs, name))
        d["grid"].start.copy_to_host(grid.start)

    # ------------------------------------------------------------------------------- appended particles
    def _offsets(self, upto, count_of) -> int:
        """Exclusive prefix sum of count_of(marks) over [0, upto) into d["offsets"] (on the host); the total."""
        if upto == 0:
            return 0
        counts = count_of(self.device["marks"][:upto].copy_to_host())
        offsets = np.cumsum(counts) - counts
        self.device["offsets"][:upto].copy_to_device(offsets)
        return int(counts.sum())

    def _room(self, total, count, flags) -> bool:
        if total + count > self.device["real"].shape[1]:
            flags[errors.CAPACITY] = 1
            return False
        return True

    def _add_images(self, n, geo, reach, flags) -> int:
        """engine.boundaries.symmetry.add_symmetry_ghosts then periodic.add_periodic_images, each plane or axis
        over the particles and the earlier images, placed in the CPU's order (marks, then a prefix sum)."""
        d = self.device
        total = n
        planes, periodic = geo.symmetry, geo.periodic
        for k in range(planes.axis.size):
            a, c = int(planes.axis[k]), float(planes.position[k])
            _launch(_mirror_marks, total, d["real"], d["ints"], total, a, c, reach, d["marks"])
            count = self._offsets(total, lambda m: m)
            if not self._room(total, count, flags):
                return total
            _launch(_mirror_images, total, d["real"], d["ints"], total, total, k, a, c, d["marks"], d["offsets"],
                    d["ghost_source"])
            total += count
        for k in range(periodic.axis.size):
            a, lower, upper = int(periodic.axis[k]), float(periodic.lower[k]), float(periodic.upper[k])
            _launch(_periodic_marks, total, d["real"], d["ints"], total, a, lower, upper, reach, d["marks"])
            count = self._offsets(total, lambda m: (m & 1) + (m >> 1))
            if not self._room(total, count, flags):
                return total
            _launch(_periodic_images, total, d["real"], d["ints"], total, total, planes.axis.size + k, a,
                    upper - lower, d["marks"], d["offsets"], d["ghost_source"])
            total += count
        return total

    def _inflow(self, n, inflow, dt, time, flags) -> int:
        """engine.boundaries.inflow.advance_inflow: buffer moved on the device, refills placed in order."""
        if not inflow.active:
            return n
        d = self.device
        _launch(_move_buffer, n, d["real"], d["ints"], n, d["inflow"], scheduled_speed(inflow.schedule, time), dt,
                d["marks"])
        count = self._offsets(n, lambda m: m)
        if count == 0 or not self._room(n, count, flags):
            return n
        _launch(_refill_buffer, n, d["real"], d["ints"], n, n, d["inflow"], d["marks"], d["offsets"])
        return n + count

    def _refresh(self, geo, count, walls_only) -> None:
        d = self.device
        for index in range(geo.symmetry.axis.size + geo.periodic.axis.size):  # corners after their sources
            _launch(_refresh, count, d["real"], d["ints"], d["ghost_list"], count, index, d["symmetry"],
                    d["periodic"], walls_only)

    # ---------------------------------------------------------------------------------------- neighbours
    def _sort(self, n, prm, drop_ghosts) -> int:
        d = self.device
        d["counts"].copy_to_device(np.zeros(d["counts"].size, dtype=np.int64))
        _launch(_bin, n, d["real"], d["ints"], n, d["grid"], drop_ghosts, prm.outflow, d["flags"], d["cells"],
                d["counts"])
        bounds = np.zeros(d["bounds"].size, dtype=np.int64)
        np.cumsum(d["counts"].copy_to_host(), out=bounds[1:])
        n_cells = d["grid"].start.size - 1
        d["grid"].start.copy_to_device(bounds[: n_cells + 1])
        d["cursor"].copy_to_device(bounds[:-1])
        d["bounds"].copy_to_device(bounds)
        _launch(_scatter, n, d["cells"], n, d["cursor"], d["order"])
        _launch(_order_bins, bounds.size - 1, d["bounds"], d["order"], bounds.size - 1)
        kept = int(bounds[n_cells + 1])  # escaped particles stay after every cell, dropped ghosts after them
        for name in ("real", "ints"):  # reordered into the spare buffer, which becomes the state
            _launch(_gather, kept, d[name], d["order"], kept, d[name + "_spare"])
            d[name], d[name + "_spare"] = d[name + "_spare"], d[name]
        return kept

    def _neighbours(self, n, prm, geo, flags, counters) -> int:
        """engine.integrate.loop._neighbours on the device."""
        d = self.device
        if geo.periodic.axis.size > 0:
            _launch(_wrap, n, d["real"], d["ints"], n, d["periodic"])
        n = self._sort(n, prm, True)
        counters[loop.GHOSTS] = 0
        if geo.symmetry.axis.size > 0 or geo.periodic.axis.size > 0:
            owned = n
            n = self._add_images(n, geo, prm.search_radius, flags)
            n = self._sort(n, prm, False)
            _launch(_invert_order, n, d["order"], n, d["cells"])
            _launch(_list_ghosts, n - owned, owned, n, d["ghost_source"], d["cells"], d["ghost_list"])
            counters[loop.GHOSTS] = n - owned
        _launch(_remember, n, d["real"], d["sorted_position"], n)
        kind = d["ints"][KIND].copy_to_host()[:n]
        before = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(kind == DYNAMIC, out=before[1:])
        d["dynamic_before"][: n + 1].copy_to_device(before)
        counters[loop.SORTS] += 1
        return n

    def _evaluate(self, n, resort, prm, geo, flags, counters) -> int:
        """engine.integrate.loop._evaluate on the device."""
        d = self.device
        ghosts = int(counters[loop.GHOSTS])
        if resort:
            n = self._neighbours(n, prm, geo, flags, counters)
            ghosts = int(counters[loop.GHOSTS])
        elif ghosts > 0:
            self._refresh(geo, ghosts, False)
        if prm.axisymmetric:
            _launch(_planar_masses, n, d["real"], d["ints"], n, prm.axis_floor)
        _launch(_update_pressure, n, d["real"], d["ints"], n, d["table"], d["art_stress"], prm.ambient_pressure)
        _launch(_walls, n, d["real"], d["ints"], n, d["grid"], d["table"], prm, self.any_solid, d["dynamic_before"])
        if ghosts > 0:
            self._refresh(geo, ghosts, True)
        _launch(_rates, n, d["real"], d["ints"], n, d["grid"], d["table"], d["classes"], d["art_stress"], prm,
                d["tally"])
        return n

    # --------------------------------------------------------------------------------------------- steps
    def _stable_dt(self, n, prm, flags):
        d = self.device
        d["maxima"].copy_to_device(np.zeros(4))
        _launch(_stability, n, d["real"], d["ints"], n, d["table"], d["maxima"], d["tally"])
        tally, maxima = d["tally"].copy_to_host(), d["maxima"].copy_to_host()
        flags |= d["flags"].copy_to_host()
        dt, limit = dt_from_maxima(maxima[SIGNAL], maxima[ACCELERATION], maxima[VISCOSITY], maxima[SPEED],
                                   tally[NOT_FINITE_STATES], tally[NONPOSITIVE_STATES], prm, flags)
        return dt, limit, tally

    def _sample(self, n, bufs, grid, table, prm, geo, clock, counters, diag) -> None:
        self.to_host(bufs, grid)
        loop.sample_diagnostics(bufs.real, bufs.ints, n, grid, table, prm, geo, clock, counters, diag)

    def advance(self, bufs, grid, table, classes, prm, geo, t_stop, max_steps, sample_interval, clock, counters,
                diag, start) -> None:
        """engine.integrate.loop.advance on the device; `start` (a fresh or restored host state) uploads it."""
        prm = _on_device(prm)
        n = int(counters[loop.COUNT])
        reset = np.zeros(N_TALLY, dtype=np.int64)
        flags = bufs.flags
        if start:
            self._upload(bufs, grid, table, classes, geo)
            self.device["tally"].copy_to_device(reset)
            n = self._evaluate(n, True, prm, geo, flags, counters)
            clock[loop.DT], counters[loop.BINDING], _ = self._stable_dt(n, prm, flags)
            self._sample(n, bufs, grid, table, prm, geo, clock, counters, diag)
        d = self.device
        layers = geo.absorbing.axis.size > 0
        for _ in range(max_steps):
            if clock[loop.T] >= t_stop * (1.0 - 1e-12) or flags.any():
                break
            dt = min(clock[loop.DT], t_stop - clock[loop.T])
            d["tally"].copy_to_device(reset)
            _launch(_kick_drift, n, d["real"], d["ints"], n, dt)
            n_before = n
            n = self._inflow(n, geo.inflow, dt, clock[loop.T], flags)
            if prm.axisymmetric:
                _launch(_reflect, n, d["real"], d["ints"], n)
            _launch(_moved, n, d["real"], d["sorted_position"], n, 0.5 * prm.skin, d["tally"])
            resort = n != n_before or d["tally"].copy_to_host()[BEYOND] > 0
            n = self._evaluate(n, resort, prm, geo, flags, counters)
            _launch(_kick, n, d["real"], d["ints"], n, dt)
            if layers:
                _launch(_damp, n, d["real"], d["ints"], n, d["table"], d["absorbing"], dt)
            clock[loop.T] += dt
            _launch(_update_material, n, d["real"], d["ints"], n, d["table"], d["absorbing"], clock[loop.T], dt)
            new_dt, limit, tally = self._stable_dt(n, prm, flags)
            counters[loop.STEPS] += 1
            counters[loop.PAIRS] += tally[PAIRS]
            clock[loop.DT] = new_dt
            counters[loop.BINDING] = limit
            if clock[loop.T] >= clock[loop.NEXT_SAMPLE] * (1.0 - 1e-12):
                self._sample(n, bufs, grid, table, prm, geo, clock, counters, diag)
                clock[loop.NEXT_SAMPLE] += sample_interval
        counters[loop.COUNT] = n
        if flags.any():  # the caller raises them and keeps the host's state: the state of that step
            self.to_host(bufs, grid)
