"""Metrics of the `custom` scenario (the registry in engine.scenarios picks each kind's metrics)."""
from __future__ import annotations

from pathlib import Path

import numpy as np


def custom_metrics(spec, sim, rows: list[list[float]], columns: list[str], out_dir: Path) -> dict:
    """Conservation and probe facts: mass change, final energies, each probe's peak pressure."""
    table = np.array(rows) if rows else np.empty((0, len(columns)))
    col = {name: k for k, name in enumerate(columns)}
    out: dict = {}
    if len(table):
        mass = table[:, col["total_mass"]]
        out["total_mass_kg"] = float(mass[-1])
        out["mass_relative_change"] = float((mass[-1] - mass[0]) / mass[0]) if mass[0] else 0.0
        out["final_kinetic_energy_j"] = float(table[-1, col["kinetic_energy"]])
        out["max_kinetic_energy_j"] = float(np.nanmax(table[:, col["kinetic_energy"]]))
    probes = {}
    for name in sim.state.probe_names:
        p = table[:, col[f"{name}_pressure"]] if len(table) else np.empty(0)
        if len(p) and np.isfinite(p).any():
            k = int(np.nanargmax(p))
            probes[name] = {"peak_pressure_pa": float(p[k]), "peak_time_s": float(table[k, 0])}
        else:
            probes[name] = {"peak_pressure_pa": None, "peak_time_s": None}
    out["probes"] = probes
    return out
