"""Energy accounting of an elastic solid (issue 13 item 5).

The internal energy of a solid holds its elastic strain energy: the pair loop's pressure work
(p / rho^2) D rho / Dt plus the deviatoric stress power s : D / rho (engine.materials.elastic.stress_power),
and the work of the artificial stress (engine.sph.pairs.solid_solid), so kinetic + internal energy is the
conserved total. Set-up: a free Kimachi sandstone bar (paper 000 Table 1), 8 mm long, periodic across its
height (uniaxial strain), given a smooth Gaussian velocity pulse (v0 = 2 m/s, 1/e half-width 5 dx) at a
quarter of its length and no stress: two pulses run up and down the bar between its free ends. The
default time step (cfl 0.25) throughout.
- Artificial viscosity off: the total stays within 1 % over five transits L / c_P (the issue's tolerance;
  measured +0.9 %, a steady time-integration drift). Before the artificial stress's work was counted the
  total rose by 7.5 % at each free-end reflection (tension).
- Without the artificial stress too, the integrated internal energy equals the strain energy read from the
  state, sum V (p^2 / 2K + s:s / 4G) (Hooke in closed form), within 1 % of the total (measured 0.75 %).
- The preset's artificial viscosity (alpha = beta = 2.5) dissipates the pulse: the mechanical energy,
  kinetic + strain, falls at every transit; the loss per transit is printed (measured 15.7 %). Its heat
  is over-counted at cfl 0.25: the total rises 24 % over five transits, where at cfl 0.1 it holds to
  0.007 %. The time step ignores the artificial viscosity: Monaghan (1992) bounds it by
  h / (c + 1.2 (alpha c + beta max mu)), with alpha = 2.5 four times below the plain CFL bound. The
  mechanical energy is nearly converged (0.426 of its start after five transits, 0.438 at cfl 0.1), so
  the motion is right and the heat bookkeeping is not: a strict xfail with the measured number.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.particles.fields import DYNAMIC, POS, VEL
from engine.scenarios import build
from engine.spec.models import BoxBody, CustomSpec, PeriodicAxis
from engine.spec.presets import preset

pytestmark = pytest.mark.slow  # physics validation: about 20 s a run (still run in CI)

DX = 2.0e-4  # [m]
LENGTH, HEIGHT = 40 * DX, 12 * DX  # [m]
V0, PULSE_WIDTH = 2.0, 5 * DX  # [m/s], [m]
TRANSITS = 5


def run_bar(av: float, artificial_stress: float = 0.3):
    """(time, kinetic, integrated internal, strain energy from the state) [s, J/m] six times a transit, and
    the transit time L / c_P [s]."""
    rock = preset("kimachi_sandstone", failure={"criterion": "none"}, av_alpha=av, av_beta=av,
                  artificial_stress=artificial_stress)
    c_p = math.sqrt((rock.bulk_modulus + 4.0 * rock.shear_modulus / 3.0) / rock.density)
    t_end = TRANSITS * LENGTH / c_p
    spec = CustomSpec(
        dimension=2, particle_spacing=DX, gravity=0.0, end_time=t_end, output_interval=t_end,
        materials={"rock": rock}, bodies=[BoxBody(material="rock", lower=(0.0, 0.0), upper=(LENGTH, HEIGHT))],
        periodic=[PeriodicAxis(axis="z", lower=0.0, upper=HEIGHT)])
    sim = Simulation(build(spec))
    real, n = sim.state.buffers.real, sim.count
    real[VEL, :n] = V0 * np.exp(-(((real[POS, :n] - LENGTH / 4.0) / PULSE_WIDTH) ** 2))
    sim.initialise()
    rows = []
    for t in np.linspace(0.0, t_end, 6 * TRANSITS + 1):
        sim.advance_to(t)
        dyn = sim.field("kind").ravel() == DYNAMIC
        m, rho = sim.field("mass")[dyn].ravel(), sim.field("density")[dyn].ravel()
        v, p, s = sim.field("velocity")[dyn], sim.field("pressure")[dyn].ravel(), sim.field("deviatoric_stress")[dyn]
        s_dot_s = (s[:, :3] ** 2).sum(axis=1) + 2.0 * (s[:, 3:] ** 2).sum(axis=1)
        strain = (m / rho * (p * p / (2.0 * rock.bulk_modulus) + s_dot_s / (4.0 * rock.shear_modulus))).sum()
        e = sim.field("internal_energy")[dyn].ravel()
        rows.append((sim.time, 0.5 * (m * (v ** 2).sum(axis=1)).sum(), (m * e).sum(), strain))
    return np.array(rows), LENGTH / c_p


def test_total_energy_without_viscosity():
    rows, _ = run_bar(0.0)
    total = rows[:, 1] + rows[:, 2]
    drift = np.max(np.abs(total / total[0] - 1.0))
    print(f"alpha = beta = 0: total energy drift {100 * drift:.2f} % of {total[0]:.4e} J/m over {TRANSITS} transits")
    assert drift <= 0.01


def test_internal_energy_is_the_strain_energy():
    rows, _ = run_bar(0.0, artificial_stress=0.0)
    total = rows[0, 1]
    mismatch = np.max(np.abs(rows[:, 2] - rows[:, 3])) / total
    print(f"integrated internal vs the state's strain energy: {100 * mismatch:.2f} % of the total")
    assert mismatch <= 0.01


@pytest.fixture(scope="module")
def viscous_bar():
    return run_bar(2.5)


def test_viscosity_damps_every_transit(viscous_bar):
    rows, transit = viscous_bar
    mechanical = rows[:, 1] + rows[:, 3]
    whole = mechanical[::6]  # at t = 0, 1, ..., 5 transits
    per_transit = 1.0 - (whole[-1] / whole[0]) ** (1.0 / TRANSITS)
    print(f"alpha = beta = 2.5: mechanical energy at whole transits {np.round(whole / whole[0], 3)}, "
          f"{100 * per_transit:.1f} % lost per transit")
    assert np.all(np.diff(whole) < 0.0)


@pytest.mark.xfail(strict=True, reason="artificial-viscosity heat over-counted at cfl 0.25: total +24 % over "
                   "five transits (0.007 % at cfl 0.1); see the module docstring")
def test_total_energy_with_viscosity(viscous_bar):
    rows, _ = viscous_bar
    total = rows[:, 1] + rows[:, 2]
    assert np.max(np.abs(total / total[0] - 1.0)) <= 0.01
