"""Non-reflecting boundary (engine.boundaries.absorbing) against 1D elastic wave theory.

A 2 mm striker hits a Kimachi sandstone bar (plane strain, 8 mm high) at v0: a compressive pulse twice the
striker long runs down the bar at cP (Graff, "Wave Motion in Elastic Solids", 1975, §2.1). At a free end it
reflects whole (reflection coefficient -1); through a matched Lysmer–Kuhlemeyer boundary nothing returns.
Read at 16 us, when the pulse reflected at x = 20 mm is back in the middle of the bar, the kinetic energy in
x < 16 mm of three runs: a 60 mm bar (the control: nothing reflected yet, the same incident pulse and its
lateral ringing), the 20 mm bar with a free end, and the 20 mm bar with an absorbing layer at its end.
Reflected energy fraction R = (E_layer - E_control) / (E_free - E_control): 1 for the free end by
construction, 0 for a perfect boundary. Measured (dx 0.2 mm, k = 3): 0.4 mm layer (2 dx) 0.9 %, 4 mm layer
-2.7 % (below the control: the layer also takes lateral ringing that reaches it); the tolerance is 5 %. A
layer ten times too stiff (k = 30) must reflect more than 5 % (measured 40 %; k = 1, too soft: 25 %), so the
test can fail.
"""
from __future__ import annotations

import numpy as np
import pytest

from engine.integrate.simulation import Simulation
from engine.scenarios import build
from engine.spec.models import AbsorbingLayer, BoxBody, CustomSpec
from engine.spec.presets import preset

V0 = 2.0  # striker speed [m/s] (strain ~ 1e-3: linear)
DX = 2.0e-4  # [m]
LENGTH, STRIKER, HALF_HEIGHT, READ_UPTO = 0.02, 0.002, 0.004, 0.016  # [m]
T_READ = 1.6e-5  # [s]


def _kinetic_energy_fraction(layers, length=LENGTH) -> float:
    """Kinetic energy in x < READ_UPTO at T_READ over the striker's initial kinetic energy."""
    rock = preset("kimachi_sandstone", failure={"criterion": "none"})
    spec = CustomSpec(
        dimension=2, particle_spacing=DX, end_time=T_READ, output_interval=T_READ, gravity=0.0,
        materials={"rock": rock}, absorbing_layers=layers,
        bodies=[BoxBody(material="rock", lower=(-STRIKER, -HALF_HEIGHT), upper=(0.0, HALF_HEIGHT), velocity=(V0, 0.0)),
                BoxBody(material="rock", lower=(0.0, -HALF_HEIGHT), upper=(length, HALF_HEIGHT))])
    sim = Simulation(build(spec))
    sim.initialise()
    m, v = sim.field("mass"), sim.field("velocity")
    e0 = 0.5 * float(np.sum(m * np.sum(v ** 2, axis=1)))
    sim.advance_to(T_READ)
    m, v, x = sim.field("mass"), sim.field("velocity"), sim.field("position")[:, 0]
    return 0.5 * float(np.sum((m * np.sum(v ** 2, axis=1))[x < READ_UPTO])) / e0


@pytest.fixture(scope="module")
def references():
    return _kinetic_energy_fraction([], length=0.06), _kinetic_energy_fraction([])


def _reflected(references, **layer) -> float:
    control, free = references
    assert free > control + 0.1, references  # the free end's reflection is there to be absorbed
    e = _kinetic_energy_fraction([AbsorbingLayer(axis="x", side="upper", face=LENGTH, **layer)])
    return (e - control) / (free - control)


@pytest.mark.parametrize("thickness", [2 * DX, 20 * DX])
def test_matched_layer_lets_the_pulse_out(references, thickness):
    assert _reflected(references, thickness=thickness) < 0.05


def test_stiff_layer_reflects(references):
    assert _reflected(references, thickness=20 * DX, strength=30.0) > 0.05
