"""Nozzle inflow by a buffer of particles moving at the prescribed jet velocity.

Buffer particles (kind INFLOW) sit inside the nozzle, a few kernel supports long, and act as neighbours
of the jet's leading particles. Each step they advance by v dt; one that crosses the nozzle exit plane
becomes an ordinary fluid particle and, while the jet runs, a new buffer particle takes its place one
buffer length upstream, so the jet is fed continuously.
"""
from __future__ import annotations

from engine import errors
from engine._jit import serial
from engine.particles.fields import DYNAMIC, GPLANE, INFLOW, KIND, POS, POS0, VEL


@serial
def advance_inflow(real, ints, n, geo, dt, time, flags):
    """Move buffer particles, release those past the exit and refill; returns the new particle count."""
    if not geo.has_inflow:
        return n
    total = n
    capacity = real.shape[1]
    d = geo.inflow_direction
    for i in range(n):
        if ints[KIND, i] != INFLOW or ints[GPLANE, i] >= 0:
            continue
        past = 0.0
        for a in range(3):
            real[POS + a, i] += dt * real[VEL + a, i]
            past += (real[POS + a, i] - geo.inflow_exit[a]) * d[a]
        if past < 0.0:
            continue
        ints[KIND, i] = DYNAMIC
        if time >= geo.inflow_stop_time:
            continue
        if total >= capacity:
            flags[errors.CAPACITY] = 1
            return total
        real[:, total] = real[:, i]
        ints[:, total] = ints[:, i]
        ints[KIND, total] = INFLOW
        for a in range(3):
            real[POS + a, total] -= geo.inflow_buffer_length * d[a]
            real[POS0 + a, total] = real[POS + a, total]
        total += 1
    return total
