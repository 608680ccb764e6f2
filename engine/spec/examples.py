"""The shipped example specs (TOML files in engine/spec/examples/)."""
from __future__ import annotations

from pathlib import Path

EXAMPLES_DIR = Path(__file__).with_name("examples")


def list_examples() -> list[str]:
    """Names of the shipped examples, sorted."""
    return sorted(p.stem for p in EXAMPLES_DIR.glob("*.toml"))


def example_path(name: str) -> Path:
    """Path of a shipped example; KeyError when unknown."""
    path = EXAMPLES_DIR / f"{name}.toml"
    if not path.exists():
        raise KeyError(f"unknown example {name!r}; known: {list_examples()}")
    return path
