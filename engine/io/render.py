"""Off-screen PNG images of a VTKHDF particle result.

This is the only module of the project that imports pyvista, and it does so only
in a child process (``python -m engine.io.render``): without a working OpenGL
stack VTK kills its process (segfault) instead of raising, so the parent turns a
dead or failing child into a :class:`RenderError`. Headless machines need EGL and
Mesa (Debian: ``libegl1 libegl-mesa0 libgl1-mesa-dri``; see ``.ci/setup-system``).

Images (window 1200 x 900, white background, lengths in metres):

* ``cross_section.png`` - the vertical x-z plane through the axis (y = 0), seen
  along +y, coloured by ``material_id``, failed particles (``failed == 1``) in red;
* ``view_3d.png`` - isometric view of all particles coloured by ``color_by``;
* ``velocity.png`` - the cross-section coloured by the velocity magnitude
  (only when the result has a ``velocity`` array);
* ``failure_map.png`` - how the crater grew: the particles of every material that
  has a failed particle, drawn at their INITIAL positions (section y0 = 0), failed
  ones coloured by failure time [us], intact ones in grey (only when the result has
  ``failed``, ``failure_time`` and ``initial_position`` and something failed).
"""
from __future__ import annotations

import functools
import json
import os
import re
import signal
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

from engine.particles.fields import WALL

__all__ = ["RenderError", "render_images", "rendering_available"]

GL_PACKAGES = ("libegl1", "libegl-mesa0", "libgl1-mesa-dri")
WINDOW_SIZE = (1200, 900)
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
WALL_COLOR = "#d9d9d9"



class RenderError(RuntimeError):
    """Images could not be rendered (no off-screen OpenGL, bad input, child failure)."""


