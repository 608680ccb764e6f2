"""Catalogue routes: scenario JSON Schemas, material presets with sources, and the shipped example specs."""
from __future__ import annotations

from typing import Any

from fastapi import APIRouter

from engine.spec import read_spec_file, scenario_schemas
from engine.spec.examples import example_path, list_examples
from engine.spec.presets import catalogue
from service.problems import ProblemError
from service.routes.responses import problems
from service.schemas import Preset

router = APIRouter(tags=["catalogue"])


@router.get("/scenarios", responses=problems(401))
def get_scenarios() -> dict[str, dict[str, Any]]:
    """The JSON Schema of each scenario kind, by its `scenario` tag."""
    return scenario_schemas()


@router.get("/presets", responses=problems(401))
def get_presets() -> list[Preset]:
    """The named materials, with the source of each parameter."""
    return [Preset(**p) for p in catalogue()]


@router.get("/examples", responses=problems(401))
def get_examples() -> list[str]:
    """Names of the shipped example specs."""
    return list_examples()


@router.get("/examples/{name}", responses=problems(401, 404))
def get_example(name: str) -> dict[str, Any]:
    """A shipped example spec as JSON, ready to POST to /v1/jobs."""
    if name not in list_examples():
        raise ProblemError(404, f"no example {name!r}; known: {', '.join(list_examples())}")
    return read_spec_file(example_path(name))
