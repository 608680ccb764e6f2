"""Every `jetsph bench` case is a valid spec of the kind its name says (no run: benchmarks are commands)."""
from __future__ import annotations

import pytest

from engine.bench import CASES, case_spec, summarise


@pytest.mark.parametrize("case", CASES)
def test_case_spec_is_valid(case):
    spec = case_spec(case)
    assert spec.dimension == 3
    assert spec.scenario == ("waterjet" if case == "waterjet_3d" else "custom")


def test_elastic_block_has_only_solids():
    spec = case_spec("elastic_block_3d")
    assert all(m.model == "elastic" for m in spec.materials.values())


def test_unknown_case_is_refused():
    with pytest.raises(ValueError, match="known"):
        case_spec("no_such_case")


def test_summary_takes_medians_and_the_dam_break_ratio_of_each_round():
    # two rounds, the second twice as fast for both cases: the per-round ratio stays 3 and 1.5 (dynamic)
    rows = []
    for round_number, speed in ((1, 1.0), (2, 2.0)):
        rows.append({"case": "dam_break_3d", "threads": 2, "round": round_number,
                     "particle_steps_per_s": 1.2e6 * speed, "dynamic_particle_steps_per_s": 0.6e6 * speed})
        rows.append({"case": "elastic_block_3d", "threads": 2, "round": round_number,
                     "particle_steps_per_s": 0.4e6 * speed, "dynamic_particle_steps_per_s": 0.4e6 * speed})
    rows.append({"case": "elastic_block_3d", "threads": 1, "round": 1,
                 "particle_steps_per_s": 0.2e6, "dynamic_particle_steps_per_s": 0.2e6})
    summary = {(r["case"], r["threads"]): r for r in summarise(rows)}
    block = summary[("elastic_block_3d", 2)]
    assert block["rounds"] == 2
    assert block["particle_steps_per_s"] == pytest.approx(0.6e6)
    assert block["particle_steps_per_s_range"] == [0.4e6, 0.8e6]
    assert block["dam_break_over_this"] == pytest.approx(3.0)
    assert block["dam_break_over_this_dynamic"] == pytest.approx(1.5)
    assert summary[("dam_break_3d", 2)]["dam_break_over_this"] == pytest.approx(1.0)
    assert summary[("elastic_block_3d", 1)]["dam_break_over_this"] is None  # no dam break at 1 thread


def test_bench_refuses_fewer_than_one_round(capsys):
    from engine.cli import main

    assert main(["bench", "--case", "elastic_block_3d", "--rounds", "0"]) == 2
    assert "--rounds" in capsys.readouterr().err
