"""One water slug of a pulsed jet on rock (paper 001), 2D half model, dx = 0.1 mm, 1 mm x 2 mm flat slug,
0.2 mm standoff, 2.2 us: stress waves against elastodynamics and paper 001's trends.

Theory (engine.scenarios.pulsed_jet): P-wave sqrt((K + 4G/3) / rho), Rayleigh c_S (0.862 + 1.14 nu)/(1 + nu)
(Viktorov), first-contact water hammer v Z_w Z_r / (Z_w + Z_r) with Z = rho c. Measured figures of this
set-up are written next to each check; the ones the model misses are strict xfails with their numbers.
"""
from __future__ import annotations

import pytest

from engine.runner import run_scenario
from engine.spec import apply_overrides, parse_spec, read_spec_file
from engine.spec.examples import example_path

SMALL = ["end_time=2.2e-6", "output_interval=1.1e-6", "slug.standoff=2e-4"]


def _run(tmp_path_factory, name: str, overrides: list[str]) -> dict:
    spec = parse_spec(apply_overrides(read_spec_file(example_path("pulsed_jet_2d")), SMALL + overrides))
    result = run_scenario(spec, tmp_path_factory.mktemp(name))
    assert result.status == "done", result.reason
    return result.metrics["scenario"]["waves"]


@pytest.fixture(scope="module")
def granite_200(warm_engine, tmp_path_factory):
    return _run(tmp_path_factory, "granite_200", [])


@pytest.fixture(scope="module")
def granite_100(warm_engine, tmp_path_factory):
    return _run(tmp_path_factory, "granite_100", ["slug.velocity=100"])


@pytest.fixture(scope="module")
def limestone_200(warm_engine, tmp_path_factory):
    return _run(tmp_path_factory, "limestone_200", ["rock=limestone"])


@pytest.mark.xfail(strict=True, reason="measured 5047 m/s vs 4758 m/s (+6.1 %, R^2 0.995) at 200 m/s since water-rock "
                   "pairs take the volume form (issue 13 item 6; 4698 m/s, -1.3 %, with the mass form). The same with "
                   "and without the gradient correction (5034 m/s), so it is the contact load: its water hammer fell "
                   "from 380 to 281 MPa (acoustic 265), and the peak-time rule reads the load's shape at the shallow points")
def test_p_wave_peak_travels_at_the_p_wave_speed(granite_200):
    # the peak of the effective stress down the axis (peak-time rule), fitted from 1 mm to 5.8 mm; 3 % is the
    # issue's tolerance
    axis = granite_200["axis"]
    c_p = granite_200["rock_wave_speeds"]["p_wave_m_s"]
    assert axis["speed_peak_time_m_s"] == pytest.approx(c_p, rel=0.03)
    assert axis["speed_peak_time_r2"] > 0.99


@pytest.mark.xfail(strict=True, reason="measured at 100 m/s: 10094 m/s, R^2 0.70: behind the "
                   "weaker water hammer the slug's steady stagnation load keeps the deeper points' stress rising to "
                   "the end of the run, so their peak is not the front's")
def test_p_wave_speed_at_the_lower_jet_speed(granite_100):
    c_p = granite_100["rock_wave_speeds"]["p_wave_m_s"]
    assert granite_100["axis"]["speed_peak_time_m_s"] == pytest.approx(c_p, rel=0.03)


@pytest.mark.xfail(strict=True, reason="measured: 5566 m/s (+17 %) at 200 m/s, 5652 m/s (+19 %) at 100 m/s. The "
                   "front spreads ahead of the P wave as it travels (artificial viscosity of the rock), so a "
                   "low fraction of the local peak is reached early at depth")
def test_peak_fraction_front_travels_at_the_p_wave_speed(granite_200):
    c_p = granite_200["rock_wave_speeds"]["p_wave_m_s"]
    assert granite_200["axis"]["speed_peak_fraction_m_s"] == pytest.approx(c_p, rel=0.03)


@pytest.mark.xfail(strict=True, reason="measured: the surface line's peak-time fit finds no front at 200 m/s "
                   "(R^2 0.06, so the speed is null); the slug's stagnation load keeps the points within ~1.5 mm of the axis at their peak "
                   "to the end, so the fit does not follow the Rayleigh band (about 2500 m/s by eye on "
                   "time_space.png; a slug placed in contact gives 2461 m/s, -2.4 %, not yet a test)")
def test_surface_wave_travels_at_the_rayleigh_speed(granite_200):
    c_r = granite_200["rock_wave_speeds"]["rayleigh_m_s"]
    assert granite_200["surface"]["speed_peak_time_m_s"] == pytest.approx(c_r, rel=0.05)


def test_threshold_rules_disagree_where_the_paper_trend_lives(granite_100, granite_200):
    # The two arrival rules give different "speeds", and the first-motion (absolute level) one moves with the
    # jet speed: measured 4351 m/s at 100 m/s and 5100 m/s at 200 m/s (+17 %), the peak-fraction one
    # 5652 vs 5566 m/s. A wave speed is the rock's; the growth is the rule's (README, Pulsed jet).
    slow, fast = granite_100["axis"], granite_200["axis"]
    assert fast["speed_first_motion_m_s"] > 1.05 * slow["speed_first_motion_m_s"]


