"""Per-job folders under the data dir: layout, atomic writes, and safe lookup of the files a client may read."""
from __future__ import annotations

import json
import re
import shutil
import time
from pathlib import Path
from typing import Any

from engine.io.files import write_atomic  # one atomic-write rule for results and job files

RESULT_FILES: dict[str, str] = {
    "spec.json": "application/json",
    "result.h5": "application/x-hdf5",
    "metrics.json": "application/json",
    "timeseries.csv": "text/csv",
    "crater_profile.csv": "text/csv",
    "log.txt": "text/plain",
}
"""The files of a job folder a client may fetch, with their media types."""
WRITTEN_IN_PLACE = frozenset({"result.h5"})
"""Files the engine appends to while the job runs: whole only once the job has finished."""

IMAGES = "images"
CHECKPOINT = "checkpoint.npz"  # written by the engine at each snapshot; a retry resumes from it
_JOB_ID = re.compile(r"^[A-Za-z0-9_-]{1,64}$")
_IMAGE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,127}\.(png|gif)$")
IMAGE_TYPES = {".png": "image/png", ".gif": "image/gif"}  # media type by image suffix


def is_image_name(name: str) -> bool:
    """True for a plain `*.png` or `*.gif` (animation) file name (no path, not hidden)."""
    return bool(_IMAGE_NAME.match(name))



def write_json_atomic(path: Path, obj: Any) -> None:
    """`write_atomic` of `obj` as indented JSON."""
    write_atomic(path, (json.dumps(obj, indent=2) + "\n").encode())


class JobStore:
    """The folder `root/<job id>/` of each job."""

    def __init__(self, root: Path):
        self.root = Path(root)
        self.root.mkdir(parents=True, exist_ok=True)

    def folder(self, job_id: str) -> Path:
        """The job's folder (not created); ValueError for an id that is not a plain name."""
        if not _JOB_ID.match(job_id):
            raise ValueError(f"invalid job id {job_id!r}")
        return self.root / job_id

    def prepare(self, job_id: str, spec: dict[str, Any]) -> Path:
        """Create the job's folder and write its resolved spec.json (atomically); returns the folder."""
        folder = self.folder(job_id)
        (folder / IMAGES).mkdir(parents=True, exist_ok=True)
        write_json_atomic(folder / "spec.json", spec)
        return folder

    def log(self, job_id: str, line: str) -> None:
        """Append a time-stamped line to the job's log.txt (which the child's output also appends to)."""
        stamp = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
        with open(self.folder(job_id) / "log.txt", "a") as f:
            f.write(f"[{stamp}] {line}\n")

    def has_checkpoint(self, job_id: str) -> bool:
        """True when an earlier attempt left a checkpoint to resume from."""
        return (self.folder(job_id) / CHECKPOINT).is_file()

    def result_file(self, job_id: str, name: str) -> Path | None:
        """Path of a fetchable result file (one of RESULT_FILES) if it exists, else None."""
        if name not in RESULT_FILES:
            return None
        return self._inside(self.folder(job_id), self.folder(job_id) / name)

    def image(self, job_id: str, name: str) -> Path | None:
        """Path of images/<name> (a plain *.png or *.gif name) if it exists, else None."""
        if not is_image_name(name):
            return None
        images = self.folder(job_id) / IMAGES
        return self._inside(images, images / name)

    def images(self, job_id: str) -> list[Path]:
        """The job's PNG images and GIF animation, sorted by name."""
        images = self.folder(job_id) / IMAGES
        if not images.is_dir():
            return []
        return [p for p in sorted(images.iterdir()) if self.image(job_id, p.name) is not None]

    def remove(self, job_id: str) -> None:
        """Delete the job's folder and everything in it (no error when absent)."""
        shutil.rmtree(self.folder(job_id), ignore_errors=True)

    @staticmethod
    def _inside(base: Path, path: Path) -> Path | None:
        """`path` if it is a regular file whose real location is inside `base` (no symlink escapes)."""
        try:
            real = path.resolve(strict=True)
        except (FileNotFoundError, RuntimeError):
            return None
        return real if real.is_file() and real.is_relative_to(base.resolve()) else None
