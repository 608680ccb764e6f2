"""Run a few steps of a shipped example on one backend and save its state: the CUDA backend's tests run this
once on the CPU and once on numba-cuda's simulator (NUMBA_ENABLE_CUDASIM=1), each in its own process
(engine._jit compiles the engine for one of them per process).

    python3 tests/physics/backend_run.py EXAMPLE STEPS OUT.npz [override ...]

EXAMPLE: a shipped example's name, or a spec file's path.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from engine.integrate.simulation import Simulation
from engine.scenarios import build
from engine.spec import load_spec
from engine.spec.examples import example_path

FIELDS = ("position", "velocity", "density", "pressure", "deviatoric_stress", "peak_von_mises_stress", "material_id",
          "kind", "failed")


def main(example: str, steps: int, out: str, overrides: list[str]) -> None:
    path = Path(example) if example.endswith((".toml", ".json")) else example_path(example)
    sim = Simulation(build(load_spec(path, overrides)))
    sim.initialise()
    sim.advance_to(1.0, max_steps=steps)
    np.savez(out, time=sim.time, steps=sim.steps, pairs=sim.pairs, sorts=sim.sorts, diag=sim.diag[: 4],
             **{name: sim.field(name) for name in FIELDS})


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4:])