def test_influence_area_and_test_point_stress_grow_with_jet_velocity(granite_100, granite_200):
    # paper 001: influence area and mean effective stress of a test particle increase with jet velocity;
    # measured area (2D: a width) 4.0 mm at 100 m/s, 10.8 mm at 200 m/s above 10 MPa; axis_1mm mean 9.2 vs 35.4 MPa
    assert granite_200["influence_area_m2"] > granite_100["influence_area_m2"] > 0.0
    assert granite_200["influence_volume_m3"] > granite_100["influence_volume_m3"]
    for name in ("axis_1mm", "axis_3mm", "oblique_2mm"):
        assert (granite_200["test_points"][name]["mean_effective_stress_pa"]
                > 1.5 * granite_100["test_points"][name]["mean_effective_stress_pa"])


@pytest.mark.xfail(strict=True, reason="measured mean effective stress granite 35.4 vs limestone 38.3 MPa (axis, 1 mm) "
                   "and 18.3 vs 20.3 MPa (3 mm), with water hammers of 281 vs 271 MPa (acoustic 265 vs 257): granite's "
                   "hammer is now the larger, as the impedances say, but its mean over the window stays the lower")
def test_granite_carries_more_stress_than_limestone(granite_200, limestone_200):
    # paper 001: granite shows the greatest mean effective stress (presets: handbook values, flagged L)
    for name in ("axis_1mm", "axis_3mm"):
        assert (granite_200["test_points"][name]["mean_effective_stress_pa"]
                > limestone_200["test_points"][name]["mean_effective_stress_pa"])


@pytest.mark.xfail(strict=True, reason="measured the opposite: power-law exponent 0.92 at 100 m/s and 0.89 at 200 m/s, "
                   "exponential rate 315 and 291 1/m (axis line, 1-5.8 mm); in a linear elastic rock the "
                   "attenuation should not depend on the load, and this model's falls with it")
def test_attenuation_rate_grows_with_jet_velocity(granite_100, granite_200):
    # paper 001: the attenuation rate of the stress wave increases with jet velocity
    assert (granite_200["axis"]["attenuation"]["exponential_rate_per_m"]
            > granite_100["axis"]["attenuation"]["exponential_rate_per_m"])


@pytest.mark.xfail(strict=True, reason="measured 281 MPa at 200 m/s vs 265 MPa acoustic (+5.9 %: within the 10 % since "
                   "water-rock pairs take the volume form, +44 % before), 90 MPa at 100 m/s vs 132 MPa (-32 %; -12 % "
                   "before): at 100 m/s the contact ramp (2.6 dx / v) outlasts the hammer")
def test_water_hammer_of_the_two_impedances(granite_100, granite_200):
    for waves in (granite_100, granite_200):
        assert waves["water_hammer"]["measured_peak_pa"] == pytest.approx(waves["water_hammer"]["acoustic_pa"],
                                                                          rel=0.10)


def test_load_duration_is_of_the_order_of_radius_over_sound_speed(granite_200):
    # measured FWHM 0.58 us vs r / c_w = 0.34 us at 200 m/s (0.76 us at 100 m/s); "of the order": within a factor of 3
    hammer = granite_200["water_hammer"]
    assert hammer["load_duration_scale_s"] / 3 < hammer["load_duration_fwhm_s"] < 3 * hammer["load_duration_scale_s"]


# ---- 3D: the shipped quarter model (paper 001's set-up), full resolution: 102,608 particles, 354 steps,
# 321 s on 2 cores, so marked `long` (deselected by default; `python3 -m pytest -m long` runs it)
@pytest.fixture(scope="module")
def granite_3d(warm_engine, tmp_path_factory):
    spec = parse_spec(read_spec_file(example_path("pulsed_jet_3d")))
    result = run_scenario(spec, tmp_path_factory.mktemp("granite_3d"))
    assert result.status == "done", result.reason
    return result.metrics["scenario"]["waves"]


@pytest.mark.long
@pytest.mark.xfail(strict=True, reason="measured since water-rock pairs take the volume form (issue 13 item 6): the axis "
                   "peak-time fit finds no front (R^2 0.004), as at 100 m/s in 2D; with the mass form it gave 4816 m/s "
                   "(+1.2 %, R^2 0.998). The hammer is now 27 % low (next test), so the load's later part holds the "
                   "peaks of the deeper points")
def test_3d_p_wave_speed(granite_3d):
    # the axis peak, fitted from 1 mm to 5.9 mm
    c_p = granite_3d["rock_wave_speeds"]["p_wave_m_s"]
    assert granite_3d["axis"]["speed_peak_time_m_s"] == pytest.approx(c_p, rel=0.03)


@pytest.mark.long
@pytest.mark.xfail(strict=True, reason="measured 1838 m/s vs c_R = 2521 m/s (-27 %, R^2 0.984) since water-rock pairs take "
                   "the volume form; 2575 m/s (+2.1 %) with the mass form")
def test_3d_surface_wave_speed(granite_3d):
    # the surface peak, from 1 mm to 3.9 mm
    c_r = granite_3d["rock_wave_speeds"]["rayleigh_m_s"]
    assert granite_3d["surface"]["speed_peak_time_m_s"] == pytest.approx(c_r, rel=0.05)


@pytest.mark.long
@pytest.mark.xfail(strict=True, reason="measured 193.0 MPa vs v Z_w Z_r / (Z_w + Z_r) = 264.9 MPa (-27 %; FWHM 0.49 us vs "
                   "r / c_w 0.34 us) since water-rock pairs take the volume form; 263.6 MPa (-0.5 %) with the mass form, "
                   "which in 2D overshoots by 44 % (+5.9 % now): the kernel-wide first contact, not either pair form, "
                   "sets the hammer")
def test_3d_water_hammer(granite_3d):
    hammer = granite_3d["water_hammer"]
    assert hammer["measured_peak_pa"] == pytest.approx(hammer["acoustic_pa"], rel=0.10)
