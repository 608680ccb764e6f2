"""The velocity gradient that drives a solid's stress (issue 13 item 2), read through the whole pair loop,
and the hourglass control on what it does not see (engine.sph.hourglass).

Closed forms: a linear velocity field v = A x has the strain rate D = (A + A^T) / 2 everywhere, so with zero
stress the Jaumann rate (paper 000 eq. 15) is 2 G dev(D) at every particle, surface, edge and corner
included; a rigid rotation (A antisymmetric) has D = 0, so it changes no stress invariant (s : ds/dt = 0)
and adds no equivalent strain; failed debris sliding over intact rock strains none of it. Tolerance:
round-off (1e-9 relative). Measured on the engine before the Randles-Libersky correction and the
intact-only gradient (5926cc4): the face and corner particles read 0.2 to 1.9 of the stress-rate components,
a rigid rotation an equivalent strain rate of 0.15 omega (2D) and 0.17 omega (3D): every check failed.
"""
from __future__ import annotations

import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.particles.particle_set import set_field
from engine.scenarios import build
from engine.spec.models import BoxBody, CustomSpec
from engine.spec.presets import preset

DX = 1.0e-3  # [m]
RATE = 1.0e3  # velocity-gradient scale [1/s]
VOIGT = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))


def _block(dimension: int, velocity, stress=None, failed=None, hourglass=0.0, initial=None, grad_u=None):
    """A stress-free (or uniformly stressed) Kimachi block of 8 x 6 (x 5) particles, no gravity, no walls,
    its rates evaluated once at the given velocity field (a function of the positions); `initial` maps the
    positions to the initial positions and `grad_u` is the displacement gradient of the previous step, both
    read by the hourglass control."""
    rock = preset("kimachi_sandstone", failure={"criterion": "none"}, hourglass_damping=hourglass)
    upper = (8 * DX, 6 * DX) if dimension == 2 else (8 * DX, 6 * DX, 5 * DX)
    lower = (0.0,) * dimension
    spec = CustomSpec(dimension=dimension, particle_spacing=DX, gravity=0.0, materials={"rock": rock},
                      bodies=[BoxBody(material="rock", lower=lower, upper=upper)], end_time=1.0, output_interval=1.0)
    state = build(spec)
    b, n = state.buffers, state.n
    pos = b.real[0:3, :n].T.copy()
    set_field(b.real, b.ints, "velocity", velocity(pos))
    if stress is not None:
        set_field(b.real, b.ints, "deviatoric_stress", np.tile(stress, (n, 1)))
    if failed is not None:
        set_field(b.real, b.ints, "failed", failed(pos).astype(np.int32))
    if initial is not None:
        set_field(b.real, b.ints, "initial_position", initial(pos))
    if grad_u is not None:
        set_field(b.real, b.ints, "displacement_gradient", np.tile(grad_u.ravel(), (n, 1)))
    sim = Simulation(state)
    sim.initialise()
    return rock, sim


def _corner_and_face(sim):
    pos = sim.field("position")
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    corner = np.argmin(np.sum((pos - lo) ** 2, axis=1))
    mid = 0.5 * (lo + hi)
    face = np.argmin((pos[:, 0] - mid[0]) ** 2 + (pos[:, 1] - mid[1]) ** 2 + (pos[:, 2] - hi[2]) ** 2)
    return corner, face


@pytest.mark.parametrize("dimension", [2, 3])
def test_linear_field_gives_its_exact_strain_rate_at_every_particle(warm_engine, dimension):
    active = [0, 2] if dimension == 2 else [0, 1, 2]
    a = np.zeros((3, 3))
    a[np.ix_(active, active)] = RATE * np.array([[0.3, -0.7, 1.1], [0.2, -0.4, 0.5], [0.9, 0.6, 0.8]])[:len(active), :len(active)]
    rock, sim = _block(dimension, lambda x: x @ a.T)
    d = 0.5 * (a + a.T)
    dev = d - np.trace(d) / 3.0 * np.eye(3)
    expected = np.array([2.0 * rock.shear_modulus * dev[p, q] for p, q in VOIGT])
    rate = sim.field("deviatoric_stress_rate")
    scale = 2.0 * rock.shear_modulus * RATE
    corner, face = _corner_and_face(sim)
    with np.errstate(invalid="ignore"):  # plane strain: the xy, yz components are 0 / 0
        print("corner", rate[corner] / expected, "face", rate[face] / expected)
    assert np.max(np.abs(rate[[corner, face]] - expected)) <= 1e-9 * scale
    assert np.max(np.abs(rate - expected)) <= 1e-9 * scale
    eq = np.sqrt(2.0 / 3.0 * np.sum(dev * dev))
    assert sim.field("strain_rate") == pytest.approx(np.full(len(rate), eq), rel=1e-9)


