"""The CUDA backend (numerics.backend = "cuda", engine.integrate.cuda_loop) against the CPU loop.

No GPU is needed: the loop runs on numba-cuda's simulator (NUMBA_ENABLE_CUDASIM=1, its kernels executed as Python
on the CPU, the engine's Numba functions they call too, engine._jit), in its own process, and its state after a
few steps is compared with the CPU loop's (tests/physics/backend_run.py); the kernels are compiled to PTX for an
H100 (sm_90) as a GPU would compile them. What only a GPU can tell (that a launch runs, and how fast) is not
checked here.
"""
from __future__ import annotations

import os
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from multiprocessing import get_context
from pathlib import Path

import numpy as np
import pytest

from engine.errors import BackendUnavailable
from engine.integrate.simulation import Simulation
from engine.scenarios import build
from engine.spec import load_spec
from engine.spec.examples import example_path

RUNNER = Path(__file__).with_name("backend_run.py")
# Relative to each field's largest magnitude. Both loops sum the same pairs in the same order (the device sort
# restores the CPU sort's order, and appended images and refills take the CPU's slots); what differs is the CPU
# pair loop's fastmath reassociation. Measured (2026-12-24), largest differences over velocity, pressure and
# deviatoric stress: dam break 1.1e-13, bar 6.4e-13, waterjet 3.2e-15, axisymmetric 5.0e-15, shot (200 m/s,
# 150 steps) 6.9e-14 and (400 m/s, 50 steps, the case below) 5.4e-14, periodic 2.5e-14; positions at most 5e-16.
RELATIVE_TOLERANCE = 1e-9
_WATERJET = ["particle_spacing=2.5e-4", "rock_width=4e-3", "rock_depth=2e-3", "standoff=7.5e-4",
             "absorbing_thickness=5e-4"]
CASES = {
    # 2D dam break at L/dx = 10: 200 water particles and 318 wall particles, the surge under way
    "water_and_walls": ("dam_break_2d", 40, ["particle_spacing=0.0146"]),
    # the plane bar impact at dx = 1 mm (160 rock particles), with a tensile criterion low enough to fail
    # rock at the impact (the failure pass and the debris's pairs)
    "rock_with_failure": ("elastic_bar_2d", 30, ["particle_spacing=0.001",
                                                 'materials.rock.failure.criterion="max_principal_stress"',
                                                 "materials.rock.failure.threshold=1.0e6"]),
    # the waterjet half model at dx = 0.25 mm: the nozzle's buffer releasing and refilling, the symmetry
    # plane's ghosts, absorbing layers on rock (76 particles growing to 82)
    "nozzle_symmetry_layers": ("waterjet_2d", 60, _WATERJET),
    # the same in (r, z) rings: the axis's mirror, the ring masses and terms
    "axisymmetric": ("waterjet_axisymmetric", 40, _WATERJET),
    # a steel shot in water at 400 m/s on HJC granite (half model, 185 particles; the shot within the
    # contact's reach from the start): the contact pairs, HJC's crushing and erosion (8 particles failed by
    # step 50; at 200 m/s none before step 60)
    "shot_on_hjc": ("particle_jet_2d", 50, ["particle_spacing=1.5e-4", "nozzle_diameter=1.5e-3",
                                            "jet_velocity=400", "duration=4e-6", "shot.diameter=0.9e-3",
                                            "rock_width=3e-3", "rock_depth=2e-3", "absorbing_thickness=4.5e-4",
                                            "standoff=1.5e-4"]),
    # a water layer sliding over a wall, periodic along x (its images)
    "periodic": (str(Path(__file__).with_name("periodic_channel.toml")), 40, []),
}


