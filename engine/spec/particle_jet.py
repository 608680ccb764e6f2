"""The `particle_jet` scenario spec: a waterjet carrying elastic steel shot onto a rock block (papers 002/003)."""
from __future__ import annotations

from typing import ClassVar, Literal

from pydantic import Field, model_validator

from engine.spec.base import Frozen
from engine.spec.materials import ElasticMaterial, FailureSpec, SolidMaterial
from engine.spec.models import ADVANCED, SCENARIO_MODELS, ScenarioBase
from engine.spec.presets import PRESETS, check_rock_preset, preset

MIN_SHOT_CELLS = 6  # lattice spacings across a shot, at least (engine.scenarios.particle_jet: why)


class ShotSpec(Frozen):
    """The steel shot the jet carries, seeded at random (from `seed`) through the jet column."""

    diameter: float = Field(1.0e-3, gt=0, description="Shot diameter d_p [m] (paper 003: 0.5-2.5 mm). In 2D a "
                            "shot is a cylinder across the plane (plane strain), not a sphere.")
    concentration: float = Field(0.02, ge=0, le=0.3, description="Volume fraction of shot in the jet column "
                                 "C_p [-] (paper 003: 0.005-0.05); in 2D the area fraction of the jet sheet. The "
                                 "lead shot counts towards it; metrics report the fraction reached.")
    seed: int = Field(0, ge=0, description="Seed of the random shot positions [-]: the same seed, the same jet.")
    lead_on_axis: bool = Field(True, description="Put the first shot on the jet axis at the column's leading "
                               "edge, so every run has an impact on the axis; False: all shots random.")
    material: str = Field("steel", description="Name of an elastic solid preset (jetsph presets) for the shot.")
    material_overrides: dict[str, float | str | dict] = Field(
        default_factory=dict, description="Fields of the shot preset to override (SI).", json_schema_extra=ADVANCED)


