"""Walls that hold a solid carry its stress (paper 004 eq. 33; issue 13 item 4).

An elastic layer (Kimachi sandstone, paper 000 Table 1: rho = 2000 kg/m^3, E = 7.7 GPa, nu = 0.2) of height
H rests on a floor of wall particles under gravity; the x axis is periodic, so the layer is laterally
confined (uniaxial strain). Static equilibrium (d sigma_zz / dz = rho g, zero traction at the top) and
Hooke's law in uniaxial strain give the closed forms (e.g. Jaeger, Cook & Zimmerman, "Fundamentals of Rock
Mechanics", 2007, §5.4):
    sigma_zz = -rho g (H - z),    sigma_xx = nu / (1 - nu) sigma_zz.
Gravity is switched on at t = 0 on a stress-free layer, so the layer rings about that state at the
fundamental period T = 4 H / c_P; artificial viscosity damps the ringing (amplitude 87 % of the static
stress in the first period, 3 % after 24 periods) and the mean over whole periods 24-30 is the static
field. Every particle row is checked but the top 2.6 dx (the free surface's one-sided kernel).
Tolerance: the issue's 2 % on sigma_zz. Measured: -1.1 to -1.4 % in every row, the first row on the wall
included. A wall that carries only its clipped pressure (the model before) holds the first row at 0.53 of
the closed form and the layer settles into a row-to-row zig-zag of about +-40 %: the check fails.

With a periodic x axis the strain is uniaxial by construction, so the issue's lateral check
sigma_xx / sigma_zz = nu / (1 - nu) is made on a column between two free-slip side walls instead
(`side_walled_column`): the walls confine it laterally and, mirroring its stress (R s R, engine.boundaries.walls),
hold it without shear. Between no-slip walls the same column hangs on them: its sigma_zz is 25-37 % of the
closed form (measured), the check below fails by far.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.particles.fields import DYNAMIC
from engine.scenarios import build
from engine.spec.models import BoxBody, CustomSpec, PeriodicAxis, WallBox
from engine.spec.presets import preset

pytestmark = pytest.mark.slow  # physics validation: seconds (still run in CI)

DX = 1.0e-3  # [m]
H = 30 * DX  # layer height [m]
WIDTH = 12 * DX  # periodic width [m]: more than two kernel supports
G = 9.81
PERIODS = (24, 30)  # averaging window [T]
COLUMN = 24 * DX  # width of the side-walled column [m]


def _settle(width, walls, periodic):
    """Mean sigma_zz and sigma_xx [Pa] per (row, column) cell over PERIODS of a Kimachi layer of height H."""
    rock = preset("kimachi_sandstone", failure={"criterion": "none"})
    spec = CustomSpec(
        dimension=2, particle_spacing=DX, gravity=G, materials={"rock": rock},
        bodies=[BoxBody(material="rock", lower=(0.0, 0.0), upper=(width, H))], walls=walls, periodic=periodic,
        end_time=1.0, output_interval=1.0)
    c_p = math.sqrt((rock.bulk_modulus + 4.0 * rock.shear_modulus / 3.0) / rock.density)
    period = 4.0 * H / c_p
    sim = Simulation(build(spec))
    sim.initialise()
    shape = (round(H / DX), round(width / DX))
    szz, sxx, samples = np.zeros(shape), np.zeros(shape), 0
    sim.advance_to(PERIODS[0] * period)
    for t in np.linspace(PERIODS[0] * period, PERIODS[1] * period, 241)[1:]:
        sim.advance_to(t)
        pos, s, p = sim.field("position"), sim.field("deviatoric_stress"), sim.field("pressure")
        solid = sim.field("kind").ravel() == DYNAMIC
        cell = (np.clip(np.rint(pos[solid, 2] / DX - 0.5).astype(int), 0, shape[0] - 1),
                np.clip(np.rint(pos[solid, 0] / DX - 0.5).astype(int), 0, shape[1] - 1))
        np.add.at(szz, cell, s[solid, 2] - p[solid])
        np.add.at(sxx, cell, s[solid, 0] - p[solid])
        samples += 1
    z = (np.arange(shape[0]) + 0.5) * DX
    return rock, z, szz / samples, sxx / samples


@pytest.fixture(scope="module")
def settled_layer():
    rock, z, szz, _ = _settle(WIDTH, [WallBox(lower=(0.0, -3 * DX), upper=(WIDTH, 0.0))],
                              [PeriodicAxis(axis="x", lower=0.0, upper=WIDTH)])
    return rock, z, szz.mean(axis=1)


@pytest.fixture(scope="module")
def side_walled_column():
    """The layer as a column COLUMN wide in a free-slip tank (floor and two side walls up to its top)."""
    layers = 3 * DX
    walls = [WallBox(lower=(-layers, -layers), upper=(COLUMN + layers, 0.0), condition="free_slip"),
             WallBox(lower=(-layers, 0.0), upper=(0.0, H), condition="free_slip"),
             WallBox(lower=(COLUMN, 0.0), upper=(COLUMN + layers, H), condition="free_slip")]
    return _settle(COLUMN, walls, [])


def test_normal_stress_is_lithostatic(settled_layer):
    rock, z, szz = settled_layer
    inner = z < H - 2.6 * DX
    expected = -rock.density * G * (H - z[inner])
    error = szz[inner] / expected - 1.0
    print("z [mm]", np.round(1e3 * z[inner], 1), "sigma_zz / closed form - 1 [%]", np.round(100 * error, 2))
    assert np.max(np.abs(error)) <= 0.02



def test_side_walls_confine_without_shear(side_walled_column):
    """Uniaxial strain between free-slip walls: sigma_xx = nu / (1 - nu) sigma_zz (Jaeger et al. 2007, §5.4)
    in the row means of the rows 8 dx above the floor to 8 dx below the top (tolerance: the issue's 5 %; the
    floor's and the free surface's kernel truncation move it more within about three supports, 8 dx), and the
    weight carried by the column, not by the walls: the row mean of sigma_zz within 6 % of -rho g (H - z) in
    the same rows (6 % is set from the measurement below, not from the issue, whose 2 % the periodic layer
    above checks). Measured: the ratio's row means within 1.3-2.1 %, its worst cell 2-12 % off (the cells next to
    walls, highest near the top); sigma_zz -2.9 to -5.5 %, a uniform offset of 8-11 Pa (about rho g dx / 2). The
    offset comes from the corners where the walls' top meets the free surface: with the side walls ending 3 dx
    below the top instead, sigma_zz is -1.8 to -2.5 % in these rows (no offset left: the gradient is 2 % short,
    the periodic layer's 1.4 %) and the ratio 1.2 %. Between no-slip walls: sigma_zz 25-37 % of the closed form
    (the column hangs on them)."""
    rock, z, szz, sxx = side_walled_column
    rows = (z > 8 * DX) & (z < H - 8 * DX)
    k0 = rock.poisson_ratio / (1.0 - rock.poisson_ratio)
    ratio = sxx[rows].mean(axis=1) / szz[rows].mean(axis=1) / k0 - 1.0
    worst = np.abs(sxx[rows] / szz[rows] / k0 - 1.0).max(axis=1)
    carried = szz[rows].mean(axis=1) / (-rock.density * G * (H - z[rows])) - 1.0
    print("z [mm]", np.round(1e3 * z[rows], 1), "\nsigma_xx / (K0 sigma_zz) - 1, row mean [%]", np.round(100 * ratio, 2),
          "\nworst cell [%]", np.round(100 * worst, 2), "\nrow mean sigma_zz / closed form - 1 [%]",
          np.round(100 * carried, 2))
    assert np.max(np.abs(ratio)) <= 0.05
    assert np.max(np.abs(carried)) <= 0.06
