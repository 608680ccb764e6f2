"""Atomic writes of the small result files (write to a temporary name, then rename)."""
from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path


def write_atomic(path: Path, text: str) -> None:
    """Replace `path` with `text` so a reader never sees a half-written file."""
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    tmp.replace(path)


def _clean(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return value


def write_json(path: Path, data: dict) -> None:
    """Atomic JSON with NaN and inf written as null."""
    write_atomic(path, json.dumps(_clean(data), indent=2, sort_keys=False) + "\n")


def write_csv(path: Path, columns: list[str], rows: list[list[float]]) -> None:
    """Atomic CSV with a header row."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    writer.writerows([[f"{v:.9g}" for v in row] for row in rows])
    write_atomic(path, buffer.getvalue())


def read_csv_rows(path: Path) -> tuple[list[str], list[list[float]]]:
    """Header and float rows of a CSV written by write_csv."""
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        return header, [[float(v) for v in row] for row in reader]
