"""Saturated rock (paper 000 §2.3 eq. 16, §3.2 Fig. 2, §4.2, §4.4): pore-water particles in the rock lattice.

1. At rest: a 2D block with bcc pore water at a known gauge pressure p0 = 1 MPa. At t = 0 every rock particle
   with pore-water neighbours carries pore_pressure = p0 (Shepard mean of its pore neighbours), its
   acceleration is exactly eq. 16 (hand-computed here in NumPy) plus gravity, eq. 16 cancels in the
   interior, and the interior stays at rest while the unconfined faces (where pore water pushes on free rock)
   start to move.
2. Trends on the small 2D waterjet of tests/physics/test_waterjet.py (4 x 3 mm block, 15 us): bcc gives a
   larger excavated ratio than checkered (paper: 0.698 % vs 0.479 %), saturated a wider entrance than dry.
"""
from __future__ import annotations

import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.particles.fields import DYNAMIC, PORE_WATER
from engine.runner import run_scenario
from engine.scenarios.waterjet import build_waterjet, pore_points
from engine.spec.models import FailureSpec, SaturationSpec, WaterjetSpec
from engine.sph.kernels import kernel_dwdr

SMALL = dict(dimension=2, particle_spacing=1.0e-4, nozzle_diameter=1.0e-3, standoff=1.0e-3, rock_width=4.0e-3,
             rock_depth=3.0e-3, end_time=1.5e-5, output_interval=1.5e-5)  # = test_waterjet.SMALL
P0 = 1.0e6  # known pore pressure [Pa]


def _run(tmp_path_factory, name: str, **fields) -> dict:
    spec = WaterjetSpec(**{**SMALL, **fields})
    result = run_scenario(spec, tmp_path_factory.mktemp(name))
    assert result.status == "done", result.reason
    return result.metrics["scenario"]


def test_patterns_and_masses():
    """Fig. 2: bcc = one pore site per interior cell centre, checkered = half of them; m = n rho_w dx^2."""
    bcc = WaterjetSpec(**SMALL, saturation=SaturationSpec(state="saturated", pattern="bcc"))
    chk = WaterjetSpec(**SMALL, saturation=SaturationSpec(state="saturated", pattern="checkered"))
    p_bcc, p_chk = pore_points(bcc), pore_points(chk)
    # 20 x 30 rock lattice (half model): 20 x 29 cell centres, the 29 on the mirror x = 0 at half mass
    assert len(p_bcc) == 20 * 29 and len(p_chk) == 20 * 29 // 2  # exact counts
    assert len(pore_points(WaterjetSpec(**SMALL))) == 0
    state = build_waterjet(bcc)
    sat = state.resolved["saturation"]
    assert sat["pore_particle_mass_kg"] == pytest.approx(0.2 * 1000.0 * 1e-8, rel=1e-12)
    assert sat["water_volume_fraction"] == pytest.approx(0.2 * (551 + 29 / 2) / 600, rel=1e-12)
    # nearest rock particle 0.71 dx away (2D square centre)
    d = np.min(np.linalg.norm(p_bcc[:, None, :] - _rock_points(bcc)[None, :, :], axis=2), axis=1)
    assert np.allclose(d, np.sqrt(0.5) * 1e-4, rtol=1e-9)


def _rock_points(spec):
    from engine.scenarios import geometry as geo
    half, depth, dx = 0.5 * spec.resolved_rock_width, spec.resolved_rock_depth, spec.particle_spacing
    return geo.lattice_box((0.0, 0.0, -depth), (half, half, 0.0), dx, 2)


