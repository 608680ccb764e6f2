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
# restores the CPU sort's order); what differs is the CPU pair loop's fastmath reassociation. Measured after 40
# water steps: velocity 1.4e-14, density 2.3e-16, pressure 1.1e-13; after 30 rock steps: velocity 4.0e-14,
# pressure 6.4e-13, deviatoric stress 9.2e-14 (2026-12-24).
RELATIVE_TOLERANCE = 1e-9
CASES = {
    # 2D dam break at L/dx = 10: 200 water particles and 318 wall particles, the surge under way
    "water_and_walls": ("dam_break_2d", 40, ["particle_spacing=0.0146"]),
    # the plane bar impact at dx = 1 mm (160 rock particles), with a tensile criterion low enough to fail
    # rock at the impact (the failure pass and the debris's pairs)
    "rock_with_failure": ("elastic_bar_2d", 30, ["particle_spacing=0.001",
                                                 'materials.rock.failure.criterion="max_principal_stress"',
                                                 "materials.rock.failure.threshold=1.0e6"]),
}


def _run(tmp_path: Path, case: str, backend: str) -> dict:
    example, steps, overrides = CASES[case]
    out = tmp_path / f"{backend}.npz"
    env = dict(os.environ)
    if backend == "cuda":
        env["NUMBA_ENABLE_CUDASIM"] = "1"
        overrides = [*overrides, 'numerics.backend="cuda"']
    done = subprocess.run([sys.executable, str(RUNNER), example, str(steps), str(out), *overrides], env=env,
                          capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    return dict(np.load(out))


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(CASES))
def test_cuda_loop_on_the_simulator_matches_the_cpu_loop(tmp_path, case):
    cpu, gpu = _run(tmp_path, case, "cpu"), _run(tmp_path, case, "cuda")
    for counter in ("steps", "pairs", "sorts"):
        assert gpu[counter] == cpu[counter], counter
    assert gpu["time"] == pytest.approx(cpu["time"], rel=1e-12)
    for name in ("material_id", "kind", "failed"):
        np.testing.assert_array_equal(gpu[name], cpu[name], err_msg=name)
    for name in ("position", "velocity", "density", "pressure", "deviatoric_stress", "peak_von_mises_stress"):
        scale = max(np.abs(cpu[name]).max(), 1e-30)
        assert np.abs(gpu[name] - cpu[name]).max() <= RELATIVE_TOLERANCE * scale, name
    np.testing.assert_allclose(gpu["diag"], cpu["diag"], rtol=1e-9, atol=1e-12, equal_nan=True)
    # the comparison means something: the state moved, and the rock case failed rock
    assert np.abs(cpu["velocity"]).max() > 0.05
    if case == "rock_with_failure":
        assert 0 < cpu["failed"].sum() < cpu["failed"].size


def _cuda_spec(example: str, *overrides: str):
    return load_spec(example_path(example), [*overrides, 'numerics.backend="cuda"'])


def test_cuda_backend_without_a_gpu_is_a_clear_error():
    from numba import cuda

    if cuda.is_available():  # a GPU machine: the backend takes the run
        Simulation(build(_cuda_spec("tiny_tank_2d")))
        return
    with pytest.raises(BackendUnavailable, match="no CUDA GPU was found"):
        Simulation(build(_cuda_spec("tiny_tank_2d")))


def test_cuda_backend_names_what_it_does_not_run_yet():
    with pytest.raises(BackendUnavailable, match="symmetry planes, a nozzle inflow"):
        Simulation(build(_cuda_spec("waterjet_2d")))
    with pytest.raises(BackendUnavailable, match="axisymmetric runs"):
        Simulation(build(_cuda_spec("waterjet_axisymmetric")))


def test_cli_run_on_the_cuda_backend_without_a_gpu_exits_2(tmp_path):
    done = subprocess.run([sys.executable, "-m", "engine.cli", "run", str(example_path("tiny_tank_2d")), "--out",
                           str(tmp_path / "run"), "--set", 'numerics.backend="cuda"'],
                          capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 2, done.stderr
    assert "no CUDA GPU was found" in done.stderr


@pytest.mark.slow
def test_cuda_kernels_compile_for_an_h100():
    """Every kernel of the loop compiles to PTX for sm_90 with the argument types a run gives it (no GPU needed:
    numba-cuda's compile_ptx; it asks the driver for the current device's compute capability while compiling
    the helper that raises a shape error, so the test answers sm_90 for it)."""
    import numba
    from numba import cuda
    from numba.cuda import dispatcher

    from engine.integrate import cuda_loop as cl

    class _H100:
        compute_capability = (9, 0)

    original = dispatcher.get_current_device
    dispatcher.get_current_device = lambda: _H100()
    try:
        state = build(load_spec(example_path("dam_break_2d"), ["particle_spacing=0.0146"]))
        b, grid, prm, layers = state.buffers, state.grid, state.params, state.geometry.absorbing
        table = state.materials.table
        classes = np.zeros((table.shape[0], table.shape[0]), dtype=np.int64)
        tally, maxima, ints64 = np.zeros(cl.N_TALLY, np.int64), np.zeros(4), np.zeros(4, np.int64)
        n, x = np.int64(10), 1.0e-6
        calls = {
            cl._kick_drift: (b.real, b.ints, n, x), cl._kick: (b.real, b.ints, n, x),
            cl._damp: (b.real, b.ints, n, table, layers, x),
            cl._update_pressure: (b.real, b.ints, n, table, b.art_stress, x),
            cl._walls: (b.real, b.ints, n, grid, table, prm, True, b.dynamic_before),
            cl._rates: (b.real, b.ints, n, grid, table, classes, b.art_stress, prm, tally),
            cl._update_material: (b.real, b.ints, n, table, layers, x, x, tally),
            cl._stability: (b.real, b.ints, n, table, maxima, tally),
            cl._moved: (b.real, b.sorted_position, n, x, tally), cl._remember: (b.real, b.sorted_position, n),
            cl._bin: (b.real, b.ints, n, grid, True, False, b.flags, b.cells, ints64),
            cl._scatter: (b.cells, n, ints64, b.order), cl._order_bins: (ints64, b.order, n),
            cl._gather: (b.real, b.order, n, b.real),
        }
        cuda.config.CUDA_ENABLE_NRT = True
        for kernel, args in [*calls.items(), (cl._gather, (b.ints, b.order, n, b.ints))]:
            ptx, _ = cuda.compile_ptx(kernel.py_func, tuple(numba.typeof(a) for a in args), cc=(9, 0))
            assert ".target sm_90" in ptx and ".entry" in ptx, kernel.py_func.__name__
    finally:
        dispatcher.get_current_device = original
