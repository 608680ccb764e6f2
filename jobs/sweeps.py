"""Parameter sweeps: a base spec, dotted parameter paths (as `jetsph run --set`) and their values, expanded
as a Cartesian product or zipped into points, one job per point. The `sweeps` table sits beside `jobs` in
the same SQLite file; the jobs stay the record of each point's state, and the table of chosen metrics is
read from each finished point's metrics.json."""
from __future__ import annotations

import csv
import io
import itertools
import json
import secrets
import sqlite3
import time
from collections.abc import Callable
from contextlib import closing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from jobs.models import TERMINAL, JobState
from jobs.queue import JobNotFound, JobQueue, StateConflict

Mode = Literal["product", "zip"]
DEFAULT_MAX_POINTS = 256

_SCHEMA = """
CREATE TABLE IF NOT EXISTS sweeps (
    seq INTEGER PRIMARY KEY AUTOINCREMENT,
    id TEXT NOT NULL UNIQUE,
    title TEXT NOT NULL DEFAULT '',
    mode TEXT NOT NULL,
    parameters TEXT NOT NULL,
    metrics TEXT NOT NULL,
    base_spec TEXT NOT NULL,
    points TEXT NOT NULL,
    created_at REAL NOT NULL,
    cancelled_at REAL
);
"""


class SweepError(ValueError):
    """A sweep request that cannot be expanded; `errors` lists (field, reason) pairs."""

    def __init__(self, message: str, errors: list[dict[str, str]]):
        super().__init__(f"{message} " + "; ".join(f"{e['field']}: {e['reason']}" for e in errors[:5]))
        self.errors = errors


class SweepNotFound(KeyError):
    """No sweep has this id."""


@dataclass(frozen=True)
class Parameter:
    """One swept spec field."""

    path: str  # dotted, as `jetsph run --set`
    values: list[Any]


@dataclass(frozen=True)
class Sweep:
    """One row of the sweeps table; `points` are [{"index", "values": {path: value}, "job_id"}]."""

    id: str
    seq: int
    title: str
    mode: str
    parameters: list[Parameter]
    metrics: list[str]
    base_spec: dict[str, Any]
    points: list[dict[str, Any]]
    created_at: float
    cancelled_at: float | None


def parse_vary(items: list[str]) -> list[Parameter]:
    """`path=v1,v2,...` strings (the CLI's --vary) as parameters; each value parsed as JSON, else a string.
    `path=[a,b]` (a JSON list) is taken whole as the list of values."""
    params = []
    for item in items:
        path, sep, raw = item.partition("=")
        if not sep or not path or not raw:
            raise SweepError(f"--vary {item!r}: expected dotted.path=v1,v2,...",
                             [{"field": "vary", "reason": f"{item!r} is not dotted.path=v1,v2,..."}])
        try:
            whole = json.loads(raw)
        except json.JSONDecodeError:
            whole = None
        if isinstance(whole, list):
            values = whole
        else:
            values = []
            for part in raw.split(","):
                try:
                    values.append(json.loads(part))
                except json.JSONDecodeError:
                    values.append(part.strip())
        params.append(Parameter(path.strip(), values))
    return params


def expand(parameters: list[Parameter], mode: Mode, max_points: int = DEFAULT_MAX_POINTS) -> list[dict[str, Any]]:
    """The points as {path: value} dicts, in order; SweepError for no parameters, empty or unequal (zip)
    value lists, repeated paths, or more than `max_points` points."""
    errors = []
    if not parameters:
        errors.append({"field": "parameters", "reason": "give at least one parameter"})
    paths = [p.path for p in parameters]
    if len(set(paths)) != len(paths):
        errors.append({"field": "parameters", "reason": "a parameter path is given twice"})
    for k, p in enumerate(parameters):
        if not p.values:
            errors.append({"field": f"parameters.{k}.values", "reason": f"{p.path}: no values"})
    if mode not in ("product", "zip"):
        errors.append({"field": "mode", "reason": "must be 'product' or 'zip'"})
    if mode == "zip" and len({len(p.values) for p in parameters}) > 1:
        errors.append({"field": "parameters", "reason": "zip needs the same number of values for every "
                       f"parameter (got {[len(p.values) for p in parameters]})"})
    if errors:
        raise SweepError("The sweep is invalid.", errors)
    count = len(parameters[0].values) if mode == "zip" else _product_size(parameters)
    if count > max_points:
        raise SweepError("The sweep has too many points.", [{"field": "parameters", "reason": f"{count} points "
                         f"exceed the cap of {max_points} (JETSPH_MAX_SWEEP_POINTS)"}])
    combos = zip(*(p.values for p in parameters)) if mode == "zip" else itertools.product(
        *(p.values for p in parameters))
    return [dict(zip(paths, combo)) for combo in combos]


