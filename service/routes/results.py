"""Result routes: metrics, time series, images and result files of a job, served from its folder with
their media types. Only known names are looked up, so nothing outside the job folder can be read."""
from __future__ import annotations

from pathlib import Path
from typing import Annotated

from fastapi import APIRouter
from fastapi import Path as Path_
from fastapi.responses import FileResponse

from jobs.models import Job
from jobs.store import IMAGE_TYPES, RESULT_FILES, WRITTEN_IN_PLACE, is_image_name
from service import deps
from service.problems import ProblemError
from service.routes.responses import problems
from service.schemas import Image, ImageList

router = APIRouter(tags=["results"])


def _content(media_type: str) -> dict:
    return {200: {"description": "The file", "content": {media_type: {}}}, **problems(401, 404, 409)}


def _serve(job: Job, path: Path | None, name: str) -> FileResponse:
    """The file, or 409 while the job may still write it, or 404 once it never will."""
    if name in WRITTEN_IN_PLACE and not job.terminal:
        raise ProblemError(409, f"{name} is being written: job {job.id} is {job.state}")
    if path is None:
        if not job.terminal:
            raise ProblemError(409, f"{name} is not there yet: job {job.id} is {job.state}")
        raise ProblemError(404, f"job {job.id} ({job.state}) has no {name}")
    media_type = RESULT_FILES.get(name) or IMAGE_TYPES[Path(name).suffix]
    return FileResponse(path, media_type=media_type, filename=Path(name).name,
                        content_disposition_type="inline")


@router.get("/jobs/{job_id}/metrics", response_class=FileResponse, responses=_content("application/json"))
def get_metrics(job: deps.JobDep, store: deps.StoreDep) -> FileResponse:
    """The job's metrics.json (erosion, penetration, forces...; SI units as named in each key)."""
    return _serve(job, store.result_file(job.id, "metrics.json"), "metrics.json")


@router.get("/jobs/{job_id}/timeseries", response_class=FileResponse, responses=_content("text/csv"))
def get_timeseries(job: deps.JobDep, store: deps.StoreDep) -> FileResponse:
    """The job's timeseries.csv (one row per recorded step; units in the column names)."""
    return _serve(job, store.result_file(job.id, "timeseries.csv"), "timeseries.csv")


@router.get("/jobs/{job_id}/images", responses=problems(401, 404))
def list_images(job: deps.JobDep, store: deps.StoreDep) -> ImageList:
    """The PNG images (and animation.gif, when asked for) the job has rendered so far."""
    return ImageList(items=[Image(name=p.name, url=f"/v1/jobs/{job.id}/images/{p.name}", bytes=p.stat().st_size)
                            for p in store.images(job.id)])


@router.get("/jobs/{job_id}/images/{name}", response_class=FileResponse,
            responses={200: {"description": "The image", "content": {t: {} for t in IMAGE_TYPES.values()}},
                       **problems(401, 404, 409)})
def get_image(name: str, job: deps.JobDep, store: deps.StoreDep) -> FileResponse:
    """One image: image/png, or image/gif for animation.gif; names are plain `*.png` / `*.gif` file names."""
    if not is_image_name(name):
        raise ProblemError(404, f"no image {name!r}: image names are plain *.png or *.gif file names")
    return _serve(job, store.image(job.id, name), name)


@router.get("/jobs/{job_id}/files/{name}", response_class=FileResponse,
            responses={200: {"description": "The file", "content": {t: {} for t in sorted(set(RESULT_FILES.values()))}},
                       **problems(401, 404, 409)})
def get_file(name: Annotated[str, Path_(description=f"One of {', '.join(RESULT_FILES)}.")], job: deps.JobDep,
             store: deps.StoreDep) -> FileResponse:
    """A file of the job folder: result.h5 (HDF5 snapshots), spec.json, metrics.json, timeseries.csv,
    crater_profile.csv, log.txt; 404 for any other name."""
    if name not in RESULT_FILES:
        raise ProblemError(404, f"no file {name!r}: the files are {', '.join(RESULT_FILES)}")
    return _serve(job, store.result_file(job.id, name), name)
