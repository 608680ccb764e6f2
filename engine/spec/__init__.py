"""Scenario specs: parse, validate, export JSON Schema, apply `--set` overrides."""
from __future__ import annotations

import functools
import json
import re
import tomllib
from pathlib import Path
from typing import Any

from pydantic import TypeAdapter, ValidationError

from engine.spec.base import _tagged
from engine.spec.models import SCENARIO_MODELS, CustomSpec, ScenarioBase
from engine.spec.overtopping_scour import OvertoppingScourSpec  # registers overtopping_scour in SCENARIO_MODELS
from engine.spec.particle_jet import ParticleJetSpec  # registers the particle_jet scenario in SCENARIO_MODELS
from engine.spec.pulsed_jet import PulsedJetSpec  # registers the pulsed_jet scenario in SCENARIO_MODELS

__all__ = ["ScenarioBase", "CustomSpec", "PulsedJetSpec", "ParticleJetSpec", "OvertoppingScourSpec", "SCENARIO_MODELS", "parse_spec", "load_spec", "apply_overrides",
           "scenario_schemas", "json_schema", "ValidationError", "format_validation_error",
           "describe_validation_error"]


def _union():
    models = tuple(SCENARIO_MODELS.values())
    if len(models) == 1:
        return models[0]
    return _tagged("custom", "scenario", *models)


@functools.cache
def _adapter(models: tuple[type[ScenarioBase], ...]) -> TypeAdapter:
    """The validator of the scenario union, built once per set of registered scenarios (building it takes
    about 0.1 s, which every API request paid before)."""
    return TypeAdapter(_union())


def parse_spec(data: dict[str, Any]) -> ScenarioBase:
    """Validate a spec mapping; raises pydantic.ValidationError naming each bad field."""
    return _adapter(tuple(SCENARIO_MODELS.values())).validate_python(data)


def read_spec_file(path: Path) -> dict[str, Any]:
    """Read a TOML or JSON spec file into a plain mapping."""
    text = Path(path).read_text()
    return tomllib.loads(text) if Path(path).suffix == ".toml" else json.loads(text)


def apply_overrides(data: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """Apply `a.b=value` overrides (value parsed as JSON, else kept as a string); list items by index."""
    data = json.loads(json.dumps(data))
    for item in overrides:
        path, sep, raw = item.partition("=")
        if not sep or not path:
            raise ValueError(f"--set {item!r}: expected dotted.path=value")
        try:
            value = json.loads(raw)
        except json.JSONDecodeError:
            value = raw
        node: Any = data
        keys = path.split(".")
        for key in keys[:-1]:
            node = node[int(key)] if isinstance(node, list) else node.setdefault(key, {})
        last = keys[-1]
        if isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
    return data


def load_spec(path: Path, overrides: list[str] | None = None) -> ScenarioBase:
    """Read, override and validate a spec file."""
    return parse_spec(apply_overrides(read_spec_file(path), overrides or []))


def scenario_schemas() -> dict[str, dict]:
    """JSON Schema of each scenario kind, by its tag."""
    return {name: model.model_json_schema() for name, model in SCENARIO_MODELS.items()}


def json_schema() -> dict:
    """JSON Schema of the scenario spec union."""
    return TypeAdapter(_union()).json_schema()


_NAMED = re.compile(r"^([A-Za-z_][A-Za-z0-9_.]*): (.+)$", re.DOTALL)


def _reason(e: dict) -> str:
    """pydantic's message, without its "Value error, " prefix, and a wrong tag named plainly."""
    if e["type"] == "union_tag_invalid":
        return f"unknown kind {e['ctx']['tag']!r}; expected one of {e['ctx']['expected_tags']}"
    return e["msg"].removeprefix("Value error, ")


def format_validation_error(err: ValidationError) -> list[dict[str, str]]:
    """Each error as {field: dotted path, reason: message}; a model check's "name: reason" message
    names its field below the model's path (e.g. (root) + "output_interval: ..." -> output_interval)."""
    out = []
    for e in err.errors():
        loc = list(e["loc"])
        if loc and loc[0] in SCENARIO_MODELS:  # the union's tag, not a field
            loc = loc[1:]
        reason = _reason(e)
        if not loc and e["type"] == "union_tag_invalid":
            loc = ["scenario"]
            reason = f"unknown scenario {e['ctx']['tag']!r}; known: {', '.join(SCENARIO_MODELS)}"
        named = _NAMED.match(reason)
        if named:
            loc, reason = [*loc, named.group(1)], named.group(2)
        out.append({"field": ".".join(str(p) for p in loc) or "(root)", "reason": " ".join(reason.split())})
    return out


def describe_validation_error(err: ValidationError) -> str:
    """The errors as one readable sentence per field: "field: reason; other reason." ..."""
    by_field: dict[str, list[str]] = {}
    for e in format_validation_error(err):
        by_field.setdefault(e["field"], []).append(e["reason"])
    return " ".join(f"{field}: {'; '.join(reasons)}." for field, reasons in by_field.items())
