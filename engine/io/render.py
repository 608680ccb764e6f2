"""Off-screen PNG images (and an animated GIF) of a VTKHDF particle result.

This is the only module of the project that imports pyvista, and it does so only
in a child process (``python -m engine.io.render``): without a working OpenGL
stack VTK kills its process (segfault) instead of raising, so the parent turns a
dead or failing child into a :class:`RenderError`. Headless machines need EGL and
Mesa (Debian: ``libegl1 libegl-mesa0 libgl1-mesa-dri``; see ``.ci/setup-system``).

Every image frames the region of interest (see :func:`_region_of_interest`: the
crater where rock failed, else the bulk of the moving particles) and fills it;
a half or quarter model is mirrored about its symmetry planes into the full
picture; particles are square splats one spacing wide (they tile the lattice, so
a field reads as a continuous map); lengths are in mm when the region is under
200 mm across, else in m; colour bars name their quantity and unit; fonts scale
with the window (readable at 400 px wide). Images (window 1200 x 900, white):

* ``cross_section.png`` - the vertical x-z plane through the axis (y = 0), seen
  along +y, coloured by ``material_id``, failed particles (``failed == 1``) in red;
* ``view_3d.png`` - isometric view of the particles coloured by ``color_by``;
* ``velocity.png`` - the cross-section coloured by the velocity magnitude
  (only when the result has a ``velocity`` array);
* ``damage.png`` - the cross-section coloured by the damage D of the materials that have any (a damage law,
  engine.materials.hjc), the other particles in light grey-blue, walls in grey (only when something is damaged);
* ``failure_map.png`` - how the crater grew: the particles of every material that
  has a failed particle, drawn at their INITIAL positions (section y0 = 0), failed
  ones coloured by failure time [us], intact ones in grey (only when the result has
  ``failed``, ``failure_time`` and ``initial_position`` and something failed);
* ``revolved_3d.png`` (axisymmetric results, ``revolve``) - the (r, z) rings of the region of interest but
  the water revolved about the z axis over 270 degrees (the quadrant facing the camera cut away, as in view_3d),
  one point per two spacings of arc, coloured by material, failed ones in red;
* ``animation.gif`` (on request) - one frame per snapshot of the cross-section,
  in the final step's frame and colour range: by material where rock failed, else
  by velocity magnitude (ANIMATION_SIZE pixels, ANIMATION_FRAME_S per frame).
"""
from __future__ import annotations

import functools
import json
import math
import os
import re
import signal
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

from engine.particles.fields import PORE_WATER, WALL

__all__ = ["RenderError", "mirror_planes", "render_images", "rendering_available"]

GL_PACKAGES = ("libegl1", "libegl-mesa0", "libgl1-mesa-dri")
WINDOW_SIZE = (1200, 900)
ANIMATION_SIZE = (720, 540)  # frames of animation.gif [px]
ANIMATION_FRAME_S = 0.25  # display time of one frame [s]
RENDER_TIMEOUT_S = 600.0
PROBE_TIMEOUT_S = 120.0

_MARKER = "JETSPH-RENDER-REPLY "
_PROJECT_ROOT = Path(__file__).resolve().parents[2]
_UNAVAILABLE = ("off-screen rendering unavailable: install " + " ".join(GL_PACKAGES)
                + " (Debian; run .ci/setup-system)")

# Category colours: materials cycle through MATERIAL_COLORS, failed particles use FAILED_COLOR.
MATERIAL_COLORS = ("#1f77b4", "#8c564b", "#7f7f7f", "#bcbd22", "#17becf", "#9467bd", "#2ca02c",
                   "#e377c2", "#ff7f0e", "#393b79")
FAILED_COLOR = "#d62728"
OTHER_COLOR = "#c6dbef"  # particles without damage on the damage map
WALL_COLOR = "#bdbdbd"  # also the legend text of walls: light, but readable on white



class RenderError(RuntimeError):
    """Images could not be rendered (no off-screen OpenGL, bad input, child failure)."""


# == parent side (no pyvista, no VTK) ===========================================================
def render_images(result_h5: Path, images_dir: Path, *, dimension: int, step: int = -1,
                  color_by: str = "material_id", material_names: Sequence[str] = (),
                  mirror: Sequence[tuple[int, float]] = (), animation: bool = False,
                  revolve: bool = False) -> list[Path]:
    """Render PNG images of one step of a result file (and, on request, an animation of all steps).

    Parameters
    ----------
    result_h5
        VTKHDF file written by :class:`engine.io.vtkhdf.VTKHDFWriter`.
    images_dir
        Output folder (created if missing).
    dimension
        2 (particles in the x-z plane, y = 0) or 3.
    step
        Step index; negative counts from the last step.
    color_by
        Point array colouring ``view_3d.png`` (vectors are shown by magnitude).
    material_names
        Names by material id for the legends (ids are shown where missing).
    mirror
        Symmetry planes (axis index 0/1/2, position [m]) to mirror the particles about, so a
        half or quarter model shows as the full one (see :func:`mirror_planes`).
    animation
        Also write ``animation.gif``: one frame per step of the file.
    revolve
        Also write ``revolved_3d.png``: an axisymmetric (r, z) result revolved about the z axis.

    Returns
    -------
    list of Path
        The images written: ``cross_section.png``, ``view_3d.png``, ``velocity.png``
        when the result has a ``velocity`` array, ``failure_map.png`` when it records
        failures, ``animation.gif`` when asked for (see the module docstring).

    Raises
    ------
    RenderError
        If off-screen rendering is unavailable or the rendering failed.
    """
    if dimension not in (2, 3):
        raise ValueError(f"dimension must be 2 or 3, got {dimension!r}")
    result_h5 = Path(result_h5).resolve()
    if not result_h5.is_file():
        raise FileNotFoundError(result_h5)
    images_dir = Path(images_dir).resolve()
    images_dir.mkdir(parents=True, exist_ok=True)
    request = {"result": str(result_h5), "images_dir": str(images_dir), "dimension": int(dimension),
               "step": int(step), "color_by": str(color_by), "window_size": list(WINDOW_SIZE),
               "material_names": [str(name) for name in material_names],
               "mirror": [[int(a), float(c)] for a, c in mirror], "animation": bool(animation),
               "revolve": bool(revolve)}
    reply = _run_child(["render", json.dumps(request)], timeout=RENDER_TIMEOUT_S)
    return [Path(p) for p in reply["images"]]


