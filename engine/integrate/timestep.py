"""The adaptive time step and the stability checks that go with it.

dt = min(cfl h / max(c_i + |v_i|), 0.25 sqrt(h / max|a_i|), 0.125 h^2 / max nu_i, 1 / drag rate)
(Monaghan 1992 CFL and force limits; Morris et al. 1997 viscous limit; the explicit drag of a two-phase soil,
stable below 2 / its relaxation rate, SolverParams.drag_rate, times Forchheimer's 1 + b k n 2 max|v_i|, the
largest relative speed of a pair), c_i the sound speed at the particle's current state
(a stiffening law shortens dt). The binding limit is reported.
"""
from __future__ import annotations

import math

from engine import errors
from engine._jit import inline, parallel_kernel, prange, serial
from engine.materials.table import VISC
from engine.particles.fields import ACC, CSOUND, DYNAMIC, GPLANE, KIND, MAT, POS, RHO, VEL

CFL_LIMIT = 0
FORCE_LIMIT = 1
VISCOUS_LIMIT = 2
DRAG_LIMIT = 3
LIMIT_NAMES = ("cfl", "force", "viscous", "drag")


COUNTED, NOT_FINITE, NONPOSITIVE_DENSITY, NOT_COUNTED = 0, 1, 2, 3


@inline
def stability_terms(real, ints, i, table):
    """(what particle i is, c + |v| [m/s], |v| [m/s], |a| [m/s^2], nu [m^2/s]): COUNTED for a dynamic, non-ghost
    particle with a finite state and a positive density, NOT_FINITE, NONPOSITIVE_DENSITY, else NOT_COUNTED."""
    if ints[KIND, i] != DYNAMIC or ints[GPLANE, i] >= 0:
        return NOT_COUNTED, 0.0, 0.0, 0.0, 0.0
    v2 = real[VEL, i] ** 2 + real[VEL + 1, i] ** 2 + real[VEL + 2, i] ** 2
    a2 = real[ACC, i] ** 2 + real[ACC + 1, i] ** 2 + real[ACC + 2, i] ** 2
    rho = real[RHO, i]
    check = v2 + a2 + rho + real[POS, i] + real[POS + 1, i] + real[POS + 2, i]
    if not math.isfinite(check):
        return NOT_FINITE, 0.0, 0.0, 0.0, 0.0
    if rho <= 0.0:
        return NONPOSITIVE_DENSITY, 0.0, 0.0, 0.0, 0.0
    speed = math.sqrt(v2)
    return COUNTED, real[CSOUND, i] + speed, speed, math.sqrt(a2), table[ints[MAT, i], VISC] / rho


@parallel_kernel
def _reduce(real, ints, n, table):
    signal = 0.0
    acc = 0.0
    nu = 0.0
    speed = 0.0
    bad = 0
    nonpositive = 0
    for i in prange(n):
        state, signal_i, speed_i, acc_i, nu_i = stability_terms(real, ints, i, table)
        if state == NOT_FINITE:
            bad += 1
        elif state == NONPOSITIVE_DENSITY:
            nonpositive += 1
        signal = max(signal, signal_i)
        speed = max(speed, speed_i)
        acc = max(acc, acc_i)
        nu = max(nu, nu_i)
    return signal, acc, nu, speed, bad, nonpositive


@serial
def stable_dt(real, ints, n, table, prm, flags):
    """Stable dt [s] and the index of the binding limit; sets the NaN, negative-density and collapse flags."""
    signal, acc, nu, speed, bad, nonpositive = _reduce(real, ints, n, table)
    return dt_from_maxima(signal, acc, nu, speed, bad, nonpositive, prm, flags)


@inline
def dt_from_maxima(signal, acc, nu, speed, bad, nonpositive, prm, flags):
    """stable_dt from the particles' largest c + |v|, |a|, nu and |v| and the counts of non-finite and non-positive
    density states (also the CUDA loop's, engine.integrate.cuda_loop, which reduces them on the device)."""
    if bad > 0:
        flags[errors.NAN] = 1
    if nonpositive > 0:
        flags[errors.NEGATIVE_DENSITY] = 1
    cfl = prm.cfl * prm.h / signal if signal > 0.0 else 1e30
    force = 0.25 * math.sqrt(prm.h / acc) if acc > 0.0 else 1e30
    visc = 0.125 * prm.h * prm.h / nu if nu > 0.0 else 1e30
    dt, limit = cfl, CFL_LIMIT
    if force < dt:
        dt, limit = force, FORCE_LIMIT
    if visc < dt:
        dt, limit = visc, VISCOUS_LIMIT
    drag = prm.drag_rate * (1.0 + 2.0 * prm.drag_growth * speed)
    if drag > 0.0 and 1.0 / drag < dt:
        dt, limit = 1.0 / drag, DRAG_LIMIT
    if dt < prm.min_dt:
        flags[errors.DT_COLLAPSE] = 1
    return dt, limit
