"""Hertz impact (issue 15): an elastic steel ball on an elastic steel half-space, the SPH bodies of the
particle jet's shot meeting through engine.sph.pairs.solid_contact.

Closed form (Hertz 1882; e.g. Johnson 1985, Contact Mechanics, section 11.4): a ball of mass m and radius R at
speed v on a half-space, E* = E / (2 (1 - nu^2)) for two equal materials, m* = m, R* = R: contact time
2.87 (m*^2 / (R* E*^2 v))^(1/5) and peak force 4/3 E* R*^(1/2) delta^(3/2), delta = (15 m* v^2 / (16 R*^(1/2)
E*))^(2/5) the largest indentation. Tolerance (issue 15): both within 10 %. The force is the ball's momentum
rate at 160 samples over 1.6 contact times; the contact time measured is the span where it exceeds 2 % of its
peak, compared with the same span of Hertz's own force history (the ODE m x'' = -4/3 E* R^(1/2) x^(3/2)
sampled alike: 0.94 of the closed-form time, the threshold cutting the slow start and end).
Set-up: paper 003 Table 1 steel (E = 210 GPa, nu = 0.3, rho = 7800 kg/m^3), R = 1 mm, a block 4 mm wide
(from the axis) and 4 mm deep, no gravity, at 50 and 100 m/s (Hertz: a = 0.23 and 0.31 mm).
- 3D quarter model (symmetry planes x = 0, y = 0), R = 8 dx (dx = 0.125 mm; a = 1.8 and 2.4 dx), `long`: not
  reproduced, measured here (33,312 particles, 800 steps, 4-5 minutes each on 2 cores): the contact is
  shorter and, at 50 m/s, harder than Hertz's. A lattice ball's lowest layer is a flat facet of radius 2.8 dx
  (0.35 mm), wider than the Hertz contact, so the impact starts as a flat punch's (force linear in the
  approach, stiffer than a sphere's delta^(3/2)), and the penalty contact acts from one spacing apart; the
  ball leaves with restitution 0.85-0.86 (the artificial viscosity of the contact pairs). A resolved Hertz
  contact wants the contact radius several spacings wide, R / dx of 30 or more at these speeds.
- Axisymmetric (engine.sph.axisymmetric: ball and block as rings about the axis), R = 32 dx (dx = 31 um; a =
  7.4 and 9.8 dx; 17,998 rings, about a minute each on 2 cores; 50 m/s in CI, 100 m/s `long`): reproduced.
  Measured (2026-12-24): 50 m/s contact 0.926 of Hertz's span, peak 0.913; 100 m/s 0.947 and 0.977;
  restitution 0.92 and 0.90. At 50 m/s against the resolution (contact, peak): R = 16 dx 0.81, 1.03; 24 dx
  0.87, 0.95; 32 dx 0.93, 0.91: the contact lengthens towards Hertz's as the lattice ball's facet shrinks.
No constant was tuned.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from engine.integrate.simulation import Simulation
from engine.scenarios import build
from engine.spec.models import BoxBody, CustomSpec, SphereBody, SymmetryPlane
from engine.spec.presets import preset

R, HALF = 1.0e-3, 4.0e-3  # ball radius [m], block half-width (axisymmetric: radius) and depth [m]
CELLS = {3: 8, "axisymmetric": 32}  # spacings per ball radius [-]
SAMPLES = 160  # ball momentum samples over the run [-]
ON = 0.02  # the force is "on" above this fraction of its peak [-]


def hertz(v: float, e_star: float, m: float) -> tuple[float, float]:
    """(contact time [s], peak force [N]) of Hertz's elastic impact."""
    delta = (15.0 * m * v * v / (16.0 * math.sqrt(R) * e_star)) ** 0.4
    return 2.87 * (m * m / (R * e_star ** 2 * v)) ** 0.2, 4.0 / 3.0 * e_star * math.sqrt(R) * delta ** 1.5


def hertz_span(v: float, e_star: float, m: float, end: float) -> float:
    """Span [s] where Hertz's own force exceeds ON of its peak, sampled as the SPH runs are (SAMPLES over
    `end`): the ODE m x'' = -4/3 E* R^(1/2) x^(3/2) from x = 0, x' = v."""
    k = 4.0 / 3.0 * e_star * math.sqrt(R)
    times = np.linspace(0.0, end, SAMPLES + 1)
    sol = solve_ivp(lambda t, y: [y[1], -k * max(y[0], 0.0) ** 1.5 / m], (0.0, end), [0.0, v], t_eval=times,
                    rtol=1e-10, atol=1e-14, max_step=end / 2000)
    return _span(times, m * np.gradient(-sol.y[1], times))


