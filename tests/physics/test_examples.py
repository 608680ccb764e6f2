"""Every shipped example (`jetsph examples`) runs to its own end_time, coarsened.

Only the particle spacing is coarsened (end_time and output_interval stay the example's own), so a run
that stops early (`escaped`, `nan`, ...) fails here. COARSEN gives the factor on particle_spacing per
example; dam_break_3d also needs its walls moved to stay 3 layers thick and its slab narrowed (the
physics test's overrides, at L / dx = 8 and 3 particles across: 2.5x its dx); waterjets go to 0.25 mm,
the coarsest their spec accepts (4 cells across the nozzle). Measured on the 2 cores shared by four
engineers (load average 7-9, about a quarter of the machine each): 15.6 min for all nine, the first
including a Numba compile (dam_break_3d 293 s, dam_break_2d 244 s with the compile, hydrostatic 134 s,
the waterjets 105 / 73 / 63 s, the rest under 15 s); on 2 idle cores that would be roughly 4 minutes (an estimate, not measured).
"""
from __future__ import annotations

import pytest
from test_dambreak import dam_break_3d_overrides

from engine.runner import run_scenario
from engine.spec import load_spec
from engine.spec.examples import example_path, list_examples

pytestmark = pytest.mark.slow  # minutes of simulation (still run in CI)

COARSEN = {  # example -> factor on its particle_spacing [-]
    "dam_break_2d": 4.0,  # L / dx = 10
    "elastic_bar_2d": 2.0,
    "hydrostatic_tank_2d": 4.0,  # 20 mm: 10 x 10 water particles
    "tiny_tank_2d": 1.0,  # already tiny
    # 0.25 mm, 4 cells across the nozzle: the coarsest the waterjet spec accepts (metrics.json warns)
    "waterjet_2d": 2.5,
    "waterjet_saturated_2d": 2.5,
    "waterjet_axisymmetric": 2.5,
    "waterjet_saturated_3d": 2.5,
    "pulsed_jet_2d": 2.0,  # 0.2 mm: 5 particles across the slug
    "pulsed_jet_3d": 2.0,  # 0.25 mm: 4 across the slug, the coarsest its spec accepts (the physics is a long test)
    "particle_jet_2d": 1.6,  # 0.16 mm: 6.25 across the 1 mm shot (the spec's minimum is 6)
    "overtopping_scour_2d": 2.0,  # 1 cm, its 3.7 s: 268 s on 2 threads, so a `long` case (LONG below)
    "overtopping_scour_coarse_2d": 1.5,  # 1.5 cm, its 0.6 s: 13 s (1 cm: 42 s)
}
LONG = {"overtopping_scour_2d"}  # examples whose coarsened run alone would take minutes of CI: `-m long`
SPECIAL = {"dam_break_3d": dam_break_3d_overrides(n=8, width=3),  # 2.5x the example's dx, walls moved
           # already at the coarsest spacing the spec accepts: a 4 x 4 x 2 mm block instead of 20 x 20 x 6 mm
           "waterjet_paper_3d": ["rock_width=0.004", "rock_depth=0.002", "absorbing_thickness=0.0005"],
           # a 3 mm jet on a 6 x 6 x 3 mm block, 0.25 mm spacing and a 1.5 mm shot (6 spacings across: the coarsest)
           "particle_jet_3d": ["nozzle_diameter=0.003", "rock_width=0.006", "rock_depth=0.003",
                               "absorbing_thickness=0.0006", "particle_spacing=0.00025", "shot.diameter=0.0015"]}


def coarse_spec(name: str):
    """The example with its particle spacing coarsened (COARSEN or SPECIAL); end_time unchanged."""
    path = example_path(name)
    if name in SPECIAL:
        return load_spec(path, SPECIAL[name])
    fine = load_spec(path)
    return load_spec(path, [f"particle_spacing={fine.particle_spacing * COARSEN[name]!r}"])


def test_every_example_has_a_coarsening():
    assert sorted({*COARSEN, *SPECIAL}) == list_examples()


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.long) if n in LONG else n
                                  for n in list_examples()])
def test_example_runs_to_its_end_time(name: str, tmp_path):
    spec = coarse_spec(name)
    assert spec.end_time == load_spec(example_path(name)).end_time
    result = run_scenario(spec, tmp_path)
    run = result.metrics["run"]
    assert (result.status, result.reason) == ("done", ""), f"{name}: stopped at {run['simulated_time_s']:.4g} s"
    assert run["simulated_time_s"] == pytest.approx(spec.end_time, rel=1e-9)
    assert (tmp_path / "metrics.json").is_file()
