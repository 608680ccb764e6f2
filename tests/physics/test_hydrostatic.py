"""Hydrostatic pressure at the bottom of a settled tank (shipped example hydrostatic_tank_2d).

H = 0.2 m is the free-surface height (the water lattice fills [0, H] with cell-centred particles, and the
initial hydrostatic state puts the free surface at the top particles' z + dx/2 = H). The probe sits at
z_p = 5 mm above the floor (half a coarse spacing: on the first particle row). The probe is a Shepard
average over water particles only, so near the floor it is one-sided: for an exact hydrostatic field it
reads rho g (H - z_eff), with z_eff the kernel-weighted mean height of the particles it sees (8.2 mm at
dx = 1 cm, computed below from the lattice; 2 % less pressure than at z_p). The settled reading must
match rho g (H - z_eff) within 2 % (measured: -0.6 %; against rho g (H - z_p) it is -2.3 %) once settled (acoustic period 4H/c0 = 0.04 s; the average is over
0.3-0.6 s, after the start-up waves have damped). Source of the target: hydrostatics, p = rho g depth.
dx = 1 cm (20 particle rows over H) is enough: the Adami wall pressure extrapolation and the
Fourtakas-corrected delta-SPH keep the column in hydrostatic balance at any resolution; the error is
the pressure noise, which the time average removes.
"""
from __future__ import annotations

import numpy as np
import pytest

from engine.io.files import read_csv_rows
from engine.runner import run_scenario
from engine.spec import load_spec
from engine.spec.examples import example_path
from engine.sph.kernels import KERNELS, kernel_value, normalisation

pytestmark = pytest.mark.slow  # physics validation: tens of seconds (still run in CI)

RHO, G, H, Z_PROBE = 1000.0, 9.81, 0.2, 0.005
REL_TOL = 0.02
DX = 0.01


def probe_height(dx: float, h: float) -> float:
    """Kernel-weighted mean z of the lattice particles (x = (i + 1/2) dx, z = (k + 1/2) dx > 0) seen by a
    Shepard probe at (0.1, Z_PROBE)."""
    kind = KERNELS["cubic_spline"]
    sigma = normalisation(kind, 2, h)
    x = (np.arange(-6, 6) + 0.5) * dx
    z = (np.arange(0, 6) + 0.5) * dx
    xx, zz = np.meshgrid(x, z)
    r = np.hypot(xx, zz - Z_PROBE)
    w = np.array([kernel_value(q, kind, sigma) if q < 2.0 else 0.0 for q in (r / h).ravel()]).reshape(r.shape)
    return float((w * zz).sum() / w.sum())


def test_settled_tank_bottom_pressure(tmp_path):
    spec = load_spec(example_path("hydrostatic_tank_2d"),
                     [f"particle_spacing={DX}", "end_time=0.6", "output_interval=0.1"])
    result = run_scenario(spec, tmp_path)
    assert result.status == "done", result.reason
    columns, rows = read_csv_rows(tmp_path / "timeseries.csv")
    data = np.array(rows, dtype=float)
    t, p = data[:, columns.index("time")], data[:, columns.index("bottom_pressure")]
    settled = t >= 0.3
    p_mean = float(np.mean(p[settled]))
    z_eff = probe_height(DX, spec.numerics.smoothing_ratio * DX)
    expected = RHO * G * (H - z_eff)
    print(f"bottom pressure {p_mean:.1f} Pa vs rho g (H - z_eff) = {expected:.1f} Pa "
          f"({100 * (p_mean / expected - 1):+.2f} %), z_eff = {1000 * z_eff:.2f} mm; "
          f"vs rho g (H - z_p) = {RHO * G * (H - Z_PROBE):.1f} Pa")
    p_mid = float(np.mean(data[settled, columns.index("middle_pressure")]))
    print(f"mid-depth pressure {p_mid:.1f} Pa vs rho g H / 2 = {RHO * G * H / 2:.1f} Pa")
    # mid-depth probe: a full (two-sided) kernel neighbourhood, so no offset
    assert abs(p_mid - RHO * G * H / 2) <= REL_TOL * RHO * G * H / 2
    assert abs(p_mean - expected) <= REL_TOL * expected
    # the water stays at rest: probe velocity well below the free-fall speed sqrt(2 g H) = 2 m/s
    for axis in ("x", "z"):
        v = data[settled, columns.index(f"bottom_velocity_{axis}")]
        assert np.max(np.abs(v)) < 0.02
