"""CLI contract: exit codes, files written, schema, examples, presets, --version, warmup."""
import json
import re
import subprocess
import sys

import h5py
import pytest

from engine.spec.examples import example_path, list_examples


def _jetsph(*args, **kw):
    return subprocess.run([sys.executable, "-m", "engine.cli", *args], capture_output=True, text=True, **kw)


def test_run_writes_the_contracted_files(tmp_path):
    out = tmp_path / "run"
    proc = _jetsph("run", str(example_path("tiny_tank_2d")), "--out", str(out), "--set", "end_time=0.02",
                   "--set", "output_interval=0.01")
    assert proc.returncode == 0, proc.stderr
    for name in ("spec.json", "result.h5", "timeseries.csv", "metrics.json", "checkpoint.npz"):
        assert (out / name).exists(), name
    spec = json.loads((out / "spec.json").read_text())
    assert spec["end_time"] == 0.02 and spec["numerics"]["kernel"] == "cubic_spline"  # defaults filled
    metrics = json.loads((out / "metrics.json").read_text())
    run = metrics["run"]
    for key in ("particles", "steps", "simulated_time_s", "wall_time_s", "particle_steps_per_s", "peak_rss_mb",
                "binding_dt_limit", "status"):
        assert key in run
    assert run["status"] == "done" and run["simulated_time_s"] == 0.02
    with h5py.File(out / "result.h5", "r") as f:
        root = f["VTKHDF"]
        assert root.attrs["Type"] in (b"PolyData", "PolyData")
        assert root["Steps"].attrs["NSteps"] == 3  # t = 0, 0.01, 0.02
        for name in ("velocity", "pressure", "density", "material_id", "kind"):
            assert name in root["PointData"]
        for group in ("Vertices", "Lines", "Polygons", "Strips"):
            assert group in root
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert header[:8] == ["time", "dt", "total_mass", "momentum_x", "momentum_y", "momentum_z", "kinetic_energy",
                          "internal_energy"]


def test_invalid_spec_exits_2_naming_the_field(tmp_path):
    proc = _jetsph("run", str(example_path("tiny_tank_2d")), "--out", str(tmp_path / "r"), "--set",
                   "particle_spacing=-1")
    assert proc.returncode == 2
    assert "particle_spacing" in proc.stderr and "greater than 0" in proc.stderr


def _run_escaping_body(tmp_path, **extra):
    """A 5 x 5 water body thrown out of its small escape box; returns (exit code, stderr, metrics)."""
    spec = {"particle_spacing": 0.01, "end_time": 0.5, "output_interval": 0.1, "gravity": 0.0,
            "materials": {"water": {"model": "fluid", "sound_speed": 20.0}},
            "bodies": [{"lower": [0, 0], "upper": [0.05, 0.05], "velocity": [2.0, 0.0]}],
            "domain": {"lower": [-0.1, -0.1], "upper": [0.2, 0.2]}, **extra}
    path = tmp_path / "s.json"
    path.write_text(json.dumps(spec))
    proc = _jetsph("run", str(path), "--out", str(tmp_path / "r"))
    return proc.returncode, proc.stderr, json.loads((tmp_path / "r" / "metrics.json").read_text())


def test_unstable_run_exits_3_with_a_named_reason(tmp_path):
    # The body leaves the domain: named reason "escaped", files kept.
    code, stderr, metrics = _run_escaping_body(tmp_path)
    assert code == 3, stderr
    assert metrics["run"]["reason"].startswith("escaped")
    assert (tmp_path / "r" / "result.h5").exists()


def test_outflow_takes_escaping_particles_out_instead_of_stopping(tmp_path):
    # The same body with outflow on: the run finishes and the mass leaves the count.
    code, stderr, metrics = _run_escaping_body(tmp_path, outflow=True)
    assert code == 0, stderr
    assert metrics["run"]["outflow_particles"] == 25  # every particle of the 5 x 5 body has left
    assert metrics["scenario"]["total_mass_kg"] == 0.0


def test_resume_continues_to_the_end(tmp_path):
    out = tmp_path / "r"
    assert _jetsph("run", str(example_path("tiny_tank_2d")), "--out", str(out), "--set", "end_time=0.02",
                   "--set", "output_interval=0.01").returncode == 0
    spec = json.loads((out / "spec.json").read_text())
    spec["end_time"] = 0.03
    (out / "spec.json").write_text(json.dumps(spec))
    proc = _jetsph("run", "--resume", str(out))
    assert proc.returncode == 0, proc.stderr
    with h5py.File(out / "result.h5", "r") as f:
        times = f["VTKHDF"]["Steps"]["Values"][:]
    assert list(times.round(6)) == [0.0, 0.01, 0.02, 0.03]