def test_pore_pressure_at_rest_eq16():
    """Eq. 16 on rock particles of a block with pore water at P0 (jet 3 mm away: never arrives)."""
    spec = WaterjetSpec(**{**SMALL, "standoff": 3.0e-3, "prefill_column": False, "end_time": 3.0e-7,
                           "output_interval": 3.0e-7},
                        saturation=SaturationSpec(state="saturated", pattern="bcc", initial_pore_pressure=P0))
    sim = Simulation(build_waterjet(spec))
    sim.initialise()
    f = {k: sim.field(k) for k in ("position", "acceleration", "pore_pressure", "phase", "kind", "material_id",
                                   "mass", "density", "pressure", "velocity")}
    prm = sim.state.params
    rock_id = sim.state.materials.id_of("rock")
    rock = (f["material_id"] == rock_id) & (f["kind"] == DYNAMIC)
    pore = f["phase"] == PORE_WATER
    x, z = f["position"][:, 0], f["position"][:, 2]
    half, depth, s = 2.0e-3, 3.0e-3, prm.support
    # the pore water's EOS pressure is P0 (Tait inverted at build) to round-off
    assert np.allclose(f["pressure"][pore], P0, rtol=1e-9)
    # every rock particle with a pore neighbour carries the pore pressure P0 (Shepard mean of uniform P0)
    has_pore = f["pore_pressure"][rock] != 0.0
    assert has_pore.sum() == rock.sum()  # every rock particle of a bcc block touches pore water
    assert np.allclose(f["pore_pressure"][rock], P0, rtol=1e-9)
    # eq. 16 by hand on rock particles away from the mirror (no ghosts needed) and from the walls (whose
    # extrapolated pressure also pushes): a_i + g e_z = -sum_a m_a p_a / (rho_i rho_a) grad W_ia
    pos_p, m_p, rho_p, p_p = f["position"][pore], f["mass"][pore], f["density"][pore], f["pressure"][pore]
    checked = 0
    for i in np.flatnonzero(rock & (x > s) & (x < half - s) & (z > -depth + s)):
        d = f["position"][i] - pos_p
        r = np.linalg.norm(d, axis=1)
        near = r < s
        dwdr = np.array([kernel_dwdr(q, prm.kernel, prm.sigma, prm.h) for q in r[near] / prm.h])
        eq16 = -np.sum((m_p[near] * p_p[near] / (f["density"][i] * rho_p[near]) * dwdr / r[near])[:, None]
                       * d[near], axis=0)
        got = f["acceleration"][i] + np.array([0.0, 0.0, prm.gravity])
        scale = P0 / (2000.0 * 1e-4)  # p0 / (rho dx) = 5e6 m/s^2, the size of one pore neighbour's push
        assert np.allclose(got, eq16, rtol=1e-9, atol=1e-9 * scale), (i, got, eq16)
        checked += 1
    assert checked > 100
    top = rock & (x > s) & (x < half - s) & (z > -0.5e-4)
    interior = rock & (x < half - s) & (z < -s) & (z > -depth + s)  # mirror included (ghosts)
    top_acc = f["acceleration"][top][:, 2] + prm.gravity
    # top row: pore water under it only, net eq. 16 push upward of order 0.1 p0 / (rho dx) (porosity 0.2)
    assert np.all(top_acc > 0.05 * scale), top_acc
    # interior: the bcc lattice is symmetric, so eq. 16 cancels to round-off
    assert np.abs(f["acceleration"][interior] + np.array([0, 0, prm.gravity])).max() < 1e-9 * scale
    # stays at rest: 0.3 us later the interior beyond the signal reach (c_water t + 2 supports from every free
    # or walled face) has not moved, while the unconfined top face has started to move
    sim.advance_to(spec.end_time)
    pos, vel, pp = sim.field("position"), sim.field("velocity"), sim.field("pore_pressure")
    rock = (sim.field("material_id") == rock_id) & (sim.field("kind") == DYNAMIC)  # reordered by the sort
    reach = 2449.0 * spec.end_time + 2.0 * s  # 0.73 mm + 0.52 mm
    x, z = pos[:, 0], pos[:, 2]
    deep = rock & (x < half - reach) & (z < -reach) & (z > -depth + reach)
    assert deep.sum() >= 20
    top = rock & (x > s) & (x < half - s) & (z > -0.6e-4)
    v_top = np.abs(vel[top][:, 2]).max()
    v_deep = np.linalg.norm(vel[deep], axis=1).max()
    # measured at 0.3 us: v_top 0.039 m/s, v_deep 3.6e-5 m/s (9e-4 of it: the SPH tail ahead of the front)
    # against g t = 2.9e-6 m/s of free fall on the walls; tolerance 1 % of v_top
    assert v_deep < 1e-2 * v_top, (v_deep, v_top)
    assert np.abs(pp[deep] / P0 - 1.0).max() < 1e-2, pp[deep]  # tolerance 1 % (same tail)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Dry, bcc and checkered under the same 244.9 m/s jet (critical strain 0.06, repulsion on)."""
    return {"dry": _run(tmp_path_factory, "dry"),
            "bcc": _run(tmp_path_factory, "bcc", saturation=SaturationSpec(state="saturated", pattern="bcc")),
            "checkered": _run(tmp_path_factory, "chk",
                              saturation=SaturationSpec(state="saturated", pattern="checkered"))}


def test_saturation_metrics(runs):
    sat = runs["bcc"]["saturation"]
    assert sat["pattern"] == "bcc" and sat["pore_water_particles"] == 580
    assert runs["checkered"]["saturation"]["pore_water_particles"] == 290
    assert runs["dry"]["saturation"]["pore_water_particles"] == 0
    assert "mean_pore_pressure_pa" in sat and np.isfinite(sat["mean_pore_pressure_pa"])


