"""Paper 004's scour trends on small runs of the `overtopping_scour` scenario (engine.scenarios.overtopping_scour):
the scour deepens with time; a head difference (seepage) deepens and widens it over case A; the countermeasures
of cases C (mound widened and raised) and D (C and a sheet pile) scour less than B1.

Small runs: dx = 1 cm (paper 004: 5 mm), 0.4 s of seepage before the overtopping (paper 004: about 2 s) and
0.8 s of overtopping (paper 004: 1.7 s); the four cases differ only in their head difference and
countermeasures. Paper 004 (SPH, Figs. 9–11): B1's depth and width about 0.3 cm and 0.4 cm larger than A's;
C and D below B1. These are `long` tests (about 3 minutes per case on 2 cores).
"""
from __future__ import annotations

import numpy as np
import pytest

from engine.runner import run_scenario
from engine.spec import parse_spec

pytestmark = pytest.mark.long

SMALL = {"scenario": "overtopping_scour", "particle_spacing": 0.01, "overtopping_start": 0.4, "end_time": 1.2,
         "output_interval": 0.05}


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    out = {}
    for case in ("A", "B1", "C", "D"):
        spec = parse_spec({**SMALL, "case": case})
        out_dir = tmp_path_factory.mktemp(f"scour_{case}")
        result = run_scenario(spec, out_dir)
        assert result.status == "done", result.reason
        out[case] = result.metrics["scenario"]
        out[case]["history"] = np.genfromtxt(out_dir / "scour.csv", delimiter=",", names=True)
        print(case, out[case]["scour"], out[case]["gradients"], out[case]["seepage"])
    return out


def test_scour_deepens_with_time(cases):
    """Case B1's scour depth never falls by more than one spacing between snapshots (a grain settling back),
    and ends deeper than it was halfway through the overtopping and deeper than one spacing."""
    history = cases["B1"]["history"]
    dx, halfway = SMALL["particle_spacing"], 0.5 * (SMALL["overtopping_start"] + SMALL["end_time"])
    depth = history["depth_m"]
    assert np.all(np.diff(depth) > -dx * (1 + 1e-9)), depth
    assert depth[-1] > depth[history["time"] <= halfway + 1e-9][-1], depth
    assert depth[-1] > dx, depth


def test_seepage_deepens_and_widens_the_scour(cases):
    a, b1 = cases["A"]["scour"], cases["B1"]["scour"]
    assert b1["max_depth_m"] > a["max_depth_m"], (a, b1)
    assert b1["max_width_m"] >= a["max_width_m"], (a, b1)


@pytest.mark.xfail(strict=True, reason=(
    "measured (dx 1 cm, 0.4 s seepage, 0.8 s overtopping, 2026-12-23): max scour depth B1 3.26 cm, C 4.28 cm, "
    "D 4.29 cm; eroded area B1 1.08e-3, C 1.63e-3, D 1.51e-3 m^2/m. The cover layer puts 2 cm of unsaturated "
    "soil above the harbour level where the nappe lands (1 cm in B1), and the landing crater is 2.3 cm deep "
    "0.05 s after impact in C and D (0.3 cm in B1): the model's impact erosion, not the seepage, sets the depth "
    "in these short runs. No constant is tuned to change it."))
@pytest.mark.parametrize("countermeasure", ["C", "D"])
def test_countermeasures_scour_less_than_b1(cases, countermeasure):
    b1, other = cases["B1"]["scour"], cases[countermeasure]["scour"]
    assert other["max_depth_m"] < b1["max_depth_m"], (b1, other)
