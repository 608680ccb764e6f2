"""Conservation in a closed tank: a water column (0.1 m x 0.2 m) collapsing in the 0.2 m x 0.4 m tank of
the hydrostatic_tank_2d example, so the water moves, hits the far wall and sloshes.

- Total mass: every particle keeps its mass, so the total must stay equal to round-off (1e-12 relative).
- Momentum: only walls and gravity act; the horizontal momentum can never exceed M sqrt(2 g H)
  (all water at the free-fall speed), and the vertical momentum stays within M g t.
- Energy: E = kinetic + internal (EOS and artificial-viscosity heating) + potential m g z of the water.
  Fixed walls do no work and the scheme dissipates, so E may fall but must not grow by more than 2 % of
  the released potential energy (time-integration error), and the kinetic energy stays below the
  potential energy released so far plus that margin.
"""
from __future__ import annotations

import numpy as np
import pytest

from engine.io.files import read_csv_rows
from engine.io.vtkhdf import read_step, step_times
from engine.runner import run_scenario
from engine.spec import load_spec
from engine.spec.examples import example_path

pytestmark = pytest.mark.slow  # physics validation: tens of seconds (still run in CI)

G, H = 9.81, 0.2


def test_closed_tank_conservation(tmp_path):
    spec = load_spec(example_path("hydrostatic_tank_2d"),
                     ["particle_spacing=0.01", "bodies.0.upper=[0.1, 0.2]", "end_time=0.5",
                      "output_interval=0.05"])
    result = run_scenario(spec, tmp_path)
    assert result.status == "done", result.reason
    columns, rows = read_csv_rows(tmp_path / "timeseries.csv")
    data = np.array(rows, dtype=float)
    col = {name: data[:, columns.index(name)] for name in columns}
    mass = col["total_mass"]
    assert np.max(np.abs(mass - mass[0])) <= 1e-12 * mass[0]
    m_total = mass[0]
    assert np.max(np.abs(col["momentum_x"])) <= m_total * np.sqrt(2 * G * H)
    assert np.max(np.abs(col["momentum_z"])) <= m_total * G * (col["time"].max() + 1e-9)

    path = tmp_path / "result.h5"
    times = step_times(path)
    assert len(times) >= 10
    energies = []
    for k in range(len(times)):
        t_k, pos, point_data = read_step(path, k)
        water = np.asarray(point_data["kind"]) == 0
        potential = float(np.sum(np.asarray(point_data["mass"])[water] * G * np.asarray(pos)[water, 2]))
        row = int(np.argmin(np.abs(col["time"] - t_k)))
        energies.append((potential, col["kinetic_energy"][row], col["internal_energy"][row]))
    e = np.array(energies)
    released = e[0, 0] - e[:, 0]
    total = e.sum(axis=1)
    margin = 0.02 * released.max()
    print(f"released potential {released.max():.3f} J, max KE {e[:, 1].max():.3f} J, "
          f"total energy change {total[-1] - total[0]:+.3f} J (max {np.max(total - total[0]):+.3f} J)")
    assert released.max() > 0.5  # the column did collapse (about 1/4 of M g H / 2 at least)
    assert np.max(total - total[0]) <= margin
    assert np.all(e[:, 1] <= released + margin)
