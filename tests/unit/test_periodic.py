"""Periodic axes: a uniformly moving water block in a box periodic in x (and free in z, no gravity) is
an exact steady state. After it has moved 1.2 periods every particle is back inside the period, none is
lost, and density and velocity are unchanged (any missing image at the faces would show up as a density
or velocity disturbance there)."""
import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.scenarios import build
from engine.spec import parse_spec

DX, PERIOD, SPEED = 0.01, 0.1, 1.0  # [m], [m], [m/s]


def test_uniform_flow_through_periodic_faces():
    spec = parse_spec({
        "dimension": 2, "particle_spacing": DX, "end_time": 1.2 * PERIOD / SPEED, "output_interval": 0.12,
        "gravity": 0.0, "materials": {"water": {"sound_speed": 20.0}},
        "bodies": [{"lower": [0.0, 0.0], "upper": [PERIOD, 0.05], "velocity": [SPEED, 0.0]}],
        "periodic": [{"axis": "x", "lower": 0.0, "upper": PERIOD}]})
    sim = Simulation(build(spec))
    sim.initialise()
    rho0 = sim.field("density").copy()
    sim.advance_to(spec.end_time)
    x, rho, v = sim.field("position")[:, 0], sim.field("density"), sim.field("velocity")
    assert len(x) == len(rho0)  # no particle lost or duplicated (images are ghosts, not owned particles)
    assert x.min() >= 0.0 and x.max() < PERIOD
    assert np.abs(v[:, 0] - SPEED).max() < 1e-6 * SPEED and np.abs(v[:, 2]).max() < 1e-6 * SPEED
    assert np.abs(rho / 1000.0 - 1.0).max() < 1e-9
    travelled = x - sim.field("initial_position")[:, 0]  # initial positions wrap too: travel stays continuous
    assert travelled == pytest.approx(np.full(len(x), 1.2 * PERIOD), abs=1e-9)


def test_periodic_errors_name_the_field():
    from pydantic import ValidationError
    base = {"dimension": 2, "particle_spacing": DX, "end_time": 0.1, "output_interval": 0.1,
            "bodies": [{"lower": [0.0, 0.0], "upper": [PERIOD, 0.05]}]}
    with pytest.raises(ValidationError, match="periodic.0.axis"):
        parse_spec({**base, "periodic": [{"axis": "y", "lower": 0.0, "upper": PERIOD}]})
    with pytest.raises(ValidationError, match="bodies.0"):
        parse_spec({**base, "periodic": [{"axis": "x", "lower": 0.0, "upper": 0.6 * PERIOD}]})
    with pytest.raises(ValidationError, match="periodic.0.upper"):
        parse_spec({**base, "periodic": [{"axis": "x", "lower": 0.0, "upper": 0.03}]})
    with pytest.raises(ValidationError, match="domain"):
        parse_spec({**base, "domain": {"lower": [0.0, -1.0], "upper": [PERIOD, 1.0]},
                    "periodic": [{"axis": "x", "lower": 0.0, "upper": PERIOD}]})
    with pytest.raises(ValidationError, match="density_diffusion"):
        parse_spec({**base, "periodic": [{"axis": "z", "lower": 0.0, "upper": PERIOD}]})
