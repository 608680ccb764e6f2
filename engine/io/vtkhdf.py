"""Particle output as a temporal VTKHDF ``PolyData`` file (format version 2.x).

Each time step is one part holding N particles: the point coordinates, one
``VTK_VERTEX`` cell per particle (so ParaView draws points) and the point arrays.
Empty ``Lines``, ``Polygons`` and ``Strips`` topologies are written for every
step, as VTK's reader requires. Steps are appended to resizable, chunked HDF5
datasets and located through the ``VTKHDF/Steps`` offsets, so the particle
count may change from step to step.

The file is written with ``libver="latest"`` in SWMR mode and flushed after each
step: ``h5py.File(path, "r", swmr=True)`` (as used by :func:`read_step` and
:func:`step_times`) can follow a run that is still writing. Readers that do not
ask for SWMR (ParaView, VTK, ``pyvista.read``) can open the file only once the
writer has closed it.

Layout (one part per step; ``S`` steps, ``P`` points in all)::

    VTKHDF                  attrs Version=[2, 0], Type="PolyData"
      NumberOfPoints        (S,)
      Points                (P, 3) float64
      Vertices/             NumberOfCells (S,), NumberOfConnectivityIds (S,),
                            Offsets (P + S,), Connectivity (P,)
      Lines/ Polygons/ Strips/   the same, with zero cells (Offsets = [0] per step)
      PointData/<name>      (P,) or (P, k)
      CellData/ FieldData/  empty
      Steps                 attr NSteps
        Values (S,), PartOffsets (S,), NumberOfParts (S,), PointOffsets (S,),
        CellOffsets (S, 4), ConnectivityIdOffsets (S, 4), PointDataOffsets/<name> (S,)

Use the ``.vtkhdf`` suffix (:data:`SUFFIX`): ParaView and pyvista pick their
reader by suffix (pyvista reads ``.h5`` as a Fluent file).
"""
from __future__ import annotations

import os
from pathlib import Path
from types import TracebackType
from typing import Self

import h5py
import numpy as np

__all__ = ["SUFFIX", "VTKHDFWriter", "read_step", "step_times"]

SUFFIX = ".vtkhdf"
VERSION = (2, 0)
TOPOLOGIES = ("Vertices", "Lines", "Polygons", "Strips")  # the order of CellOffsets columns

_ROOT = "VTKHDF"
_BULK_CHUNK = 1 << 15  # rows per chunk for per-point datasets
_META_CHUNK = 256  # rows per chunk for per-step datasets


