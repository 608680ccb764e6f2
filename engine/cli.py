"""The `jetsph` command line: run, schema, examples, presets, bench, warmup; serve and worker forward to the
service and job packages (imported only for those commands, so the engine never imports FastAPI)."""
from __future__ import annotations

import argparse
import importlib
import json
import signal
import sys
from pathlib import Path

EXIT_INVALID = 2
FORWARDED = {"serve": "service.cli", "worker": "jobs.cli", "sweep": "jobs.sweep_cli"}


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="jetsph", description="SPH simulator of rock breaking by water jets.")
    parser.add_argument("--version", action="version", version=f"jetsph {_version()}")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scenario spec (TOML or JSON)")
    run.add_argument("spec", nargs="?", type=Path, help="spec file (omit with --resume)")
    run.add_argument("--out", type=Path, help="run folder to write")
    run.add_argument("--set", dest="overrides", action="append", default=[], metavar="a.b=VALUE",
                     help="override a spec field (value parsed as JSON); repeatable")
    run.add_argument("--resume", type=Path, metavar="DIR", help="continue a stopped run from its checkpoint")
    run.add_argument("--render", action="store_true", help="write off-screen images to DIR/images/")
    run.add_argument("--animation", action="store_true",
                     help="also write DIR/images/animation.gif, one frame per snapshot (implies --render)")
    sub.add_parser("schema", help="print the scenario JSON Schema")
    ex = sub.add_parser("examples", help="list shipped examples, or write one")
    ex.add_argument("name", nargs="?")
    ex.add_argument("--write", type=Path, metavar="FILE")
    presets = sub.add_parser("presets", help="print the material presets with their sources (a table)")
    presets.add_argument("--json", action="store_true", help="the presets as JSON instead")
    sub.add_parser("warmup", help="compile the Numba kernels once (minutes) so later runs start at once")
    bench = sub.add_parser("bench", help="measure particle-steps per second and memory")
    bench.add_argument("--json", action="store_true", help="one JSON object per case and thread count")
    bench.add_argument("--case", action="append", help="dam_break_3d, block_1m, waterjet_3d, elastic_block_3d, "
                       "block_4m (repeatable; default all but block_4m)")
    bench.add_argument("--steps", type=int, help="steps per case (default: 0.02 s simulated / 20 steps)")
    bench.add_argument("--threads", type=int, action="append", help="thread counts (default 1 and 2)")
    bench.add_argument("--rounds", type=int, default=1, help="measure every case this many times, round after "
                       "round, and print the median, range and ratio to dam_break_3d of each (default 1)")
    bench.add_argument("--backend", choices=("cpu", "cuda"), default="cpu",
                       help="numerics.backend of every case (cuda: an NVIDIA GPU through numba-cuda)")
    bench.add_argument("--profile", action="store_true", help="time each phase of a step instead (this process's "
                       "threads; default case dam_break_3d)")
    for name in FORWARDED:
        sub.add_parser(name, help=f"{name} (see jetsph {name} --help)", add_help=False)
    return parser


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("jetsph")
    except metadata.PackageNotFoundError:
        return "dev"


def _presets_table(presets: list[dict]) -> str:
    """The presets as text: a heading per preset, then one line per parameter with its value and source."""
    lines = []
    for p in presets:
        lines += [f"{p['name']} ({p['model']}): {p['description']}"]
        rows = [(k, json.dumps(v, ensure_ascii=False) if isinstance(v, dict) else str(v), p["sources"].get(k, ""))
                for k, v in p["parameters"].items() if k != "model"]
        width = [max(len(r[i]) for r in rows) for i in (0, 1)]
        lines += [f"  {k:<{width[0]}}  {v:<{width[1]}}  {src}".rstrip() for k, v, src in rows] + [""]
    return "\n".join(lines).rstrip() + "\n"


def _invalid(message: str) -> int:
    print(f"invalid spec: {message}", file=sys.stderr)
    return EXIT_INVALID


def _load(args) -> tuple[object, Path] | int:
    from engine.spec import ValidationError, describe_validation_error, load_spec, parse_spec, read_spec_file

    try:
        if args.resume is not None:
            data = read_spec_file(args.resume / "spec.json")
            from engine.spec import apply_overrides
            return parse_spec(apply_overrides(data, args.overrides)), args.resume
        if args.spec is None or args.out is None:
            return _invalid("give SPEC and --out DIR (or --resume DIR)")
        return load_spec(args.spec, args.overrides), args.out
    except ValidationError as err:
        return _invalid(describe_validation_error(err))
    except (OSError, ValueError, KeyError, IndexError, TypeError) as err:
        return _invalid(str(err))


