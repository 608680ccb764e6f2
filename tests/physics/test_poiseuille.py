"""Laminar viscosity (Morris, Fox & Zhu 1997, paper 004 eq. 32) against start-up plane Poiseuille flow.

Reference: ../shared/data/poiseuille_couette_morris1997_analytic.csv, the series solution for plates
L = 1 mm apart, nu = 1e-6 m^2/s, body force F = 1e-4 m/s^2 (Re = u_max L / nu = 0.0125), at
t = 0.0225, 0.045, 0.1125, 0.225 s.

Set-up, rotated because the spec's only body force is gravity along -z: the plates are no-slip walls
normal to x (x < 0 and x > L, 4 layers), gravity = 1e-4 m/s^2 is the driving force, and the flow runs
along -z. First without periodicity: the water is a column 4 mm tall with free ends, falling freely
between the plates. It starts at uniform density rho0 (a body velocity of 1e-12 m/s, 1e-7 of the
flow speed, switches off the hydrostatic start, which would hold the column up against gravity), so
the pressure stays ~0 and the middle of the column sees exactly the start-up Poiseuille problem. The
disturbance of the free ends spreads along z by viscous diffusion, sqrt(nu t) = 0.47 mm at t = 0.225 s;
u is sampled only within 0.5 mm of the middle, >= 1.5 mm (3.2 diffusion lengths) from either end.
Displacements are ~3 um, far below dx, so the lattice stays regular. Then the same channel periodic
along z (1 mm period, engine.boundaries.periodic), which can run on to t = 1 s (96 % of the steady
profile; measured max error 0.69 %, same tolerances).

Numerics: 24 particles across (Morris: 0.5 % error at 40); artificial viscosity and delta-SPH off
(they are not part of the problem); sound speed c0 = 1e-3 m/s, 80 x u_max (Mach 0.0125; chosen, not
physical, so the viscous limit 0.125 h^2 / nu binds dt: about 0.37 ms, ~620 steps, a few seconds).
Tolerances, relative to the exact centreline speed at that time:
- max |u_SPH - u_exact| over the channel <= 4 %. The largest error sits in the particle row next to a
  wall at the earliest time, where the start-up profile is steepest (no-slip particle walls resolve the
  wall layer only to ~dx). Measured: 2.8, 1.6, 0.9, 0.7 % at the four times (16 across: 4.2, 2.5, 1.4,
  1.2 %: it converges);
- centreline speed within 1.5 % (measured -0.02, 0.11, 0.35, 0.51 %).
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.particles.fields import DYNAMIC
from engine.scenarios import build
from engine.spec import parse_spec

pytestmark = pytest.mark.slow  # physics validation: tens of seconds (still run in CI)

DATA = Path(__file__).resolve().parents[3] / "shared" / "data" / "poiseuille_couette_morris1997_analytic.csv"
WIDTH, NU, F = 1.0e-3, 1.0e-6, 1.0e-4  # plate gap [m], kinematic viscosity [m^2/s], body force [m/s^2]
RHO = 1000.0
ACROSS = 24  # particles across the channel
LENGTH = 4.0e-3  # column length along z [m]
PERIOD = 1.0e-3  # period along z of the periodic channel [m]
TIMES = (0.0225, 0.045, 0.1125, 0.225)
REL_TOL = 0.04
CENTRE_TOL = 0.015


def analytic(times=TIMES) -> tuple[np.ndarray, dict[float, np.ndarray]]:
    if not DATA.exists():
        pytest.fail(f"reference data not found: {DATA} (shared/ must sit beside the checkout)")
    lines = [line for line in DATA.read_text().splitlines() if not line.startswith("#")]
    rows = list(csv.reader(lines))
    head, body = rows[0], np.array(rows[1:], dtype=float)
    return body[:, 0], {t: body[:, head.index(f"pois_t{t}")] for t in times}


def spec_dict() -> dict:
    dx = WIDTH / ACROSS
    wall = 4 * dx
    zlo, zhi = -wall, LENGTH + wall
    return {
        "title": "start-up Poiseuille flow (Morris et al. 1997), rotated: flow along -z",
        "dimension": 2, "particle_spacing": dx, "end_time": TIMES[-1], "output_interval": TIMES[-1],
        "gravity": F,
        "materials": {"water": {"density": RHO, "viscosity": RHO * NU, "sound_speed": 1.0e-3,
                                "av_alpha": 0.0, "av_beta": 0.0}},
        "numerics": {"density_diffusion": 0.0, "xsph_epsilon": 0.0},
        "bodies": [{"lower": [0.0, 0.0], "upper": [WIDTH, LENGTH], "velocity": [0.0, -1.0e-12]}],
        "walls": [{"lower": [-wall, zlo], "upper": [0.0, zhi], "condition": "no_slip"},
                  {"lower": [WIDTH, zlo], "upper": [WIDTH + wall, zhi], "condition": "no_slip"}],
    }


def periodic_spec_dict() -> dict:
    """The same channel, periodic along the flow: a 1 mm long period, walls as long as the period."""
    data = spec_dict()
    dx = WIDTH / ACROSS
    wall = 4 * dx
    data["title"] = "start-up Poiseuille flow (Morris et al. 1997), periodic along the flow"
    data["bodies"] = [{"lower": [0.0, 0.0], "upper": [WIDTH, PERIOD]}]
    data["walls"] = [{"lower": [-wall, 0.0], "upper": [0.0, PERIOD], "condition": "no_slip"},
                     {"lower": [WIDTH, 0.0], "upper": [WIDTH + wall, PERIOD], "condition": "no_slip"}]
    data["periodic"] = [{"axis": "z", "lower": 0.0, "upper": PERIOD}]
    return data


@pytest.mark.parametrize("periodic", [False, True], ids=["free_column", "periodic"])
def test_startup_poiseuille_profile(periodic):
    """Free column: the four start-up times. Periodic: the same plus t = 1 s (96 % of the steady profile),
    which the free column cannot reach (its ends' disturbance would reach the middle)."""
    y_ref, u_ref = analytic(TIMES + ((1.0,) if periodic else ()))
    spec = parse_spec(periodic_spec_dict() if periodic else spec_dict())
    sim = Simulation(build(spec))
    sim.initialise()
    dx = spec.particle_spacing
    for t in u_ref:
        sim.advance_to(t)
        water = sim.field("kind") == DYNAMIC
        pos, vel = sim.field("position")[water], sim.field("velocity")[water]
        middle = np.ones(len(pos), bool) if periodic else np.abs(pos[:, 2] - 0.5 * LENGTH) < 0.5e-3
        x, u = pos[middle, 0], -vel[middle, 2]  # flow speed along -z
        columns = np.round(x / dx - 0.5).astype(int)
        xs = (np.arange(ACROSS) + 0.5) * dx
        u_col = np.array([u[columns == k].mean() for k in range(ACROSS)])
        exact = np.interp(xs, y_ref, u_ref[t])
        err = float(np.max(np.abs(u_col - exact)) / exact.max())
        print(f"t = {t} s: u_max SPH {u_col.max():.4e}, exact {exact.max():.4e} m/s, max error {100 * err:.2f} %")
        assert err <= REL_TOL, (t, err)
        centre = abs(u_col[ACROSS // 2 - 1 : ACROSS // 2 + 1].mean() - exact.max()) / exact.max()
        assert centre <= CENTRE_TOL, (t, centre)
