"""`jetsph sweep SPEC --vary a.b=v1,v2 ... --out DIR`: run a parameter sweep on the embedded queue (local
child processes) or on a Dask scheduler (--dask), with a progress bar, and write DIR/sweep.csv and
DIR/sweep.json beside each point's run folder DIR/pNNN_<name>-<value>/.

A `[sweep]` table in SPEC gives the defaults: vary = ["a.b=v1,v2", ...] (replaced by --vary), mode
("product" or "zip"), metrics (metrics.json paths), set = ["a.b=v", ...] (base overrides applied before
--set; e.g. "driving_pressure=null", which TOML cannot write), title. Shipped: engine/spec/examples/sweeps/. The job database of the sweep lives in DIR/.jetsph/ (it can be deleted afterwards)."""
from __future__ import annotations

import argparse
import logging
import os
import signal
import sys
import threading
import time
from pathlib import Path
from typing import Any

from jobs.config import WorkerSettings
from jobs.models import TERMINAL
from jobs.queue import JobQueue
from jobs.store import JobStore, write_json_atomic
from jobs.sweeps import (
    DEFAULT_MAX_POINTS,
    SweepError,
    cancel_sweep,
    create_sweep,
    parse_vary,
    sweep_status,
    table_csv,
)

EXIT_INVALID = 2
log = logging.getLogger("jetsph.sweep")


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="jetsph sweep", description="Run a parameter sweep of a scenario spec.")
    p.add_argument("spec", type=Path, help="base spec file (TOML or JSON), optionally with a [sweep] table")
    p.add_argument("--vary", action="append", default=[], metavar="a.b=V1,V2,...",
                   help="a swept field and its values (each parsed as JSON); repeatable")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="a.b=VALUE",
                   help="override a base spec field for every point (as jetsph run --set)")
    p.add_argument("--zip", action="store_true", help="zip the value lists instead of their Cartesian product")
    p.add_argument("--metric", action="append", metavar="PATH", help="metrics.json path to tabulate "
                   "(e.g. scenario.crater_depth_m); repeatable; default by scenario")
    p.add_argument("--out", type=Path, required=True, help="sweep folder to write")
    p.add_argument("--dask", metavar="tcp://HOST:PORT", default=os.environ.get("JETSPH_DASK_SCHEDULER"),
                   help="run the points on this Dask scheduler's workers (JETSPH_DASK_SCHEDULER)")
    p.add_argument("--workers", type=int, help="points run at once (default: CPU count locally; on Dask, "
                   "the scheduler's worker threads)")
    p.add_argument("--threads-per-job", type=int, default=1, help="NUMBA_NUM_THREADS per point (default 1)")
    p.add_argument("--max-points", type=int, default=DEFAULT_MAX_POINTS, help="refuse sweeps with more points")
    p.add_argument("--render", action="store_true", help="render images for each point")
    return p


class _NamedStore(JobStore):
    """Job folders named after the sweep points (DIR/p000_jet_velocity-100) instead of job ids."""

    def __init__(self, root: Path):
        super().__init__(root)
        self.names: dict[str, str] = {}

    def folder(self, job_id: str) -> Path:
        name = self.names.get(job_id)
        return self.root / name if name else super().folder(job_id)


def _base_and_section(spec_path: Path, overrides: list[str]) -> tuple[dict[str, Any], dict[str, Any]]:
    from engine.spec import apply_overrides, read_spec_file

    data = read_spec_file(spec_path)
    section = data.pop("sweep", None) or {}
    return apply_overrides(data, [*section.get("set", []), *overrides]), section


