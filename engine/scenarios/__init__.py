"""Scenario builders: one per scenario kind, spec -> InitialState."""
from __future__ import annotations

from typing import Callable

from engine.scenarios.custom import build_custom, estimate_custom
from engine.scenarios.state import InitialState
from engine.spec.models import ScenarioBase

BUILDERS: dict[str, Callable] = {"custom": build_custom}
ESTIMATORS: dict[str, Callable] = {"custom": estimate_custom}


def build(spec: ScenarioBase) -> InitialState:
    """The particle set of any scenario."""
    return BUILDERS[spec.scenario](spec)


def estimate_particle_count(spec: ScenarioBase) -> int:
    """Particles the scenario will have at most, cheaply (no neighbour search), for caps."""
    return ESTIMATORS[spec.scenario](spec)