class VTKHDFWriter:
    """Append particle time steps to a VTKHDF ``PolyData`` file.

    Parameters
    ----------
    path
        File to create (an existing file is replaced).
    resume_after_time
        Restart mode: if given and ``path`` exists, keep its steps with
        ``time <= resume_after_time``, drop the later ones and append after them.

    Notes
    -----
    The set of point arrays (names, trailing shapes) is fixed by the first step
    written (or by the resumed file); later steps must provide the same names.
    Values are cast to the dtype stored first (bool is stored as uint8).
    """

    def __init__(self, path: Path, *, resume_after_time: float | None = None):
        self.path = Path(path)
        self._file: h5py.File | None = None
        self._fields: dict[str, tuple[np.dtype, tuple[int, ...]]] | None = None  # set by the first step
        if resume_after_time is not None and self.path.exists():
            self._resume(float(resume_after_time))
        else:
            self._create()

    # -- public -------------------------------------------------------------------------------
    @property
    def n_steps(self) -> int:
        """Number of steps in the file."""
        return int(self._f[_ROOT]["Steps"].attrs["NSteps"])

    def write_step(self, time: float, points: np.ndarray, point_data: dict[str, np.ndarray]) -> None:
        """Append one time step.

        Parameters
        ----------
        time
            Simulation time of the step [s].
        points
            (N, 3) particle positions [m].
        point_data
            Arrays of shape (N,) or (N, k), float or int, keyed by field name.
        """
        pts = np.ascontiguousarray(points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise ValueError(f"points must have shape (N, 3), got {pts.shape}")
        n = pts.shape[0]
        arrays = {name: _as_point_array(name, a, n) for name, a in point_data.items()}
        if self._fields is None:
            self._create_datasets(arrays)
        arrays = self._conform(arrays)

        root = self._f[_ROOT]
        p0 = root["Points"].shape[0]
        _append(root["Points"], pts)
        for name, a in arrays.items():
            _append(root["PointData"][name], a)
        _append(root["NumberOfPoints"], [n])
        ids = np.arange(n, dtype=np.int64)
        cells = {"Vertices": (ids, np.arange(n + 1, dtype=np.int64))}
        starts = {}
        for topo in TOPOLOGIES:
            conn, offsets = cells.get(topo, (np.empty(0, np.int64), np.zeros(1, np.int64)))
            g = root[topo]
            starts[topo] = (_total(g["NumberOfCells"]), g["Connectivity"].shape[0])
            _append(g["Connectivity"], conn)
            _append(g["Offsets"], offsets)
            _append(g["NumberOfCells"], [offsets.size - 1])
            _append(g["NumberOfConnectivityIds"], [conn.size])
        self._f.flush()  # the bulk data is on disk before the steps that point at it

        steps = root["Steps"]
        k = int(steps.attrs["NSteps"])
        _append(steps["Values"], [float(time)])
        _append(steps["PartOffsets"], [root["NumberOfPoints"].shape[0] - 1])
        _append(steps["NumberOfParts"], [1])
        _append(steps["PointOffsets"], [p0])
        _append(steps["CellOffsets"], [[starts[t][0] for t in TOPOLOGIES]])
        _append(steps["ConnectivityIdOffsets"], [[starts[t][1] for t in TOPOLOGIES]])
        for name in arrays:
            _append(steps["PointDataOffsets"][name], [p0])
        steps.attrs.modify("NSteps", np.int64(k + 1))  # last: a reader sees the step whole or not at all
        self._f.flush()

    def close(self) -> None:
        """Flush and close the file (idempotent)."""
        if self._file is not None:
            self._file.close()
            self._file = None

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    # -- file setup ---------------------------------------------------------------------------
    @property
    def _f(self) -> h5py.File:
        if self._file is None:
            raise ValueError(f"VTKHDFWriter for {self.path} is closed")
        return self._file

    def _create(self) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        f = self._file = h5py.File(self.path, "w", libver="latest")
        root = f.create_group(_ROOT)
        root.attrs["Version"] = np.array(VERSION, dtype=np.int64)
        root.attrs["Type"] = np.bytes_(b"PolyData")  # fixed-length ASCII, as VTK writes it
        for name in ("PointData", "CellData", "FieldData"):
            root.create_group(name)
        _new(root, "NumberOfPoints", np.int64)
        _new(root, "Points", np.float64, (3,), bulk=True)
        for topo in TOPOLOGIES:
            g = root.create_group(topo)
            _new(g, "NumberOfCells", np.int64)
            _new(g, "NumberOfConnectivityIds", np.int64)
            _new(g, "Offsets", np.int64, bulk=topo == "Vertices")  # other topologies: one 0 per step
            _new(g, "Connectivity", np.int64, bulk=topo == "Vertices")
        steps = root.create_group("Steps")
        steps.attrs["NSteps"] = np.int64(0)
        _new(steps, "Values", np.float64)
        for name in ("PartOffsets", "NumberOfParts", "PointOffsets"):
            _new(steps, name, np.int64)
        _new(steps, "CellOffsets", np.int64, (len(TOPOLOGIES),))
        _new(steps, "ConnectivityIdOffsets", np.int64, (len(TOPOLOGIES),))
        for name in ("PointDataOffsets", "CellDataOffsets", "FieldDataOffsets"):
            steps.create_group(name)
        f.flush()

    def _create_datasets(self, arrays: dict[str, np.ndarray]) -> None:
        """Create the point-array datasets on the first step, then enter SWMR mode."""
        root = self._f[_ROOT]
        self._fields = {}
        for name, a in arrays.items():
            _new(root["PointData"], name, a.dtype, a.shape[1:], bulk=True)
            _new(root["Steps"]["PointDataOffsets"], name, np.int64)
            self._fields[name] = (a.dtype, a.shape[1:])
        self._start_swmr()

    def _start_swmr(self) -> None:
        self._f.flush()
        self._f.swmr_mode = True

    def _conform(self, arrays: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Check the arrays against the stored fields and cast them to the stored dtypes."""
        assert self._fields is not None
        if set(arrays) != set(self._fields):
            missing, extra = set(self._fields) - set(arrays), set(arrays) - set(self._fields)
            raise ValueError(f"point_data must keep the fields of the first step: missing {sorted(missing)}, "
                             f"unexpected {sorted(extra)}")
        out = {}
        for name, (dtype, tail) in self._fields.items():
            a = arrays[name]
            if a.shape[1:] != tail:
                want = "(N" + "".join(f", {d}" for d in tail) + ")"
                raise ValueError(f"point array {name!r}: shape {a.shape} does not match {want} of earlier steps")
            if dtype.kind in "iu" and a.dtype.kind == "f":
                raise ValueError(f"point array {name!r}: cannot store {a.dtype} values as {dtype}")
            out[name] = a.astype(dtype, copy=False)
        return out

    def _resume(self, after_time: float) -> None:
        """Open an existing file and drop the steps later than ``after_time``."""
        try:
            f = h5py.File(self.path, "r+", libver="latest")
        except OSError:  # e.g. consistency flags left by a writer that crashed in SWMR mode
            _rewrite_clean(self.path)
            f = h5py.File(self.path, "r+", libver="latest")
        self._file = f
        if _ROOT not in f or "Steps" not in f[_ROOT]:
            self.close()
            raise ValueError(f"cannot resume {self.path}: not a temporal VTKHDF file")
        root = f[_ROOT]
        keep = _steps_to_keep(root, after_time)
        if keep == 0:
            self.close()
            self._create()
            return
        _truncate(root, keep)
        self._fields = {name: (ds.dtype, ds.shape[1:]) for name, ds in root["PointData"].items()}
        self._start_swmr()


# -- reading ----------------------------------------------------------------------------------
def step_times(path: Path) -> np.ndarray:
    """Times [s] of the steps in a VTKHDF file (works on a file still being written)."""
    with _open_read(path) as f:
        steps = f[_ROOT]["Steps"]
        n = _n_steps(steps)
        return np.asarray(steps["Values"][:n], dtype=np.float64)


def read_step(path: Path, index: int = -1) -> tuple[float, np.ndarray, dict[str, np.ndarray]]:
    """Read one step of a VTKHDF particle file.

    Parameters
    ----------
    path
        File written by :class:`VTKHDFWriter` (may still be open for writing).
    index
        Step index; negative values count from the last step.

    Returns
    -------
    time, points, point_data
        The step time [s], the (N, 3) positions [m] and the point arrays by name.
    """
    with _open_read(path) as f:
        root = f[_ROOT]
        steps = root["Steps"]
        n = _n_steps(steps)
        if not -n <= index < n:
            raise IndexError(f"step {index} out of range: {path} has {n} steps")
        i = index % n
        part = int(steps["PartOffsets"][i])
        n_parts = int(steps["NumberOfParts"][i]) if "NumberOfParts" in steps else 1
        n_points = int(np.sum(root["NumberOfPoints"][part:part + n_parts]))
        p0 = int(steps["PointOffsets"][i])
        points = root["Points"][p0:p0 + n_points]
        data = {}
        for name, ds in root["PointData"].items():
            offsets = steps["PointDataOffsets"]
            o = int(offsets[name][i]) if name in offsets else p0
            data[name] = ds[o:o + n_points]
        return float(steps["Values"][i]), points, data


# -- helpers ----------------------------------------------------------------------------------
def _open_read(path: Path) -> h5py.File:
    return h5py.File(path, "r", libver="latest", swmr=True)


def _n_steps(steps: h5py.Group) -> int:
    """NSteps, bounded by the datasets' lengths (a live writer updates NSteps last)."""
    return min(int(steps.attrs["NSteps"]), steps["Values"].shape[0], steps["PointOffsets"].shape[0])


def _as_point_array(name: str, values: np.ndarray, n: int) -> np.ndarray:
    if not name or "/" in name or "." in name:
        raise ValueError(f"invalid point array name {name!r} (VTKHDF names cannot contain '/' or '.')")
    a = np.asarray(values)
    if a.dtype == np.bool_:
        a = a.astype(np.uint8)
    elif a.dtype == np.float16:
        a = a.astype(np.float32)
    if a.dtype.kind not in "iuf":
        raise ValueError(f"point array {name!r}: dtype {a.dtype} is not a float or integer type")
    if a.ndim not in (1, 2) or a.shape[0] != n:
        raise ValueError(f"point array {name!r}: shape {a.shape} is not ({n},) or ({n}, k)")
    return np.ascontiguousarray(a)


def _new(group: h5py.Group, name: str, dtype, tail: tuple[int, ...] = (), *, bulk: bool = False) -> h5py.Dataset:
    """An empty dataset growable along its first axis."""
    rows = _BULK_CHUNK if bulk else _META_CHUNK
    rows = max(1, rows // max(1, int(np.prod(tail, dtype=np.int64))))
    return group.create_dataset(name, shape=(0, *tail), maxshape=(None, *tail), chunks=(rows, *tail),
                                dtype=dtype)


def _append(ds: h5py.Dataset, values) -> None:
    a = np.asarray(values, dtype=ds.dtype)
    if a.shape[0] == 0:
        return
    n = ds.shape[0]
    ds.resize(n + a.shape[0], axis=0)
    ds[n:] = a


def _total(ds: h5py.Dataset) -> int:
    return int(np.sum(ds[()], dtype=np.int64)) if ds.shape[0] else 0


def _steps_to_keep(root: h5py.Group, after_time: float) -> int:
    """Length of the leading run of steps with time <= after_time."""
    times = root["Steps"]["Values"][:_n_steps(root["Steps"])]
    later = np.flatnonzero(times > after_time)
    return int(later[0]) if later.size else int(times.size)


def _kept_lengths(root: h5py.Group, keep: int) -> dict[str, int]:
    """First-axis length of every growable dataset once only ``keep`` steps remain."""
    steps = root["Steps"]
    if keep:
        parts = int(steps["PartOffsets"][keep - 1]) + int(steps["NumberOfParts"][keep - 1])
    else:
        parts = 0
    n_points = int(np.sum(root["NumberOfPoints"][:parts], dtype=np.int64))
    lengths = {"NumberOfPoints": parts, "Points": n_points}
    for name in root["PointData"]:
        lengths[f"PointData/{name}"] = n_points
    for topo in TOPOLOGIES:
        g = root[topo]
        n_cells = int(np.sum(g["NumberOfCells"][:parts], dtype=np.int64))
        lengths[f"{topo}/NumberOfCells"] = parts
        lengths[f"{topo}/NumberOfConnectivityIds"] = parts
        lengths[f"{topo}/Offsets"] = n_cells + parts
        lengths[f"{topo}/Connectivity"] = int(np.sum(g["NumberOfConnectivityIds"][:parts], dtype=np.int64))

    def per_step(name: str, obj) -> None:
        if isinstance(obj, h5py.Dataset):
            lengths[f"Steps/{name}"] = keep

    steps.visititems(per_step)
    return lengths


def _truncate(root: h5py.Group, keep: int) -> None:
    for name, length in _kept_lengths(root, keep).items():
        ds = root[name]
        if ds.shape[0] > length:
            ds.resize(length, axis=0)
    root["Steps"].attrs.modify("NSteps", np.int64(keep))
    root.file.flush()


def _rewrite_clean(path: Path) -> None:
    """Replace a file that cannot be opened for writing by a clean copy of its steps.

    A writer that dies in SWMR mode leaves the file marked as open; it still opens
    in SWMR read mode, so its content is copied into a new file that then replaces
    it (atomically, via a temporary file in the same folder).
    """
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with _open_read(path) as src, h5py.File(tmp, "w", libver="latest") as dst:
            keep = _n_steps(src[_ROOT]["Steps"])
            lengths = _kept_lengths(src[_ROOT], keep)

            def copy(name: str, obj) -> None:
                if isinstance(obj, h5py.Group):
                    dst.require_group(f"{_ROOT}/{name}").attrs.update(obj.attrs)
                    return
                n = lengths.get(name, obj.shape[0])
                dst.create_dataset(f"{_ROOT}/{name}", data=obj[:n], maxshape=obj.maxshape, chunks=obj.chunks)

            dst.require_group(_ROOT).attrs.update(src[_ROOT].attrs)
            src[_ROOT].visititems(copy)
            dst[_ROOT]["Steps"].attrs["NSteps"] = np.int64(keep)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