class ParticleJetSpec(ScenarioBase):
    """A jet of water and steel shot on a rock block (papers 002/003).

    Geometry as the waterjet and pulsed_jet scenarios: rock surface z = 0, jet axis x = 0 (, y = 0), a half
    (2D) or quarter (3D) model on symmetry planes, non-reflecting layers in the block's far side(s) and bottom
    (paper 003: non-reflecting sides and bottom). The jet is a column of water of the nozzle's diameter and
    length jet_velocity x duration, pre-placed in flight with its leading edge `standoff` above the rock and
    moving at the jet speed; the shot ride in it at the same speed. The flight from the nozzle is not
    simulated (no spreading, no drag), so the standoff only delays the impact.
    """

    scenario: Literal["particle_jet"] = "particle_jet"
    DEFAULT_METRICS: ClassVar[tuple[str, ...]] = (
        "scenario.impact_depth_m", "scenario.breaking_volume", "scenario.crater_diameter_m",
        "scenario.efficiency_factor", "scenario.shots.rebounds", "run.wall_time_s")
    particle_spacing: float = Field(1.0e-4, gt=0, description="Lattice spacing dx [m].")
    end_time: float = Field(2.0e-5, gt=0, description="Simulated time to reach [s].")
    output_interval: float = Field(1.0e-6, gt=0, description="Simulated time between snapshots [s]; the shot "
                                   "statistics (impacts, rebounds, collisions) are read at this interval.")
    outflow: bool = Field(True, description="True: splash, rebounding shot and fragments leaving the domain are "
                          "taken out (kind 3, counted in metrics); False: they stop the run as `escaped`.")
    nozzle_diameter: float = Field(4.0e-3, gt=0, description="Jet (nozzle) diameter d_n [m]; papers 002/003 do "
                                   "not give theirs (flag L).")
    jet_velocity: float = Field(200.0, gt=0, le=1000.0, description="Speed of the water and shot at impact [m/s] "
                                "(paper 003 Table 4: 100-240 m/s).")
    duration: float = Field(1.0e-5, gt=0, description="Time the jet column takes to pass [s]: its length is "
                            "jet_velocity x duration.")
    standoff: float = Field(2.0e-4, gt=0, description="Distance from the column's leading edge to the rock at "
                            "t = 0 [m]. The flight from the nozzle is not simulated, so this is not paper 002's "
                            "nozzle standoff (10-40 mm): it only delays the impact by standoff / jet_velocity.")
    shot: ShotSpec = Field(default_factory=ShotSpec, description="The steel shot.")
    rock: str = Field("granite_hjc", description="Name of a rock preset (jetsph presets): granite_hjc (paper 003's "
                      "hot dry rock), kimachi_sandstone_hjc, or an elastic one (granite, kimachi_sandstone, ...).")
    rock_overrides: dict[str, float | str | dict] = Field(
        default_factory=dict, description="Fields of the rock preset to override (SI).", json_schema_extra=ADVANCED)
    failure: FailureSpec | None = Field(None, description="Failure criterion of the rock; None: the preset's "
                                        "(granite_hjc: erosion at plastic strain 0.004, paper 003).")
    broken_damage: float = Field(1.0, gt=0, le=1, description="Breaking rule: a rock particle is broken once it "
                                 "has failed (eroded) or its damage D reaches this level [-].")
    rock_width: float | None = Field(None, gt=0, description="Full width of the rock block across the jet [m] "
                                     "(square in 3D); None: 3 nozzle diameters.")
    rock_depth: float | None = Field(None, gt=0, description="Depth of the rock block [m]; None: 2 nozzle diameters.")
    absorbing_thickness: float | None = Field(None, ge=0, description="Thickness of the non-reflecting layers "
                                              "inside the block's far side(s) and bottom [m]; None: 10 spacings; "
                                              "0: walls instead.")
    confining_pressure: float = Field(0.0, ge=0, le=2.0e8, description="Confining pressure P_c [Pa] (paper 003 "
                                      "Table 4: 0-50 MPa): the rock starts under the in-situ stress -P_c I and "
                                      "every free face, the impact face and the jet's surface included, carries "
                                      "P_c, as at the bottom of a borehole whose fluid stands at P_c "
                                      "(engine.boundaries.confinement).")
    water_model: Literal["tait", "mie_gruneisen"] = Field(
        "mie_gruneisen", description="Water EOS: 'mie_gruneisen' (paper 003 eq. 5) or 'tait' (gamma = 7); both "
        "with the sound speed of real water, 1480 m/s.", json_schema_extra=ADVANCED)
    wall_layers: int = Field(3, ge=1, le=6, description="Layers of wall particles where no absorbing layer "
                             "frees the face [-].", json_schema_extra=ADVANCED)

    @property
    def ambient_pressure(self) -> float:
        """The confining pressure [Pa]: what every free surface stands at."""
        return self.confining_pressure

    @property
    def column_length(self) -> float:
        """Length of the jet column [m]."""
        return self.jet_velocity * self.duration

    @property
    def resolved_rock_width(self) -> float:
        """Full block width [m]."""
        return self.rock_width if self.rock_width is not None else 3.0 * self.nozzle_diameter

    @property
    def resolved_rock_depth(self) -> float:
        """Block depth [m]."""
        return self.rock_depth if self.rock_depth is not None else 2.0 * self.nozzle_diameter

    @property
    def resolved_absorbing_thickness(self) -> float:
        """Non-reflecting layer thickness [m]."""
        if self.absorbing_thickness is not None:
            return self.absorbing_thickness
        return 10.0 * self.particle_spacing

    def rock_material(self) -> SolidMaterial:
        """The rock preset with overrides and the failure spec applied."""
        extra = {"failure": self.failure.model_dump()} if self.failure is not None else {}
        return preset(self.rock, **{**self.rock_overrides, **extra})

    def shot_material(self) -> ElasticMaterial:
        """The shot preset with its overrides."""
        return preset(self.shot.material, **self.shot.material_overrides)

    @model_validator(mode="after")
    def _check(self) -> ParticleJetSpec:
        dx, shot = self.particle_spacing, self.shot
        if self.axisymmetric:
            raise ValueError("dimension: 'axisymmetric' is not offered for particle_jet: a stream of shot is not a "
                             "body of revolution (each ring would be a torus of steel), and a steel ball moving "
                             "through water along the axis is unstable in the ring model (README, 'Axisymmetric "
                             "mode'); use 2 or 3")
        if shot.diameter < MIN_SHOT_CELLS * dx * (1.0 - 1e-9):
            raise ValueError(f"shot.diameter: {shot.diameter} m is under {MIN_SHOT_CELLS} particle spacings; "
                             "refine particle_spacing (a coarser shot is mostly its contact's 2h cushion)")
        if shot.material not in PRESETS or not isinstance(PRESETS[shot.material]["material"], ElasticMaterial):
            elastic = sorted(k for k, e in PRESETS.items() if isinstance(e["material"], ElasticMaterial))
            raise ValueError(f"shot.material: {shot.material!r} is not an elastic preset; known: {elastic}")
        try:
            self.shot_material()
        except Exception as exc:  # noqa: BLE001 - reported with the field named
            raise ValueError(f"shot.material_overrides: {exc}") from None
        if self.nozzle_diameter < max(shot.diameter, 4.0 * dx):
            raise ValueError("nozzle_diameter: must be at least the shot diameter and 4 particle spacings")
        if self.column_length < shot.diameter + 2.0 * dx:
            raise ValueError("duration: the jet column (jet_velocity x duration) must be longer than one shot "
                             "diameter plus 2 spacings")
        half, depth = 0.5 * self.resolved_rock_width, self.resolved_rock_depth
        if half < self.nozzle_diameter or depth < 10.0 * dx:
            raise ValueError("rock_width: must be at least 2 nozzle diameters (rock_depth at least 10 spacings)")
        if self.resolved_absorbing_thickness > 0.5 * min(half, depth):
            raise ValueError("absorbing_thickness: must be under half the rock depth and a quarter of its width")
        check_rock_preset(self.rock, self.rock_overrides)
        if self.output_interval > self.end_time:
            raise ValueError("output_interval: must not exceed end_time")
        return self


SCENARIO_MODELS["particle_jet"] = ParticleJetSpec
