"""Turn a submitted body into a resolved spec and its resource estimate: the engine's validation plus the
service's caps, with every problem reported as a (field, reason) pair for a 422."""
from __future__ import annotations

from typing import Any

from engine.spec import ScenarioBase, ValidationError, format_validation_error, parse_spec
from service.config import Settings
from service.estimate import SpecEstimate, estimate
from service.problems import ProblemError


def parse_body(body: Any) -> ScenarioBase:
    """The validated spec; ProblemError(422) naming each bad field otherwise."""
    if not isinstance(body, dict):
        raise ProblemError(422, "The body must be a scenario spec (a JSON object).",
                           errors=[{"field": "(root)", "reason": "expected a JSON object"}])
    try:
        return parse_spec(body)
    except ValidationError as err:
        raise ProblemError(422, "The scenario spec is invalid.", errors=format_validation_error(err)) from None


def estimate_spec(spec: ScenarioBase, settings: Settings, throughput: float | None = None) -> SpecEstimate:
    """The spec's estimate at `throughput` (measured), else at the configured one; 422 naming
    particle_spacing when its sizes cannot be estimated."""
    try:
        return estimate(spec, throughput=throughput or settings.throughput, measured=throughput is not None)
    except (ValueError, ArithmeticError) as err:
        raise ProblemError(422, "The scenario spec cannot be sized.", errors=[
            {"field": "particle_spacing", "reason": f"cannot estimate the particle count: {err}"}]) from None


def _gib(n: float) -> str:
    return f"{n / 2**30:.3g} GiB"


def limit_errors(spec: ScenarioBase, est: SpecEstimate, settings: Settings) -> list[dict[str, str]]:
    """Each cap the spec exceeds, as (field to change, reason naming the estimate and the setting)."""
    memory_field = "output_interval" if 2 * est.series_bytes > est.memory_bytes else "particle_spacing"
    checks = [  # (over the cap, field, what is estimated, the cap, setting)
        (spec.end_time > settings.max_end_time, "end_time", f"the simulated time of {spec.end_time} s",
         f"{settings.max_end_time} s", "JETSPH_MAX_END_TIME"),
        (est.particles > settings.max_particles, "particle_spacing", f"the particle count of about {est.particles}",
         f"{settings.max_particles}", "JETSPH_MAX_PARTICLES"),
        (est.outputs > settings.max_outputs, "output_interval", f"the snapshot count of {est.outputs}",
         f"{settings.max_outputs}", "JETSPH_MAX_OUTPUTS"),
        (est.samples > settings.max_samples, "output_interval", f"the time-series row count of {est.samples}",
         f"{settings.max_samples}", "JETSPH_MAX_SAMPLES"),
        (est.steps > settings.max_steps, "end_time", (f"the step count of about {est.steps} "
         f"(dt = {est.dt_s:.3g} s)"), f"{settings.max_steps}", "JETSPH_MAX_STEPS"),
        (est.wall_s > settings.max_wall_s, "end_time", (f"the stepping wall time of about {est.wall_s:.3g} s "
         f"at {est.throughput:.3g} particle-steps/s"), f"{settings.max_wall_s} s", "JETSPH_MAX_WALL_S"),
        (est.memory_bytes > settings.max_memory_bytes, memory_field, f"the memory of about {_gib(est.memory_bytes)}",
         _gib(settings.max_memory_bytes), "JETSPH_MAX_MEMORY_BYTES"),
        (est.disk_bytes > settings.max_disk_bytes, "output_interval",
         f"the file size of about {_gib(est.disk_bytes)}", _gib(settings.max_disk_bytes), "JETSPH_MAX_DISK_BYTES"),
    ]
    return [{"field": field, "reason": f"{what} exceeds the cap of {cap} ({setting})"}
            for over, field, what, cap, setting in checks if over]


def resolve_spec(body: Any, settings: Settings, throughput: float | None = None) -> tuple[ScenarioBase, SpecEstimate]:
    """The validated spec and its estimate; ProblemError(422) naming each bad field or exceeded cap
    (with the estimate, so a client can show what it would cost)."""
    spec = parse_body(body)
    est = estimate_spec(spec, settings, throughput)
    errors = limit_errors(spec, est, settings)
    if errors:
        raise ProblemError(422, "The scenario spec exceeds the service's limits.", errors=errors,
                           extra={"estimate": est.model_dump()})
    return spec, est
