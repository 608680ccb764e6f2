"""A uniform load held on an elastic half-space: the quasi-static reference of paper 000 §4.3's crater shapes
(issue 13 item 10), and the zero-energy (zig-zag) modes the load excites (issue 13 item 2).

Closed forms, compression negative, depth d below the surface, Poisson's ratio nu, shear modulus G:
- 2D (plane strain): pressure q on the strip |x| < a. Flamant's line load P (Johnson 1985, Contact
  Mechanics, eq. 2.15: sigma_x = -2P/pi x^2 d / r^4, sigma_z = -2P/pi d^3 / r^4, tau_xz = -2P/pi x d^2 / r^4)
  integrated over the strip (400-point Gauss-Legendre), sigma_y = nu (sigma_x + sigma_z); checked against the
  axis form sigma_z = -(q/pi)(2b + sin 2b), sigma_x = -(q/pi)(2b - sin 2b), tan b = a/d (Johnson eq. 2.27).
- 3D: pressure q on the disc r < a. Boussinesq's point load (Johnson eq. 3.21, displacements and stresses)
  integrated over the disc (80 x 160 Gauss-Legendre points in r and theta); checked against the axis forms
  sigma_z = -q (1 - d^3 / (a^2 + d^2)^1.5), sigma_r = -(q/2)((1 + 2 nu) - 2 (1 + nu) d / rho + d^3 / rho^3),
  rho = sqrt(a^2 + d^2), and the surface centre displacement 2 (1 - nu^2) q a / E (Johnson §3.4).
Shapes of the closed-form fields (the paper's ordering is critical strain -> columnar hole, travel distance ->
bowl); the equivalent strain is the engine's failure measure, sigma_vM / 3G (engine.materials.failure):
- 2D: the region where the equivalent strain exceeds 0.9-0.5 of its peak is jet-wide (half-width
  1.05-1.85 a) but NOT deeper than wide: depth / width 0.67-0.92 (0.98 at 0.3 of the peak). The issue
  expected "deeper than wide"; elasticity does not give it, so the test asserts what it gives.
- 3D: the region where |u| exceeds 0.8-0.3 of its peak is a bowl, depth / diameter 0.31-0.68; the region where
  the equivalent strain exceeds 0.9-0.5 of its peak stays jet-wide, diameter 2.0-2.4 a. So elasticity already
  orders the two criteria as the paper does, in 3D.
The engine's settled 2D field (test below): a Kimachi block (paper 000 Table 1) 40 x 40 dx, a = 4 dx, half
model (symmetry plane x = 0), held by walls at the bottom and the far side (10 a away), the load a dead
traction on the top row (spec surface_loads), settled by mass-proportional damping at 2 pi / T (numerics.
damping_rate; T = 4 H / c_P) for 12 T: the field is static from about 2 T on.
Tolerances and what they cover (measured):
- stresses, rows 2 dx and deeper within 3 a: sigma_zz and tau_xz within 0.08 q (measured 0.065, 0.036 q);
  sigma_xx within 0.12 q (measured 0.104 q): the walls 10 a away confine it, +0.049 q on average; with the
  block twice as wide and deep (20 a) the mean offset is 0.017 q and the largest error 0.072 q, so it is the
  finite block, not the engine. The top row carries the load as a body force over one dx and the next one
  has a kernel-truncated neighbourhood: rows within 2 dx of the surface are left out (0.15 q off in sigma_xx
  at 1.5 dx, at dx = a/4 and at a/8 alike).
- the strain region at 0.5 of the closed form's peak: half-width within 1 dx, depth within 2 dx (measured
  7 dx against 7, 16 against 14).
- no zig-zag: the rms of f_j - (f_{j-1} + f_{j+1}) / 2 of sigma_xx between axis rows 2-20 at most 0.03 q
  (measured 0.009 q). Without hourglass control (hourglass_damping 0) it grows without bound under the same
  damping: 0.010 q at 2 T, 0.037 q at 11 T, 0.22 q at 20 T, a row-to-row pattern of +-0.3 q; the test then
  reads 0.06 q at 12 T and fails.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.particles.fields import DYNAMIC, ROW
from engine.particles.particle_set import set_field
from engine.scenarios import build
from engine.spec.models import BoxBody, CustomSpec, SurfaceLoad, SymmetryPlane, WallBox
from engine.spec.presets import preset
from tests.physics.boussinesq import disc_fields

pytestmark = pytest.mark.slow  # physics validation: seconds (still run in CI)

DX = 1.0e-3  # [m]
HALF_WIDTH = 4  # a [dx]
SIZE = 40  # block width and depth [dx]
LOAD = 1.0e6  # q [Pa]
PERIODS = 12  # settling time [T]


def strip_stress(x, depth, a, q):
    """(sigma_x, sigma_z, tau_xz) [Pa] of pressure q on the strip |x| < a of a half-space (plane strain)."""
    nodes, weights = np.polynomial.legendre.leggauss(400)
    u, w = (nodes * a)[None, :], (weights * a)[None, :]
    xr, d = np.asarray(x, float)[:, None] - u, np.asarray(depth, float)[:, None]
    c = -2.0 * q / math.pi / (xr * xr + d * d) ** 2 * w
    return (c * xr * xr * d).sum(1), (c * d ** 3).sum(1), (c * xr * d * d).sum(1)


def von_mises(sxx, syy, szz, sxy, sxz, syz):
    """sqrt(3/2 s:s) of a stress given by its components [Pa]."""
    m = (sxx + syy + szz) / 3.0
    return np.sqrt(1.5 * ((sxx - m) ** 2 + (syy - m) ** 2 + (szz - m) ** 2 + 2.0 * (sxy ** 2 + sxz ** 2 + syz ** 2)))


def region_extent(x, depth, field, level, cell):
    """(half-width, depth) of the points where field > level, each to the outer edge of its cell."""
    inside = field > level
    return float(x[inside].max() + 0.5 * cell), float(depth[inside].max() + 0.5 * cell)


def test_closed_forms_match_their_axis_formulas():
    a, q, nu = 1.0, 1.0, 0.2
    d = np.array([0.125, 0.5, 1.0, 2.0, 5.0])
    b = np.arctan(a / d)
    sx, sz, txz = strip_stress(np.zeros_like(d), d, a, q)
    assert sz == pytest.approx(-(q / math.pi) * (2 * b + np.sin(2 * b)), rel=1e-9)
    assert sx == pytest.approx(-(q / math.pi) * (2 * b - np.sin(2 * b)), rel=1e-9, abs=1e-12)
    assert np.abs(txz).max() < 1e-12
    f = disc_fields(np.zeros_like(d), d, a, q, 1.0, nu)
    rho = np.sqrt(a * a + d * d)
    assert f[:, 4] == pytest.approx(-q * (1 - d ** 3 / rho ** 3), rel=1e-6)
    assert f[:, 2] == pytest.approx(-q / 2 * ((1 + 2 * nu) - 2 * (1 + nu) * d / rho + d ** 3 / rho ** 3), rel=1e-6, abs=1e-9)
    centre = disc_fields(np.array([0.0]), np.array([1e-4]), a, q, 1.0, nu)[0, 1]
    assert centre == pytest.approx(2 * (1 - nu * nu) * q * a, rel=1e-3)


def test_closed_form_shapes_order_the_criteria():
    """Elasticity's own ordering (module docstring): 2D strain region jet-wide and about as deep as wide; 3D
    displacement region a bowl, 3D strain region jet-wide."""
    a, q, young, nu = 1.0, 1.0, 1.0, 0.2
    shear = young / (2 * (1 + nu))
    cell = 0.05
    x, d = (g.ravel() for g in np.meshgrid(np.arange(cell / 2, 6, cell), np.arange(cell / 2, 6, cell), indexing="ij"))
    sx, sz, txz = strip_stress(x, d, a, q)
    strain = von_mises(sx, nu * (sx + sz), sz, 0 * sx, txz, 0 * sx) / (3 * shear)
    for level in (0.9, 0.7, 0.5):
        half, depth = region_extent(x, d, strain, level * strain.max(), cell)
        print(f"2D strain > {level} peak: half-width {half:.2f} a, depth/width {depth / (2 * half):.2f}")
        assert half <= 2.0 * a and 0.6 <= depth / (2 * half) <= 1.0
    cell = 0.1
    x, d = (g.ravel() for g in np.meshgrid(np.arange(cell / 2, 4, cell), np.arange(cell / 2, 4, cell), indexing="ij"))
    f = disc_fields(x, d, a, q, young, nu)
    displacement = np.hypot(f[:, 0], f[:, 1])
    strain = von_mises(*f[:, 2:].T) / (3 * shear)
    for level in (0.8, 0.5, 0.3):
        half, depth = region_extent(x, d, displacement, level * displacement.max(), cell)
        print(f"3D |u| > {level} peak: depth/diameter {depth / (2 * half):.2f}")
        assert 0.3 <= depth / (2 * half) <= 0.7
    for level in (0.9, 0.7, 0.5):
        half, depth = region_extent(x, d, strain, level * strain.max(), cell)
        print(f"3D strain > {level} peak: diameter {2 * half:.2f} a")
        assert half <= 1.25 * a


@pytest.fixture(scope="module")
def settled_strip():
    rock = preset("kimachi_sandstone", failure={"criterion": "none"})
    width = depth = SIZE * DX
    a = HALF_WIDTH * DX
    period = 4.0 * depth / math.sqrt((rock.bulk_modulus + 4.0 * rock.shear_modulus / 3.0) / rock.density)
    spec = CustomSpec(dimension=2, particle_spacing=DX, gravity=0.0, materials={"rock": rock},
                      bodies=[BoxBody(material="rock", lower=(0.0, 0.0), upper=(width, depth))],
                      walls=[WallBox(lower=(0.0, -3 * DX), upper=(width + 3 * DX, 0.0)),
                             WallBox(lower=(width, 0.0), upper=(width + 3 * DX, depth))],
                      symmetry_planes=[SymmetryPlane(axis="x", position=0.0)],
                      surface_loads=[SurfaceLoad(lower=(0.0, depth - DX), upper=(a, depth), traction=(0.0, -LOAD))],
                      numerics={"damping_rate": 2.0 * math.pi / period}, end_time=1.0, output_interval=1.0)
    sim = Simulation(build(spec))
    sim.initialise()
    sim.advance_to(PERIODS * period)
    solid = sim.field("kind") == DYNAMIC
    pos, s, p = sim.field("position")[solid], sim.field("deviatoric_stress")[solid], sim.field("pressure")[solid]
    col = np.rint(pos[:, 0] / DX - 0.5).astype(int)
    row = np.rint((depth - pos[:, 2]) / DX - 0.5).astype(int)
    return rock, col, row, s, p


def test_settled_strip_load_matches_flamant(settled_strip):
    rock, col, row, s, p = settled_strip
    x, d = (col + 0.5) * DX, (row + 0.5) * DX
    sx, sz, txz = strip_stress(x, d, HALF_WIDTH * DX, LOAD)
    near = (row >= 2) & (d < 3 * HALF_WIDTH * DX) & (x < 3 * HALF_WIDTH * DX)
    errors = [np.max(np.abs(engine[near] - exact[near])) / LOAD
              for engine, exact in ((s[:, 0] - p, sx), (s[:, 2] - p, sz), (s[:, 4], -txz))]
    print("largest error / q: sigma_xx {:.3f}, sigma_zz {:.3f}, tau_xz {:.3f}".format(*errors))
    assert errors[0] <= 0.12 and errors[1] <= 0.08 and errors[2] <= 0.08
    shear, nu = rock.shear_modulus, rock.poisson_ratio
    engine_strain = von_mises(*s.T) / (3 * shear)
    exact_strain = von_mises(sx, nu * (sx + sz), sz, 0 * sx, txz, 0 * sx) / (3 * shear)
    level = 0.5 * exact_strain[row >= 1].max()
    below = row >= 1  # the loaded row's stress is the body force's, not the traction's
    engine_half, engine_depth = region_extent(x[below], d[below], engine_strain[below], level, DX)
    exact_half, exact_depth = region_extent(x[below], d[below], exact_strain[below], level, DX)
    print(f"strain > 0.5 peak: half-width {engine_half / DX:.1f} vs {exact_half / DX:.1f} dx, depth "
          f"{engine_depth / DX:.1f} vs {exact_depth / DX:.1f} dx")
    assert abs(engine_half - exact_half) <= 1.01 * DX and abs(engine_depth - exact_depth) <= 2.01 * DX


def test_settled_strip_load_has_no_zigzag(settled_strip):
    _, col, row, s, p = settled_strip
    axis = (col == 0) & (row >= 2) & (row <= 20)
    sxx = (s[:, 0] - p)[axis][np.argsort(row[axis])] / LOAD
    zigzag = float(np.sqrt(np.mean((sxx[1:-1] - 0.5 * (sxx[:-2] + sxx[2:])) ** 2)))
    print(f"zig-zag rms of sigma_xx on the axis: {zigzag:.3f} q")
    assert zigzag <= 0.03


@pytest.mark.long
def test_settled_disc_load_matches_boussinesq():
    """3D quarter model (symmetry planes x = 0, y = 0) of a Kimachi block 24 dx wide and deep on walls, the
    disc load on the top-row particles whose centres lie within 4 dx of the axis (13 in the quarter; the
    closed form takes the radius of the same area, 4.07 dx), settled as in 2D for 4 T (static from 2 T on).
    The disc is set on the built state: `surface_loads` selects boxes. Long: 19,683 particles, about 2-3
    minutes here.
    Measured (rows 2 dx and deeper within 3 a; tolerances 0.1 q and the shape margins below): sigma_xx
    0.060 q, sigma_zz 0.094 q, tau_xz 0.021 q. Displacement region depth / diameter at 0.8, 0.5, 0.3 of its
    peak: 0.50, 0.60, 0.75 (closed form 0.50, 0.70, 0.75) - a bowl; equivalent-strain region half-width
    4, 5, 6 dx (closed form 4, 5, 6 dx) - jet-wide. The centre's settled displacement (0.916 um, measured
    with an earlier form of the hourglass control) lies between the half-space's 0.962 um at the same depth
    and 0.824 um with the bottom's displacement taken off: at a block 6 a deep the walls matter too much for
    the issue-18 check (2 (1 - nu^2) q a / E within 5 %)."""
    rock = preset("kimachi_sandstone", failure={"criterion": "none"})
    size, radius = 24, 4
    width = depth = size * DX
    period = 4.0 * depth / math.sqrt((rock.bulk_modulus + 4.0 * rock.shear_modulus / 3.0) / rock.density)
    spec = CustomSpec(dimension=3, particle_spacing=DX, gravity=0.0, materials={"rock": rock},
                      bodies=[BoxBody(material="rock", lower=(0.0, 0.0, 0.0), upper=(width, width, depth))],
                      walls=[WallBox(lower=(0.0, 0.0, -3 * DX), upper=(width + 3 * DX, width + 3 * DX, 0.0)),
                             WallBox(lower=(width, 0.0, 0.0), upper=(width + 3 * DX, width + 3 * DX, depth)),
                             WallBox(lower=(0.0, width, 0.0), upper=(width, width + 3 * DX, depth))],
                      symmetry_planes=[SymmetryPlane(axis="x", position=0.0), SymmetryPlane(axis="y", position=0.0)],
                      numerics={"damping_rate": 2.0 * math.pi / period}, end_time=1.0, output_interval=1.0)
    state = build(spec)
    b, n = state.buffers, state.n
    pos = b.real[0:3, :n].T
    dynamic = b.ints[ROW["kind"], :n] == DYNAMIC
    loaded = dynamic & (pos[:, 2] > depth - DX) & (np.hypot(pos[:, 0], pos[:, 1]) < radius * DX)
    acc = np.zeros((n, 3))
    acc[loaded, 2] = -LOAD / (rock.density * DX)
    set_field(b.real, b.ints, "applied_acceleration", acc)
    a = math.sqrt(4.0 * loaded.sum() / math.pi) * DX  # the quarter's loaded area is a^2 pi / 4
    sim = Simulation(state)
    sim.initialise()
    sim.advance_to(4 * period)
    solid = sim.field("kind") == DYNAMIC
    x0 = sim.field("initial_position")[solid]
    u = sim.field("position")[solid] - x0
    s, p = sim.field("deviatoric_stress")[solid], sim.field("pressure")[solid]
    ix, iy = (np.rint(x0[:, k] / DX - 0.5).astype(int) for k in (0, 1))
    row = np.rint((depth - x0[:, 2]) / DX - 0.5).astype(int)
    plane = (iy == 0) & (row >= 1)
    x, d = (ix[plane] + 0.5) * DX, (row[plane] + 0.5) * DX
    exact = disc_fields(x, d, a, LOAD, rock.young_modulus, rock.poisson_ratio)
    near = (row[plane] >= 2) & (d < 3 * a) & (x < 3 * a)
    sp, pp = s[plane], p[plane]
    errors = [np.max(np.abs(engine[near] - ref[near])) / LOAD
              for engine, ref in ((sp[:, 0] - pp, exact[:, 2]), (sp[:, 2] - pp, exact[:, 4]), (sp[:, 4], -exact[:, 6]))]
    print("largest error / q: sigma_xx {:.3f}, sigma_zz {:.3f}, tau_xz {:.3f}".format(*errors))
    assert max(errors) <= 0.1
    shear = rock.shear_modulus
    fields = {"displacement": (np.hypot(u[plane, 0], u[plane, 2]), np.hypot(exact[:, 0], exact[:, 1])),
              "strain": (von_mises(*sp.T) / (3 * shear), von_mises(*exact[:, 2:].T) / (3 * shear))}
    for level in (0.8, 0.5, 0.3):
        (eh, ed), (ch, cd) = (region_extent(x, d, f, level * f.max(), DX) for f in fields["displacement"])
        print(f"|u| > {level} peak: depth/diameter {ed / (2 * eh):.2f} vs {cd / (2 * ch):.2f}")
        assert 0.3 <= ed / (2 * eh) <= 0.8 and abs(ed / (2 * eh) - cd / (2 * ch)) <= 0.15
        (eh, _), (ch, _) = (region_extent(x, d, f, level * f.max(), DX) for f in fields["strain"])
        print(f"strain > {level} peak: half-width {eh / DX:.1f} vs {ch / DX:.1f} dx")
        assert abs(eh - ch) <= 1.01 * DX
