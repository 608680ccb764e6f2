"""Elastic wave speeds of the SPH solid, from standing modes with known frequencies (granite, 2D, dx = 0.1 mm).

- Shear and P waves: a doubly periodic box (x: 8 dx, z: one wavelength lambda) starts with the velocity
  sin(k z) along x (shear) or z (P) and no stress; it rings at omega = c k with c_S = sqrt(G / rho) and
  c_P = sqrt((K + 4G/3) / rho).
- Rayleigh wave: a half-space periodic in x over one wavelength, 3 lambda deep (the mode decays as exp(0.39 k z)
  and faster, so the free bottom is e^-7 away), starts with the velocity of the Rayleigh mode and no stress;
  it rings at omega = c_R k, c_R the root of the Rayleigh equation (2 - c^2/c_S^2)^2 = 4 sqrt(1 - c^2/c_P^2)
  sqrt(1 - c^2/c_S^2) (e.g. Achenbach, "Wave Propagation in Elastic Solids", 1973, §5.11): 0.9194 c_S at
  nu = 0.25, within 0.2 % of Viktorov's approximation that engine.scenarios.pulsed_jet reports.
The period is read from the zero crossings of the mode's amplitude (projection of the velocity on the mode
shape) over three periods. Measured at 40 dx per wavelength; the shorter waves run slower (SPH dispersion,
measured: Rayleigh -4.6 % at 20 dx and -15 % at 10 dx, shear -2.0 % at 20 dx and -9.2 % at 10 dx).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from engine.integrate.simulation import Simulation
from engine.particles.particle_set import field_view, set_field
from engine.scenarios import build
from engine.spec.models import BoxBody, CustomSpec, PeriodicAxis
from engine.spec.presets import preset

DX = 1.0e-4  # [m]
WAVELENGTH = 40 * DX  # [m]
K = 2.0 * math.pi / WAVELENGTH  # wavenumber [1/m]


def _granite(**overrides):
    return preset("granite", failure={"criterion": "none"}, **overrides)


def _speeds(rock) -> tuple[float, float, float]:
    """P, S and Rayleigh speeds [m/s] (the Rayleigh equation solved exactly)."""
    g, k, rho = rock.shear_modulus, rock.bulk_modulus, rock.density
    c_p, c_s = math.sqrt((k + 4.0 * g / 3.0) / rho), math.sqrt(g / rho)

    def rayleigh(c):
        return (2.0 - c * c / c_s ** 2) ** 2 - 4.0 * math.sqrt(1.0 - c * c / c_p ** 2) * math.sqrt(1.0 - c * c / c_s ** 2)

    return c_p, c_s, brentq(rayleigh, 0.5 * c_s, 0.999 * c_s)


def _ringing_speed(spec: CustomSpec, velocity, mode_amplitude, speed_guess: float) -> float:
    """Wave speed lambda / T [m/s] of a run started with velocity(positions) and no stress; T from the zero
    crossings of mode_amplitude(positions, velocities) over three periods."""
    state = build(spec)
    b = state.buffers
    set_field(b.real, b.ints, "velocity", velocity(field_view(b.real, b.ints, "position", state.n)))
    sim = Simulation(state)
    sim.initialise()
    times, amplitude = [], []
    for t in np.linspace(0.0, 3.0 * WAVELENGTH / speed_guess, 181)[1:]:
        sim.advance_to(t)
        times.append(sim.time)
        amplitude.append(mode_amplitude(sim.field("position"), sim.field("velocity")))
    t, a = np.array(times), np.array(amplitude)
    crossings = [t[i] - a[i] * (t[i + 1] - t[i]) / (a[i + 1] - a[i]) for i in range(len(a) - 1) if a[i] * a[i + 1] < 0]
    assert len(crossings) >= 4, crossings
    return WAVELENGTH / (2.0 * float(np.mean(np.diff(crossings))))


def _bulk_wave_speed(rock, axis: int) -> float:
    """Speed of the standing wave sin(k z) polarised along `axis` (0: shear, 2: P) in a doubly periodic box."""
    width = 8 * DX
    spec = CustomSpec(dimension=2, particle_spacing=DX, gravity=0.0, materials={"rock": rock}, end_time=1.0,
                      output_interval=1.0, bodies=[BoxBody(material="rock", lower=(0.0, 0.0), upper=(width, WAVELENGTH))],
                      periodic=[PeriodicAxis(axis="x", lower=0.0, upper=width),
                                PeriodicAxis(axis="z", lower=0.0, upper=WAVELENGTH)])

    def velocity(pos):
        v = np.zeros((len(pos), 3))
        v[:, axis] = np.sin(K * pos[:, 2])
        return v

    def amplitude(pos, v):
        shape = np.sin(K * pos[:, 2])
        return float(np.sum(v[:, axis] * shape) / np.sum(shape * shape))

    c_p, c_s, _ = _speeds(rock)
    return _ringing_speed(spec, velocity, amplitude, c_s if axis == 0 else c_p)


def _rayleigh_speed(rock) -> float:
    """Speed of the standing Rayleigh mode of a periodic half-space z <= 0 (module docstring)."""
    c_p, c_s, c_r = _speeds(rock)
    q, s = K * math.sqrt(1.0 - (c_r / c_p) ** 2), K * math.sqrt(1.0 - (c_r / c_s) ** 2)
    ratio = 2.0 * K * q / (s * s + K * K)  # shear-potential over compression-potential amplitude (free surface)
    spec = CustomSpec(dimension=2, particle_spacing=DX, gravity=0.0, materials={"rock": rock}, end_time=1.0,
                      output_interval=1.0,
                      bodies=[BoxBody(material="rock", lower=(0.0, -3.0 * WAVELENGTH), upper=(WAVELENGTH, 0.0))],
                      periodic=[PeriodicAxis(axis="x", lower=0.0, upper=WAVELENGTH)])

    def velocity(pos):
        x, z = pos[:, 0], pos[:, 2]
        v = np.zeros((len(pos), 3))
        v[:, 0] = (K * np.exp(q * z) - s * ratio * np.exp(s * z)) * np.cos(K * x)
        v[:, 2] = (q * np.exp(q * z) - K * ratio * np.exp(s * z)) * np.sin(K * x)
        return v

    def amplitude(pos, v):
        top = pos[:, 2] > -DX
        shape = np.sin(K * pos[top, 0])
        return float(np.sum(v[top, 2] * shape) / np.sum(shape * shape))

    return _ringing_speed(spec, velocity, amplitude, c_r)


def test_shear_and_p_waves_ring_at_their_speeds():
    # granite preset (artificial stress off); measured shear -0.10 %, P -0.08 %; 1 %: dispersion at 40 dx
    rock = _granite()
    c_p, c_s, _ = _speeds(rock)
    assert _bulk_wave_speed(rock, 0) == pytest.approx(c_s, rel=0.01)
    assert _bulk_wave_speed(rock, 2) == pytest.approx(c_p, rel=0.01)


def test_rayleigh_mode_rings_at_the_rayleigh_speed():
    # measured -1.25 % at 40 dx (-0.16 % at 80 dx); 2 %: dispersion at 40 dx (module docstring)
    rock = _granite()
    assert _rayleigh_speed(rock) == pytest.approx(_speeds(rock)[2], rel=0.02)


@pytest.mark.xfail(strict=True, reason="measured -3.3 % (shear) and -3.2 % (P) with the Monaghan/Gray artificial "
                   "stress at epsilon = 0.3, the default of ElasticMaterial: f^4 (R_i + R_j) is linear in the tensile "
                   "principal stress, so it softens every wave carrying tension (Rayleigh mode -4.6 % at 40 dx)")
def test_the_default_artificial_stress_leaves_the_shear_wave_speed():
    rock = _granite(artificial_stress=0.3)
    assert _bulk_wave_speed(rock, 0) == pytest.approx(_speeds(rock)[1], rel=0.01)
