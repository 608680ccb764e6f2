"""The particle jet (papers 002/003) on small 2D runs: a steel shot on HJC granite hits, breaks rock and
rebounds from elastic rock, crushing rock takes its rebound, and it breaks more than the same water alone;
confinement leaves an elastic impact as it was and makes HJC granite break less.

Set-up (half model, plane strain, dx = 0.1 mm): a 2 mm jet 6 us long (1.2 mm of water at 200 m/s) carrying
one 1 mm steel shot on its axis (paper 003 Table 1), 0.2 mm above the rock at t = 0, onto granite_hjc (paper
003 Table 3, misprints corrected; erosion at plastic strain 0.004), a 6 x 4 mm block with 1 mm
non-reflecting layers; 10 us. In 2D a shot is a cylinder across the plane, so the numbers are per unit
thickness and compare runs with each other, not with the paper's 3D figures (measured figures in each test).
Paper 003's trends are tested on the broken count in 2D (velocity and confinement; the diameter's is a strict
xfail there: a 2D shot's line load fails the axis columns deep wherever the block lets it, README, "Scenario
particle_jet") and the diameter's in the 3D quarter model (`long`); the concentration's is not.
"""
from __future__ import annotations

import pytest

from engine.runner import run_scenario
from engine.spec.particle_jet import ParticleJetSpec

pytestmark = pytest.mark.slow

BASE = {"dimension": 2, "particle_spacing": 1e-4, "end_time": 1.0e-5, "output_interval": 5e-7,
        "nozzle_diameter": 2e-3, "jet_velocity": 200.0, "duration": 6e-6, "standoff": 2e-4, "rock": "granite_hjc",
        "rock_width": 6e-3, "rock_depth": 4e-3, "shot": {"diameter": 1e-3, "concentration": 0.0}}


CONFINING = 30.0e6  # [Pa] paper 003 Table 4: 0-50 MPa


def _run(tmp_path_factory, name: str, **changes) -> dict:
    spec = ParticleJetSpec.model_validate({**BASE, **changes})
    result = run_scenario(spec, tmp_path_factory.mktemp(name))
    assert (result.status, result.reason) == ("done", "")
    return result.metrics["scenario"]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    no_shot = {"diameter": 1e-3, "concentration": 0.0, "lead_on_axis": False}
    return {"hjc": _run(tmp_path_factory, "hjc"), "water_only": _run(tmp_path_factory, "water", shot=no_shot),
            "elastic": _run(tmp_path_factory, "elastic", rock="granite"),
            "hjc_confined": _run(tmp_path_factory, "hjc30", confining_pressure=CONFINING),
            "elastic_confined": _run(tmp_path_factory, "elastic30", rock="granite", confining_pressure=CONFINING),
            "slow": _run(tmp_path_factory, "v100", jet_velocity=100.0, duration=12e-6),  # the same column
            "small_shot": _run(tmp_path_factory, "d08", shot={**BASE["shot"], "diameter": 0.8e-3})}


def test_the_shot_rebounds_from_elastic_rock(runs):
    """Elastic granite (no failure): the shot hits and rebounds. Measured restitution 0.45 (91 m/s): the
    water following the shot pushes on it and the artificial viscosity takes some of the impact."""
    shots = runs["elastic"]["shots"]
    assert (shots["shots"], shots["impacts"], shots["rebounds"]) == (1, 1, 1)
    assert 0.2 < shots["restitution_mean"] < 1.0, shots
    assert runs["elastic"]["breaking_volume"] == 0.0


def test_crushing_rock_takes_the_rebound(runs):
    """On HJC granite, which crushes under the shot, the shot keeps far less of its speed than on elastic
    granite (measured: no upward motion at all within the 10 us, against 0.45 on elastic granite; at
    100 m/s it rebounds at 0.05)."""
    hjc, elastic = runs["hjc"]["shots"], runs["elastic"]["shots"]
    assert hjc["impacts"] == 1
    assert (hjc["restitution_mean"] or 0.0) < 0.5 * elastic["restitution_mean"], (hjc, elastic)


def test_the_shot_breaks_more_rock_than_the_water_alone(runs):
    """The same jet without its shot breaks less (measured 2026-12-24: 450 against 339 broken particles of
    the 600 outside the layers at 10 us; 423 against 362 before the wetted rock's density rate summed its own
    body only, and 244 against 154 at 3 us then). In this small block most of the breaking is the
    boundary artefact described in the README ("Scenario particle_jet"), so the test compares the two runs
    and claims no crater size."""
    hjc, water = runs["hjc"], runs["water_only"]
    assert hjc["broken_particles"] > 1.1 * water["broken_particles"], (hjc["broken_particles"], water["broken_particles"])
    assert hjc["breaking_volume"] > water["breaking_volume"]
    assert hjc["kinetic_energy_delivered_j"] > water["kinetic_energy_delivered_j"]



