"""The stress-wave read-outs (engine.analysis.waves) on synthetic travelling pulses with known answers."""
from __future__ import annotations

import numpy as np
import pytest

from engine.analysis.waves import (
    arrival_first_motion,
    arrival_peak_fraction,
    attenuation_fits,
    full_width_half_maximum,
    peak_times,
    speed_fit,
    waveform_arrivals,
)

C = 4000.0  # pulse speed [m/s]
T = np.arange(0.0, 4e-6, 2e-8)  # 20 ns samples, as the pulsed_jet default
D = np.linspace(1e-3, 6e-3, 30)


def pulse(amplitude: np.ndarray, rise: float = 1e-7) -> np.ndarray:
    """(n_t, n_d) Gaussian pulses of the given peak amplitudes travelling at C from t = 0.2 us."""
    lag = T[:, None] - 2e-7 - D[None, :] / C
    return amplitude[None, :] * np.exp(-0.5 * (lag / rise) ** 2) * (lag > -6 * rise)


def test_peak_fraction_rule_recovers_the_speed_independently_of_amplitude():
    # A travelling shape: every arrival rule tied to the shape gives C; exact up to sampling (0.5 % here)
    for scale in (1e6, 1e8):
        signals = pulse(scale * (D / D[0]) ** -0.5)
        assert speed_fit(D, arrival_peak_fraction(T, signals, 0.1))["speed_m_s"] == pytest.approx(C, rel=5e-3)
        assert speed_fit(D, peak_times(T, signals))["speed_m_s"] == pytest.approx(C, rel=5e-3)


def test_first_motion_rule_makes_speed_grow_with_amplitude():
    # a fixed level is crossed earlier in a stronger pulse's rise, and the decay makes that lead shrink with
    # distance: the apparent speed depends on the load (the threshold artefact the README warns of)
    level = 2e6
    weak = speed_fit(D, arrival_first_motion(T, pulse(1e7 * (D / D[0]) ** -1.0), level))["speed_m_s"]
    strong = speed_fit(D, arrival_first_motion(T, pulse(1e8 * (D / D[0]) ** -1.0), level))["speed_m_s"]
    assert strong > weak * 1.02
    never = arrival_first_motion(T, pulse(np.full(len(D), 1e5)), level)
    assert np.isnan(never).all()


def _spreading_step(growth: float) -> np.ndarray:
    """(n_t, n_d) stress rising at D / C, its rise time growing with distance by `growth` [s] on the leading
    side only (the rock's artificial viscosity acts in compression), then decaying, on a quasi-static ramp."""
    lag = T[:, None] - 2e-7 - D[None, :] / C
    width = 3e-8 + growth * (D[None, :] / D[-1])
    step = np.where(lag < 0, np.exp(-0.5 * (lag / width) ** 2), 1.0) * np.exp(-np.clip(lag, 0, None) / 3e-7)
    return 1e7 * step + 1e12 * np.clip(lag, 0, None)


def test_waveform_rule_is_exact_for_a_travelling_shape_and_less_misled_by_a_spreading_front():
    # a shape that travels unchanged (on a load ramp the rate turns into a constant): delays give C within
    # 0.5 %; a front spreading ahead by 0.15 us over the line: the peak-fraction rule runs 27 % ahead, the
    # waveform rule 5.6 % (measured here), under a quarter of that
    assert speed_fit(D, waveform_arrivals(T, _spreading_step(0.0), 0))["speed_m_s"] == pytest.approx(C, rel=5e-3)
    spreading = _spreading_step(1.5e-7)
    waveform = speed_fit(D, waveform_arrivals(T, spreading, 0))["speed_m_s"] / C - 1.0
    threshold = speed_fit(D, arrival_peak_fraction(T, spreading, 0.1))["speed_m_s"] / C - 1.0
    assert threshold > 0.2 and 0.0 < waveform < 0.25 * threshold


def test_attenuation_fits_recover_power_and_exponential_laws():
    power = attenuation_fits(D, 5e7 * (D / D[0]) ** -1.3)
    assert power["power_exponent"] == pytest.approx(1.3, rel=1e-9)
    assert power["power_r2"] == pytest.approx(1.0)
    exponential = attenuation_fits(D, 5e7 * np.exp(-400.0 * D))
    assert exponential["exponential_rate_per_m"] == pytest.approx(400.0, rel=1e-9)
    assert exponential["exponential_r2"] == pytest.approx(1.0)


def test_full_width_at_half_maximum_of_a_gaussian():
    sigma = 1e-7
    signal = np.exp(-0.5 * ((T - 1e-6) / sigma) ** 2)
    # 2 sqrt(2 ln 2) sigma = 2.355 sigma, within one sample (20 ns)
    assert full_width_half_maximum(T, signal) == pytest.approx(2.3548 * sigma, abs=2e-8)


def test_no_front_gives_no_speed():
    # arrival times scattered around a constant: R^2 ~ 0 < MIN_SPEED_R2, so no speed is reported
    rng = np.random.default_rng(0)
    assert np.isnan(speed_fit(D, 1e-6 + 1e-8 * rng.standard_normal(len(D)))["speed_m_s"])