def _span(times: np.ndarray, force: np.ndarray) -> float:
    on = np.nonzero(force > ON * force.max())[0]
    return float(times[on[-1]] - times[on[0]])


def _ball_spec(v: float, dimension, end: float) -> CustomSpec:
    """The ball on the block: the 3D quarter model (planes x = 0, y = 0) or the (r, z) rings about the axis."""
    rings = dimension == "axisymmetric"

    def vec(x: float, z: float) -> tuple:  # (r, z) in rings, (x, y, z) in 3D
        return (x, z) if rings else (x, x, z)

    return CustomSpec(dimension=dimension, particle_spacing=R / CELLS[dimension], end_time=end, output_interval=end,
                      gravity=0.0, materials={"steel": preset("steel")},
                      symmetry_planes=[] if rings else [SymmetryPlane(axis="x"), SymmetryPlane(axis="y")],
                      bodies=[BoxBody(material="steel", lower=vec(0.0, -HALF), upper=vec(HALF, 0.0)),
                              SphereBody(material="steel", center=vec(0.0, R), radius=R, velocity=vec(0.0, -v),
                                         contact_body=1)])


def impact(v: float, dimension, end: float) -> tuple[float, float]:
    """(contact time [s], peak force [N]) of the SPH ball: the span where the force exceeds ON of its peak;
    the force is the whole ball's momentum rate (the quarter model's x 4; rings weigh the whole ball)."""
    sim = Simulation(build(_ball_spec(v, dimension, end)))
    sim.initialise()
    times, speeds = [0.0], [-v]
    for k in range(1, SAMPLES + 1):
        sim.advance_to(end * k / SAMPLES)
        ball = sim.field("body") == 1
        mass = sim.field("mass")[ball]
        times.append(sim.time)
        speeds.append(float(np.dot(mass, sim.field("velocity")[ball, 2]) / mass.sum()))
    whole = 4.0 if dimension == 3 else 1.0
    force = whole * mass.sum() * np.gradient(np.array(speeds), np.array(times))
    return _span(np.array(times), force), float(force.max())


def _check(speed: float, dimension) -> None:
    steel = preset("steel")
    e_star = steel.young_modulus / (2.0 * (1.0 - steel.poisson_ratio ** 2))
    m = steel.density * 4.0 / 3.0 * math.pi * R ** 3
    t_hertz, f_hertz = hertz(speed, e_star, m)
    end = 1.6 * t_hertz
    duration, peak = impact(speed, dimension, end)
    reference = hertz_span(speed, e_star, m, end)
    print(f"{dimension}, {speed:g} m/s: contact {duration * 1e6:.3f} us against {reference * 1e6:.3f} us "
          f"({duration / reference:.3f}), peak {peak:.0f} N against {f_hertz:.0f} N ({peak / f_hertz:.3f})")
    assert abs(duration / reference - 1.0) < 0.10, (duration, reference)
    assert abs(peak / f_hertz - 1.0) < 0.10, (peak, f_hertz)


@pytest.mark.xfail(strict=True, reason="not reproduced at R = 8 dx (measured): 50 m/s contact span 0.67 of "
                   "Hertz's 3.15 us (0.71 of the 2 % span of Hertz's own history, 0.94 of it), peak force 1.15 "
                   "of 1907 N, restitution 0.86; 100 m/s 0.77 (2.11 of 2.75 us; 0.82), 0.99 of 4380 N, "
                   "restitution 0.85 (see the module docstring): the lattice ball's flat facet and the penalty "
                   "contact's cushion; no constant tuned. Reproduced in rings at R = 32 dx (below)")
@pytest.mark.long
@pytest.mark.parametrize("speed", [50.0, 100.0])
def test_an_elastic_ball_on_a_half_space_follows_hertz(speed):
    _check(speed, 3)


@pytest.mark.slow
@pytest.mark.parametrize("speed", [50.0, pytest.param(100.0, marks=pytest.mark.long)])
def test_an_elastic_ball_on_a_half_space_follows_hertz_in_rings(speed):
    """The axisymmetric model at R = 32 dx (module docstring): contact span and peak force within 10 %. The
    50 m/s case runs in CI, the 100 m/s one with the `long` tests (CI time)."""
    _check(speed, "axisymmetric")
