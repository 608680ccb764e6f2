"""`jetsph bench`: particle-steps per second, pair interactions per second and peak memory.

Cases
- dam_break_3d: the SPHERIC Test 2 tank of PySPH's `dam_break_3d` example (tank 3.22 x 1.0 x 1.0 m,
  water column 1.228 x 1.0 x 0.55 m, dx = 0.02 m, h = 1.3 dx, c0 = 10 sqrt(2 g 0.55)), three wall layers,
  about 170,000 particles; also reports the wall time to simulate 0.02 s (time to solution).
- block_1m: a 100^3 block of water (1,000,000 particles) falling freely.
- block_4m: the same at 160^3 (4,096,000 particles; not in the default set: memory and size scaling).
- waterjet_3d: water + rock + failure, the 3D quarter-model waterjet of the shipped example
  waterjet_saturated_3d without its pore water (30 MPa jet, dry Kimachi sandstone, tensile criterion).
- elastic_block_3d: solid only, two Kimachi sandstone blocks (8 x 8 x 4 mm each, dx = 0.2 mm, 64,000
  particles) meeting at 2 m/s: every pair is a solid pair (stress, velocity gradient, artificial stress).
Every row counts all particles (walls too: more than half of dam_break_3d's, and cheap, since only their
extrapolation near water touches them) and, apart, the dynamic ones that the pair loop computes rates for
(`dynamic_particle_steps_per_s`): the figure to compare a walled fluid case with a solid one by.
Each case and thread count runs in its own process, so peak memory is per case and the JIT cache is warm
(a warm-up process compiles first). `--profile` times each phase of a step alone instead (its first run
compiles each phase's kernel as an entry point of its own, a few minutes, cached after).
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numpy as np

CASES = ("dam_break_3d", "block_1m", "waterjet_3d", "elastic_block_3d", "block_4m")
DEFAULT_CASES = CASES[:4]
DAM_BREAK_SIMULATED_S = 0.02


def case_spec(case: str):
    """The spec of a benchmark case."""
    from engine.spec import parse_spec

    if case == "dam_break_3d":
        return parse_spec({
            "title": "SPHERIC Test 2 dam break (PySPH dam_break_3d set-up)", "dimension": 3,
            "particle_spacing": 0.02, "end_time": 1.0, "output_interval": 1.0,
            "materials": {"water": {"model": "fluid", "sound_speed": 10.0 * (2 * 9.81 * 0.55) ** 0.5}},
            "bodies": [{"shape": "box", "lower": [0.0, 0.0, 0.0], "upper": [1.228, 1.0, 0.55]}],
            "walls": [{"shape": "tank", "inner_lower": [0.0, 0.0, 0.0], "inner_upper": [3.22, 1.0, 1.0]}],
            "domain": {"lower": [-0.2, -0.2, -0.2], "upper": [3.42, 1.2, 1.6]}})
    if case in ("block_1m", "block_4m"):
        side = 1.0 if case == "block_1m" else 1.6  # [m] at dx = 0.01 m: 100^3 or 160^3 particles
        return parse_spec({
            "title": f"{round(side / 0.01) ** 3:,}-particle falling water block", "dimension": 3,
            "particle_spacing": 0.01, "end_time": 1.0, "output_interval": 1.0,
            "materials": {"water": {"model": "fluid", "sound_speed": 20.0}},
            "bodies": [{"shape": "box", "lower": [0.0, 0.0, 0.0], "upper": [side, side, side],
                        "velocity": [0.0, 0.0, -0.5]}],
            "domain": {"lower": [-0.3, -0.3, -1.0], "upper": [side + 0.3, side + 0.3, side + 0.3]}})
    if case == "waterjet_3d":
        return parse_spec({
            "title": "Waterjet on dry Kimachi sandstone, 3D quarter model", "scenario": "waterjet", "dimension": 3,
            "particle_spacing": 1.0e-4, "end_time": 1.5e-5, "output_interval": 5.0e-6, "nozzle_diameter": 1.0e-3,
            "driving_pressure": 3.0e7, "standoff": 1.0e-3, "rock_width": 6.0e-3, "rock_depth": 2.5e-3,
            "rock": "kimachi_sandstone", "absorbing_thickness": 5.0e-4,
            "failure": {"criterion": "max_principal_stress", "threshold": 3.5e6}})
    if case == "elastic_block_3d":
        from engine.spec.presets import preset

        rock = preset("kimachi_sandstone", failure={"criterion": "none"}).model_dump()
        half = {"material": "rock", "shape": "box"}
        return parse_spec({
            "title": "Two elastic blocks meeting at 2 m/s", "dimension": 3, "particle_spacing": 2.0e-4,
            "end_time": 1.0, "output_interval": 1.0, "gravity": 0.0, "materials": {"rock": rock},
            "bodies": [{**half, "lower": [-0.004, 0.0, 0.0], "upper": [0.0, 0.008, 0.008], "velocity": [2.0, 0.0, 0.0]},
                       {**half, "lower": [0.0, 0.0, 0.0], "upper": [0.004, 0.008, 0.008]}]})
    raise ValueError(f"unknown bench case {case!r}; known: {CASES}")


def _on_backend(spec, backend: str):
    return spec.model_copy(update={"numerics": spec.numerics.model_copy(update={"backend": backend})})


def measure(case: str, steps: int | None, backend: str = "cpu") -> dict:
    """Run one case in this process on `backend` (numerics.backend) and return its figures."""
    from engine._jit import thread_count
    from engine.integrate.simulation import Simulation
    from engine.particles.fields import DYNAMIC
    from engine.runner import peak_memory_mb
    from engine.scenarios import build

    sim = Simulation(build(_on_backend(case_spec(case), backend)))
    sim.initialise()
    sim.advance_to(1.0, max_steps=1)  # compiled code loaded, caches warm
    steps0, pairs0, sorts0, t0 = sim.steps, sim.pairs, sim.sorts, sim.time
    started = time.perf_counter()
    if case == "dam_break_3d" and steps is None:
        sim.advance_to(t0 + DAM_BREAK_SIMULATED_S)
    else:
        sim.advance_to(1.0, max_steps=steps or 20)
    wall = time.perf_counter() - started
    n = sim.state.n
    dynamic = int(np.count_nonzero(sim.field("kind") == DYNAMIC))
    taken = sim.steps - steps0
    out = {"case": case, "backend": backend, "particles": n, "steps": taken, "threads": thread_count(),
           "particle_steps_per_s": n * taken / wall, "dynamic_particles": dynamic,
           "dynamic_particle_steps_per_s": dynamic * taken / wall,
           "pair_interactions_per_s": (sim.pairs - pairs0) / wall,
           "pairs_per_particle": (sim.pairs - pairs0) / max(n * taken, 1), "cell_sorts": sim.sorts - sorts0,
           "peak_rss_mb": peak_memory_mb(),
           "wall_s": wall, "simulated_s": sim.time - t0}
    return out


def profile(case: str, repeats: int = 5) -> dict:
    """Wall time per call [s] of each phase of a step, each kernel run `repeats` times on the case's state after
    20 steps (the cell sort with its images; dt = 0 where a phase steps), beside the whole step's wall time
    over as many steps."""
    from engine.boundaries.walls import extrapolate_walls_pairwise
    from engine.integrate import loop
    from engine.integrate.scheme import kick_drift_pointwise, kick_pointwise, update_pressure_pointwise
    from engine.integrate.simulation import Simulation
    from engine.integrate.timestep import stable_dt
    from engine.materials.update import update_material_state_pointwise
    from engine.scenarios import build
    from engine.sph.neighbours import moved_beyond
    from engine.sph.rates import compute_rates_pairwise

    sim = Simulation(build(case_spec(case)))
    sim.initialise()
    sim.advance_to(1.0, max_steps=20)  # a waterjet's contact develops over its first steps
    b, grid, table, classes, prm, geo = sim._args()
    n = sim.count
    phases = {
        "cell sort": lambda: loop._neighbours(b.real, b.ints, n, b, grid, prm, geo, sim.counters),
        "skin check": lambda: moved_beyond(b.real, b.sorted_position, n, 0.5 * prm.skin),
        "pressure": lambda: update_pressure_pointwise(b.real, b.ints, n, table, b.art_stress, 0.0),
        "walls": lambda: extrapolate_walls_pairwise(b.real, b.ints, n, grid, table, prm, b.dynamic_before),
        "pair rates": lambda: compute_rates_pairwise(b.real, b.ints, n, grid, table, classes, b.art_stress, prm),
        "kicks": lambda: (kick_drift_pointwise(b.real, b.ints, n, 0.0), kick_pointwise(b.real, b.ints, n, 0.0)),
        "material update": lambda: update_material_state_pointwise(b.real, b.ints, n, table, geo.absorbing, sim.time,
                                                                           0.0),
        "time step": lambda: stable_dt(b.real, b.ints, n, table, prm, b.flags),
    }
    out = {"case": case, "particles": n}
    for name, call in phases.items():
        call()
        started = time.perf_counter()
        for _ in range(repeats):
            call()
        out[name] = (time.perf_counter() - started) / repeats
    steps0, sorts0 = sim.steps, sim.sorts
    started = time.perf_counter()
    sim.advance_to(1.0, max_steps=repeats)
    out["whole step"] = (time.perf_counter() - started) / max(sim.steps - steps0, 1)
    out["sorts per step"] = (sim.sorts - sorts0) / max(sim.steps - steps0, 1)
    return out


def run_profile(cases: list[str] | None, as_json: bool) -> int:
    """Print each case's phase times (ms per call and share of the whole step)."""
    for case in cases or ["dam_break_3d"]:
        row = profile(case)
        if as_json:
            print(json.dumps(row), flush=True)
            continue
        whole = row["whole step"]
        print(f"{case}: {row['particles']} particles, whole step {whole * 1e3:.1f} ms "
              f"({row['sorts per step']:.2f} sorts per step)")
        for name, value in row.items():
            if name not in ("case", "particles", "whole step", "sorts per step"):
                print(f"  {name:<16}{value * 1e3:9.2f} ms {100 * value / whole:6.1f} %", flush=True)
    return 0


