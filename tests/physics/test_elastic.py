"""Elastic solver against analytic answers, on a Kimachi sandstone block set up as a `custom` scenario.

Two identical half-blocks meet at x = 0, the left one moving at +v0 (a symmetric bar impact). In
uniaxial strain (plane strain, laterally wide block, read on the centre line) the two fronts run at
the P-wave speed cP = sqrt((K + 4G/3) / rho) (Kimachi: 2068 m/s, paper 000 Table 1 constants), and
behind them the axial stress is sigma_xx = -rho cP v0 / 2 (1D elastic impact of identical bars,
e.g. Meyers, "Dynamic Behavior of Materials", 1994, §2.4; Graff, "Wave Motion in Elastic Solids").
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.scenarios import build
from engine.spec.models import BoxBody, CustomSpec
from engine.spec.presets import preset

V0 = 2.0  # impact speed [m/s] (linear regime: strain ~ v0 / cP = 1e-3)
DX = 2.0e-4  # [m]
T_END = 3.0e-6  # [s]: the fronts travel ~6.2 mm of the 10 mm half-length


@pytest.fixture(scope="module")
def impact():
    rock = preset("kimachi_sandstone", failure={"criterion": "none"})
    spec = CustomSpec(
        dimension=2, particle_spacing=DX, end_time=T_END, output_interval=T_END, gravity=0.0,
        materials={"rock": rock},
        bodies=[BoxBody(material="rock", lower=(-0.01, -0.004), upper=(0.0, 0.004), velocity=(V0, 0.0)),
                BoxBody(material="rock", lower=(0.0, -0.004), upper=(0.01, 0.004))])
    sim = Simulation(build(spec))
    sim.initialise()
    sim.advance_to(T_END)
    pos = sim.field("position")
    line = np.abs(pos[:, 2]) < 1.5 * DX  # centre line, far from the free top and bottom
    order = np.argsort(pos[line, 0])
    x = pos[line, 0][order]
    sxx = (sim.field("deviatoric_stress")[line, 0] - sim.field("pressure")[line])[order]
    return rock, x, sxx, sim.time


def test_p_wave_speed(impact):
    """Front position (half of the plateau stress) / t = cP within 4 % (tolerance: SPH smears the
    front over ~2h = 0.5 mm of the 6.2 mm travelled, and artificial viscosity alpha = beta = 2.5)."""
    rock, x, sxx, t = impact
    c_p = math.sqrt((rock.bulk_modulus + 4.0 * rock.shear_modulus / 3.0) / rock.density)
    plateau = -rock.density * c_p * V0 / 2.0
    right = x > 0.0
    ahead = x[right][sxx[right] > 0.5 * plateau]  # not yet reached by half the stress
    front = ahead.min()
    measured = front / t
    assert measured == pytest.approx(c_p, rel=0.04), (measured, c_p)


def test_bar_impact_stress(impact):
    """Plateau sigma_xx between the fronts = -rho cP v0 / 2 within 5 % (mean over |x| < 3 mm)."""
    rock, x, sxx, _ = impact
    c_p = math.sqrt((rock.bulk_modulus + 4.0 * rock.shear_modulus / 3.0) / rock.density)
    plateau = -rock.density * c_p * V0 / 2.0
    inside = np.abs(x) < 3.0e-3
    assert float(np.mean(sxx[inside])) == pytest.approx(plateau, rel=0.05)