@pytest.mark.xfail(strict=True, reason="not reproduced (measured, 15 us, dx 0.1 mm, critical strain 0.06, pore "
                   "water at 0 Pa gauge): excavated ratio dry 8.33 % > checkered 7.17 % > bcc 5.50 % (50/43/33 "
                   "removed): undrained pore water stiffens and loads the rock, and the strain criterion sees "
                   "no effective stress; no constant tuned")
def test_bcc_excavates_more_than_checkered(runs):
    """Paper 000 §4.2: excavated ratio bcc (0.698 %) > checkered (0.479 %)."""
    assert runs["bcc"]["excavated_ratio_percent"] > runs["checkered"]["excavated_ratio_percent"], runs


@pytest.mark.xfail(strict=True, reason="not reproduced (measured, same runs): entrance diameter dry 2.8 mm, "
                   "checkered 2.8 mm, bcc 2.6 mm; the pore water resists the impact instead of weakening the "
                   "rock under the critical-strain criterion; no constant tuned")
def test_saturated_entrance_wider_than_dry(runs):
    """Paper 000 §4.4, Figs. 8-10: the saturated borehole entrance is larger than the dry one."""
    assert runs["bcc"]["entrance_diameter_m"] > runs["dry"]["entrance_diameter_m"], runs


TENSILE_3D = dict(dimension=3, particle_spacing=1.0e-4, nozzle_diameter=1.0e-3, standoff=1.0e-3, rock_width=6.0e-3,
                  rock_depth=2.5e-3, end_time=1.5e-5, output_interval=1.5e-5, absorbing_thickness=5.0e-4,
                  failure=FailureSpec(criterion="max_principal_stress", threshold=3.5e6))


@pytest.mark.slow
def test_saturated_excavates_wider_under_the_effective_stress_criterion(tmp_path_factory):
    """Paper 000 §4.2/§4.4's explanation (pore pressure lowers the effective stress that holds the rock), under
    the first-strength-theory criterion on EFFECTIVE stress (paper 003 §3.1; Kimachi tensile strength 3.5 MPa,
    a literature value): 3D quarter model, 6 x 6 x 2.5 mm, 15 us, absorbing sides. Measured: entrance dry
    4.62 mm vs bcc 4.93 mm, excavated 12.3 % vs 19.0 %. Not the paper's criterion: it used the critical
    strain, under which the trend is not reproduced (the xfails above)."""
    dry = _run(tmp_path_factory, "t3d_dry", **{**SMALL, **TENSILE_3D})
    bcc = _run(tmp_path_factory, "t3d_bcc", **{**SMALL, **TENSILE_3D},
               saturation=SaturationSpec(state="saturated", pattern="bcc"))
    assert bcc["entrance_diameter_m"] > dry["entrance_diameter_m"], (dry, bcc)
    assert bcc["excavated_ratio_percent"] > dry["excavated_ratio_percent"], (dry, bcc)


def test_failure_sees_effective_stress():
    """Terzaghi, tension positive: sigma' = -P I + s + p_pore I. Both particles: s_xz = 3 MPa under 1 MPa
    pressure (total max principal 2 MPa < 3 MPa strength); particle 1 also has 1.5 MPa pore pressure ->
    effective max principal 3.5 MPa >= 3 MPa: only it fails. Exact comparisons (value >= threshold)."""
    from engine.particles.materials import build_material_table
    from engine.particles.particle_set import allocate, field_view, set_field
    from engine.physics.failure import apply_failure_pointwise
    from engine.spec.presets import preset
    rock = preset("kimachi_sandstone", failure={"criterion": "max_principal_stress", "threshold": 3.0e6})
    table = build_material_table({"rock": rock}, 1.0).table
    real, ints = allocate(2)
    set_field(real, ints, "kind", np.full(2, DYNAMIC))
    sdev = np.zeros((2, 6))
    sdev[:, 4] = 3.0e6
    set_field(real, ints, "deviatoric_stress", sdev)
    set_field(real, ints, "pressure", np.array([1.0e6, 1.0e6]))
    set_field(real, ints, "pore_pressure", np.array([0.0, 1.5e6]))
    apply_failure_pointwise(real, ints, 2, table, 0.0)
    assert list(field_view(real, ints, "failed", 2)) == [0, 1]
    seff = field_view(real, ints, "effective_principal_stress", 2)
    assert seff[0] == pytest.approx(2.0e6, rel=1e-9) and seff[1] == pytest.approx(3.5e6, rel=1e-9)