# == parent side (no pyvista, no VTK) ===========================================================
def render_images(result_h5: Path, images_dir: Path, *, dimension: int, step: int = -1,
                  color_by: str = "material_id", material_names: Sequence[str] = ()) -> list[Path]:
    """Render PNG images of one step of a result file.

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

    Returns
    -------
    list of Path
        The images written: ``cross_section.png``, ``view_3d.png``, ``velocity.png``
        when the result has a ``velocity`` array, ``failure_map.png`` when it records
        failures (see the module docstring).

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
               "material_names": [str(name) for name in material_names]}
    reply = _run_child(["render", json.dumps(request)], timeout=RENDER_TIMEOUT_S)
    return [Path(p) for p in reply["images"]]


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
    from engine.io.vtkhdf import read_step, step_times

    path, out = Path(req["result"]), Path(req["images_dir"])
    n_steps = len(step_times(path))
    time, points, data = read_step(path, req["step"])
    if len(points) == 0:
        raise ValueError(f"step {req['step']} of {path} has no particles")
    color_by = req["color_by"]
    if color_by not in data:
        raise ValueError(f"no point array {color_by!r} in {path} (has: {', '.join(sorted(data))})")
    scene = _Scene(points=points, data=data, time=time, step=req["step"] % n_steps,
                   dimension=req["dimension"], window_size=tuple(req["window_size"]),
                   spacing=_typical_spacing(points), material_names=tuple(req.get("material_names", ())))
    images = [scene.cross_section(out / "cross_section.png"),
              scene.view_3d(out / "view_3d.png", color_by)]
    if "velocity" in data:
        images.append(scene.velocity(out / "velocity.png"))
    if scene.has_failure_history():
        images.append(scene.failure_map(out / "failure_map.png"))
    return images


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


class _Scene:
    """One step's particles and the plot settings shared by the images.

    Cross-sections are drawn in screen coordinates (x, z, -y): the section plane
    becomes the x-y plane of a 2D-style plot seen from -y, so x points right and z up.
    """

    LEGEND_WIDTH = 0.2  # fraction of the window kept free for the legend / scalar bar

    def __init__(self, *, points, data, time, step, dimension, window_size, spacing, material_names=()):
        import numpy as np

        self.pv = _pyvista()
        self.points, self.data, self.time, self.step = points, data, time, step
        self.dimension, self.window_size, self.spacing = dimension, window_size, spacing
        self.material_names = material_names
        if dimension == 2:
            self.section = np.ones(len(points), dtype=bool)
        else:  # a slab 1.5 spacings thick around the y = 0 plane
            self.section = np.abs(points[:, 1]) < 0.75 * spacing
        if not self.section.any():
            raise ValueError("no particles near the plane y = 0 for the cross-section")

    # -- the three images -----------------------------------------------------------------------
    def cross_section(self, png: Path) -> Path:
        """Particles of the x-z section coloured by material, failed ones in red."""
        plotter = self._plotter()
        categories = self._categories(self.section, with_failed=True)
        for label, color, mask, lift in categories:
            plotter.add_mesh(self._section_cloud(mask, lift=lift), color=color, **self._point_style())
        self._legend(plotter, categories)
        self._section_view(plotter)
        self._title(plotter, "Cross-section y = 0: material")
        return self._save(plotter, png)

    def view_3d(self, png: Path, color_by: str) -> Path:
        """Isometric view of all particles coloured by ``color_by``."""
        import numpy as np

        plotter = self._plotter()
        everything = np.ones(len(self.points), dtype=bool)
        if self._is_categorical(color_by):
            categories = self._categories(everything, with_failed=color_by == "material_id", key=color_by)
            for label, color, mask, _ in categories:
                plotter.add_mesh(self.pv.PolyData(self.points[mask]), color=color, **self._point_style())
            self._legend(plotter, categories)
        else:
            values, title = self._scalar(color_by)
            cloud = self.pv.PolyData(self.points)
            cloud[title] = values
            plotter.add_mesh(cloud, scalars=title, cmap="viridis", scalar_bar_args=self._bar_args(title),
                             **self._point_style())
        self._iso_view(plotter)
        self._title(plotter, "Particles coloured by " + ("material" if color_by == "material_id" else color_by))
        return self._save(plotter, png)

    def velocity(self, png: Path) -> Path:
        """The x-z section coloured by the velocity magnitude."""
        plotter = self._plotter()
        values, title = self._scalar("velocity")
        cloud = self._section_cloud(self.section)
        cloud[title] = values[self.section]
        plotter.add_mesh(cloud, scalars=title, cmap="turbo", scalar_bar_args=self._bar_args(title),
                         **self._point_style())
        self._section_view(plotter)
        self._title(plotter, "Cross-section y = 0: velocity magnitude")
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
        shown = np.isin(material, np.unique(material[failed])) & near_plane
        if "kind" in self.data:
            shown &= self._column("kind") != WALL
        plotter = self._plotter()
        section = np.column_stack([start[:, 0], start[:, 2], -start[:, 1]])
        intact = shown & ~failed
        if intact.any():
            plotter.add_mesh(self.pv.PolyData(section[intact]), color=WALL_COLOR, **self._point_style())
        title = "failure time [us]"
        cloud = self.pv.PolyData(section[shown & failed] + [0.0, 0.0, 0.5 * self.spacing])
        cloud[title] = 1.0e6 * np.asarray(self.data["failure_time"], dtype=np.float64)[shown & failed]
        plotter.add_mesh(cloud, scalars=title, cmap="viridis", scalar_bar_args=self._bar_args(title),
                         **self._point_style())
        self._section_view(plotter, start[shown])
        self._title(plotter, "Failure time at initial positions (grey: intact)")
        return self._save(plotter, png)

    # -- data -----------------------------------------------------------------------------------
    def _column(self, name: str):
        """First component of a point array."""
        import numpy as np

        return np.asarray(self.data[name]).reshape(len(self.points), -1)[:, 0]

    def _section_cloud(self, mask, *, lift: float = 0.0):
        """The masked particles in section coordinates, ``lift`` spacings towards the viewer."""
        import numpy as np

        p = self.points[mask]
        return self.pv.PolyData(np.column_stack([p[:, 0], p[:, 2], -p[:, 1] + lift * self.spacing]))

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
            for i, v in enumerate(np.unique(values[mask & ~wall])):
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
            values, name = np.linalg.norm(values, axis=1), f"{name} magnitude"
        return values, f"{name} [{unit}]"

    # -- plot pieces ----------------------------------------------------------------------------
    def _plotter(self):
        plotter = self.pv.Plotter(off_screen=True, window_size=list(self.window_size),
                                  theme=self.pv.themes.DocumentTheme())
        plotter.set_background("white")
        return plotter

    @staticmethod
    def _point_style() -> dict:
        return {"style": "points", "render_points_as_spheres": True, "point_size": 4.0, "lighting": False}

    def _legend(self, plotter, categories) -> None:
        rows = len(categories)
        plotter.add_legend(labels=[(label, color) for label, color, *_ in categories], bcolor="white",
                           border=True, face="circle", loc="upper right",
                           size=(self.LEGEND_WIDTH - 0.03, min(0.6, 0.045 * rows + 0.02)))

    def _bar_args(self, title: str) -> dict:
        return {"title": title, "vertical": True, "position_x": 0.86, "position_y": 0.2, "width": 0.05,
                "height": 0.6, "fmt": "%.3g", "title_font_size": 18, "label_font_size": 16, "color": "black"}

    def _section_view(self, plotter, p=None) -> None:
        """Orthographic camera on the section plane fitted to points ``p`` (default: the section's
        particles) with nice axis bounds and x/z axes."""
        import numpy as np

        p = self.points[self.section] if p is None else p
        (x0, x1, nx, fx), (z0, z1, nz, fz) = _nice_ticks(p[:, 0].min(), p[:, 0].max()), _nice_ticks(
            p[:, 2].min(), p[:, 2].max())
        pad = 0.5 * self.spacing
        lo = np.minimum([x0, z0], [p[:, 0].min() - pad, p[:, 2].min() - pad])
        hi = np.maximum([x1, z1], [p[:, 0].max() + pad, p[:, 2].max() + pad])
        w_px, h_px = self.window_size
        usable = np.array([(1.0 - self.LEGEND_WIDTH - 0.12) * w_px, 0.78 * h_px])  # axes, title, legend
        m_per_px = float(np.max((hi - lo) / usable))
        center = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.0])
        # move the data left of the legend and up from the x-axis labels
        center[0] += (self.LEGEND_WIDTH / 2 - 0.04) * w_px * m_per_px
        center[1] -= 0.03 * h_px * m_per_px
        self._place_camera(plotter, center, direction=(0.0, 0.0, -1.0), up=(0.0, 1.0, 0.0),
                           parallel_scale=0.5 * h_px * m_per_px)
        self._set_point_size(plotter, m_per_px)
        axes = plotter.show_bounds(bounds=(x0, x1, z0, z1, 0.0, 0.0), n_xlabels=nx, n_ylabels=nz,
                                   xtitle="x [m]", ytitle="z [m]", show_zaxis=False, show_zlabels=False,
                                   location="front", font_size=16, color="black", use_2d=True)
        axes.x_label_format, axes.y_label_format = fx, fz

    def _iso_view(self, plotter) -> None:
        """Orthographic isometric camera from (+x, -y, +z), z up, with axes."""
        import numpy as np

        lo, hi = self.points.min(axis=0), self.points.max(axis=0)
        extent = np.maximum(hi - lo, 1e-12)
        targets = np.clip(np.rint(6 * extent / extent.max()), 3, 6).astype(int)  # fewer ticks on short axes
        ticks = [_nice_ticks(a, b, int(n)) for a, b, n in zip(lo, hi, targets)]
        flat = self.dimension == 2
        axes = plotter.show_bounds(bounds=[v for t in ticks for v in t[:2]], n_xlabels=ticks[0][2],
                                   n_ylabels=ticks[1][2], n_zlabels=ticks[2][2], xtitle="x [m]",
                                   ytitle="" if flat else "y [m]", ztitle="z [m]", show_yaxis=not flat,
                                   show_ylabels=not flat, location="outer", font_size=14, color="black")
        axes.x_label_format, axes.y_label_format, axes.z_label_format = (t[3] for t in ticks)
        box_lo, box_hi = np.array([t[0] for t in ticks]), np.array([t[1] for t in ticks])
        radius = 0.5 * float(np.linalg.norm(box_hi - box_lo))
        center = 0.5 * (box_lo + box_hi)
        center[0] += 0.06 * radius  # leave the right edge to the legend / scalar bar
        center[2] += 0.05 * radius  # and the top to the title
        scale = 1.15 * radius * max(1.0, self.window_size[1] / ((1 - self.LEGEND_WIDTH) * self.window_size[0]))
        # isometric in 3D; in 2D a gentler oblique view of the x-z plane
        direction = -np.array([1.0, -1.0, 1.0] if not flat else [0.6, -1.0, 0.5])
        direction /= np.linalg.norm(direction)
        self._place_camera(plotter, center, direction=tuple(direction), up=(0.0, 0.0, 1.0),
                           parallel_scale=scale)
        self._set_point_size(plotter, 2.0 * scale / self.window_size[1])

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

    def _set_point_size(self, plotter, m_per_px: float) -> None:
        """One particle spacing across, between 2 and 30 pixels."""
        size = min(30.0, max(2.0, self.spacing / m_per_px))
        for actor in plotter.renderer.actors.values():
            prop = getattr(actor, "prop", None)
            if prop is not None and hasattr(prop, "point_size"):
                prop.point_size = size

    def _title(self, plotter, what: str) -> None:
        plotter.add_text(f"{what}    t = {self.time:.4g} s  (step {self.step}, {len(self.points)} particles)",
                         position="upper_edge", font_size=12, color="black")

    def _save(self, plotter, png: Path) -> Path:
        try:
            plotter.screenshot(str(png), window_size=list(self.window_size))
        finally:
            plotter.close()
        return png


def _nice_ticks(lo: float, hi: float, target: int = 6) -> tuple[float, float, int, str]:
    """Round ``[lo, hi]`` outwards to multiples of a 1-2-5 step: (lo, hi, number of ticks, format)."""
    import math

    if not hi > lo:
        half = max(abs(lo) * 0.05, 1e-3)
        lo, hi = lo - half, hi + half
    raw = (hi - lo) / (target - 1)
    exp = math.floor(math.log10(raw))
    step = min((m * 10.0 ** exp for m in (1, 2, 2.5, 5, 10) if m * 10.0 ** exp >= raw), default=10 * 10.0 ** exp)
    first, last = math.floor(lo / step + 1e-9), math.ceil(hi / step - 1e-9)
    decimals = max(0, -math.floor(math.log10(step) + 1e-9) + (1 if step / 10.0 ** math.floor(
        math.log10(step) + 1e-9) == 2.5 else 0))
    return first * step, last * step, int(last - first) + 1, f"%.{decimals}f"


_UNITS = {"velocity": "m/s", "pressure": "Pa", "density": "kg/m^3", "material_id": "-", "kind": "-",
          "damage": "-", "failed": "-", "failure_time": "s", "mass": "kg", "smoothing_length": "m", "temperature": "K"}


if __name__ == "__main__":
    sys.exit(_child_main(sys.argv[1:]))