@pytest.mark.parametrize("dimension", [2, 3])
def test_rigid_rotation_of_a_stressed_block_changes_no_invariant(warm_engine, dimension):
    axis = np.array([0.0, 1.0, 0.0]) if dimension == 2 else np.array([0.3, 0.8, -0.5]) / np.sqrt(0.98)
    omega = RATE * axis
    stress = np.array([2.0e6, -1.5e6, -0.5e6, 0.7e6, -0.4e6, 0.3e6])  # deviatoric (trace 0) [Pa]
    if dimension == 2:
        stress[[3, 5]] = 0.0  # plane strain: no xy, yz shear
    _, sim = _block(dimension, lambda x: np.cross(omega, x - x.mean(axis=0)), stress=stress)
    rate = sim.field("deviatoric_stress_rate")
    weights = np.array([1, 1, 1, 2, 2, 2])
    # d(s:s)/dt = 2 s : ds/dt = 0 for a pure spin; relative to |s|^2 |omega|
    j2_rate = rate @ (weights * stress) / (stress @ (weights * stress) * RATE)
    print("max |s:ds| / (|s|^2 omega)", np.max(np.abs(j2_rate)), "max strain rate / omega",
          np.max(sim.field("strain_rate")) / RATE)
    assert np.max(np.abs(j2_rate)) <= 1e-9
    assert np.max(sim.field("strain_rate")) <= 1e-9 * RATE


def test_sliding_debris_does_not_strain_intact_rock(warm_engine):
    # the top two particle rows have failed and slide at 100 m/s over rock at rest
    top = 6 * DX - 2 * DX
    _, sim = _block(2, lambda x: np.where(x[:, 2:3] > top, [[100.0, 0.0, 0.0]], 0.0),
                       failed=lambda x: x[:, 2] > top)
    intact = sim.field("failed") == 0
    assert intact.sum() == 8 * 4
    assert np.max(sim.field("strain_rate")[intact]) == 0.0
    assert np.max(np.abs(sim.field("deviatoric_stress_rate")[intact])) == 0.0


def _zigzag(x):
    """+1 / -1 on alternating particle rows (z)."""
    return np.where(np.rint(x[:, 2] / DX - 0.5).astype(int) % 2 == 0, 1.0, -1.0)


@pytest.mark.parametrize("dimension", [2, 3])
def test_hourglass_control_leaves_homogeneous_motion_alone(warm_engine, dimension):
    """A homogeneous deformation x = F X (stretch, shear and rotation) has no residual at any particle,
    surfaces and corners included: the accelerations with and without the control agree to round-off
    (1e-9 of the control's zig-zag scale below), and the displacement gradient it writes for the next step
    is the exact H = I - F^-1."""
    active = [0, 2] if dimension == 2 else [0, 1, 2]
    a = np.zeros((3, 3))
    a[np.ix_(active, active)] = np.array([[0.3, -0.7, 1.1], [0.2, -0.4, 0.5], [0.9, 0.6, 0.8]])[:len(active), :len(active)]
    f_inv = np.linalg.inv(np.eye(3) + 1e-3 * a)
    grad_u = np.eye(3) - f_inv
    runs = [_block(dimension, lambda x: RATE * x @ a.T, hourglass=z, initial=lambda x: x @ f_inv.T,
                   grad_u=grad_u)[1] for z in (0.0, 0.1)]
    without, with_control = (sim.field("acceleration") for sim in runs)
    scale = 0.1 * 3.21e9 / 2000.0 * 1e-6 / DX ** 2  # zeta G / rho * |u| / dx^2 for a 1 um zig-zag
    print("max |a difference| / scale", np.max(np.abs(with_control - without)) / scale)
    assert np.max(np.abs(with_control - without)) <= 1e-9 * scale
    written = runs[1].field("displacement_gradient_next")
    assert np.max(np.abs(written - grad_u.ravel())) <= 1e-9 * np.abs(grad_u).max()


def test_hourglass_control_restores_a_zigzag(warm_engine):
    """A 2 dx zig-zag of vertical displacement, which the gradient hardly sees, is pushed back at every
    interior particle: the control's acceleration opposes it, at least 0.1 zeta G / rho |u| / dx^2 with
    zeta = 0.1 (the Laplacian of a zig-zag is of order -8 u / dx^2 per axis); without it, nothing does."""
    amp_u = 1e-6  # [m]
    up = np.array([0.0, 0.0, 1.0])
    runs = [_block(2, lambda x: 0.0 * x, hourglass=z, initial=lambda x: x - amp_u * _zigzag(x)[:, None] * up)[1]
            for z in (0.0, 0.1)]
    pos = runs[0].field("position")
    interior = ((pos[:, 0] > 2 * DX) & (pos[:, 0] < 6 * DX) & (pos[:, 2] > 2 * DX) & (pos[:, 2] < 4 * DX))
    control = runs[1].field("acceleration")[interior, 2] - runs[0].field("acceleration")[interior, 2]
    sign = _zigzag(pos[interior])
    scale = 0.1 * 3.21e9 / 2000.0 * amp_u / DX ** 2
    print("control / scale", control * sign / scale)
    assert np.all(control * sign <= -0.1 * scale)
