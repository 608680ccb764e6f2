"""Nozzle inflow by a buffer of particles moving at the scheduled jet velocity.

Buffer particles (kind INFLOW) sit inside the nozzle, a few kernel supports long, and act as neighbours
of the jet's leading particles. Each step they move at the schedule's speed along the jet; one that
crosses the nozzle exit plane becomes an ordinary fluid particle and, while the jet is on, a new buffer
particle takes its place one buffer length upstream, so the jet is fed continuously. The schedule is a
list of periods (start, end, speed): between periods the nozzle is shut (the buffer rests), so a pulsed
jet is data, not code.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from engine import errors
from engine._jit import inline, serial
from engine.particles.copy import copy_particle
from engine.particles.fields import DYNAMIC, GPLANE, INFLOW, KIND, POS, POS0, VEL


class Inflow(NamedTuple):
    """A nozzle: exit plane, jet direction, buffer length and the on-periods of its schedule."""

    active: bool  # False: no nozzle
    exit: np.ndarray  # (3,) a point of the nozzle exit plane [m]
    direction: np.ndarray  # (3,) unit jet direction
    buffer_length: float  # buffer length along the jet [m]
    schedule: np.ndarray  # (n_periods, 3): start [s], end [s], jet speed [m/s]; shut outside the periods


def no_inflow() -> Inflow:
    """The Inflow of a scenario without a nozzle."""
    return Inflow(active=False, exit=np.zeros(3), direction=np.array([0.0, 0.0, -1.0]), buffer_length=0.0,
                  schedule=np.zeros((0, 3)))


def nozzle(exit_point, direction, buffer_length: float, periods) -> Inflow:
    """An Inflow from its exit point [m], direction, buffer length [m] and (start, end, speed) periods."""
    return Inflow(active=True, exit=np.asarray(exit_point, dtype=np.float64),
                  direction=np.asarray(direction, dtype=np.float64), buffer_length=float(buffer_length),
                  schedule=np.asarray(periods, dtype=np.float64).reshape(-1, 3))


@inline
def scheduled_speed(schedule, time):
    """Jet speed [m/s] at `time` [s]: that of the period holding it, 0 while the nozzle is shut."""
    for k in range(schedule.shape[0]):
        if schedule[k, 0] <= time < schedule[k, 1]:
            return schedule[k, 2]
    return 0.0


@serial
def advance_inflow(real, ints, n, inflow, dt, time, flags):
    """Move buffer particles, release those past the exit and refill; returns the new particle count."""
    if not inflow.active:
        return n
    total = n
    speed = scheduled_speed(inflow.schedule, time)
    for i in range(n):
        if not move_buffer_particle(real, ints, i, inflow, speed, dt):
            continue
        if total >= real.shape[1]:
            flags[errors.CAPACITY] = 1
            return total
        refill_behind(real, ints, i, total, inflow)
        total += 1
    return total


@inline
def move_buffer_particle(real, ints, i, inflow, speed, dt):
    """Move nozzle particle i at the jet `speed` [m/s] by dt [s] and release it (DYNAMIC) once past the exit;
    returns whether it was released while the jet runs, so the buffer needs a particle behind it."""
    if ints[KIND, i] != INFLOW or ints[GPLANE, i] >= 0:
        return False
    d = inflow.direction
    past = 0.0
    for a in range(3):
        real[VEL + a, i] = speed * d[a]
        real[POS + a, i] += dt * real[VEL + a, i]
        past += (real[POS + a, i] - inflow.exit[a]) * d[a]
    if past < 0.0:
        return False
    ints[KIND, i] = DYNAMIC
    return speed > 0.0


@inline
def refill_behind(real, ints, i, slot, inflow):
    """Slot `slot` <- a nozzle particle one buffer length behind released particle i."""
    copy_particle(real, ints, i, slot)
    ints[KIND, slot] = INFLOW
    for a in range(3):
        real[POS + a, slot] -= inflow.buffer_length * inflow.direction[a]
        real[POS0 + a, slot] = real[POS + a, slot]
