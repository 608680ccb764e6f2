"""VTKHDF particle output: VTK/pyvista see every step; h5py read-back, restart and SWMR reading."""
from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import h5py
import numpy as np
import pytest

from engine.io.vtkhdf import VTKHDFWriter, read_step, step_times

TIMES = (0.0, 1.0e-4, 2.5e-4)
COUNTS = (5, 9, 4)  # particles per step: the count changes between steps
ROOT = Path(__file__).resolve().parents[2]


def make_step(i: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Deterministic particles of step i."""
    n = COUNTS[i]
    rng = np.random.default_rng(i)
    points = rng.random((n, 3))
    data = {
        "velocity": rng.normal(size=(n, 3)),
        "pressure": np.linspace(0.0, 1.0e6, n) + i,
        "density": np.full(n, 1000.0 + i, dtype=np.float32),
        "material_id": (np.arange(n) % 3).astype(np.int32),
        "kind": np.full(n, i, dtype=np.int8),
        "failed": np.arange(n) % 2 == 0,
    }
    return points, data


def write_steps(path: Path, indices=range(3), writer: VTKHDFWriter | None = None) -> None:
    w = writer or VTKHDFWriter(path)
    for i in indices:
        points, data = make_step(i)
        w.write_step(TIMES[i], points, data)
    if writer is None:
        w.close()


def assert_step_equal(points, data, i: int) -> None:
    want_points, want_data = make_step(i)
    np.testing.assert_array_equal(points, want_points)
    assert set(data) == set(want_data)
    for name, want in want_data.items():
        np.testing.assert_array_equal(np.asarray(data[name]), want.astype(np.asarray(data[name]).dtype),
                                      err_msg=name)


@pytest.fixture
def result(tmp_path: Path) -> Path:
    path = tmp_path / "result.vtkhdf"
    write_steps(path)
    return path


def pyvista_steps(path: Path) -> list[tuple[float, object]]:
    """(time, mesh) of every step as VTK's reader (through pyvista) presents them to ParaView."""
    import pyvista as pv
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP

    reader = pv.get_reader(str(path))
    vtk_reader = reader.reader
    vtk_reader.UpdateInformation()
    times = vtk_reader.GetOutputInformation(0).Get(SDDP.TIME_STEPS())
    assert vtk_reader.GetNumberOfSteps() == len(times)
    out = []
    for t in times:
        vtk_reader.UpdateTimeStep(t)
        out.append((t, pv.wrap(vtk_reader.GetOutputDataObject(0)).copy()))
    return out


def test_pyvista_sees_every_step(result: Path):
    import pyvista as pv

    steps = pyvista_steps(result)
    assert len(steps) == 3
    for i, (t, mesh) in enumerate(steps):
        assert t == pytest.approx(TIMES[i])
        assert isinstance(mesh, pv.PolyData)
        n = COUNTS[i]
        assert mesh.n_points == n
        assert mesh.n_verts == n and mesh.n_lines == 0 and mesh.GetNumberOfPolys() == 0 and mesh.n_strips == 0
        np.testing.assert_array_equal(mesh.verts.reshape(-1, 2), np.c_[np.ones(n, int), np.arange(n)])
        points, data = make_step(i)
        np.testing.assert_array_equal(mesh.points, points)
        for name, want in data.items():
            np.testing.assert_array_equal(mesh.point_data[name], want.astype(mesh.point_data[name].dtype),
                                          err_msg=name)
        assert mesh.point_data["velocity"].shape == (n, 3)

    # pyvista.read opens the file (the first step), and SetStep walks the steps too
    first = pv.read(result)
    assert first.n_points == COUNTS[0]
    reader = pv.get_reader(str(result))
    for i in range(3):
        reader.reader.SetStep(i)
        assert reader.read().n_points == COUNTS[i]


def test_read_step_and_step_times_round_trip(result: Path):
    np.testing.assert_array_equal(step_times(result), TIMES)
    for i in range(3):
        time, points, data = read_step(result, i)
        assert time == TIMES[i]
        assert_step_equal(points, data, i)
    time, points, data = read_step(result)  # default: the last step
    assert time == TIMES[-1] and len(points) == COUNTS[-1]
    assert read_step(result, -3)[0] == TIMES[0]
    assert data["material_id"].dtype == np.int32 and data["density"].dtype == np.float32
    assert data["failed"].dtype == np.uint8
    with pytest.raises(IndexError):
        read_step(result, 3)


def test_layout_follows_the_spec(result: Path):
    with h5py.File(result, "r") as f:
        root = f["VTKHDF"]
        assert root.attrs["Version"][0] == 2
        assert root.attrs["Type"] == b"PolyData"
        steps = root["Steps"]
        assert steps.attrs["NSteps"] == 3
        np.testing.assert_array_equal(steps["PartOffsets"][()], [0, 1, 2])
        np.testing.assert_array_equal(steps["NumberOfParts"][()], [1, 1, 1])
        starts = np.cumsum((0,) + COUNTS[:-1])
        np.testing.assert_array_equal(steps["PointOffsets"][()], starts)
        np.testing.assert_array_equal(steps["CellOffsets"][()], np.c_[starts, np.zeros((3, 3), int)])
        np.testing.assert_array_equal(steps["ConnectivityIdOffsets"][()], np.c_[starts, np.zeros((3, 3), int)])
        for name in ("velocity", "pressure", "material_id"):
            np.testing.assert_array_equal(steps["PointDataOffsets"][name][()], starts)
        np.testing.assert_array_equal(root["NumberOfPoints"][()], COUNTS)
        np.testing.assert_array_equal(root["Vertices/NumberOfCells"][()], COUNTS)
        assert root["Vertices/Offsets"].shape == (sum(COUNTS) + 3,)
        for topo in ("Lines", "Polygons", "Strips"):
            np.testing.assert_array_equal(root[topo]["NumberOfCells"][()], [0, 0, 0])
            np.testing.assert_array_equal(root[topo]["NumberOfConnectivityIds"][()], [0, 0, 0])
            np.testing.assert_array_equal(root[topo]["Offsets"][()], [0, 0, 0])
            assert root[topo]["Connectivity"].shape == (0,)


def test_resume_drops_later_steps(result: Path):
    with VTKHDFWriter(result, resume_after_time=TIMES[1]) as w:
        np.testing.assert_array_equal(step_times(result), TIMES[:2])
        points, data = make_step(2)
        w.write_step(1.5e-4, points[:3], {k: v[:3] for k, v in data.items()})
    np.testing.assert_array_equal(step_times(result), [TIMES[0], TIMES[1], 1.5e-4])
    for i in range(2):
        assert_step_equal(*read_step(result, i)[1:], i)
    assert len(read_step(result, 2)[1]) == 3
    assert [mesh.n_points for _, mesh in pyvista_steps(result)] == [COUNTS[0], COUNTS[1], 3]


def test_resume_keeps_everything_up_to_the_time_and_handles_missing_files(tmp_path: Path, result: Path):
    with VTKHDFWriter(result, resume_after_time=1.0):
        pass
    np.testing.assert_array_equal(step_times(result), TIMES)
    with VTKHDFWriter(result, resume_after_time=-1.0) as w:  # nothing kept: a fresh file
        write_steps(result, [1], writer=w)
    np.testing.assert_array_equal(step_times(result), [TIMES[1]])
    fresh = tmp_path / "new" / "fresh.vtkhdf"
    with VTKHDFWriter(fresh, resume_after_time=5.0) as w:
        write_steps(fresh, [0], writer=w)
    assert len(step_times(fresh)) == 1


def test_resume_after_a_crash_in_swmr_mode(tmp_path: Path):
    """A writer killed mid-run leaves the file flagged as open; restart still works."""
    path = tmp_path / "crashed.vtkhdf"
    script = textwrap.dedent(f"""
        import os, sys
        sys.path.insert(0, {str(ROOT)!r}); sys.path.insert(0, {str(Path(__file__).parent)!r})
        from test_vtkhdf import write_steps
        from engine.io.vtkhdf import VTKHDFWriter
        w = VTKHDFWriter({str(path)!r})
        write_steps(None, range(3), writer=w)
        os.kill(os.getpid(), 9)
    """)
    subprocess.run([sys.executable, "-c", script], check=False, timeout=120)
    with pytest.raises(OSError):
        h5py.File(path, "r+").close()
    assert len(step_times(path)) == 3  # SWMR readers can still read it
    with VTKHDFWriter(path, resume_after_time=TIMES[0]) as w:
        write_steps(path, [2], writer=w)
    np.testing.assert_array_equal(step_times(path), [TIMES[0], TIMES[2]])
    assert_step_equal(*read_step(path, 1)[1:], 2)
    assert [mesh.n_points for _, mesh in pyvista_steps(path)] == [COUNTS[0], COUNTS[2]]


READER = textwrap.dedent("""
    import sys, json, h5py
    from engine.io.vtkhdf import read_step, step_times
    path = sys.argv[1]
    with h5py.File(path, "r", libver="latest", swmr=True) as f:
        n_steps = int(f["VTKHDF/Steps"].attrs["NSteps"])
    time, points, data = read_step(path)
    print(json.dumps({"n_steps": n_steps, "times": step_times(path).tolist(), "last_time": time,
                      "last_n": len(points), "last_kind": data["kind"].tolist()}))
""")


def swmr_read(path: Path) -> dict:
    import json

    proc = subprocess.run([sys.executable, "-c", READER, str(path)], check=False, capture_output=True,
                          text=True, timeout=120, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_swmr_reader_follows_a_running_writer(tmp_path: Path):
    path = tmp_path / "live.vtkhdf"
    with VTKHDFWriter(path) as w:
        write_steps(path, range(2), writer=w)
        seen = swmr_read(path)
        assert seen["n_steps"] == 2 and seen["times"] == list(TIMES[:2])
        assert seen["last_n"] == COUNTS[1] and seen["last_kind"] == [1] * COUNTS[1]
        # the same process can read too (e.g. metrics during a run)
        np.testing.assert_array_equal(step_times(path), TIMES[:2])

        write_steps(path, [2], writer=w)
        seen = swmr_read(path)
        assert seen["n_steps"] == 3 and seen["last_time"] == TIMES[2] and seen["last_n"] == COUNTS[2]
    assert [mesh.n_points for _, mesh in pyvista_steps(path)] == list(COUNTS)


def test_point_arrays_are_checked(tmp_path: Path):
    with VTKHDFWriter(tmp_path / "x.vtkhdf") as w:
        with pytest.raises(ValueError, match="shape"):
            w.write_step(0.0, np.zeros((3, 2)), {})
        with pytest.raises(ValueError, match="name"):
            w.write_step(0.0, np.zeros((3, 3)), {"a.b": np.zeros(3)})
        w.write_step(0.0, np.zeros((3, 3)), {"p": np.zeros(3), "id": np.zeros(3, dtype=np.int64)})
        with pytest.raises(ValueError, match="missing"):
            w.write_step(1.0, np.zeros((2, 3)), {"p": np.zeros(2)})
        with pytest.raises(ValueError, match="cannot store"):
            w.write_step(1.0, np.zeros((2, 3)), {"p": np.zeros(2), "id": np.full(2, 0.5)})
        with pytest.raises(ValueError, match=r"\(2,\)"):
            w.write_step(1.0, np.zeros((2, 3)), {"p": np.zeros(5), "id": np.zeros(2, dtype=np.int64)})
        w.write_step(1.0, np.zeros((2, 3)), {"p": np.arange(2), "id": np.arange(2)})  # int into float is fine
    assert len(step_times(tmp_path / "x.vtkhdf")) == 2


def test_steps_without_point_arrays(tmp_path: Path):
    path = tmp_path / "bare.vtkhdf"
    with VTKHDFWriter(path) as w:
        w.write_step(0.0, np.zeros((2, 3)), {})
        w.write_step(1.0, np.ones((3, 3)), {})
    with VTKHDFWriter(path, resume_after_time=0.5) as w:
        w.write_step(2.0, np.ones((4, 3)), {})
    np.testing.assert_array_equal(step_times(path), [0.0, 2.0])
    assert [mesh.n_points for _, mesh in pyvista_steps(path)] == [2, 4]
    assert read_step(path)[2] == {}
