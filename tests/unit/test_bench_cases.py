"""Every `jetsph bench` case is a valid spec of the kind its name says (no run: benchmarks are commands)."""
from __future__ import annotations

import pytest

from engine.bench import CASES, case_spec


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
