"""Elastic bending: the oscillating cantilever plate of Gray, Monaghan & Swift (2001, Comput. Methods Appl.
Mech. Engrg. 190, §5.1), the standard SPH test of the Jaumann-rate solid with artificial stress.

A plate L = 0.2 m, H = 0.02 m (E = 2 MPa, nu = 0.3975, rho = 1000 kg/m^3, plane strain) is clamped at x = 0
by a `held` block of the same material (4 dx long) and starts in its first bending mode with tip speed
V_f c0 (V_f = 0.001, c0 = sqrt(K / rho): 0.057 m/s, tip amplitude 2.3 mm, linear). Thin-plate theory:
omega^2 = E H^2 k^4 / (12 rho (1 - nu^2)), kL = 1.875 (as in Gray et al.), period T = 0.2540 s. The
period is read from the zero crossings of the tip speed (T/4 and 3T/4). SPH under-resolves the bending stiffness near the free faces (kernel truncation over
2.6 dx of a 10 dx plate) and smears the clamp, so the period converges from above as dx shrinks.
Measured: dx = H/8: +23.9 %, dx = H/12: +16.6 %; first-order extrapolation to dx = 0: +2.0 % (before, at
H/10 and H/16: +19.6 %, +13.4 %, +3.2 %; the coarser pair costs 2x less CI time). Tolerances: the error
must shrink by at least 20 % under the 1.5x refinement (convergence), and the extrapolated period must be within 5 % of theory (Timoshenko shear and rotary inertia alone lower the
frequency ~1-2 % at L/H = 10).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.particles.particle_set import field_view, set_field
from engine.scenarios import build
from engine.spec.materials import ElasticMaterial
from engine.spec.models import BoxBody, CustomSpec

L, H = 0.2, 0.02  # [m]
E, NU, RHO = 2.0e6, 0.3975, 1000.0
KL = 1.875104
K = KL / L
OMEGA = math.sqrt(E * H ** 2 * K ** 4 / (12.0 * RHO * (1.0 - NU ** 2)))
PERIOD = 2.0 * math.pi / OMEGA
END = PERIOD  # one theoretical period: past the 3T/4 crossing of a period up to 30 % longer [s]
SAMPLES = 160  # tip-speed samples up to END [-]
V_TIP = 0.001 * math.sqrt(E / (3.0 * (1.0 - 2.0 * NU)) / RHO)  # [m/s]


def _mode(x):
    """First clamped-free bending mode shape of a cantilever (Euler-Bernoulli)."""
    return ((math.sin(KL) + math.sinh(KL)) * (np.cos(K * x) - np.cosh(K * x))
            - (math.cos(KL) + math.cosh(KL)) * (np.sin(K * x) - np.sinh(K * x)))


def _period(dx: float) -> tuple[float, float]:
    """(measured period [s], largest displacement of a held particle [m])."""
    plate = ElasticMaterial(density=RHO, young_modulus=E, poisson_ratio=NU, av_alpha=1.0, av_beta=1.0,
                            artificial_stress=0.3)
    spec = CustomSpec(dimension=2, particle_spacing=dx, end_time=END, output_interval=END, gravity=0.0,
                      materials={"plate": plate},
                      bodies=[BoxBody(material="plate", lower=(-4 * dx, -H / 2), upper=(0.0, H / 2), held=True),
                              BoxBody(material="plate", lower=(0.0, -H / 2), upper=(L, H / 2))])
    state = build(spec)
    pos = field_view(state.buffers.real, state.buffers.ints, "position", state.n).copy()
    vel = np.zeros((state.n, 3))
    free = pos[:, 0] > 0.0
    vel[free, 2] = V_TIP * _mode(pos[free, 0]) / _mode(L)
    set_field(state.buffers.real, state.buffers.ints, "velocity", vel)
    sim = Simulation(state)
    sim.initialise()
    times, tip_speed = [], []
    for k in range(1, SAMPLES + 1):
        sim.advance_to(END * k / SAMPLES)
        p0 = sim.field("initial_position")
        tip = np.argmin((p0[:, 0] - p0[:, 0].max()) ** 2 + p0[:, 2] ** 2)
        times.append(sim.time)
        tip_speed.append(sim.field("velocity")[tip, 2])
    t, v = np.array(times), np.array(tip_speed)
    crossings = [t[j] - v[j] * (t[j + 1] - t[j]) / (v[j + 1] - v[j]) for j in range(len(v) - 1)
                 if (v[j] > 0.0) != (v[j + 1] > 0.0)]
    held = sim.field("initial_position")[:, 0] < 0.0
    drift = float(np.abs(sim.field("position")[held] - sim.field("initial_position")[held]).max())
    return 2.0 * (crossings[1] - crossings[0]), drift


@pytest.fixture(scope="module")
def periods():
    return {dx: _period(dx) for dx in (H / 8, H / 12)}


def test_clamp_holds(periods):
    assert all(drift == 0.0 for _, drift in periods.values())


def test_period_converges_to_thin_plate_theory(periods):
    (coarse, _), (fine, _) = periods[H / 8], periods[H / 12]
    err_coarse, err_fine = coarse / PERIOD - 1.0, fine / PERIOD - 1.0
    assert abs(err_fine) < 0.8 * abs(err_coarse), (coarse, fine, PERIOD)
    dx1, dx2 = H / 8, H / 12
    extrapolated = (fine * dx1 - coarse * dx2) / (dx1 - dx2)  # first order: T(dx) = T0 + C dx
    assert extrapolated == pytest.approx(PERIOD, rel=0.05), (coarse, fine, extrapolated, PERIOD)