def mirror_planes(spec) -> list[tuple[int, float]]:
    """The symmetry planes of a scenario spec as (axis index, position [m]): x = 0 (and y = 0 in 3D) for
    the half / quarter waterjet model, a custom spec's ``symmetry_planes``."""
    if spec.scenario in ("waterjet", "pulsed_jet", "particle_jet"):  # the jet axis x = 0 (, y = 0)
        return [(0, 0.0)] + ([(1, 0.0)] if spec.space_dimension == 3 else [])
    axis = [(0, 0.0)] if spec.axisymmetric else []
    return axis + [("xyz".index(p.axis), float(p.position)) for p in getattr(spec, "symmetry_planes", ())]


@functools.cache
def rendering_available() -> tuple[bool, str]:
    """Whether off-screen rendering works here: ``(True, renderer)`` or ``(False, reason)``.

    Renders a tiny scene in a child process; the answer is cached per process.
    """
    try:
        reply = _run_child(["probe"], timeout=PROBE_TIMEOUT_S)
    except RenderError as exc:
        return False, str(exc)
    return True, reply["renderer"]


def _run_child(args: list[str], *, timeout: float, env: dict[str, str] | None = None) -> dict:
    """Run ``python -m engine.io.render ARGS`` and return its JSON reply."""
    cmd = [sys.executable, "-m", "engine.io.render", *args]
    try:
        proc = subprocess.run(cmd, check=False, capture_output=True, text=True, timeout=timeout,
                              env=_child_env(env), cwd=_PROJECT_ROOT)
    except subprocess.TimeoutExpired as exc:
        raise RenderError(f"rendering timed out after {timeout:.0f} s") from exc
    reply = _parse_reply(proc.stdout)
    detail = _tail(proc.stderr)
    if proc.returncode < 0:
        raise RenderError(f"{_UNAVAILABLE}; the rendering process was killed by "
                          f"{_signal_name(-proc.returncode)}: {detail}")
    if reply is None:
        raise RenderError(f"rendering process exited with status {proc.returncode} without a reply: {detail}")
    if not reply["ok"]:
        if not reply.get("gl", True):
            raise RenderError(f"{_UNAVAILABLE}; {reply['error']}")
        raise RenderError(f"rendering failed: {reply['error']}")
    return reply


def _child_env(extra: dict[str, str] | None) -> dict[str, str]:
    env = dict(os.environ)
    env["PYVISTA_OFF_SCREEN"] = "true"
    if not env.get("DISPLAY") and not env.get("WAYLAND_DISPLAY"):
        env.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")  # skip the X11 attempt
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(_PROJECT_ROOT), env.get("PYTHONPATH")) if p)
    env.update(extra or {})
    return env


def _parse_reply(stdout: str) -> dict | None:
    for line in reversed(stdout.splitlines()):
        if line.startswith(_MARKER):
            return json.loads(line[len(_MARKER):])
    return None


def _tail(text: str, n_lines: int = 5) -> str:
    """The last lines of a child's stderr, without terminal colour codes."""
    lines = [line.strip() for line in re.sub(r"\x1b\[[0-9;]*m", "", text).splitlines() if line.strip()]
    return " | ".join(lines[-n_lines:]) or "(no output)"


def _signal_name(signum: int) -> str:
    try:
        return signal.Signals(signum).name
    except ValueError:
        return f"signal {signum}"


# == child side (imports pyvista) ===============================================================
def _child_main(argv: list[str]) -> int:
    """Entry point of the rendering process; prints one JSON reply line."""
    import traceback

    reply: dict
    try:
        renderer = _probe()
    except Exception as exc:  # noqa: BLE001 - reported to the parent
        reply = {"ok": False, "gl": False, "error": f"{type(exc).__name__}: {exc}"}
    else:
        try:
            if argv[0] == "probe":
                reply = {"ok": True, "renderer": renderer}
            elif argv[0] == "render":
                reply = {"ok": True, "images": [str(p) for p in _render(json.loads(argv[1]))]}
            else:
                raise ValueError(f"unknown command {argv[0]!r}")
        except Exception as exc:  # noqa: BLE001 - reported to the parent
            traceback.print_exc()
            reply = {"ok": False, "gl": True, "error": f"{type(exc).__name__}: {exc}"}
    print(_MARKER + json.dumps(reply), flush=True)
    return 0 if reply["ok"] else 1