def test_schema_and_examples_commands(tmp_path):
    schema = json.loads(_jetsph("schema").stdout)
    assert "$defs" in schema or "properties" in schema
    names = _jetsph("examples").stdout.split()
    assert names == list_examples() and "tiny_tank_2d" in names
    target = tmp_path / "x.toml"
    assert _jetsph("examples", "tiny_tank_2d", "--write", str(target)).returncode == 0
    assert target.read_text() == example_path("tiny_tank_2d").read_text()


def test_run_metrics_keep_compile_time_apart(tmp_path):
    out = tmp_path / "run"
    assert _jetsph("run", str(example_path("tiny_tank_2d")), "--out", str(out), "--set", "end_time=0.01",
                   "--set", "output_interval=0.01").returncode == 0
    run = json.loads((out / "metrics.json").read_text())["run"]
    assert 0.0 <= run["compile_s"] <= run["wall_time_s"]
    stepping = run["wall_time_s"] - run["compile_s"]
    assert abs(run["particle_steps_per_s"] - run["particles"] * run["steps"] / stepping) < 1e-6 * run[
        "particle_steps_per_s"]  # over stepping only


@pytest.mark.parametrize("override, field", [
    ("gravity=Infinity", "gravity"),
    ("gravity=NaN", "gravity"),
    ('particle_spacing="0.01"', "particle_spacing"),
    ("end_time=true", "end_time"),
])
def test_non_finite_and_non_numeric_overrides_exit_2_naming_the_field(tmp_path, override, field):
    proc = _jetsph("run", str(example_path("tiny_tank_2d")), "--out", str(tmp_path / "r"), "--set", override)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.startswith(f"invalid spec: {field}: ") and proc.stderr.count("\n") == 1, proc.stderr


def test_version():
    proc = _jetsph("--version")
    assert proc.returncode == 0 and re.fullmatch(r"jetsph \S+\n", proc.stdout), proc.stdout


def test_presets_print_a_readable_table_and_json_on_request():
    table = _jetsph("presets").stdout
    assert "\\u" not in table and "°C" in table and "{" not in table.splitlines()[0]
    lines = table.splitlines()
    assert lines[0].startswith("water (fluid): ")
    assert re.match(r"  density +1000\.0 +common value$", lines[1]), lines[1]
    assert any(line.startswith("kimachi_sandstone (elastic): ") for line in lines)
    presets = json.loads(_jetsph("presets", "--json").stdout)
    assert {p["name"] for p in presets} >= {"water", "kimachi_sandstone"}


def test_the_progress_line_says_when_kernels_compile(capsys):
    from engine.cli import _Reporter
    from engine.runner import Progress

    reporter = _Reporter(end_time=1.0)  # stderr is not a terminal here: log lines
    reporter(Progress(fraction=0.0, time=0.0, step=0, wall_s=0.1, phase="compiling"))
    reporter(Progress(fraction=1.0, time=1.0, step=10, wall_s=60.0))
    err = capsys.readouterr().err.splitlines()
    assert err[0].startswith("compiling kernels") and err[1].startswith("t = 1 s (100.0 %)")


def test_warmup_fills_the_cache_and_says_so(tmp_path):
    proc = _jetsph("warmup", timeout=900)
    assert proc.returncode == 0, proc.stderr
    assert re.search(r"kernels ready in [0-9.]+ s \((compiled in [0-9.]+ s|all loaded from the cache)", proc.stderr)


def test_run_animation_writes_a_gif_of_every_snapshot(tmp_path):
    """--animation (with or without --render) writes images/animation.gif, one frame per result.h5 step
    (t = 0, 0.01, 0.02 s: 3), beside the PNGs, and lists it in metrics.json."""
    from PIL import Image

    out = tmp_path / "run"
    proc = _jetsph("run", str(example_path("tiny_tank_2d")), "--out", str(out), "--set", "end_time=0.02",
                   "--set", "output_interval=0.01", "--animation")
    assert proc.returncode == 0, proc.stderr
    files = json.loads((out / "metrics.json").read_text())["images"]["files"]
    assert "animation.gif" in files and "cross_section.png" in files
    with Image.open(out / "images" / "animation.gif") as gif, h5py.File(out / "result.h5") as f:
        assert gif.format == "GIF" and gif.n_frames == f["VTKHDF"]["Steps"].attrs["NSteps"] == 3
