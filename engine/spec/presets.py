"""Named material presets with their sources; a scenario names a preset and may override its fields."""
from __future__ import annotations

from typing import Any

from engine.spec.models import FluidMaterial

PRESETS: dict[str, dict[str, Any]] = {
    "water": {
        "material": FluidMaterial(),
        "description": "Water at 20 °C, weakly compressible Tait EOS (paper 000 eq. 9, gamma = 7).",
        "sources": {"density": "common value", "viscosity": "common value (1.0e-3 Pa s at 20 °C)",
                    "av_alpha": "paper 000 §2.4", "av_beta": "paper 000 §2.4",
                    "tait_gamma": "paper 000 eq. 9; paper 004"},
    },
}


def catalogue() -> list[dict[str, Any]]:
    """Every preset as {name, model, description, parameters, sources} (SI units)."""
    return [{"name": name, "model": entry["material"].model, "description": entry["description"],
             "parameters": entry["material"].model_dump(), "sources": entry["sources"]}
            for name, entry in PRESETS.items()]


def preset(name: str, **overrides: Any):
    """The preset's material with `overrides` applied (validated)."""
    if name not in PRESETS:
        raise KeyError(f"unknown preset {name!r}; known: {sorted(PRESETS)}")
    material = PRESETS[name]["material"]
    return type(material).model_validate({**material.model_dump(), **overrides})
