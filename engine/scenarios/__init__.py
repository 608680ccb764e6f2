"""Scenario builders: one per scenario kind, spec -> InitialState.

Builders are imported on first use (they pull in the compiled engine); estimators are numba-free, so
`estimate_particle_count` is cheap for the service.
"""
from __future__ import annotations

import importlib

from engine.spec.models import ScenarioBase

BUILDERS: dict[str, str] = {"custom": "engine.scenarios.custom:build_custom",
                            "waterjet": "engine.scenarios.waterjet:build_waterjet"}
ESTIMATORS: dict[str, str] = {"custom": "engine.scenarios.estimate:estimate_custom",
                              "waterjet": "engine.scenarios.estimate:estimate_waterjet"}


def _resolve(target: str):
    module, _, name = target.partition(":")
    return getattr(importlib.import_module(module), name)


def build(spec: ScenarioBase):
    """The particle set (engine.scenarios.state.InitialState) of any scenario."""
    return _resolve(BUILDERS[spec.scenario])(spec)


def estimate_particle_count(spec: ScenarioBase) -> int:
    """Particles the scenario will have at most, from sizes alone (no arrays), for caps."""
    return _resolve(ESTIMATORS[spec.scenario])(spec)
