"""A water column at rest on rock holds a continuous normal stress across the interface (issue 13 item 6).

Water (physical c0 = 1480 m/s), 20 dx deep, on an elastic Kimachi layer (paper 000 Table 1, 2000 kg/m^3),
10 dx thick, on a floor of wall particles; x periodic (uniaxial strain), dx = 1 mm. Statics: p = rho_w g
(H_top - z) in the water and sigma_zz = -rho_w g H_w - rho_r g (z_i - z) in the rock, continuous at the
interface z_i. Gravity acts from t = 0 on hydrostatic water and unstressed rock; the ringing (water column
period T = 4 H_w / c_w) is damped by artificial viscosity and the field is the mean over periods 20-26.
Water and rock pairs use the Colagrossi & Landrini (2003) volume form (engine.sph.pairs.fluid_solid).
Tolerances: every water row (but the top 2.6 dx, the free surface's one-sided kernel) within the issue's
2 % of hydrostatic; the two sides' linear fits meet at the interface within 2 %; every rock row within
10 %. Measured with the pair's normal traction form (engine.sph.pairs.fluid_solid: the solid's normal stress
along its outward normal): interface jump -0.99 %, rock rows within 4.7 %; with the solid's whole stress across
it (the form before) -1.3 % and 4.8 %, water rows within 0.51 %. The mass form of eq. 11-12 across the density
ratio 2 (before that): water rows off by 5.6 % next to the rock and a row-to-row zig-zag of +-101 % in the rock:
it fails. A flat interface on the lattice's rows holds; a ball's staircase surface drifting in still water stays
quiet in the plane model, not in rings or 3D (the strict xfails at the end).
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
# quarter model. The water it disturbs should move at about the ball's speed, not ten times it.
# With the solid's whole stress across the water-solid pair (the form before, engine.sph.pairs.fluid_solid) a
# linear instability grew from the 1 mm/s instead (measured 2026-12-24): a steel ball drove the water to
# 63.6 m/s by 8 us in rings; a granite ball to 36.7 m/s by 20 us in the plane model and 27.6 m/s in 3D.
# Pair forms tried on this test and on the column above (2026-12-24): the water's pressure alone both ways
# keeps the ball quiet (0.5-3.4 mm/s) but the column's rock rows zig-zag (interface jump +90 %); pressures
# only, -(p_s + p_w), hold the column to +3.6 % (rock rows 12.7 %: fails); the solid's normal stress along
# the pair's line holds the column (1.0 %) but moves the round jet's load in rings 10.7 % away from 3D's. The
# pair now carries the solid's normal stress along its own outward normal, n . s . n: the column holds (jump
# -0.99 %, rock rows within 4.7 %), the plane ball stays quiet (0.6 mm/s at 20 us), and the others still grow,
# more slowly: the rings' steel ball 1.09 m/s at 8 us, about x3.5 per us from 4 us on (water just below the
# ball on the axis and at its upper shoulder; the ball's own surface at r = 0.45 mm moves with it), the 3D
# granite ball 10.1 m/s at 20 us. With the traction's adjoint in the solid's strain rate every case is quiet
# (rings 0.14 mm/s, plane 0.60, 3D 0.54; its normal part only: rings 21 mm/s), but it loads the rock with the
# water's strain (engine.sph.pairs.fluid_solid), so it is not built.
DRIFT = 1.0e-3  # [m/s]


@pytest.mark.parametrize(("dimension", "solid", "duration"),
                         [pytest.param("axisymmetric", "steel", 8.0e-6, marks=pytest.mark.xfail(
                             strict=True, reason="measured (2026-12-24): water at 1.09 m/s by 8 us from a 1 mm/s "
                             "drift, growing about x3.5 per us; in rings the interface round a lattice ball is "
                             "still unstable (63.6 m/s with the pair before). Not resolved")),
                          (2, "granite", 2.0e-5),
                          pytest.param(3, "granite", 2.0e-5, marks=[pytest.mark.long, pytest.mark.xfail(  # 20 s
                              strict=True, reason="measured (2026-12-24): water at 10.1 m/s by 20 us from a 1 mm/s "
                              "drift (27.6 m/s with the pair before). Not resolved")])])
def test_a_ball_drifting_through_still_water_stays_quiet(dimension, solid, duration):
    sim = Simulation(build(ball_in_water(dimension, solid, 1.5e-3, DRIFT, duration)))
    sim.initialise()
    sim.advance_to(duration)
    fastest = fastest_water(sim)
    print(f"{dimension} {solid}: fastest water at {duration * 1e6:g} us {fastest:.3g} m/s (drift {DRIFT:g} m/s)")
    assert fastest < 10.0 * DRIFT
