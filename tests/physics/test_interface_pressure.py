"""A water column at rest on rock holds a continuous normal stress across the interface (issue 13 item 6).

Water (physical c0 = 1480 m/s), 20 dx deep, on an elastic Kimachi layer (paper 000 Table 1, 2000 kg/m^3),
10 dx thick, on a floor of wall particles; x periodic (uniaxial strain), dx = 1 mm. Statics: p = rho_w g
(H_top - z) in the water and sigma_zz = -rho_w g H_w - rho_r g (z_i - z) in the rock, continuous at the
interface z_i. Gravity acts from t = 0 on hydrostatic water and unstressed rock; the ringing (water column
period T = 4 H_w / c_w) is damped by artificial viscosity and the field is the mean over periods 20-26.
Water and rock pairs use the Colagrossi & Landrini (2003) volume form (engine.sph.pairs.fluid_solid).
Tolerances: every water row (but the top 2.6 dx, the free surface's one-sided kernel) within the issue's
2 % of hydrostatic; the two sides' linear fits meet at the interface within 2 %; every rock row within
10 %. Measured: water rows within 0.51 %, interface jump -1.3 %, rock rows within 4.8 % (an odd-even
residual at its top rows). The mass form of eq. 11-12 across the density ratio 2 (the pair before):
water rows off by 5.6 % next to the rock and a row-to-row zig-zag of +-101 % in the rock: it fails.
A flat interface on the lattice's rows holds; a ball's staircase surface in still water does not (the strict
xfail at the end).
"""
from __future__ import annotations

import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.particles.fields import DYNAMIC
from engine.scenarios import build
from engine.spec.models import BoxBody, CustomSpec, PeriodicAxis, WallBox
from engine.spec.presets import preset
from tests.physics.ball_in_water import ball_in_water, fastest_water

pytestmark = pytest.mark.slow  # physics validation: seconds (still run in CI)

DX = 1.0e-3  # [m]
ROCK_ROWS, WATER_ROWS = 10, 20
WIDTH = 12 * DX  # periodic width [m]: more than two kernel supports
G = 9.81
C_WATER = 1480.0  # [m/s]
PERIODS = (20, 26)  # averaging window [T]


@pytest.fixture(scope="module")
def column():
    rock = preset("kimachi_sandstone", failure={"criterion": "none"})
    water = preset("water", sound_speed=C_WATER)
    z_i, top = ROCK_ROWS * DX, (ROCK_ROWS + WATER_ROWS) * DX
    spec = CustomSpec(
        dimension=2, particle_spacing=DX, gravity=G, materials={"rock": rock, "water": water},
        bodies=[BoxBody(material="rock", lower=(0.0, 0.0), upper=(WIDTH, z_i)),
                BoxBody(material="water", lower=(0.0, z_i), upper=(WIDTH, top))],
        walls=[WallBox(lower=(0.0, -3 * DX), upper=(WIDTH, 0.0))],
        periodic=[PeriodicAxis(axis="x", lower=0.0, upper=WIDTH)], end_time=1.0, output_interval=1.0)
    period = 4.0 * (top - z_i) / C_WATER
    sim = Simulation(build(spec))
    sim.initialise()
    n_rows = ROCK_ROWS + WATER_ROWS
    normal, samples = np.zeros(n_rows), 0
    sim.advance_to(PERIODS[0] * period)
    for t in np.linspace(PERIODS[0] * period, PERIODS[1] * period, 121)[1:]:
        sim.advance_to(t)
        dyn = sim.field("kind") == DYNAMIC
        pos, s, p = sim.field("position")[dyn], sim.field("deviatoric_stress")[dyn], sim.field("pressure")[dyn]
        row = np.clip(np.rint(pos[:, 2] / DX - 0.5).astype(int), 0, n_rows - 1)
        normal += np.bincount(row, p - s[:, 2], minlength=n_rows) / np.bincount(row, minlength=n_rows)
        samples += 1
    z = (np.arange(n_rows) + 0.5) * DX
    expected = np.where(z > z_i, water.density * G * (top - z),
                        water.density * G * (top - z_i) + rock.density * G * (z_i - z))
    return z, z_i, top, normal / samples, expected


