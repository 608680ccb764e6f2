"""The `overtopping_scour` spec, layout and scour read-outs (engine.spec.overtopping_scour,
engine.scenarios.overtopping_scour, engine.analysis.scour) against hand-computed values."""
from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from engine.analysis.scour import scour_facts, surface_profile
from engine.scenarios import build, estimate_particle_count
from engine.scenarios.overtopping_scour import layout, mound_surface, nappe_geometry
from engine.spec import parse_spec

COARSE = {"scenario": "overtopping_scour", "particle_spacing": 0.01}


def test_paper_geometry_and_whirlpool_diameter():
    """Paper 004: crest 22.5 cm and base 88.5 cm at the experiments' 16.5 cm height; R of eq. 1 'approximately
    0.04 m' for q = 0.015 m^3/s/m, z_f = 0.135 m."""
    spec = parse_spec({**COARSE, "mound_height": 0.165})
    lay = layout(spec)
    assert lay["harbour_toe"] - lay["sea_toe"] == pytest.approx(0.885)
    assert mound_surface(spec, np.array([0.0, 0.1125, 0.4425]))[[0, 1]] == pytest.approx([0.165, 0.165])
    nappe = spec.nappe()
    assert nappe["whirlpool_diameter_m"] == pytest.approx(9.81 ** -0.25 * math.sqrt(0.015) * 0.135 ** 0.25)
    assert nappe["whirlpool_diameter_m"] == pytest.approx(0.04, abs=0.003)


def test_levels_follow_the_case_and_the_fall_height():
    """Harbour level = crown - z_f = 0.10 + 0.125 - 0.135; the sea higher by the case's head difference."""
    for case, head in (("A", 0.0), ("B1", 0.05), ("B2", 0.075), ("C", 0.05), ("D", 0.05)):
        spec = parse_spec({**COARSE, "case": case})
        assert spec.harbour_level == pytest.approx(0.09)
        assert spec.sea_level == pytest.approx(0.09 + head)
    assert parse_spec({**COARSE, "case": "A", "head_difference": 0.03}).sea_level == pytest.approx(0.12)


def test_cover_layer_widens_and_raises_the_harbour_side_only():
    plain, widened = parse_spec({**COARSE, "case": "B1"}), parse_spec({**COARSE, "case": "C"})
    x = np.array([-0.2, -0.08, 0.08, 0.2])
    assert mound_surface(widened, x) - mound_surface(plain, x) == pytest.approx([0.0, 0.0, 0.01, 0.01])
    assert layout(widened)["harbour_toe"] - layout(plain)["harbour_toe"] == pytest.approx(0.02)  # slope 2 x 1 cm


def test_nappe_carries_the_discharge_exactly():
    spec = parse_spec(COARSE)
    nappe = nappe_geometry(spec)
    assert nappe["layers"] == 3  # round(2.84 cm / 1 cm)
    assert nappe["speed_m_s"] * nappe["thickness_m"] == pytest.approx(0.015)


def test_built_particles():
    """Pore water only inside the soil below its local water level; walls for floor, end walls and caisson
    (and the sheet pile in D); the service's estimate bounds the count."""
    walls = {}
    for case in ("C", "D"):
        spec = parse_spec({**COARSE, "case": case})
        state = build(spec)
        facts = state.resolved
        assert 0 < facts["pore_water_particles"] <= facts["soil_particles"]
        assert estimate_particle_count(spec) >= facts["particles"]
        assert state.relaxation_until == pytest.approx(0.1) and state.params.damping_rate == pytest.approx(200.0)
        walls[case] = facts["wall_particles_built"]
    assert walls["D"] - walls["C"] == 2 * 7  # the sheet pile: 2 spacings wide, 7 cm deep


@pytest.mark.parametrize("change, field", [
    ({"fall_height": 0.3}, "fall_height"),
    ({"case": "B2", "head_difference": 0.2}, "head_difference"),
    ({"case": "D", "sheet_pile_depth": 0.095}, "sheet_pile_depth"),
    ({"overtopping_start": 5.0}, "overtopping_start"),
    ({"soil": "granite"}, "soil"),
    ({"soil_overrides": {"friction_angle": 95}}, "soil_overrides"),
    ({"gauges": [{"name": "a", "offset": 0.02, "depth": 0.02}] * 4}, "gauges"),
    ({"numerics": {"damping_rate": 5.0}}, "numerics.damping_rate"),
])
def test_bad_specs_name_the_field(change, field):
    with pytest.raises(ValidationError, match=field.replace(".", r"\.")):
        parse_spec({**COARSE, **change})


def test_surface_profile_ignores_suspended_soil():
    """A column of grains at 0.5, 1.5, 2.5 dx has its top at 3 dx; a grain 3 dx above that (a gap over 2 dx)
    is in suspension, not bed."""
    dx = 0.01
    x = np.array([0.005, 0.005, 0.005, 0.005, 0.015])
    z = np.array([0.005, 0.015, 0.025, 0.055, 0.005])
    top = surface_profile(x, z, np.array([0.0, 0.01, 0.02, 0.03]), dx)
    assert top == pytest.approx([0.03, 0.01, 0.0])


def test_scour_facts():
    dx = 0.01
    drop = np.array([0.0, 0.02, 0.035, 0.015, 0.004, 0.03, -0.01])
    facts = scour_facts(drop, dx, threshold=dx)
    assert facts["depth_m"] == pytest.approx(0.035)
    assert facts["width_m"] == pytest.approx(0.03)  # the run 0.02, 0.035, 0.015 around the deepest column
    assert facts["eroded_area_m2"] == pytest.approx(0.104 * dx)
    assert facts["deposited_area_m2"] == pytest.approx(0.01 * dx)
    assert scour_facts(np.full(3, 0.002), dx, dx)["width_m"] == 0.0
