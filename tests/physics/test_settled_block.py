"""An elastic block settled under gravity on a floor carries its weight through a smooth stress field, not
through a zero-energy (zig-zag, hourglass) pattern (issue 13 item 2).

A free Kimachi block (paper 000 Table 1), 40 x 20 particles, dx = 1 mm, rests on a floor of wall particles;
gravity is switched on at t = 0 and the ringing (period T = 4 H / c_P) is damped by the preset's artificial
viscosity; the field is averaged over periods 20-26. Away from the free sides (2 columns) and the top
(3 rows), the zig-zag residual of a field, f_j - (f_{j-1} + f_{j+1}) / 2 between neighbouring columns (shear
sigma_xz) or rows (sigma_zz), is the part a smooth field does not have (it is zero for any linear field).
Tolerances: the rms residual of sigma_xz <= 5 % of its largest magnitude, and of sigma_zz <= 5 % of the
base load rho g H. Measured: sigma_xz 0.5 %, sigma_zz 0.4 % (1.3 % and 2.3 % before the hourglass control,
engine.sph.hourglass). The engine before the stress-carrying walls and
the corrected gradient (5926cc4): sigma_xz 3.7 % (passes: the column-to-column shear pattern the review saw
is not in this set-up) and sigma_zz 82.7 % (a row-to-row zig-zag of the load): it fails.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.particles.fields import DYNAMIC
from engine.scenarios import build
from engine.spec.models import BoxBody, CustomSpec, WallBox
from engine.spec.presets import preset

pytestmark = pytest.mark.slow  # physics validation: seconds (still run in CI)

DX = 1.0e-3  # [m]
COLUMNS, ROWS = 40, 20
G = 9.81
PERIODS = (20, 26)  # averaging window [T]


def _zigzag_rms(field: np.ndarray, axis: int) -> float:
    """rms of f_j - (f_{j-1} + f_{j+1}) / 2 along `axis` of a 2D array."""
    f = np.moveaxis(field, axis, 0)
    return float(np.sqrt(np.mean((f[1:-1] - 0.5 * (f[:-2] + f[2:])) ** 2)))


@pytest.fixture(scope="module")
def settled_block():
    rock = preset("kimachi_sandstone", failure={"criterion": "none"})
    width, height = COLUMNS * DX, ROWS * DX
    spec = CustomSpec(dimension=2, particle_spacing=DX, gravity=G, materials={"rock": rock},
                      bodies=[BoxBody(material="rock", lower=(0.0, 0.0), upper=(width, height))],
                      walls=[WallBox(lower=(-10 * DX, -3 * DX), upper=(width + 10 * DX, 0.0))],
                      end_time=1.0, output_interval=1.0)
    period = 4.0 * height / math.sqrt((rock.bulk_modulus + 4.0 * rock.shear_modulus / 3.0) / rock.density)
    sim = Simulation(build(spec))
    sim.initialise()
    sim.advance_to(PERIODS[0] * period)
    sums, samples = np.zeros((2, ROWS, COLUMNS)), 0
    for t in np.linspace(PERIODS[0] * period, PERIODS[1] * period, 121)[1:]:
        sim.advance_to(t)
        solid = sim.field("kind") == DYNAMIC
        pos, s, p = sim.field("position")[solid], sim.field("deviatoric_stress")[solid], sim.field("pressure")[solid]
        col = np.clip(np.rint(pos[:, 0] / DX - 0.5).astype(int), 0, COLUMNS - 1)
        row = np.clip(np.rint(pos[:, 2] / DX - 0.5).astype(int), 0, ROWS - 1)
        sums[0, row, col] += s[:, 4]
        sums[1, row, col] += s[:, 2] - p
        samples += 1
    return rock, sums / samples


def test_settled_stress_has_no_zigzag(settled_block):
    rock, (sxz, szz) = settled_block
    inner = (slice(0, ROWS - 3), slice(2, COLUMNS - 2))
    shear = _zigzag_rms(sxz[inner], axis=1) / np.max(np.abs(sxz[inner]))
    normal = _zigzag_rms(szz[inner], axis=0) / (rock.density * G * ROWS * DX)
    print(f"zig-zag rms: sigma_xz {100 * shear:.1f} % of its max, sigma_zz {100 * normal:.1f} % of rho g H")
    assert shear <= 0.05
    assert normal <= 0.05