def _measure_in_process(case: str, steps: int | None, backend: str, n_threads: int) -> dict:
    """`measure` in a fresh process with `n_threads` Numba threads."""
    env = {**os.environ, "NUMBA_NUM_THREADS": str(n_threads)}
    code = (f"import json; from engine.bench import measure; "
            f"print(json.dumps(measure({case!r}, {steps!r}, {backend!r})))")
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        raise subprocess.CalledProcessError(proc.returncode, code, stderr=proc.stderr)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def summarise(rows: list[dict]) -> list[dict]:
    """Per case and thread count over the rounds: the median and range of particle-steps/s and dynamic
    particle-steps/s, and, where dam_break_3d ran in the same round at the same thread count, the median of
    the per-round ratios dam break / this case (what issue 17's "solids within 2x of the fluid case" reads)."""
    fluid = {(r["round"], r["threads"]): r for r in rows if r["case"] == "dam_break_3d"}
    out = []
    for case, n_threads in dict.fromkeys((r["case"], r["threads"]) for r in rows):
        mine = [r for r in rows if r["case"] == case and r["threads"] == n_threads]
        rates = [r["particle_steps_per_s"] for r in mine]
        dynamic = [r["dynamic_particle_steps_per_s"] for r in mine]
        paired = [(fluid[(r["round"], n_threads)], r) for r in mine if (r["round"], n_threads) in fluid]
        out.append({
            "case": case, "threads": n_threads, "rounds": len(mine),
            "particle_steps_per_s": float(np.median(rates)),
            "particle_steps_per_s_range": [min(rates), max(rates)],
            "dynamic_particle_steps_per_s": float(np.median(dynamic)),
            "dam_break_over_this": float(np.median([f["particle_steps_per_s"] / r["particle_steps_per_s"]
                                                    for f, r in paired])) if paired else None,
            "dam_break_over_this_dynamic": float(np.median([
                f["dynamic_particle_steps_per_s"] / r["dynamic_particle_steps_per_s"] for f, r in paired]))
            if paired else None,
        })
    return out


