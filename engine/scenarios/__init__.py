"""The builder-side scenario registry: for each scenario kind, its builder (spec -> InitialState), its
particle-count estimator (numba-free, for the service's caps) and its metrics (final state -> metrics.json).

Targets are "module:function" strings imported on first use, so importing this registry pulls in neither
the compiled engine nor the analysis; the spec-side registry is engine.spec.SCENARIO_MODELS.
"""
from __future__ import annotations

import importlib
from pathlib import Path

from engine.spec.models import ScenarioBase

SCENARIOS: dict[str, dict[str, str]] = {
    "custom": {"build": "engine.scenarios.custom:build_custom",
               "estimate": "engine.scenarios.estimate:estimate_custom",
               "metrics": "engine.analysis.metrics:custom_metrics"},
    "waterjet": {"build": "engine.scenarios.waterjet:build_waterjet",
                 "estimate": "engine.scenarios.estimate:estimate_waterjet",
                 "metrics": "engine.analysis.crater:waterjet_metrics"},
    "pulsed_jet": {"build": "engine.scenarios.pulsed_jet:build_pulsed_jet",
                   "estimate": "engine.scenarios.estimate:estimate_pulsed_jet",
                   "metrics": "engine.analysis.waves:pulsed_jet_metrics"},
    "particle_jet": {"build": "engine.scenarios.particle_jet:build_particle_jet",
                     "estimate": "engine.scenarios.estimate:estimate_particle_jet",
                     "metrics": "engine.analysis.particle_jet:particle_jet_metrics"},
    "overtopping_scour": {"build": "engine.scenarios.overtopping_scour:build_overtopping_scour",
                          "estimate": "engine.scenarios.estimate:estimate_overtopping_scour",
                          "metrics": "engine.analysis.scour:overtopping_scour_metrics"},
}


def _resolve(scenario: str, role: str):
    module, _, name = SCENARIOS[scenario][role].partition(":")
    return getattr(importlib.import_module(module), name)


def build(spec: ScenarioBase):
    """The particle set (engine.scenarios.state.InitialState) of any scenario."""
    return _resolve(spec.scenario, "build")(spec)


def estimate_particle_count(spec: ScenarioBase) -> int:
    """Particles the scenario will have at most, from sizes alone (no arrays), for caps."""
    return _resolve(spec.scenario, "estimate")(spec)


def scenario_metrics(spec: ScenarioBase, sim, rows: list[list[float]], columns: list[str], out_dir: Path) -> dict:
    """The `scenario` section of metrics.json for the spec's scenario kind."""
    return _resolve(spec.scenario, "metrics")(spec, sim, rows, columns, out_dir)
