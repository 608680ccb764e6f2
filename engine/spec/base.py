"""Shared pieces of the spec models: the frozen base class and tagged unions (numba-free)."""
from __future__ import annotations

from typing import Annotated, Union

from pydantic import BaseModel, ConfigDict, Discriminator, Tag


def _tagged(default: str, field: str, *models: type) -> object:
    """A discriminated union on `field` whose tag may be omitted (then `default`)."""
    def pick(value: object) -> str:
        return value.get(field, default) if isinstance(value, dict) else getattr(value, field, default)
    return Annotated[Union[tuple(Annotated[m, Tag(m.model_fields[field].default)] for m in models)],
                     Discriminator(pick)]


class Frozen(BaseModel):
    """Base for every spec model: immutable, unknown fields rejected, numbers strict and finite.

    Strict: a number field takes a JSON/TOML number only (an int for a float is fine), never a string
    ("0.001") or a bool (true); finite: Infinity and NaN are refused, so no value fails later in the engine.
    """

    model_config = ConfigDict(frozen=True, extra="forbid", strict=True, allow_inf_nan=False)