def test_water_is_hydrostatic_down_to_the_rock(column):
    z, z_i, top, normal, expected = column
    rows = (z > z_i) & (z < top - 2.6 * DX)
    error = normal[rows] / expected[rows] - 1.0
    print("water rows: compression / hydrostatic - 1 [%]", np.round(100 * error, 2))
    assert np.max(np.abs(error)) <= 0.02


def test_normal_stress_is_continuous_across_the_interface(column):
    z, z_i, top, normal, expected = column
    water = (z > z_i) & (z < top - 2.6 * DX)
    rock = z < z_i
    at_interface = [np.polyval(np.polyfit(z[side], normal[side], 1), z_i) for side in (water, rock)]
    jump = at_interface[1] / at_interface[0] - 1.0
    rock_error = normal[rock] / expected[rock] - 1.0
    print(f"interface: water {at_interface[0]:.1f} Pa, rock {at_interface[1]:.1f} Pa, jump {100 * jump:.2f} %;"
          f" rock rows / closed form - 1 [%] {np.round(100 * rock_error, 2)}")
    assert abs(jump) <= 0.02
    assert np.max(np.abs(rock_error)) <= 0.10


# A solid ball drifting slowly through still water (the interface of a particle jet's shot, where a lattice
# surface is a convex staircase): a ball R = 0.5 mm = 5 dx at 1 mm/s along z in a water
# cylinder (tests/physics/ball_in_water.py), in rings, the half plane model and the 3D
# quarter model. The water it disturbs should move at about the ball's speed; a linear instability of the
# interface grows from that 1 mm/s instead. Measured (2026-12-24): in rings a steel ball drives the water to
# 63.6 m/s by 8 us; a granite ball to 36.7 m/s by 20 us in the plane model and 27.6 m/s in 3D. A steel ball
# grows slowly in the plane model (3.6 mm/s at 20 us) and not in 3D (0.9 mm/s). At rest (no seed) nothing moves,
# to round-off. The water moving instead of the ball grows alike. The concave case stays quiet: a water drop of
# the same size drifting at 1 mm/s in a round granite cavity or a hemispherical pit moves at 7e-5 to 7e-4 m/s
# at 20 us (plane and rings). The rings' ball at 200 m/s (tests/physics/test_axisymmetric.py) and the particle
# jet's shot in a long flight (the standoff runs, README) meet this instability.
# Pair forms tried on this test and on the column above (2026-12-24; branch wip/axisymmetric-particle-jet,
# WIP_NOTES.md), none on main: the water's pressure alone both ways keeps the ball quiet (0.5-3.4 mm/s) but the
# column's rock rows zig-zag (interface jump +90 %); the solid's normal stress along the pair's line keeps the
# plane ball quiet (0.6 mm/s), lets the rings' ball grow slowly (87 mm/s at 8 us), holds the column (jump 1.0 %),
# and moves the round jet's load in rings 10.7 % away from 3D's (tests/physics/test_axisymmetric.py).
# The solid's normal stress along its own outward normal (from its solid neighbours' kernel-gradient sum) holds
# the column (jump -0.99 %) and keeps the plane ball quiet, lets the rings' ball grow to 1.09 m/s at 8 us, and
# moves the round jet's 50 MPa zone in rings 12.5 % away from 3D's: the lead, not yet built.
DRIFT = 1.0e-3  # [m/s]


@pytest.mark.xfail(strict=True, reason="measured (2026-12-24): water at 63.6 m/s by 8 us (rings, steel), 36.7 m/s "
                   "(plane, granite) and 27.6 m/s (3D, granite) by 20 us, from a 1 mm/s drift: the water-solid "
                   "interface round a lattice ball is unstable. Not resolved")
@pytest.mark.parametrize(("dimension", "solid", "duration"),
                         [("axisymmetric", "steel", 8.0e-6), (2, "granite", 2.0e-5),
                          pytest.param(3, "granite", 2.0e-5, marks=pytest.mark.long)])  # 3D: 30 s, CI time
def test_a_ball_drifting_through_still_water_stays_quiet(dimension, solid, duration):
    sim = Simulation(build(ball_in_water(dimension, solid, 1.5e-3, DRIFT, duration)))
    sim.initialise()
    sim.advance_to(duration)
    fastest = fastest_water(sim)
    print(f"{dimension} {solid}: fastest water at {duration * 1e6:g} us {fastest:.3g} m/s (drift {DRIFT:g} m/s)")
    assert fastest < 10.0 * DRIFT