def _product_size(parameters: list[Parameter]) -> int:
    n = 1
    for p in parameters:
        n *= len(p.values)
    return n


def point_overrides(values: dict[str, Any]) -> list[str]:
    """`apply_overrides` strings of a point."""
    return [f"{path}={json.dumps(value)}" for path, value in values.items()]


def point_name(index: int, values: dict[str, Any]) -> str:
    """A readable folder name of a point, e.g. p003_jet_velocity-150 (only [A-Za-z0-9_.-])."""
    parts = [f"{path.split('.')[-1]}-{value}" for path, value in values.items()]
    slug = "".join(c if c.isalnum() or c in "_.-" else "-" for c in "_".join(parts))
    return f"p{index:03d}_{slug}"[:64].rstrip("-_.") or f"p{index:03d}"


def default_metrics(base_spec: dict[str, Any]) -> list[str]:
    """The metrics a sweep tabulates unless told: the scenario's DEFAULT_METRICS (its schema's
    x-default-metrics); run statistics for an unknown scenario (validation then names it)."""
    from engine.spec import SCENARIO_MODELS, ScenarioBase  # numba-free; imported where used, like parse_spec
    return list(SCENARIO_MODELS.get(base_spec.get("scenario", "custom"), ScenarioBase).DEFAULT_METRICS)


def metric_value(metrics: dict[str, Any], path: str) -> Any:
    """The value at dotted `path` of a metrics.json mapping; None when absent."""
    node: Any = metrics
    for key in path.split("."):
        if isinstance(node, dict) and key in node:
            node = node[key]
        elif isinstance(node, list) and key.isdigit() and int(key) < len(node):
            node = node[int(key)]
        else:
            return None
    return node


class SweepTable:
    """The sweeps table in the job database at `path` (created on first use)."""

    def __init__(self, path: Path):
        self.path = Path(path)
        with closing(self._connect()) as db:
            db.executescript(_SCHEMA)

    def _connect(self) -> sqlite3.Connection:
        db = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
        db.row_factory = sqlite3.Row
        return db

    def add(self, *, title: str, mode: str, parameters: list[Parameter], metrics: list[str],
            base_spec: dict[str, Any], points: list[dict[str, Any]]) -> Sweep:
        sweep_id = secrets.token_hex(8)
        with closing(self._connect()) as db:
            db.execute("INSERT INTO sweeps (id, title, mode, parameters, metrics, base_spec, points, created_at)"
                       " VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                       (sweep_id, title, mode, json.dumps([p.__dict__ for p in parameters]), json.dumps(metrics),
                        json.dumps(base_spec), json.dumps(points), time.time()))
        return self.get(sweep_id)

    def get(self, sweep_id: str) -> Sweep:
        with closing(self._connect()) as db:
            row = db.execute("SELECT * FROM sweeps WHERE id = ?", (sweep_id,)).fetchone()
        if row is None:
            raise SweepNotFound(sweep_id)
        return _sweep(row)

    def page(self, limit: int = 50) -> list[Sweep]:
        with closing(self._connect()) as db:
            rows = db.execute("SELECT * FROM sweeps ORDER BY seq DESC LIMIT ?", (limit,)).fetchall()
        return [_sweep(r) for r in rows]

    def mark_cancelled(self, sweep_id: str) -> None:
        with closing(self._connect()) as db:
            db.execute("UPDATE sweeps SET cancelled_at = COALESCE(cancelled_at, ?) WHERE id = ?",
                       (time.time(), sweep_id))


def _sweep(row: sqlite3.Row) -> Sweep:
    d = dict(row)
    return Sweep(id=d["id"], seq=d["seq"], title=d["title"], mode=d["mode"],
                 parameters=[Parameter(**p) for p in json.loads(d["parameters"])],
                 metrics=json.loads(d["metrics"]), base_spec=json.loads(d["base_spec"]),
                 points=json.loads(d["points"]), created_at=d["created_at"], cancelled_at=d["cancelled_at"])


