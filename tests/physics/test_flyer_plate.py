"""Mie–Gruneisen water in the engine: a flyer-plate (piston) test.

A water block moving at u_p onto a rigid wall, periodic across (uniaxial strain), no gravity: a shock runs
back into the water at U_s - u_p in the wall's frame, leaving water at rest at P = rho0 U_s u_p
(Rankine–Hugoniot). For water, U_s = C + S1 u_p (paper 003 Table 2: C = 1480 m/s, S1 = 2.56; S2, S3 bend
the Hugoniot down by about 1 % at these speeds). Required (the material-seam issue): the measured U_s and
the plateau pressure within 5 % of C + S1 u_p and rho0 (C + S1 u_p) u_p, at two impact speeds.
Measured: the front is where the pressure first exceeds half the Hugoniot pressure on a column of
particles, fitted over four outputs; the plateau is the median pressure between the wall and the front.
Artificial viscosity alpha = 1 captures the shock (alpha = 0.01, the default for free-surface water, rings).
"""
from __future__ import annotations

import numpy as np
import pytest

from engine.io.vtkhdf import read_step, step_times
from engine.runner import run_scenario
from engine.spec import parse_spec

pytestmark = pytest.mark.slow

C, S1, RHO0 = 1480.0, 2.56, 1000.0
DX, HEIGHT, WIDTH = 2.5e-4, 0.02, 0.002


def _spec(up: float) -> dict:
    return {"scenario": "custom", "dimension": 2, "particle_spacing": DX, "gravity": 0.0,
            "end_time": 8.0e-6, "output_interval": 1.0e-6,
            "materials": {"water": {"model": "mie_gruneisen", "av_alpha": 1.0, "av_beta": 0.0}},
            "numerics": {"density_diffusion": 0.0},
            "bodies": [{"shape": "box", "material": "water", "lower": [0.0, 0.0], "upper": [WIDTH, HEIGHT],
                        "velocity": [0.0, -up]}],
            "walls": [{"shape": "box", "lower": [0.0, -3 * DX], "upper": [WIDTH, 0.0], "condition": "free_slip"}],
            "periodic": [{"axis": "x", "lower": 0.0, "upper": WIDTH}],
            "domain": {"lower": [-0.004, -0.004], "upper": [0.006, 0.03]}}


@pytest.mark.parametrize("up", [50.0, 150.0])
def test_shock_speed_and_pressure(tmp_path, up):
    result = run_scenario(parse_spec(_spec(up)), tmp_path)
    assert result.status == "done", result.reason
    us_ref = C + S1 * up
    p_ref = RHO0 * us_ref * up
    path = tmp_path / "result.h5"
    times, fronts, plateaus = [], [], []
    for k in range(3, len(step_times(path))):
        t, pts, data = read_step(path, k)
        water = data["kind"] == 0
        z, p = pts[water, 2], data["pressure"][water]
        shocked = z[p > 0.5 * p_ref]
        front = np.max(shocked)
        times.append(t)
        fronts.append(front)
        plateaus.append(np.median(p[(z > 4 * DX) & (z < front - 6 * DX)]))
    speed = np.polyfit(times, fronts, 1)[0]  # lab frame: the shock climbs at U_s - u_p
    us = speed + up
    print(f"up {up}: Us {us:.1f} m/s (C + S1 up = {us_ref:.1f}), plateau {np.median(plateaus) / 1e6:.2f} MPa "
          f"(rho0 Us up = {p_ref / 1e6:.2f})")
    assert us == pytest.approx(us_ref, rel=0.05)
    assert np.median(plateaus) == pytest.approx(p_ref, rel=0.05)
