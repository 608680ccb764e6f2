"""Off-screen images of a result file (needs EGL + Mesa: .ci/setup-system installs them): PNGs that frame
the region of interest, mirror half models, and an animated GIF of the snapshots on request."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from engine.io import render
from engine.io.render import RenderError, mirror_planes, render_images, rendering_available
from engine.io.vtkhdf import VTKHDFWriter, step_times
from engine.spec import load_spec
from engine.spec.examples import example_path

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
DX = 0.002  # particle spacing [m]


def synthetic_particles(dimension: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """A rock block (material 1) with a failed crater under a water jet (material 0) along -z."""
    ys = [0.0] if dimension == 2 else np.arange(-4, 5) * DX
    X, Y, Z = np.meshgrid(np.arange(-20, 21) * DX, ys, np.arange(-15, 0) * DX, indexing="ij")
    rock = np.c_[X.ravel(), Y.ravel(), Z.ravel()]
    r2 = (rock[:, 0] ** 2 + rock[:, 1] ** 2) / 0.012**2 + (rock[:, 2] / 0.008) ** 2
    rock = rock[r2 > 1.0]
    failed_rock = ((rock[:, 0] ** 2 + rock[:, 1] ** 2) / 0.02**2 + (rock[:, 2] / 0.014) ** 2) < 1.0
    X, Y, Z = np.meshgrid(np.arange(-2, 3) * DX, [0.0] if dimension == 2 else np.arange(-2, 3) * DX,
                          np.arange(-3, 25) * DX, indexing="ij")
    jet = np.c_[X.ravel(), Y.ravel(), Z.ravel()]
    points = np.r_[rock, jet]
    n_rock = len(rock)
    velocity = np.zeros_like(points)
    velocity[n_rock:, 2] = -120.0
    velocity[:n_rock][failed_rock, 2] = -3.0
    data = {
        "material_id": np.r_[np.ones(n_rock, np.int32), np.zeros(len(jet), np.int32)],
        "failed": np.r_[failed_rock, np.zeros(len(jet), bool)].astype(np.int8),
        "velocity": velocity,
        "pressure": np.where(np.arange(len(points)) < n_rock, 1.0e6 * -points[:, 2], 2.0e5),
    }
    return points, data


def write_result(path: Path, dimension: int) -> Path:
    points, data = synthetic_particles(dimension)
    with VTKHDFWriter(path) as w:
        w.write_step(0.0, points[: len(points) // 2], {k: v[: len(points) // 2] for k, v in data.items()})
        w.write_step(2.0e-4, points, data)
    return path


def check_png(path: Path) -> np.ndarray:
    assert path.is_file(), path
    assert path.read_bytes()[:8] == PNG_MAGIC, f"{path.name} is not a PNG"
    with Image.open(path) as image:
        assert image.size == render.WINDOW_SIZE, image.size
        pixels = np.asarray(image.convert("RGB"))
    colours = np.unique(pixels.reshape(-1, 3), axis=0)
    assert len(colours) > 10, f"{path.name} is (nearly) one flat colour"
    assert (pixels[:8, :8] == 255).all(), f"{path.name}: background is not white"
    return pixels


def colour_fraction(pixels: np.ndarray, hex_colour: str, tol: int = 12) -> float:
    rgb = np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)])
    return float((np.abs(pixels.reshape(-1, 3).astype(int) - rgb).max(axis=1) <= tol).mean())


def test_rendering_is_available():
    ok, detail = rendering_available()
    assert ok, detail  # CI installs the GL packages (.ci/setup-system): fail, do not skip


def test_render_2d_result(tmp_path: Path):
    result = write_result(tmp_path / "result.vtkhdf", dimension=2)
    images = render_images(result, tmp_path / "images", dimension=2)
    assert [p.name for p in images] == ["cross_section.png", "view_3d.png", "velocity.png"]
    assert all(p.parent == (tmp_path / "images").resolve() for p in images)
    pixels = {p.stem: check_png(p) for p in images}
    # the section shows the materials and, in their own colour, the failed particles
    assert colour_fraction(pixels["cross_section"], render.MATERIAL_COLORS[0]) > 0.001
    assert colour_fraction(pixels["cross_section"], render.MATERIAL_COLORS[1]) > 0.1  # the rock fills the frame
    assert colour_fraction(pixels["cross_section"], render.FAILED_COLOR) > 0.001
    assert colour_fraction(pixels["velocity"], render.FAILED_COLOR) < colour_fraction(
        pixels["cross_section"], render.FAILED_COLOR)


def test_render_3d_result_and_first_step(tmp_path: Path):
    result = write_result(tmp_path / "result3d.vtkhdf", dimension=3)
    images = render_images(result, tmp_path / "img", dimension=3, step=0, color_by="pressure")
    assert len(images) == 3
    for p in images:
        check_png(p)


def test_bad_request_is_a_render_error(tmp_path: Path):
    result = write_result(tmp_path / "result.vtkhdf", dimension=2)
    with pytest.raises(RenderError, match="no point array 'nonexistent'"):
        render_images(result, tmp_path / "images", dimension=2, color_by="nonexistent")
    with pytest.raises(ValueError):
        render_images(result, tmp_path / "images", dimension=1)
    with pytest.raises(FileNotFoundError):
        render_images(tmp_path / "missing.vtkhdf", tmp_path / "images", dimension=2)


def test_a_missing_gl_stack_is_reported_not_crashed():
    """With no usable EGL vendor VTK segfaults; the parent must raise a RenderError saying what to install."""
    env = {"__EGL_VENDOR_LIBRARY_FILENAMES": "/nonexistent", "VTK_DEFAULT_OPENGL_WINDOW": "vtkEGLRenderWindow",
           "DISPLAY": ""}
    try:
        render._run_child(["probe"], timeout=120, env=env)
    except RenderError as exc:
        assert "off-screen rendering unavailable: install libegl1 libegl-mesa0 libgl1-mesa-dri" in str(exc)
    else:
        pytest.skip("this machine renders even without an EGL vendor (e.g. OSMesa): cannot simulate")


def test_failure_map_draws_failed_particles_where_they_started(tmp_path: Path):
    """Failed rock is drawn at its initial position (the crater it left), coloured by failure time; the rest
    of the failing material in grey; no image without failures."""
    points, data = synthetic_particles(2)
    start = points.copy()
    moved = data["failed"] == 1
    points = points.copy()
    points[moved, 2] += 0.05  # failed rock blown 50 mm up: the map still shows the crater at z < 0
    data = {**data, "initial_position": start, "failure_time": np.where(moved, 1.0e-5 * -start[:, 2] / 0.014, 0.0)}
    path = tmp_path / "fm.vtkhdf"
    with VTKHDFWriter(path) as w:
        w.write_step(0.0, points, data)
    images = render_images(path, tmp_path / "images", dimension=2)
    assert [p.name for p in images][-1] == "failure_map.png"
    pixels = check_png(images[-1])
    assert colour_fraction(pixels, render.WALL_COLOR) > 0.01  # intact rock
    assert colour_fraction(pixels, render.MATERIAL_COLORS[0]) == 0.0  # the jet (never fails) is not drawn
    (tmp_path / "none").mkdir()
    data["failed"] = np.zeros_like(data["failed"])
    with VTKHDFWriter(tmp_path / "none" / "r.vtkhdf") as w:
        w.write_step(0.0, points, data)
    assert "failure_map.png" not in [p.name for p in render_images(tmp_path / "none" / "r.vtkhdf",
                                                                   tmp_path / "none", dimension=2)]


def test_half_model_is_mirrored_and_animated(tmp_path: Path):
    """The x >= 0 half of the 2D crater with mirror=[x = 0] shows both halves alike (rock pixels left and
    right of the jet axis within 15 %; without mirroring the left has under a third of the right's); with
    animation=True animation.gif holds one frame per step of the file, frames that differ."""
    points, data = synthetic_particles(2)
    half = points[:, 0] > 0.0
    path = tmp_path / "half.vtkhdf"
    with VTKHDFWriter(path) as w:
        jet = (data["material_id"][half] == 0).astype(float)
        for k in range(3):  # the jet moves down between the steps
            moved = points[half] - np.outer(0.002 * k * jet, [0.0, 0.0, 1.0])
            w.write_step(1.0e-5 * k, moved, {key: v[half] for key, v in data.items()})
    plain = check_png(render_images(path, tmp_path / "plain", dimension=2)[0])
    images = render_images(path, tmp_path / "full", dimension=2, mirror=[(0, 0.0)], animation=True)
    assert [p.name for p in images] == ["cross_section.png", "view_3d.png", "velocity.png", "animation.gif"]
    full = check_png(images[0])

    def rock_left_right(pixels):
        """Rock pixels left and right of the jet's axis (the mean column of the jet's pixels)."""
        rock, jet = (np.abs(pixels.astype(int) - np.array([int(c[i:i + 2], 16) for i in (1, 3, 5)])).max(axis=2)
                     <= 12 for c in render.MATERIAL_COLORS[1::-1])
        axis = int(np.nonzero(jet)[1].mean())
        return rock[:, :axis].sum(), rock[:, axis:].sum()

    left, right = rock_left_right(full)
    assert abs(left - right) <= 0.15 * right, (left, right)
    left, right = rock_left_right(plain)
    assert left < right / 3, (left, right)  # the half model alone: the jet at its left edge
    gif = images[-1]
    assert gif.read_bytes()[:6] == b"GIF89a"
    with Image.open(gif) as anim:
        assert anim.n_frames == len(step_times(path)) == 3
        frames = []
        for k in range(anim.n_frames):
            anim.seek(k)
            frames.append(np.asarray(anim.convert("RGB")))
    assert frames[0].shape == (render.ANIMATION_SIZE[1], render.ANIMATION_SIZE[0], 3)
    assert not np.array_equal(frames[0], frames[-1])  # the jet moved


def test_mirror_planes_of_the_examples():
    assert mirror_planes(load_spec(example_path("waterjet_2d"))) == [(0, 0.0)]
    assert mirror_planes(load_spec(example_path("waterjet_saturated_3d"))) == [(0, 0.0), (1, 0.0)]
    assert mirror_planes(load_spec(example_path("dam_break_3d"))) == [(1, 0.0)]
    assert mirror_planes(load_spec(example_path("dam_break_2d"))) == []