def test_confinement_leaves_an_elastic_impact_as_it_was(runs):
    """An elastic rock under 30 MPa of confining pressure answers the shot as it does unconfined (a uniform
    stress superposes on a linear elastic response; engine.boundaries.confinement): the rebound within 5 %
    (measured restitution 0.455 against 0.454, +0.2 %; +2.9 % before the wetted rock's density rate summed its
    own body only: the water, whose Mie-Gruneisen law is nonlinear, is 1.4 % denser under 30 MPa), and nothing
    breaks."""
    free, confined = runs["elastic"]["shots"], runs["elastic_confined"]["shots"]
    assert confined["impacts"] == free["impacts"] == 1
    assert abs(confined["restitution_mean"] / free["restitution_mean"] - 1.0) < 0.05, (confined, free)
    assert runs["elastic_confined"]["breaking_volume"] == 0.0


def test_confinement_hinders_the_breaking(runs):
    """Paper 003 (section 3.2.4, Fig. 7): the breaking volume decreases with the confining pressure. HJC
    granite under 30 MPa (its strength and damage read P* = p / f'c of the absolute pressure) breaks less than
    unconfined: measured 276 against 450 broken particles (2026-12-24; before the wetted rock's density rate
    summed its own body only 312 against 424, and 0 / 10 / 30 / 50 MPa: 424 / 346 / 312 / 220).
    The impact depth is not compared: in this small block both reach the bottom layer (3.0 mm), the boundary
    artefact of the README ("Scenario particle_jet")."""
    free, confined = runs["hjc"], runs["hjc_confined"]
    assert confined["broken_particles"] < 0.9 * free["broken_particles"], (confined["broken_particles"],
                                                                           free["broken_particles"])
    assert confined["breaking_volume"] < free["breaking_volume"]


def test_a_faster_jet_breaks_more(runs):
    """Paper 003 (section 3.2.1): the breaking volume grows with the particle velocity. The same column (and
    shot) at 100 m/s, a quarter of the kinetic energy, lands 1 us later and has not all arrived by 10 us.
    Measured at 10 us: 450 broken at 200 m/s against 330 at 100 m/s (424 against 305 before the wetted rock's
    density rate summed its own body only)."""
    fast, slow = runs["hjc"], runs["slow"]
    assert slow["broken_particles"] < 0.9 * fast["broken_particles"], (slow["broken_particles"],
                                                                       fast["broken_particles"])
    assert slow["breaking_volume"] < fast["breaking_volume"]


@pytest.mark.xfail(strict=True, reason="not reproduced (measured 2026-12-24 at 10 us, broken of 600): shot 0.8 / "
                   "1.0 mm 541 / 450 (472 / 424 before the wetted rock's density rate summed its own body "
                   "only; a 1.2 mm shot needs a longer column: 416 in an earlier set-up): in this small block "
                   "the breaking is boundary-driven (README, 'Scenario particle_jet'), and with a smaller shot "
                   "more of the column is water; no constant tuned. Reproduced in 3D: "
                   "test_a_larger_shot_breaks_more_in_3d")
def test_a_larger_shot_breaks_more(runs):
    """Paper 003 (section 3.2.2): the impact depth and breaking volume grow with the particle diameter."""
    small, large = runs["small_shot"]["broken_particles"], runs["hjc"]["broken_particles"]
    assert small < large, (small, large)


@pytest.mark.long
def test_a_larger_shot_breaks_more_in_3d(tmp_path_factory):
    """Paper 003 (section 3.2.2) in the 3D quarter model, where the shot is a ball (the 2D test above is a
    cylinder's line load, whose axis columns fail deep wherever the block lets them: README, "Scenario
    particle_jet"): the set-up of the 2D runs (dx = 0.1 mm, a 2 mm jet 6 us long at 200 m/s, a 6 x 6 x 4 mm
    block with 1 mm layers), 0.8 against 1.0 mm shot, at 3 us (the failed front, about 1.8 mm deep, not yet at
    the bottom layer). Measured (2026-12-24, 45,124 / 45,118 particles, about 100 s each on 2 cores): broken
    2,279 against 2,739 particles of 36,000 (+20 %), impact depth 1.7 against 1.9 mm, breaking volume (the
    full jet's) 9.1 against 11.0 mm^3."""
    shot3d = {"dimension": 3, "end_time": 3.0e-6, "output_interval": 1.0e-6}
    small = _run(tmp_path_factory, "d08_3d", **shot3d, shot={**BASE["shot"], "diameter": 0.8e-3})
    large = _run(tmp_path_factory, "d10_3d", **shot3d)
    assert large["broken_particles"] > 1.1 * small["broken_particles"], (small["broken_particles"],
                                                                         large["broken_particles"])
    assert large["breaking_volume"] > small["breaking_volume"]
    assert large["impact_depth_m"] >= small["impact_depth_m"]