class _Reporter:
    """A progress bar on a terminal, plain log lines otherwise."""

    def __init__(self, end_time: float):
        self.bar = None
        self.last_logged = -1.0
        if sys.stderr.isatty():
            from tqdm import tqdm
            self.bar = tqdm(total=100, unit="%", desc="simulating", file=sys.stderr)

    def __call__(self, p) -> None:
        if p.phase == "compiling":
            self._compiling()
            return
        if self.bar is not None:
            self.bar.set_description("simulating")
            self.bar.n = round(100 * p.fraction, 1)
            self.bar.set_postfix(t=f"{p.time:.4g} s", step=p.step)
            self.bar.refresh()
        elif p.wall_s - self.last_logged >= 5.0 or p.fraction >= 1.0:
            self.last_logged = p.wall_s
            print(f"t = {p.time:.6g} s ({100 * p.fraction:.1f} %), step {p.step}, wall {p.wall_s:.1f} s",
                  file=sys.stderr, flush=True)

    def _compiling(self) -> None:
        message = "compiling kernels (first run only, several minutes; `jetsph warmup` does it ahead)"
        if self.bar is not None:
            self.bar.set_description("compiling kernels")
            self.bar.refresh()
        else:
            print(message, file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _run(args) -> int:
    loaded = _load(args)
    if isinstance(loaded, int):
        return loaded
    spec, out_dir = loaded
    from engine.errors import BackendUnavailable
    from engine.runner import run_scenario

    stop = {"requested": False}

    def on_sigint(signum, frame):
        stop["requested"] = True

    previous = signal.signal(signal.SIGINT, on_sigint)
    reporter = _Reporter(spec.end_time)
    try:
        result = run_scenario(spec, out_dir, progress=reporter, should_stop=lambda: stop["requested"],
                              resume=args.resume is not None, render=args.render,
                              animation=args.animation)
    except BackendUnavailable as err:
        return _invalid(str(err))
    finally:
        reporter.close()
        signal.signal(signal.SIGINT, previous)
    run = result.metrics["run"]
    print(f"{result.status}{': ' + result.reason if result.reason else ''} — {run['particles']} particles, "
          f"{run['steps']} steps, {run['simulated_time_s']:.6g} s simulated in {run['wall_time_s']:.1f} s "
          f"({run['particle_steps_per_s'] / 1e6:.3f} M particle-steps/s); results in {out_dir}")
    if "error" in result.metrics.get("images", {}):
        print(f"render failed: {result.metrics['images']['error']}", file=sys.stderr)
    return result.exit_code


def _examples(args) -> int:
    from engine.spec.examples import example_path, list_examples

    if args.name is None:
        print("\n".join(list_examples()))
        return 0
    try:
        text = example_path(args.name).read_text()
    except KeyError as err:
        print(err.args[0], file=sys.stderr)
        return EXIT_INVALID
    if args.write is None:
        print(text, end="")
    else:
        args.write.write_text(text)
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point of the `jetsph` console script; returns the exit code."""
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in FORWARDED:
        return importlib.import_module(FORWARDED[argv[0]]).main(argv[1:])
    args = _parser().parse_args(argv)
    if args.command == "run":
        return _run(args)
    if args.command == "schema":
        from engine.spec import json_schema
        print(json.dumps(json_schema(), indent=2))
        return 0
    if args.command == "examples":
        return _examples(args)
    if args.command == "presets":
        from engine.spec.presets import catalogue
        print(json.dumps(catalogue(), indent=2, ensure_ascii=False) if args.json else _presets_table(catalogue()),
              end="\n" if args.json else "")
        return 0
    if args.command == "warmup":
        from engine.warmup import main as warmup
        return warmup()
    if args.command == "bench":
        from engine.bench import run_bench, run_profile
        if args.profile:
            return run_profile(cases=args.case, as_json=args.json)
        if args.rounds < 1:
            print("jetsph bench: --rounds must be at least 1", file=sys.stderr)
            return EXIT_INVALID
        return run_bench(cases=args.case, steps=args.steps, threads=args.threads, as_json=args.json,
                         backend=args.backend, rounds=args.rounds)
    return EXIT_INVALID


if __name__ == "__main__":
    sys.exit(main())