def _run(out_dir: Path, case: str, backend: str) -> dict:
    example, steps, overrides = CASES[case]
    out = out_dir / f"{case}-{backend}.npz"
    env = dict(os.environ)
    if backend == "cuda":
        env["NUMBA_ENABLE_CUDASIM"] = "1"
        overrides = [*overrides, 'numerics.backend="cuda"']
    done = subprocess.run([sys.executable, str(RUNNER), example, str(steps), str(out), *overrides], env=env,
                          capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    return dict(np.load(out))


@pytest.fixture(scope="module")
def runs(request, tmp_path_factory):
    """The selected cases' two runs each, two processes at a time (a simulator run is single-threaded Python;
    CI time), started when the first case asks: {(case, backend): future of its saved state}."""
    selected = sorted({item.callspec.params["case"] for item in request.session.items
                       if item.originalname == "test_cuda_loop_on_the_simulator_matches_the_cpu_loop"})
    out_dir = tmp_path_factory.mktemp("backends")
    pool = ThreadPoolExecutor(max_workers=2)
    futures = {(case, backend): pool.submit(_run, out_dir, case, backend)
               for case in selected for backend in ("cpu", "cuda")}
    yield futures
    pool.shutdown(wait=True, cancel_futures=True)


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(CASES))
def test_cuda_loop_on_the_simulator_matches_the_cpu_loop(runs, case):
    cpu, gpu = runs[case, "cpu"].result(), runs[case, "cuda"].result()
    for counter in ("steps", "pairs", "sorts"):
        assert gpu[counter] == cpu[counter], counter
    assert gpu["time"] == pytest.approx(cpu["time"], rel=1e-12)
    for name in ("material_id", "kind", "failed"):
        np.testing.assert_array_equal(gpu[name], cpu[name], err_msg=name)
    for name in ("position", "velocity", "density", "pressure", "deviatoric_stress", "peak_von_mises_stress"):
        scale = max(np.abs(cpu[name]).max(), 1e-30)
        assert np.abs(gpu[name] - cpu[name]).max() <= RELATIVE_TOLERANCE * scale, name
    np.testing.assert_allclose(gpu["diag"], cpu["diag"], rtol=1e-9, atol=1e-12, equal_nan=True)
    # the comparison means something: the state moved, rock failed where it should, the nozzle refilled
    assert np.abs(cpu["velocity"]).max() > 0.05
    if case in ("rock_with_failure", "shot_on_hjc"):
        assert 0 < cpu["failed"].sum() < cpu["failed"].size
    if case == "nozzle_symmetry_layers":
        assert cpu["kind"].size > 76


def _cuda_spec(example: str, *overrides: str):
    return load_spec(example_path(example), [*overrides, 'numerics.backend="cuda"'])


def test_cuda_backend_without_a_gpu_is_a_clear_error():
    from numba import cuda

    if cuda.is_available():  # a GPU machine: the backend takes the run
        Simulation(build(_cuda_spec("tiny_tank_2d")))
        return
    with pytest.raises(BackendUnavailable, match="no CUDA GPU was found"):
        Simulation(build(_cuda_spec("tiny_tank_2d")))