def _pyvista():
    os.environ["PYVISTA_OFF_SCREEN"] = "true"
    import pyvista as pv

    pv.OFF_SCREEN = True
    return pv


def _probe() -> str:
    """Render a small sphere; return the OpenGL renderer string or raise."""
    import numpy as np

    pv = _pyvista()
    plotter = pv.Plotter(off_screen=True, window_size=(64, 48))
    try:
        plotter.set_background("white")
        plotter.add_mesh(pv.Sphere(), color="red")
        image = plotter.screenshot(return_img=True)
        if image is None or np.ptp(image.reshape(-1, image.shape[-1]), axis=0).max() == 0:
            raise RuntimeError("the test render came back blank")
        report = plotter.render_window.ReportCapabilities() or ""
    finally:
        plotter.close()
    for line in report.splitlines():
        if "renderer string" in line:
            return line.split(":", 1)[1].strip()
    return "unknown OpenGL renderer"


def _render(req: dict) -> list[Path]:
    """Write the images described by a request from :func:`render_images`."""
    from engine.io.vtkhdf import step_times

    path, out = Path(req["result"]), Path(req["images_dir"])
    n_steps = len(step_times(path))
    scene = _scene(req, req["step"] % n_steps)
    if req["color_by"] not in scene.data:
        raise ValueError(f"no point array {req['color_by']!r} in {path} (has: {', '.join(sorted(scene.data))})")
    images = [scene.cross_section(out / "cross_section.png"),
              scene.view_3d(out / "view_3d.png", req["color_by"])]
    if "velocity" in scene.data:
        images.append(scene.velocity(out / "velocity.png"))
    if scene.has_damage():
        images.append(scene.damage(out / "damage.png"))
    if scene.has_failure_history():
        images.append(scene.failure_map(out / "failure_map.png"))
    if req.get("revolve"):
        images.append(_revolved(scene).view_3d(out / "revolved_3d.png", "material_id"))
    if req.get("animation"):
        images.append(_animation(req, scene, n_steps, out / "animation.gif"))
    return images


def _revolved(scene: _Scene) -> _Scene:
    """The scene's simulated (r, z) particles inside its frame, water left out, as rings about the z axis over
    270 degrees (angles 0 to 3 pi / 2: the quadrant x > 0, y < 0 stays open), a point every two spacings of arc."""
    import numpy as np

    points, data = scene.points[:scene.n_simulated], {k: np.asarray(v)[:scene.n_simulated] for k, v in scene.data.items()}
    keep = scene.frame.contains(points) & (points[:, 0] >= 0.0)
    if "material_id" in data and "water" in scene.material_names:  # the water would hide the crater
        keep &= data["material_id"] != scene.material_names.index("water")
    points, data = points[keep], {k: v[keep] for k, v in data.items()}
    radius = points[:, 0]
    copies = np.maximum(np.ceil(0.75 * np.pi * radius / scene.spacing).astype(int), 1)
    owner = np.repeat(np.arange(len(points)), copies)
    start = np.repeat(np.cumsum(copies) - copies, copies)
    angle = 1.5 * np.pi * (np.arange(len(owner)) - start + 0.5) / copies[owner]
    ring = np.column_stack([radius[owner] * np.cos(angle), radius[owner] * np.sin(angle), points[owner, 2]])
    frame = _Frame([-scene.frame.hi[0], -scene.frame.hi[0], scene.frame.lo[2]],
                   [scene.frame.hi[0], scene.frame.hi[0], scene.frame.hi[2]], scene.spacing)
    return _Scene(points=ring, data={k: v[owner] for k, v in data.items()}, time=scene.time, step=scene.step,
                  dimension=3, window_size=scene.window_size, spacing=scene.spacing, frame=frame,
                  n_simulated=scene.n_simulated, mirrored=False, material_names=scene.material_names)


def _scene(req: dict, step: int, frame: _Frame | None = None, window_size=None) -> _Scene:
    """The scene of one step, framed by ``frame`` (default: its own region of interest)."""
    import numpy as np

    from engine.io.vtkhdf import read_step

    time, points, data = read_step(Path(req["result"]), step)
    if len(points) == 0:
        raise ValueError(f"step {step} of {req['result']} has no particles")
    n_simulated = len(points)
    lattice = points[data["phase"] != PORE_WATER] if "phase" in data else points  # pores sit off-lattice
    spacing = frame.spacing if frame is not None else _typical_spacing(lattice if len(lattice) else points)
    points, data = _mirrored(np.asarray(points, dtype=np.float64), data, req.get("mirror", ()))
    if frame is None:
        frame = _Frame.fit(_region_of_interest(points, data, spacing, req["dimension"]), spacing)
    return _Scene(points=points, data=data, time=time, step=step, dimension=req["dimension"],
                  window_size=tuple(window_size or req["window_size"]), spacing=spacing,
                  material_names=tuple(req.get("material_names", ())), frame=frame, n_simulated=n_simulated,
                  mirrored=bool(req.get("mirror")))