def run_bench(cases: list[str] | None, steps: int | None, threads: list[int] | None, as_json: bool,
              backend: str = "cpu", rounds: int = 1) -> int:
    """Run every case at every thread count, each in a fresh process, `rounds` times (round after round, so a
    slow spell of the machine falls on every case alike); print a table or JSON lines, and with more than one
    round a summary (`summarise`). On the cuda backend the threads are the host's, which only drive the
    GPU."""
    cases = cases or list(DEFAULT_CASES)
    threads = threads or [1, 2]
    for case in cases:
        case_spec(case)  # validates the name
    subprocess.run([sys.executable, "-c", "from engine.bench import warm_up; warm_up()"], check=True)
    if not as_json:
        print(f"{'case':<18}{'threads':>8}{'particles':>11}{'steps':>7}{'M p-steps/s':>13}{'M dyn/s':>9}"
              f"{'M pairs/s':>11}{'peak MB':>9}{'wall s':>8}{'sim s':>9}")
    rows = []
    for round_number in range(1, rounds + 1):
        for case in cases:
            for n_threads in threads:
                try:
                    row = _measure_in_process(case, steps, backend, n_threads)
                except subprocess.CalledProcessError as failure:
                    print(failure.stderr, file=sys.stderr)
                    return failure.returncode
                row["round"] = round_number
                rows.append(row)
                if as_json:
                    print(json.dumps(row), flush=True)
                else:
                    print(f"{row['case']:<18}{row['threads']:>8}{row['particles']:>11}{row['steps']:>7}"
                          f"{row['particle_steps_per_s'] / 1e6:>13.3f}"
                          f"{row['dynamic_particle_steps_per_s'] / 1e6:>9.3f}"
                          f"{row['pair_interactions_per_s'] / 1e6:>11.1f}"
                          f"{row['peak_rss_mb']:>9.0f}{row['wall_s']:>8.2f}{row['simulated_s']:>9.4f}",
                          flush=True)
    if rounds > 1:
        _print_summary(summarise(rows), as_json)
    return 0


