"""The Verlet skin on the cell sort (engine.sph.neighbours): reusing a sort while no particle has moved half
the skin must give the same run as sorting every step, up to summation order, with symmetry ghosts, walls and
periodic images refreshed in place between sorts."""
import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.scenarios import build
from engine.spec import parse_spec
from engine.sph.neighbours import moved_beyond

DX = 0.01  # [m]


def _run(spec_dict: dict, skin: float, steps: int) -> Simulation:
    spec = parse_spec({**spec_dict, "numerics": {"neighbour_skin": skin}})
    sim = Simulation(build(spec))
    sim.initialise()
    sim.advance_to(spec.end_time, max_steps=steps)
    return sim


def _by_origin(sim: Simulation, name: str) -> np.ndarray:
    origin = sim.field("initial_position")
    return sim.field(name)[np.lexsort(origin.T)]


def test_trigger_is_exact_and_catches_nan():
    reference = np.zeros((3, 3))
    real = np.zeros((60, 3))
    real[0, 1] = 0.5  # particle 1 moved 0.5 m along x
    assert not moved_beyond(real, reference, 3, 0.5)
    assert moved_beyond(real, reference, 3, 0.4999)
    real[0, 1] = 0.0
    real[2, 2] = np.nan
    assert moved_beyond(real, reference, 3, 1.0)


QUARTER_TANK = {  # a water block sloshing in the corner of a tank cut by two symmetry planes (3D quarter model)
    "dimension": 3, "particle_spacing": DX, "end_time": 1.0, "output_interval": 1.0,
    "materials": {"water": {"sound_speed": 20.0}},
    "bodies": [{"lower": [0.0, 0.0, 0.0], "upper": [0.08, 0.06, 0.1], "velocity": [0.3, 0.2, 0.0]}],
    "walls": [{"shape": "box", "lower": [0.0, 0.0, -0.03], "upper": [0.2, 0.12, 0.0]},  # floor, far walls
              {"shape": "box", "lower": [0.2, 0.0, -0.03], "upper": [0.23, 0.15, 0.2]},
              {"shape": "box", "lower": [0.0, 0.12, -0.03], "upper": [0.2, 0.15, 0.2]}],
    "symmetry_planes": [{"axis": "x", "position": 0.0}, {"axis": "y", "position": 0.0}]}


def test_skin_run_matches_a_sort_every_step():
    """60 steps: positions and velocities agree to 1e-9 of dx and of the speed (round-off: summation order)."""
    every = _run(QUARTER_TANK, 0.0, 60)
    reused = _run(QUARTER_TANK, 0.25, 60)
    assert every.sorts == every.steps + 1  # the sort of initialise, then one per step
    assert reused.sorts < every.sorts / 3
    assert np.abs(_by_origin(reused, "position") - _by_origin(every, "position")).max() < 1e-9 * DX
    assert np.abs(_by_origin(reused, "velocity") - _by_origin(every, "velocity")).max() < 1e-9 * 0.3


@pytest.mark.parametrize("skin", [0.0, 0.5])
def test_periodic_images_between_sorts(skin):
    """A water block moving at 1 m/s through the faces of the shortest period allowed (two supports): with the
    largest skin, particles leave the period between sorts and their images must follow."""
    period = 4.0 * 1.3 * DX
    spec = {"dimension": 2, "particle_spacing": DX, "end_time": 0.05, "output_interval": 0.05, "gravity": 0.0,
            "materials": {"water": {"sound_speed": 20.0}},
            "bodies": [{"lower": [0.0, 0.0], "upper": [period, 0.05], "velocity": [1.0, 0.0]}],
            "periodic": [{"axis": "x", "lower": 0.0, "upper": period}]}
    sim = _run(spec, skin, 10_000)
    assert sim.time == pytest.approx(0.05)
    v, rho = sim.field("velocity"), sim.field("density")
    assert np.abs(v[:, 0] - 1.0).max() < 1e-6 and np.abs(v[:, 2]).max() < 1e-6
    assert np.abs(rho / 1000.0 - 1.0).max() < 1e-9
    if skin > 0:
        assert sim.sorts < sim.steps / 2