class _Bar:
    """tqdm on a terminal, a log line every few seconds otherwise."""

    def __init__(self, total: int):
        self.total, self.bar, self.last = total, None, 0.0
        if sys.stderr.isatty():
            from tqdm import tqdm
            self.bar = tqdm(total=total, unit="pt", desc="sweep", file=sys.stderr)

    def update(self, status: dict[str, Any]) -> None:
        done = status["finished"]
        fraction = sum(p["progress"] if p["state"] not in {str(s) for s in TERMINAL} else 1.0
                       for p in status["points"]) / max(1, self.total)
        if self.bar is not None:
            self.bar.n = done
            self.bar.set_postfix(running=status["counts"]["running"], failed=status["counts"]["failed"],
                                 overall=f"{100 * fraction:.0f}%")
            self.bar.refresh()
        elif time.monotonic() - self.last > 5.0 or done == self.total:
            self.last = time.monotonic()
            print(f"sweep: {done}/{self.total} points finished, {status['counts']['running']} running, "
                  f"{100 * fraction:.0f} % overall", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run_sweep(args: argparse.Namespace) -> int:
    from engine.spec import ValidationError, describe_validation_error

    try:
        base, section = _base_and_section(args.spec, args.overrides)
        parameters = parse_vary(args.vary or list(section.get("vary", [])))
    except SweepError as err:
        print(f"jetsph sweep: {err}: {err.errors}", file=sys.stderr)
        return EXIT_INVALID
    except (OSError, ValueError, KeyError, IndexError, TypeError) as err:
        print(f"jetsph sweep: cannot read {args.spec}: {err}", file=sys.stderr)
        return EXIT_INVALID
    mode = "zip" if args.zip else section.get("mode", "product")
    metrics = args.metric or section.get("metrics") or None
    out = args.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    data_dir = out / ".jetsph"
    (data_dir / "jobs.db").unlink(missing_ok=True)  # a fresh queue per run of the command
    for suffix in ("-wal", "-shm"):
        (data_dir / f"jobs.db{suffix}").unlink(missing_ok=True)
    queue = JobQueue(data_dir / "jobs.db")
    try:
        sweep = create_sweep(queue, base, parameters, mode=mode, metrics=metrics, max_points=args.max_points,
                             title=section.get("title", ""))
    except SweepError as err:
        for e in err.errors:
            print(f"invalid sweep: {e['field']}: {e['reason']}", file=sys.stderr)
        return EXIT_INVALID
    except ValidationError as err:
        print(f"invalid spec: {describe_validation_error(err)}", file=sys.stderr)
        return EXIT_INVALID
    store = _NamedStore(out)
    store.names = {p["job_id"]: p["name"] for p in sweep.points}

    executor, workers = _executor(args, data_dir, len(sweep.points))
    settings = WorkerSettings(data_dir=data_dir, workers=workers, threads_per_job=args.threads_per_job,
                              render=args.render, lease_s=30.0, poll_s=0.2, cancel_grace_s=5.0)
    from jobs.supervisor import Supervisor

    supervisor = Supervisor(queue, store, executor, settings)
    interrupted = threading.Event()
    previous = signal.signal(signal.SIGINT, lambda *_: interrupted.set())
    bar = _Bar(len(sweep.points))
    started = time.monotonic()
    supervisor.start()
    try:
        while True:
            status = sweep_status(queue, sweep, store.folder)
            bar.update(status)
            if status["finished"] == status["total"]:
                break
            if interrupted.is_set() and sweep.cancelled_at is None:
                print("jetsph sweep: interrupted; cancelling the remaining points", file=sys.stderr)
                cancel_sweep(queue, sweep)
                sweep = type(sweep)(**{**sweep.__dict__, "cancelled_at": time.time()})
            interrupted.wait(0.5)
    finally:
        bar.close()
        signal.signal(signal.SIGINT, previous)
        supervisor.stop()
        if hasattr(executor, "close"):
            executor.close()
    status = sweep_status(queue, sweep, store.folder)
    status["wall_s"] = time.monotonic() - started
    status["executor"] = f"dask {args.dask}" if args.dask else "embedded"
    status["base_spec"] = base
    write_json_atomic(out / "sweep.json", status)
    (out / "sweep.csv").write_text(table_csv(status))
    _print_table(status)
    print(f"{status['counts']['succeeded']}/{status['total']} points succeeded in {status['wall_s']:.1f} s; "
          f"table in {out / 'sweep.csv'}", file=sys.stderr)
    return 0 if status["counts"]["succeeded"] == status["total"] else 1


def _executor(args: argparse.Namespace, data_dir: Path, points: int):
    from engine._jit import _configure_cache  # noqa: F401  (sets JETSPH_NUMBA_CACHE_ROOT for the children)

    cache = Path(os.environ["JETSPH_NUMBA_CACHE_ROOT"])
    if args.dask:
        from jobs.dask_executor import DaskExecutor

        executor = DaskExecutor(args.dask, cache)
        threads = sum(executor.client.nthreads().values()) or 1
        return executor, min(points, args.workers or threads)
    from jobs.local import LocalExecutor

    return LocalExecutor(cache), min(points, args.workers or max(1, (os.cpu_count() or 1) // args.threads_per_job))


def _print_table(status: dict[str, Any]) -> None:
    cols = status["table"]["columns"]
    rows = [["" if v is None else (f"{v:.6g}" if isinstance(v, float) else str(v)) for v in r]
            for r in status["table"]["rows"]]
    widths = [max(len(str(c)), *(len(r[k]) for r in rows)) if rows else len(str(c)) for k, c in enumerate(cols)]
    print("  ".join(str(c).ljust(w) for c, w in zip(cols, widths)))
    for r in rows:
        print("  ".join(v.ljust(w) for v, w in zip(r, widths)))


def main(argv: list[str]) -> int:
    """Entry point of `jetsph sweep`; returns the exit code (0 when every point succeeded)."""
    args = parser().parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    return run_sweep(args)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