def test_cli_run_on_the_cuda_backend_without_a_gpu_exits_2(tmp_path):
    done = subprocess.run([sys.executable, "-m", "engine.cli", "run", str(example_path("tiny_tank_2d")), "--out",
                           str(tmp_path / "run"), "--set", 'numerics.backend="cuda"'],
                          capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 2, done.stderr
    assert "no CUDA GPU was found" in done.stderr


def _kernel_calls() -> dict:
    """{kernel name: (kernel, arguments of the types a run gives it)} for every kernel of the loop."""
    from engine.integrate import cuda_loop as cl

    state = build(load_spec(example_path("waterjet_2d"), _WATERJET))  # a nozzle, a plane, layers
    b, grid, prm, geo = state.buffers, state.grid, state.params, state.geometry
    table = state.materials.table
    classes = np.zeros((table.shape[0], table.shape[0]), dtype=np.int64)
    tally, maxima, marks = np.zeros(cl.N_TALLY, np.int64), np.zeros(4), np.zeros(4, np.int64)
    n, i, x = np.int64(10), np.int64(1), 1.0e-6
    calls = [
        (cl._kick_drift, (b.real, b.ints, n, x)), (cl._kick, (b.real, b.ints, n, x)),
        (cl._damp, (b.real, b.ints, n, table, geo.absorbing, x)),
        (cl._update_pressure, (b.real, b.ints, n, table, b.art_stress, x)),
        (cl._walls, (b.real, b.ints, n, grid, table, prm, True, b.dynamic_before)),
        (cl._rates, (b.real, b.ints, n, grid, table, classes, b.art_stress, prm, tally)),
        (cl._update_material, (b.real, b.ints, n, table, geo.absorbing, x, x)),
        (cl._stability, (b.real, b.ints, n, table, maxima, tally)),
        (cl._moved, (b.real, b.sorted_position, n, x, tally)), (cl._remember, (b.real, b.sorted_position, n)),
        (cl._bin, (b.real, b.ints, n, grid, True, False, b.flags, b.cells, marks)),
        (cl._scatter, (b.cells, n, marks, b.order)), (cl._order_bins, (marks, b.order, n)),
        (cl._gather, (b.real, b.order, n, b.real)), (cl._gather, (b.ints, b.order, n, b.ints)),
        (cl._wrap, (b.real, b.ints, n, geo.periodic)),
        (cl._mirror_marks, (b.real, b.ints, n, i, x, x, marks)),
        (cl._mirror_images, (b.real, b.ints, n, n, i, i, x, marks, marks, b.ghost_source)),
        (cl._periodic_marks, (b.real, b.ints, n, i, x, x, x, marks)),
        (cl._periodic_images, (b.real, b.ints, n, n, i, i, x, marks, marks, b.ghost_source)),
        (cl._invert_order, (b.order, n, b.cells)),
        (cl._list_ghosts, (n, n, b.ghost_source, b.cells, b.ghost_list)),
        (cl._refresh, (b.real, b.ints, b.ghost_list, n, i, geo.symmetry, geo.periodic, True)),
        (cl._move_buffer, (b.real, b.ints, n, geo.inflow, x, x, marks)),
        (cl._refill_buffer, (b.real, b.ints, n, n, geo.inflow, marks, marks)),
        (cl._reflect, (b.real, b.ints, n)), (cl._planar_masses, (b.real, b.ints, n, x)),
    ]
    return {f"{kernel.py_func.__name__}/{k}": (kernel, args) for k, (kernel, args) in enumerate(calls)}


def _compile_for_sm90(pair_loop: bool) -> list[str]:
    """Compile the pair loop (`pair_loop`) or every other kernel to PTX for sm_90; the names that did not
    give an sm_90 entry. numba-cuda asks the driver for the current device's compute capability while it
    compiles the helper that raises a shape error, so the current device answers sm_90 here."""
    import numba
    from numba import cuda
    from numba.cuda import dispatcher

    class _H100:
        compute_capability = (9, 0)

    original = dispatcher.get_current_device
    dispatcher.get_current_device = lambda: _H100()
    try:
        wrong = []
        for name, (kernel, args) in _kernel_calls().items():
            if name.startswith("_rates/") == pair_loop:
                ptx, _ = cuda.compile_ptx(kernel.py_func, tuple(numba.typeof(a) for a in args), cc=(9, 0))
                if ".target sm_90" not in ptx or ".entry" not in ptx:
                    wrong.append(name)
        return wrong
    finally:
        dispatcher.get_current_device = original


@pytest.mark.slow
def test_cuda_kernels_compile_for_an_h100():
    """Every kernel of the loop compiles to PTX for sm_90 with the argument types a run gives it (no GPU needed:
    numba-cuda's compile_ptx). The pair loop, half the compile time, compiles in a second process (CI time)."""
    with ProcessPoolExecutor(max_workers=1, mp_context=get_context("spawn")) as pool:
        pair_loop = pool.submit(_compile_for_sm90, True)
        assert _compile_for_sm90(False) == []
        assert pair_loop.result() == []
