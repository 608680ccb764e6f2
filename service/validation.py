"""Turn a submitted body into a resolved spec: the engine's validation plus the service's caps, with every
problem reported as a (field, reason) pair for a 422."""
from __future__ import annotations

from typing import Any

from engine.scenarios import estimate_particle_count
from engine.spec import ScenarioBase, ValidationError, format_validation_error, parse_spec
from service.config import Settings
from service.problems import ProblemError


def resolve_spec(body: Any, settings: Settings) -> ScenarioBase:
    """The validated spec; ProblemError(422) naming each bad field otherwise."""
    if not isinstance(body, dict):
        raise ProblemError(422, "The body must be a scenario spec (a JSON object).",
                           errors=[{"field": "(root)", "reason": "expected a JSON object"}])
    try:
        spec = parse_spec(body)
    except ValidationError as err:
        raise ProblemError(422, "The scenario spec is invalid.", errors=format_validation_error(err)) from None
    errors = []
    if spec.end_time > settings.max_end_time:
        errors.append({"field": "end_time", "reason": f"{spec.end_time} s exceeds the cap of "
                                                      f"{settings.max_end_time} s (JETSPH_MAX_END_TIME)"})
    try:
        particles = estimate_particle_count(spec)
    except (ValueError, ArithmeticError) as err:
        errors.append({"field": "particle_spacing", "reason": f"cannot estimate the particle count: {err}"})
    else:
        if particles > settings.max_particles:
            errors.append({"field": "particle_spacing",
                           "reason": f"about {particles} particles exceed the cap of {settings.max_particles} "
                                     "(JETSPH_MAX_PARTICLES); coarsen the spacing or shrink the geometry"})
    if errors:
        raise ProblemError(422, "The scenario spec exceeds the service's limits.", errors=errors)
    return spec