def _animation(req: dict, final: _Scene, n_steps: int, gif: Path) -> Path:
    """animation.gif: every step's cross-section in one frame (the union of the steps' regions of
    interest) and, by speed, one colour range (0 to the largest of the steps' 99th percentiles)."""
    import numpy as np
    from PIL import Image

    scenes = [_scene(req, step, frame=final.frame, window_size=ANIMATION_SIZE) for step in range(n_steps)]
    boxes = [_region_of_interest(s.points, s.data, final.spacing, req["dimension"]) for s in scenes]
    frame = _Frame(np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0), final.spacing)
    by_material = final.has_failure_history() or "velocity" not in final.data
    images = []
    for s in scenes:
        s.reframe(frame)
    limits = None if by_material else (0.0, max(s.speed_range()[1] for s in scenes))
    for s in scenes:
        image = s.cross_section(None) if by_material else s.velocity(None, limits=limits)
        images.append(Image.fromarray(image).quantize(colors=255, method=Image.Quantize.MEDIANCUT))
    images[0].save(gif, save_all=True, append_images=images[1:], duration=int(1000 * ANIMATION_FRAME_S),
                   loop=0)
    return gif


def _mirrored(points, data: dict, planes) -> tuple:
    """Points and point arrays with a mirror copy about each plane (axis, position): positions reflect,
    other 3-vectors flip that component; scalars and tensors (shown by magnitude) are copied."""
    import numpy as np

    for axis, position in planes:
        flipped = points.copy()
        flipped[:, axis] = 2.0 * position - flipped[:, axis]
        mirrored = {}
        for name, values in data.items():
            values = np.asarray(values)
            copy = values.copy()
            if values.ndim == 2 and values.shape[1] == 3:
                copy[:, axis] = (2.0 * position - copy[:, axis]) if name.endswith("position") else -copy[:, axis]
            mirrored[name] = np.concatenate([values, copy])
        points, data = np.concatenate([points, flipped]), mirrored
    return points, data


def _region_of_interest(points, data: dict, spacing: float, dimension: int):
    """Box (lo, hi) [m] to frame: where rock failed, the failed particles' initial positions plus a
    quarter of their extent (at least 4 spacings) on every side; else the moving particles (no walls, nozzle buffer
    or outflow) between their 1st and 99th percentiles, plus 2 spacings. Clipped to all particles."""
    import numpy as np

    lo_all, hi_all = points.min(axis=0), points.max(axis=0)
    failed = np.asarray(data["failed"]).reshape(len(points), -1)[:, 0] == 1 if "failed" in data else None
    if failed is not None and failed.any():
        start = np.asarray(data.get("initial_position", points), dtype=np.float64)[failed]
        lo, hi = start.min(axis=0), start.max(axis=0)
        pad = np.maximum(0.25 * (hi - lo).max(), 4.0 * spacing)
    else:
        moving = np.ones(len(points), dtype=bool)
        if "kind" in data:
            moving = np.asarray(data["kind"]).reshape(len(points), -1)[:, 0] == 0  # DYNAMIC
        chosen = points[moving] if moving.any() else points
        lo, hi = np.percentile(chosen, 1.0, axis=0), np.percentile(chosen, 99.0, axis=0)
        pad = 2.0 * spacing
    lo, hi = lo - pad, hi + pad
    # the section (x, z) grows to the plot's aspect ratio, so the frame is filled with particles, not paper
    (left, bottom, right, top), (w_px, h_px) = _Scene.PLOT, WINDOW_SIZE
    aspect = (right - left) * w_px / ((top - bottom) * h_px)
    short, need = (2, (hi[0] - lo[0]) / aspect) if (hi[0] - lo[0]) > aspect * (hi[2] - lo[2]) else (
        0, aspect * (hi[2] - lo[2]))
    grow = 0.5 * (need - (hi[short] - lo[short]))
    lo[short], hi[short] = lo[short] - grow, hi[short] + grow
    lo, hi = np.maximum(lo, lo_all - 0.5 * spacing), np.minimum(hi, hi_all + 0.5 * spacing)
    if dimension == 2:
        lo[1], hi[1] = -spacing, spacing
    return lo, hi


def _typical_spacing(points) -> float:
    """Median nearest-neighbour distance of a sample of the points [m]."""
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import vtkIdList, vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkPolyData, vtkStaticPointLocator

    extent = float(np.ptp(points, axis=0).max()) if len(points) else 0.0
    if len(points) < 2:
        return extent / 50 or 1.0
    vtk_points = vtkPoints()
    vtk_points.SetData(numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=True))
    poly = vtkPolyData()
    poly.SetPoints(vtk_points)
    locator = vtkStaticPointLocator()
    locator.SetDataSet(poly)
    locator.BuildLocator()
    sample = np.random.default_rng(0).choice(len(points), size=min(len(points), 2000), replace=False)
    ids, dists = vtkIdList(), []
    for i in sample:
        locator.FindClosestNPoints(2, points[i], ids)
        d = [np.linalg.norm(points[ids.GetId(k)] - points[i]) for k in range(ids.GetNumberOfIds())]
        d = [x for x in d if x > 0]
        if d:
            dists.append(min(d))
    return float(np.median(dists)) if dists else (extent / 50 or 1.0)


class _Frame:
    """The region an image shows: a box [m], the particle spacing [m] and the length unit of the axes."""

    def __init__(self, lo, hi, spacing: float):
        import numpy as np

        self.lo, self.hi, self.spacing = np.asarray(lo, float), np.asarray(hi, float), float(spacing)
        across = float(max(self.hi[0] - self.lo[0], self.hi[2] - self.lo[2]))
        self.scale, self.unit = (1.0e3, "mm") if across < 0.2 else (1.0, "m")

    @classmethod
    def fit(cls, box, spacing: float) -> _Frame:
        return cls(box[0], box[1], spacing)

    def contains(self, p, axes=(0, 2)):
        """Which points lie in the box (plus half a spacing) along ``axes``."""
        import numpy as np

        half = 0.5 * self.spacing
        return np.all([(p[:, a] >= self.lo[a] - half) & (p[:, a] <= self.hi[a] + half) for a in axes], axis=0)


