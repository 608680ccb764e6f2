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
the closed form and the layer settles into a row-to-row zig-zag of about +-40 %: the check fails. The
issue's lateral check sigma_xx / sigma_zz = nu / (1 - nu) is not a test here: with a periodic x axis the
strain is uniaxial by construction, so Hooke's law gives the ratio (0.250 with the old walls too).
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


@pytest.fixture(scope="module")
def settled_layer():
    rock = preset("kimachi_sandstone", failure={"criterion": "none"})
    spec = CustomSpec(
        dimension=2, particle_spacing=DX, gravity=G, materials={"rock": rock},
        bodies=[BoxBody(material="rock", lower=(0.0, 0.0), upper=(WIDTH, H))],
        walls=[WallBox(lower=(0.0, -3 * DX), upper=(WIDTH, 0.0))],
        periodic=[PeriodicAxis(axis="x", lower=0.0, upper=WIDTH)],
        end_time=1.0, output_interval=1.0)
    c_p = math.sqrt((rock.bulk_modulus + 4.0 * rock.shear_modulus / 3.0) / rock.density)
    period = 4.0 * H / c_p
    sim = Simulation(build(spec))
    sim.initialise()
    rows = np.arange(int(round(H / DX)))
    szz_sum, samples = np.zeros(rows.size), 0
    sim.advance_to(PERIODS[0] * period)
    for t in np.linspace(PERIODS[0] * period, PERIODS[1] * period, 241)[1:]:
        sim.advance_to(t)
        pos, s, p = sim.field("position"), sim.field("deviatoric_stress"), sim.field("pressure")
        solid = sim.field("kind").ravel() == DYNAMIC
        row = np.clip(np.rint(pos[solid, 2] / DX - 0.5).astype(int), 0, rows.size - 1)
        counts = np.bincount(row, minlength=rows.size)
        szz_sum += np.bincount(row, s[solid, 2] - p[solid], minlength=rows.size) / counts
        samples += 1
    z = (rows + 0.5) * DX
    return rock, z, szz_sum / samples


def test_normal_stress_is_lithostatic(settled_layer):
    rock, z, szz = settled_layer
    inner = z < H - 2.6 * DX
    expected = -rock.density * G * (H - z[inner])
    error = szz[inner] / expected - 1.0
    print("z [mm]", np.round(1e3 * z[inner], 1), "sigma_zz / closed form - 1 [%]", np.round(100 * error, 2))
    assert np.max(np.abs(error)) <= 0.02