def _print_summary(summary: list[dict], as_json: bool) -> None:
    if as_json:
        for row in summary:
            print(json.dumps({"summary": True, **row}), flush=True)
        return
    print(f"\nmedian of {summary[0]['rounds']} rounds")
    print(f"{'case':<18}{'threads':>8}{'M p-steps/s':>13}{'range':>15}{'M dyn/s':>9}{'dam break / this':>18}"
          f"{'dynamic':>9}")
    for row in summary:
        low, high = row["particle_steps_per_s_range"]
        ratio, ratio_dyn = (("" if row[key] is None else f"{row[key]:.2f}")
                            for key in ("dam_break_over_this", "dam_break_over_this_dynamic"))
        print(f"{row['case']:<18}{row['threads']:>8}{row['particle_steps_per_s'] / 1e6:>13.3f}"
              f"{f'{low / 1e6:.3f}-{high / 1e6:.3f}':>15}{row['dynamic_particle_steps_per_s'] / 1e6:>9.3f}"
              f"{ratio:>18}{ratio_dyn:>9}", flush=True)


def warm_up() -> None:
    """Compile (or load from cache) every kernel once on a tiny 3D case."""
    from engine.integrate.simulation import Simulation
    from engine.scenarios import build
    from engine.spec import parse_spec

    spec = parse_spec({"dimension": 3, "particle_spacing": 0.05, "end_time": 0.01, "output_interval": 0.01,
                       "bodies": [{"lower": [0, 0, 0], "upper": [0.2, 0.2, 0.2]}],
                       "walls": [{"shape": "tank", "inner_lower": [0, 0, 0], "inner_upper": [0.3, 0.2, 0.3]}]})
    sim = Simulation(build(spec))
    sim.initialise()
    sim.advance_to(0.005)