class _Scene:
    """One step's particles and the plot settings shared by the images.

    Cross-sections are drawn in screen coordinates (x, z, -y), scaled to the frame's length unit: the
    section plane becomes the x-y plane of a 2D-style plot seen from -y, so x points right and z up.
    The window has a title strip on top, the plot in PLOT (fractions of the window: left, bottom,
    right, top) and the legend or colour bar in the column right of it.
    """

    PLOT = (0.11, 0.11, 0.76, 0.88)

    def __init__(self, *, points, data, time, step, dimension, window_size, spacing, frame, n_simulated,
                 mirrored=False, material_names=()):
        import numpy as np

        self.pv = _pyvista()
        self.points, self.data, self.time, self.step = points, data, time, step
        self.dimension, self.window_size, self.spacing, self.frame = dimension, window_size, spacing, frame
        self.n_simulated, self.mirrored, self.material_names = n_simulated, mirrored, material_names
        self.font = window_size[1] / 900.0  # font sizes below are for a 900 px high window
        if dimension == 2:
            self.section = np.ones(len(points), dtype=bool)
        else:  # a slab 1.5 spacings thick around the y = 0 plane
            self.section = np.abs(points[:, 1]) < 0.75 * spacing
        if not self.section.any():
            raise ValueError("no particles near the plane y = 0 for the cross-section")
        # pore water sits between the rock particles it saturates: drawn, it would hide the rock
        self.shown = ~(self._column("phase") == PORE_WATER) if "phase" in data else np.ones(len(points), bool)
        self.near_plane = self.section
        self.reframe(frame)

    def reframe(self, frame: _Frame) -> None:
        """Show ``frame``: the section keeps the particles inside it."""
        self.frame = frame
        self.section = self.near_plane & frame.contains(self.points) & self.shown

    # -- the images: each writes `png` and returns its path, or returns the pixels when png is None ------
    def cross_section(self, png: Path | None):
        """Particles of the x-z section coloured by material, failed ones in red."""
        plotter = self._plotter()
        categories = self._categories(self.section, with_failed=True)
        for label, color, mask, lift in categories:
            plotter.add_mesh(self._section_cloud(self.points[mask], lift=lift), color=color, **self._splats())
        self._legend(plotter, categories)
        self._section_view(plotter)
        self._title(plotter, "Material" + self._where())
        return self._save(plotter, png)

    def view_3d(self, png: Path, color_by: str) -> Path:
        """Isometric view of the particles in the frame coloured by ``color_by``, without walls; in 3D the
        quadrant x > 0, y < 0 facing the camera is cut away, so the two section planes show the inside."""
        plotter = self._plotter()
        shown = self.frame.contains(self.points, axes=(0, 1, 2) if self.dimension == 3 else (0, 2))
        shown &= self.shown
        if "kind" in self.data:
            shown &= self._column("kind") != WALL
        if self.dimension == 3:
            shown &= ~((self.points[:, 0] > 0.0) & (self.points[:, 1] < 0.0))
        scale = self.frame.scale
        if self._is_categorical(color_by):
            categories = self._categories(shown, with_failed=color_by == "material_id", key=color_by)
            for label, color, mask, _ in categories:
                plotter.add_mesh(self.pv.PolyData(scale * self.points[mask]), color=color, **self._spheres())
            self._legend(plotter, categories)
        else:
            values, title = self._scalar(color_by)
            cloud = self.pv.PolyData(scale * self.points[shown])
            cloud[title] = values[shown]
            plotter.add_mesh(cloud, scalars=title, cmap="viridis", clim=_robust_range(values[shown]),
                             scalar_bar_args=self._bar_args(title), **self._spheres())
        self._iso_view(plotter, scale * self.points[shown] if shown.any() else scale * self.points)
        what = "Material" if color_by == "material_id" else color_by.replace("_", " ").capitalize()
        self._title(plotter, what + self._where(section=False))
        return self._save(plotter, png)

    def velocity(self, png: Path | None, limits: tuple[float, float] | None = None):
        """The x-z section coloured by the speed (velocity magnitude), within ``limits`` [m/s] if given;
        walls in grey."""
        import numpy as np

        plotter = self._plotter()
        values, title = self._scalar("velocity")
        wall = self._column("kind") == WALL if "kind" in self.data else np.zeros(len(self.points), bool)
        if (self.section & wall).any():
            plotter.add_mesh(self._section_cloud(self.points[self.section & wall]), color=WALL_COLOR,
                             **self._splats())
        moving = self.section & ~wall
        cloud = self._section_cloud(self.points[moving])
        cloud[title] = values[moving]
        plotter.add_mesh(cloud, scalars=title, cmap="turbo", clim=limits or self.speed_range(),
                         scalar_bar_args=self._bar_args(title), **self._splats())
        self._section_view(plotter)
        self._title(plotter, "Speed" + self._where())
        return self._save(plotter, png)

    def speed_range(self) -> tuple[float, float]:
        """0 to the 99th percentile of the section's speeds [m/s] (a few splash particles do not wash
        out the colours)."""
        return _robust_range(self._scalar("velocity")[0][self.section], low=0.0)

    def has_damage(self) -> bool:
        return "damage" in self.data and bool((self._column("damage") > 0.0).any())

    def damage(self, png: Path) -> Path:
        """The x-z section coloured by the damage D [-] (0 to 1) of the materials that have any; the other
        particles in OTHER_COLOR, walls in grey."""
        import numpy as np

        plotter = self._plotter()
        values = self._column("damage")
        wall = self._column("kind") == WALL if "kind" in self.data else np.zeros(len(self.points), bool)
        damaged = np.zeros(len(self.points), bool)
        if "material_id" in self.data:
            material = self._column("material_id")
            damaged = np.isin(material, np.unique(material[values > 0.0])) & ~wall
        for mask, colour in ((self.section & wall, WALL_COLOR), (self.section & ~wall & ~damaged, OTHER_COLOR)):
            if mask.any():
                plotter.add_mesh(self._section_cloud(self.points[mask]), color=colour, **self._splats())
        shown = self.section & damaged
        if shown.any():
            cloud = self._section_cloud(self.points[shown])
            cloud["damage D [-]"] = values[shown]
            plotter.add_mesh(cloud, scalars="damage D [-]", cmap="inferno_r", clim=(0.0, 1.0),
                             scalar_bar_args=self._bar_args("damage D [-]"), **self._splats())
        self._section_view(plotter)
        self._title(plotter, "Damage" + self._where())
        return self._save(plotter, png)

    def has_failure_history(self) -> bool:
        keys = ("failed", "failure_time", "initial_position")
        return all(k in self.data for k in keys) and bool((self._column("failed") == 1).any())

    def failure_map(self, png: Path) -> Path:
        """Particles of failing materials at their initial positions, failed ones by failure time."""
        import numpy as np

        failed = self._column("failed") == 1
        material = self._column("material_id") if "material_id" in self.data else np.zeros(len(failed))
        start = np.asarray(self.data["initial_position"], dtype=np.float64)
        near_plane = np.ones(len(start), bool) if self.dimension == 2 else np.abs(start[:, 1]) < 0.75 * self.spacing
        shown = np.isin(material, np.unique(material[failed])) & near_plane & self.frame.contains(start)
        if "kind" in self.data:
            shown &= self._column("kind") != WALL
        plotter = self._plotter()
        intact = shown & ~failed
        if intact.any():
            plotter.add_mesh(self._section_cloud(start[intact]), color=WALL_COLOR, **self._splats())
        title = "failure time [us]"
        cloud = self._section_cloud(start[shown & failed], lift=0.5)
        cloud[title] = 1.0e6 * np.asarray(self.data["failure_time"], dtype=np.float64)[shown & failed]
        plotter.add_mesh(cloud, scalars=title, cmap="viridis", scalar_bar_args=self._bar_args(title),
                         **self._splats())
        self._section_view(plotter)
        self._title(plotter, "Failure time at initial positions (grey: intact)")
        return self._save(plotter, png)

    # -- data -----------------------------------------------------------------------------------
    def _column(self, name: str):
        """First component of a point array."""
        import numpy as np

        return np.asarray(self.data[name]).reshape(len(self.points), -1)[:, 0]

    def _section_cloud(self, p, *, lift: float = 0.0):
        """Points in scaled section coordinates, ``lift`` spacings towards the viewer."""
        import numpy as np

        return self.pv.PolyData(self.frame.scale * np.column_stack(
            [p[:, 0], p[:, 2], -p[:, 1] + lift * self.spacing]))

    def _categories(self, mask, *, with_failed: bool, key: str = "material_id") -> list:
        """(label, colour, mask, lift) for each value of ``key`` and, last, for failed particles."""
        import numpy as np

        n = len(self.points)
        failed = np.zeros(n, dtype=bool)
        if with_failed and "failed" in self.data:
            failed = self._column("failed") == 1
        out = []
        wall = np.zeros(n, dtype=bool)
        if key == "material_id" and "kind" in self.data:  # fixed wall particles apart, whatever material
            wall = self._column("kind") == WALL
            if (mask & wall).any():
                out.append(("wall", WALL_COLOR, mask & wall, 0.0))
        if key in self.data:
            values = self._column(key)
            for i, v in enumerate(np.unique(values[~wall])):  # colours by value, the same in every frame
                sel = mask & (values == v) & ~failed & ~wall
                if sel.any():
                    out.append((self._label(key, v), MATERIAL_COLORS[i % len(MATERIAL_COLORS)], sel, 0.0))
        else:
            out.append(("particles", MATERIAL_COLORS[0], mask & ~failed, 0.0))
        if (mask & failed).any():
            out.append(("failed", FAILED_COLOR, mask & failed, 0.5))
        return out

    def _label(self, key: str, value) -> str:
        """Legend text of one category: the material's name where known."""
        if key == "material_id" and 0 <= int(value) < len(self.material_names):
            return self.material_names[int(value)]
        return f"{key} {value:g}"

    def _is_categorical(self, name: str) -> bool:
        import numpy as np

        values = np.asarray(self.data[name])
        return (values.ndim == 1 and values.dtype.kind in "iub"
                and len(np.unique(values)) <= 2 * len(MATERIAL_COLORS))

    def _scalar(self, name: str):
        """Values of a point array for colouring (vectors by magnitude) and a title with units."""
        import numpy as np

        values = np.asarray(self.data[name], dtype=np.float64)
        unit = _UNITS.get(name, "-")
        if values.ndim == 2:
            values, name = np.linalg.norm(values, axis=1), ("speed" if name == "velocity" else f"|{name}|")
        return values, f"{name.replace('_', ' ')} [{unit}]"

    # -- plot pieces ----------------------------------------------------------------------------
    def _plotter(self):
        plotter = self.pv.Plotter(off_screen=True, window_size=list(self.window_size),
                                  theme=self.pv.themes.DocumentTheme())
        plotter.set_background("white")
        return plotter

    @staticmethod
    def _splats() -> dict:
        """Square points, sized to one spacing by _section_view: they tile the lattice."""
        return {"style": "points", "render_points_as_spheres": False, "point_size": 4.0, "lighting": False}

    @staticmethod
    def _spheres() -> dict:
        return {"style": "points", "render_points_as_spheres": True, "point_size": 4.0, "lighting": False}

    def _legend(self, plotter, categories) -> None:
        """The categories' colours in the column right of PLOT, from its top down."""
        height = min(0.5, 0.055 * len(categories))
        legend = plotter.add_legend(labels=[(label, color) for label, color, *_ in categories], bcolor="white",
                                    border=False, face="rectangle")
        legend.SetPosition(self.PLOT[2] + 0.02, self.PLOT[3] - height)
        legend.SetPosition2(0.96 - self.PLOT[2] - 0.02, height)

    def _bar_args(self, title: str) -> dict:
        left = self.PLOT[2] + 0.05
        return {"title": title + "\n", "vertical": True, "position_x": left, "position_y": self.PLOT[1] + 0.05,
                "width": 0.98 - left, "height": 0.62, "fmt": "%.3g", "n_labels": 5,
                "title_font_size": int(34 * self.font), "label_font_size": int(32 * self.font),
                "color": "black", "unconstrained_font_size": True, "bold": False}

    def _section_view(self, plotter) -> None:
        """Orthographic camera on the section plane that fills PLOT with the frame, and x/z axes."""
        import numpy as np

        f = self.frame
        (x0, x1, nx, fx), (z0, z1, nz, fz) = (_nice_ticks(f.scale * f.lo[a], f.scale * f.hi[a], n)
                                              for a, n in ((0, 9), (2, 9)))
        lo = np.array([max(x0, f.scale * f.lo[0]), max(z0, f.scale * f.lo[2])])
        hi = np.array([min(x1, f.scale * f.hi[0]), min(z1, f.scale * f.hi[2])])
        lo, hi = np.minimum(lo, [x0, z0]), np.maximum(hi, [x1, z1])
        w_px, h_px = self.window_size
        left, bottom, right, top = self.PLOT
        usable = np.array([(right - left) * w_px, (top - bottom) * h_px])
        m_per_px = float(np.max((hi - lo) / usable))
        center = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.0])
        # put the box centre at the centre of PLOT, not of the window
        center[0] -= ((left + right) / 2 - 0.5) * w_px * m_per_px
        center[1] -= ((bottom + top) / 2 - 0.5) * h_px * m_per_px
        self._place_camera(plotter, center, direction=(0.0, 0.0, -1.0), up=(0.0, 1.0, 0.0),
                           parallel_scale=0.5 * h_px * m_per_px)
        self._set_point_size(plotter, f.scale * self.spacing / m_per_px)
        axes = plotter.show_bounds(bounds=(x0, x1, z0, z1, 0.0, 0.0), n_xlabels=nx, n_ylabels=nz,
                                   xtitle=f"x [{f.unit}]", ytitle=f"z [{f.unit}]", show_zaxis=False,
                                   show_zlabels=False, location="front", font_size=int(32 * self.font),
                                   color="black", use_2d=True)
        axes.x_label_format, axes.y_label_format = fx, fz

    def _iso_view(self, plotter, p) -> None:
        """Orthographic isometric camera from (+x, -y, +z), z up, on the (scaled) points p, with axes."""
        import numpy as np

        lo, hi = p.min(axis=0), p.max(axis=0)
        extent = np.maximum(hi - lo, 1e-12)
        targets = np.clip(np.rint(6 * extent / extent.max()), 3, 6).astype(int)  # fewer ticks on short axes
        ticks = [_nice_ticks(a, b, int(n)) for a, b, n in zip(lo, hi, targets)]
        flat = self.dimension == 2
        unit = self.frame.unit
        axes = plotter.show_bounds(bounds=[v for t in ticks for v in t[:2]], n_xlabels=ticks[0][2],
                                   n_ylabels=ticks[1][2], n_zlabels=ticks[2][2], xtitle=f"x [{unit}]",
                                   ytitle="" if flat else f"y [{unit}]", ztitle=f"z [{unit}]",
                                   show_yaxis=not flat, show_ylabels=not flat, location="outer",
                                   font_size=int(34 * self.font), color="black")
        axes.x_label_format, axes.y_label_format, axes.z_label_format = (t[3] for t in ticks)
        box_lo, box_hi = np.array([t[0] for t in ticks]), np.array([t[1] for t in ticks])
        radius = 0.5 * float(np.linalg.norm(box_hi - box_lo))
        center = 0.5 * (box_lo + box_hi)
        (w_px, h_px), (left, bottom, right, top) = self.window_size, self.PLOT
        # the bounding sphere (its projection, 0.85 of it, in practice) fits PLOT both ways
        scale = 0.85 * radius * max(1.0 / (top - bottom), h_px / ((right - left) * w_px))
        m_per_px = 2.0 * scale / h_px
        # isometric in 3D; in 2D a gentler oblique view of the x-z plane
        direction = -np.array([1.0, -1.0, 1.0] if not flat else [0.6, -1.0, 0.5])
        direction /= np.linalg.norm(direction)
        screen_x = np.cross(direction, [0.0, 0.0, 1.0])
        screen_x /= np.linalg.norm(screen_x)
        screen_y = np.cross(screen_x, direction)
        center = (center - ((left + right) / 2 - 0.5) * w_px * m_per_px * screen_x
                  - ((bottom + top) / 2 - 0.5) * h_px * m_per_px * screen_y)  # centre of PLOT
        self._place_camera(plotter, center, direction=tuple(direction), up=(0.0, 0.0, 1.0),
                           parallel_scale=scale)
        self._set_point_size(plotter, self.frame.scale * self.spacing / m_per_px)

    @staticmethod
    def _place_camera(plotter, center, *, direction, up, parallel_scale: float) -> None:
        """Orthographic camera looking along ``direction`` at ``center``."""
        import numpy as np

        camera = plotter.camera
        camera.parallel_projection = True
        camera.parallel_scale = parallel_scale
        camera.focal_point = tuple(center)
        # the distance reset_camera would choose (the axes' label placement depends on it)
        distance = parallel_scale / np.tan(np.radians(15.0))
        camera.position = tuple(np.asarray(center) - distance * np.asarray(direction))
        camera.up = up
        plotter.renderer.ResetCameraClippingRange()

    @staticmethod
    def _set_point_size(plotter, pixels: float) -> None:
        """Point sprites one pixel wider than ``pixels`` (one particle spacing: neighbours overlap, no
        seams), between 2 and 120 pixels."""
        size = min(120.0, max(2.0, math.ceil(pixels) + 1.0))
        for actor in plotter.renderer.actors.values():
            prop = getattr(actor, "prop", None)
            if prop is not None and hasattr(prop, "point_size"):
                prop.point_size = size

    def _where(self, section: bool = True) -> str:
        plane = ", section y = 0" if section and self.dimension == 3 else ""
        return f" at t = {_format_time(self.time)}{plane}"

    def _title(self, plotter, what: str) -> None:
        # corner annotations: VTK scales their font with the window already
        plotter.add_text(what, position="upper_edge", font_size=18, color="black")
        model = ", mirrored about the symmetry plane(s)" if self.mirrored else ""
        plotter.add_text(f"step {self.step}, {self.n_simulated} particles simulated{model}",
                         position="lower_left", font_size=9, color="#555555")

    def _save(self, plotter, png: Path | None):
        try:
            if png is None:
                return plotter.screenshot(return_img=True, window_size=list(self.window_size))
            plotter.screenshot(str(png), window_size=list(self.window_size))
        finally:
            plotter.close()
        return png