def create_sweep(queue: JobQueue, base: dict[str, Any], parameters: list[Parameter], *, mode: Mode = "product",
                 metrics: list[str] | None = None, title: str = "", max_points: int = DEFAULT_MAX_POINTS,
                 resolve: Callable[[dict[str, Any]], Any] | None = None, max_attempts: int = 3,
                 max_active: int | None = None) -> Sweep:
    """Validate every point first (all or nothing), then queue one job per point and record the sweep.
    `resolve(spec_dict)` validates a point and returns the engine spec (default: engine.spec.parse_spec);
    it may raise SweepError or anything with `errors`; QueueFull passes through."""
    from engine.spec import ValidationError, apply_overrides, format_validation_error, parse_spec

    points = expand(parameters, mode, max_points)
    resolve = resolve or parse_spec
    specs, errors = [], []
    for k, values in enumerate(points):
        try:
            data = apply_overrides(base, point_overrides(values))
            specs.append(resolve(data))
        except ValidationError as err:
            errors += [{"field": f"points.{k}.{e['field']}", "reason": e["reason"]}
                       for e in format_validation_error(err)]
        except (KeyError, IndexError, TypeError, ValueError) as err:
            found = getattr(err, "errors", None)
            if found:
                errors += [{"field": f"points.{k}.{e['field']}", "reason": e["reason"]} for e in found]
            else:
                errors.append({"field": f"points.{k}", "reason": f"{values}: {err}"})
        except Exception as err:  # noqa: BLE001 - e.g. the service's ProblemError with its field errors
            found = getattr(err, "errors", None) or [{"field": "(spec)", "reason": str(err)}]
            errors += [{"field": f"points.{k}.{e['field']}", "reason": e["reason"]} for e in found]
    if errors:
        raise SweepError("A sweep point is invalid.", errors[:50])
    if max_active is not None:
        counts = queue.counts()
        active = sum(counts[s] for s in ("queued", "running", "cancelling"))
        if active + len(specs) > max_active:
            from jobs.queue import QueueFull
            raise QueueFull(f"{active} jobs are active and the sweep adds {len(specs)} (cap {max_active})")
    table = SweepTable(queue.path)
    recorded = []
    for k, (values, spec) in enumerate(zip(points, specs)):
        resolved = spec.model_dump(mode="json")
        job, _ = queue.submit(resolved, scenario=spec.scenario,
                              title=f"{title or spec.title} [{', '.join(f'{p}={v}' for p, v in values.items())}]",
                              max_attempts=max_attempts)
        recorded.append({"index": k, "values": values, "job_id": job.id, "name": point_name(k, values)})
    return table.add(title=title, mode=mode, parameters=parameters,
                     metrics=list(metrics) if metrics else default_metrics(base), base_spec=base, points=recorded)


def cancel_sweep(queue: JobQueue, sweep: Sweep) -> int:
    """Cancel every point not finished yet; returns how many were asked to cancel."""
    SweepTable(queue.path).mark_cancelled(sweep.id)
    n = 0
    for point in sweep.points:
        try:
            queue.request_cancel(point["job_id"])
            n += 1
        except (StateConflict, JobNotFound):
            pass
    return n


def sweep_status(queue: JobQueue, sweep: Sweep, folder_of: Callable[[str], Path]) -> dict[str, Any]:
    """The sweep as JSON: counts by state, each point with its state and metrics, and the table."""
    points, counts = [], {str(s): 0 for s in JobState}
    for point in sweep.points:
        try:
            job = queue.get(point["job_id"])
            state, error, progress = job.state, job.error, job.progress
        except JobNotFound:
            state, error, progress = None, "job deleted", 0.0
        values = {}
        if state in TERMINAL:
            try:
                data = json.loads((folder_of(point["job_id"]) / "metrics.json").read_text())
                values = {m: metric_value(data, m) for m in sweep.metrics}
            except (OSError, ValueError):
                values = {}
        if state is not None:
            counts[str(state)] += 1
        points.append({"index": point["index"], "name": point.get("name"), "values": point["values"],
                       "job_id": point["job_id"], "state": None if state is None else str(state),
                       "progress": progress, "error": error, "metrics": values})
    finished = sum(counts[str(s)] for s in TERMINAL)
    overall = ("finished" if finished == len(points) else "cancelling" if sweep.cancelled_at is not None
               else "running" if counts["running"] or counts["cancelling"] or finished else "queued")
    columns = ["index", *[p.path for p in sweep.parameters], "state", *sweep.metrics]
    rows = [[p["index"], *[p["values"][q.path] for q in sweep.parameters], p["state"],
             *[p["metrics"].get(m) for m in sweep.metrics]] for p in points]
    return {"id": sweep.id, "title": sweep.title, "mode": sweep.mode, "state": overall,
            "parameters": [p.__dict__ for p in sweep.parameters], "metrics": sweep.metrics,
            "counts": counts, "total": len(points), "finished": finished,
            "created_at": sweep.created_at, "cancelled_at": sweep.cancelled_at,
            "points": points, "table": {"columns": columns, "rows": rows}}


def table_csv(status: dict[str, Any]) -> str:
    """The status's table as CSV text (a header row, then one row per point)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(status["table"]["columns"])
    for row in status["table"]["rows"]:
        writer.writerow(["" if v is None else v for v in row])
    return buf.getvalue()
