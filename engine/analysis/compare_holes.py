"""Dry vs saturated boreholes side by side (paper 000 Figs. 9-10): runs the same waterjet on dry and on
saturated rock and draws the final cross-sections (3D: the slab |y| <= dx; mirrored about the jet axis)
into one PNG. The 3D example waterjet_saturated_3d.toml is the case that reproduces the paper's trends.

    python -m engine.analysis.compare_holes OUT_DIR [--spec engine/spec/examples/waterjet_saturated_2d.toml]
        [--set end_time=1.5e-5 ...] [--patterns bcc checkered] [--reuse]

Writes OUT_DIR/{dry,<pattern>...}/ (ordinary run folders) and OUT_DIR/images/dry_vs_saturated.png.
Colours: intact rock grey, failed rock red (removed: dark red), pore water blue, jet water light blue.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from engine.analysis.crater import removed_mask
from engine.particles.fields import DYNAMIC, PORE_WATER


def _panel(ax, run_dir: Path, metrics: dict, label: str, dx: float) -> None:
    d = np.load(run_dir / "checkpoint.npz")
    pos, mat, kind, phase = d["position"], d["material_id"], d["kind"], d["phase"]
    failed, pos0 = d["failed"], d["initial_position"]
    rock_id = 1  # build_material_table({"water", "rock"}): rock is id 1
    dyn = (kind == DYNAMIC) & (np.abs(pos[:, 1]) <= dx)  # 3D: the slab along the plane y = 0 (2D: all)
    rock = dyn & (mat == rock_id)
    removed = np.zeros(len(pos), bool)
    removed[rock] = removed_mask(pos[rock], pos0[rock], failed[rock], dx)
    groups = [(rock & (failed == 0), "#9a9a9a", "intact rock"), (rock & (failed != 0) & ~removed, "#e03030",
              "failed rock"), (removed, "#700000", "removed rock"),
              (dyn & (mat != rock_id) & (phase == PORE_WATER), "#1f4fd0", "pore water"),
              (dyn & (mat != rock_id) & (phase != PORE_WATER), "#8cc8ff", "jet water")]
    size = 1.2
    for mask, colour, name in groups:
        if not mask.any():
            continue
        x, z = pos[mask, 0] * 1e3, pos[mask, 2] * 1e3
        ax.scatter(np.concatenate([x, -x]), np.concatenate([z, z]), s=size, c=colour, label=name, linewidths=0)
    ax.set_aspect("equal")
    half, depth = 1e3 * pos0[rock, 0].max(), -1e3 * pos0[rock, 2].min()
    ax.set_xlim(-half - 0.2, half + 0.2)
    ax.set_ylim(-depth - 0.2, 1.0)
    ax.set_xlabel("x [mm]")
    ax.set_title(f"{label}\nexcavated {metrics['excavated_ratio_percent']:.2f} %, depth "
                 f"{metrics['crater_depth_m'] * 1e3:.2f} mm\nentrance {metrics['entrance_diameter_m'] * 1e3:.2f} mm "
                 f"(area-equivalent {metrics['entrance_equivalent_diameter_m'] * 1e3:.2f} mm)", fontsize=9)


def main(argv: list[str] | None = None) -> int:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from engine.runner import run_scenario
    from engine.spec import apply_overrides, parse_spec, read_spec_file

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", type=Path)
    parser.add_argument("--spec", type=Path, default=Path(__file__).parents[1] / "spec" / "examples"
                        / "waterjet_saturated_2d.toml")
    parser.add_argument("--set", dest="overrides", action="append", default=[])
    parser.add_argument("--patterns", nargs="+", default=["bcc", "checkered"])
    parser.add_argument("--reuse", action="store_true", help="plot existing run folders instead of running")
    args = parser.parse_args(argv)
    base = apply_overrides(read_spec_file(args.spec), args.overrides)
    cases = [("dry", {**base, "saturation": {"state": "dry"}})]
    for pattern in args.patterns:
        sat = {**base.get("saturation", {}), "state": "saturated", "pattern": pattern}
        cases.append((pattern, {**base, "saturation": sat}))
    fig, axes = plt.subplots(1, len(cases), figsize=(4.2 * len(cases), 4.6), sharey=True)
    for ax, (name, data) in zip(np.atleast_1d(axes), cases):
        spec = parse_spec(data)
        if args.reuse and (args.out_dir / name / "metrics.json").exists():
            import json
            metrics = json.loads((args.out_dir / name / "metrics.json").read_text())
            status = metrics["run"]["status"]
        else:
            result = run_scenario(spec, args.out_dir / name)
            metrics, status = result.metrics, result.status
        m = metrics["scenario"]
        print(name, status, {k: m[k] for k in ("excavated_ratio_percent", "entrance_diameter_m",
                                                        "entrance_equivalent_diameter_m", "crater_depth_m",
                                                        "removed_particles")},
              m["saturation"].get("pore_water_particles"), m["saturation"].get("mean_pore_pressure_pa"))
        _panel(ax, args.out_dir / name, m, "dry" if name == "dry" else f"saturated ({name})",
               spec.particle_spacing)
    np.atleast_1d(axes)[0].set_ylabel("z [mm]")
    np.atleast_1d(axes)[-1].legend(loc="upper right", fontsize=7, markerscale=5)
    fig.suptitle(f"{spec.title}: t = {spec.end_time * 1e6:.0f} us", fontsize=10)
    fig.tight_layout()
    png = args.out_dir / "images" / "dry_vs_saturated.png"
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=130)
    print(png)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