def _robust_range(values, low: float | None = None) -> tuple[float, float]:
    """(1st or `low`, 99th) percentile of finite values, widened where flat: colours not washed out by
    a few extreme particles."""
    import numpy as np

    finite = values[np.isfinite(values)]
    if not len(finite):
        return (0.0, 1.0)
    lo = float(np.percentile(finite, 1.0)) if low is None else low
    hi = float(np.percentile(finite, 99.0))
    if not hi > lo:
        hi = lo + max(abs(lo) * 1e-3, 1e-12)
    return lo, hi


def _format_time(t: float) -> str:
    """A simulated time with a readable unit: us below 1 ms, ms below 1 s, else s."""
    if t < 1.0e-3:
        return f"{t * 1e6:.3g} us"
    if t < 1.0:
        return f"{t * 1e3:.3g} ms"
    return f"{t:.3g} s"


def _nice_ticks(lo: float, hi: float, max_ticks: int = 6) -> tuple[float, float, int, str]:
    """Round ``[lo, hi]`` outwards to multiples of a 1-2-2.5-5 step, the one that adds the least with at
    most ``max_ticks`` ticks: (lo, hi, number of ticks, label format)."""
    import math

    if not hi > lo:
        half = max(abs(lo) * 0.05, 1e-3)
        lo, hi = lo - half, hi + half
    exp = math.floor(math.log10((hi - lo) / max(max_ticks - 1, 1)))
    best = None
    for step in (m * 10.0 ** e for e in (exp, exp + 1) for m in (1, 2, 2.5, 5)):
        first, last = math.floor(lo / step + 1e-9), math.ceil(hi / step - 1e-9)
        if last - first + 1 <= max_ticks and (best is None or (last - first) * step < best[0]):
            best = ((last - first) * step, step, first, last)
    _, step, first, last = best
    mantissa_exp = math.floor(math.log10(step) + 1e-9)
    decimals = max(0, -mantissa_exp + (1 if round(step / 10.0 ** mantissa_exp, 6) == 2.5 else 0))
    return first * step, last * step, int(last - first) + 1, f"%.{decimals}f"


_UNITS = {"velocity": "m/s", "pressure": "Pa", "density": "kg/m^3", "material_id": "-", "kind": "-",
          "damage": "-", "failed": "-", "failure_time": "s", "mass": "kg", "smoothing_length": "m", "temperature": "K"}


if __name__ == "__main__":
    sys.exit(_child_main(sys.argv[1:]))
