"""The `overtopping_scour` scenario spec: a caisson breakwater on a saturated rubble mound, scoured on its
harbour side by the water overtopping the caisson, with or without seepage through the mound (paper 004)."""
from __future__ import annotations

import math
from typing import ClassVar, Literal

from pydantic import Field, model_validator

from engine.spec.base import Frozen
from engine.spec.materials import DruckerPragerSoil
from engine.spec.models import ADVANCED, SCENARIO_MODELS, ScenarioBase
from engine.spec.presets import PRESETS, preset

# Paper 004 Table 2: head difference [m], and whether the mound is widened and raised (C) and carries a sheet
# pile (D). Case B2's 7.5 cm is the simulations' (the experiments' B2 was 6.0 cm, Table 1).
CASES: dict[str, dict] = {
    "A": {"head_difference": 0.0, "widened": False, "sheet_pile": False},
    "B1": {"head_difference": 0.05, "widened": False, "sheet_pile": False},
    "B2": {"head_difference": 0.075, "widened": False, "sheet_pile": False},
    "C": {"head_difference": 0.05, "widened": True, "sheet_pile": False},
    "D": {"head_difference": 0.05, "widened": True, "sheet_pile": True},
}


class Gauge(Frozen):
    """A pore-pressure gauge in the harbour-side mound (paper 004 Fig. 1b; its positions are not tabulated)."""

    name: str = Field(pattern=r"^[A-Za-z][A-Za-z0-9_]{0,31}$", description="Name (timeseries column prefix).")
    offset: float = Field(description="Distance from the caisson's harbour-side face towards the harbour [m].")
    depth: float = Field(gt=0, description="Depth below the original mound crest [m].")


def _default_gauges() -> list[Gauge]:
    """A 2 x 2 square under the harbour-side berm, 4 cm apart (a modelling choice: the paper draws, but does
    not give, its four gauges' positions)."""
    return [Gauge(name="g1", offset=0.02, depth=0.02), Gauge(name="g2", offset=0.06, depth=0.02),
            Gauge(name="g3", offset=0.02, depth=0.06), Gauge(name="g4", offset=0.06, depth=0.06)]


class OvertoppingScourSpec(ScenarioBase):
    """Overtopping scour of a caisson breakwater's rubble mound, 2D (paper 004's 1/200 Kamaishi model).

    Geometry (x along the breakwater's cross-section towards the harbour, z up, floor at z = 0): a trapezoidal
    mound centred on x = 0 with the caisson (rigid, wall particles) on its crest, centred too. The sea lies at
    x < 0, the harbour at x > 0. The harbour water level is the caisson crown less the fall height z_f; the sea
    level is higher by the head difference h, so water seeps under the caisson through the saturated mound.
    The harbour ends in a weir at its level, over which the water leaves the model (taken out), so its level
    holds while the overtopping water arrives. The overtopping nappe leaves the crown's harbour edge
    horizontally at the critical speed (q g)^(1/3) with the critical depth (q^2 / g)^(1/3) (a broad crest) and
    falls z_f onto the harbour side.

    Time line: dynamic relaxation under gravity (damped) for gravity_loading_time; then free seepage until
    overtopping_start (paper 004: about 2 s of seepage before the overtopping for cases B-D; here every case
    gets the same time, so case A settles for as long as the others seep); then the overtopping to end_time.
    """

    scenario: Literal["overtopping_scour"] = "overtopping_scour"
    DEFAULT_METRICS: ClassVar[tuple[str, ...]] = (
        "scenario.scour.max_depth_m", "scenario.scour.max_width_m", "scenario.scour.eroded_area_m2",
        "scenario.gradients.i_y_max", "scenario.seepage.discharge_m2_s", "run.wall_time_s")
    dimension: Literal[2] = Field(2, description="2 (the x–z cross-section, plane strain), as in paper 004.")
    particle_spacing: float = Field(5.0e-3, gt=0, description="Lattice spacing dx [m] (paper 004: 5 mm).")
    end_time: float = Field(3.7, gt=0, description="Simulated time to reach [s] (default: 2 s of seepage, then "
                            "1.7 s of overtopping, paper 004's case A duration).")
    output_interval: float = Field(0.1, gt=0, description="Simulated time between snapshots [s]; the scour "
                                   "profile is read from the snapshots.")
    sample_interval: float | None = Field(0.01, gt=0, description="Simulated time between time-series rows "
                                          "(gauges) [s].", json_schema_extra=ADVANCED)
    outflow: bool = Field(True, description="True: water leaving over the weir (or splash leaving the domain) "
                          "is taken out (kind 3, counted in metrics); False: it stops the run as `escaped`.")
    case: Literal["A", "B1", "B2", "C", "D"] = Field(
        "B1", description="Paper 004 Table 2 case: A overtopping only (h = 0); B1 and B2 overtopping with seepage "
        "(h = 5 and 7.5 cm); C as B1 with the harbour-side mound widened and raised by cover_thickness; D as C "
        "with a sheet pile under the caisson's harbour-side edge.")
    head_difference: float | None = Field(None, ge=0, description="Sea level above the harbour level h [m]; "
                                          "None: the case's (0, 0.05, 0.075, 0.05, 0.05).")
    discharge: float = Field(0.015, gt=0, description="Overtopping discharge q per metre of breakwater "
                             "[m^3/s/m] (paper 004 simulations: 0.015).")
    fall_height: float = Field(0.135, gt=0, description="Fall height z_f from the caisson crown to the harbour "
                               "water level [m] (paper 004 simulations: 0.135).")
    overtopping_start: float = Field(2.0, ge=0, description="Time the overtopping starts [s] (the seepage phase "
                                     "before it; paper 004: about 2 s).")
    mound_height: float = Field(0.10, gt=0, description="Mound height above the floor [m] (paper 004's "
                                "simulations: 10 cm; the experiments' 16.5 cm).")
    mound_crest_width: float = Field(0.225, gt=0, description="Width of the mound's crest [m] (paper 004: 22.5 cm).")
    mound_slope: float = Field(2.0, gt=0, description="Side slopes, horizontal per vertical [-] (paper 004's "
                               "22.5 cm crest and 88.5 cm base over 16.5 cm: 2.0).")
    caisson_height: float = Field(0.125, gt=0, description="Caisson height above the mound crest [m] (paper 004: "
                                  "12.5 cm).")
    caisson_width: float = Field(0.10, gt=0, description="Caisson width [m] (paper 004: 10 cm).")
    cover_thickness: float = Field(0.01, gt=0, description="Cases C and D: the soil layer added over the "
                                   "harbour-side crest and slope [m] (paper 004: 1 cm).")
    sheet_pile_depth: float = Field(0.07, gt=0, description="Case D: the sheet pile's depth below the mound crest "
                                    "[m], under the caisson's harbour-side edge (the paper gives none: a "
                                    "modelling choice).")
    sea_length: float = Field(0.10, gt=0, description="Sea basin beyond the mound's seaside toe [m].")
    harbour_length: float = Field(0.25, gt=0, description="Harbour basin from the mound's harbour-side toe to the "
                                  "weir [m].")
    soil: str = Field("mound_kamaishi", description="Name of a two-phase soil preset (jetsph presets): "
                      "mound_kamaishi (paper 004 Table 3).")
    soil_overrides: dict[str, float | str | None] = Field(
        default_factory=dict, description="Fields of the soil preset to override (SI, e.g. permeability).",
        json_schema_extra=ADVANCED)
    water_sound_speed: float = Field(50.0, gt=0, description="Artificial sound speed c0 of the water [m/s]: "
                                     "at least ten times the nappe's impact speed sqrt(v_c^2 + 2 g z_f) (1.7 m/s "
                                     "by default); up to the soil's P-wave speed (126 m/s) it costs no time step.",
                                     json_schema_extra=ADVANCED)
    gravity_loading_time: float = Field(0.1, ge=0, description="Dynamic relaxation under gravity at the start "
                                        "[s] (paper 004's gravity loading with a damping force).",
                                        json_schema_extra=ADVANCED)
    gravity_loading_damping: float = Field(200.0, ge=0, description="Damping rate zeta of that relaxation "
                                           "dv/dt = -zeta v [1/s].", json_schema_extra=ADVANCED)
    gauges: list[Gauge] = Field(default_factory=_default_gauges, max_length=8, description="Pore-pressure "
                                "gauges; i_x and i_y come from the first four as a square (g1 g2 on top, "
                                "g3 g4 under them).")
    scour_threshold: float | None = Field(None, gt=0, description="A column is scoured where its soil surface "
                                          "has dropped by more than this [m]; None: one particle spacing.")

    @property
    def resolved_head_difference(self) -> float:
        """Sea level above harbour level [m]."""
        return self.head_difference if self.head_difference is not None else CASES[self.case]["head_difference"]

    @property
    def widened(self) -> bool:
        """Whether the harbour-side mound carries the cover layer (cases C, D)."""
        return CASES[self.case]["widened"]

    @property
    def sheet_pile(self) -> bool:
        """Whether a sheet pile stands under the caisson's harbour-side edge (case D)."""
        return CASES[self.case]["sheet_pile"]

    @property
    def crown_level(self) -> float:
        """Caisson crown above the floor [m]."""
        return self.mound_height + self.caisson_height

    @property
    def harbour_level(self) -> float:
        """Harbour water level above the floor [m]: crown less the fall height."""
        return self.crown_level - self.fall_height

    @property
    def sea_level(self) -> float:
        """Sea water level above the floor [m]."""
        return self.harbour_level + self.resolved_head_difference

    @property
    def resolved_scour_threshold(self) -> float:
        """Surface drop that counts as scour [m]."""
        return self.scour_threshold if self.scour_threshold is not None else self.particle_spacing

    def nappe(self) -> dict:
        """Critical depth (q^2/g)^(1/3) [m] and speed (q g)^(1/3) [m/s] at the crown, and paper 004 eq. 1's
        whirlpool diameter R = g^(-1/4) q^(1/2) z_f^(1/4) (Noguchi et al.) [m]."""
        q, g = self.discharge, self.gravity
        return {"critical_depth_m": (q * q / g) ** (1.0 / 3.0), "critical_speed_m_s": (q * g) ** (1.0 / 3.0),
                "whirlpool_diameter_m": g ** -0.25 * math.sqrt(q) * self.fall_height ** 0.25,
                "impact_speed_m_s": math.sqrt((q * g) ** (2.0 / 3.0) + 2.0 * g * self.fall_height)}

    def soil_material(self) -> DruckerPragerSoil:
        """The soil preset with the overrides applied."""
        return preset(self.soil, **self.soil_overrides)

    @model_validator(mode="after")
    def _check(self) -> OvertoppingScourSpec:
        dx = self.particle_spacing
        if self.soil not in PRESETS or not isinstance(PRESETS[self.soil]["material"], DruckerPragerSoil):
            soils = sorted(k for k, e in PRESETS.items() if isinstance(e["material"], DruckerPragerSoil))
            raise ValueError(f"soil: {self.soil!r} is not a soil preset; known: {soils}")
        try:
            soil = self.soil_material()
        except Exception as exc:  # noqa: BLE001 - reported with the field named
            raise ValueError(f"soil_overrides: {exc}") from None
        if soil.hydraulic_conductivity is None:
            raise ValueError("soil_overrides: the mound needs a permeability (or grain_diameter): it is saturated")
        if self.mound_height < 6.0 * dx or self.caisson_width < 4.0 * dx:
            raise ValueError("particle_spacing: the mound must be at least 6 spacings high and the caisson 4 wide")
        if self.caisson_width >= self.mound_crest_width:
            raise ValueError("caisson_width: must be under mound_crest_width (the caisson stands on the crest)")
        if not 2.0 * dx <= self.harbour_level <= self.mound_height + (self.cover_thickness if self.widened else 0):
            raise ValueError(f"fall_height: puts the harbour level at {self.harbour_level:.4g} m above the floor; "
                             "it must lie between 2 spacings and the mound crest (fall_height between "
                             "caisson_height and the crown height)")
        if self.sea_level >= self.crown_level - 2.0 * dx:
            raise ValueError("head_difference: the sea would overtop the caisson")
        if self.sheet_pile and self.sheet_pile_depth > self.mound_height - 2.0 * dx:
            raise ValueError("sheet_pile_depth: must stop at least 2 spacings above the floor")
        if self.overtopping_start >= self.end_time:
            raise ValueError("overtopping_start: must be before end_time")
        if self.gravity_loading_time > self.overtopping_start:
            raise ValueError("gravity_loading_time: must not exceed overtopping_start")
        if self.output_interval > self.end_time:
            raise ValueError("output_interval: must not exceed end_time")
        if self.numerics.damping_rate != 0.0:
            raise ValueError("numerics.damping_rate: must be 0 here; gravity_loading_damping sets the relaxation")
        if self.gravity <= 0.0:
            raise ValueError("gravity: the scenario needs gravity")
        half_base = 0.5 * self.mound_crest_width + self.mound_slope * self.mound_height
        for k, g in enumerate(self.gauges):
            x = 0.5 * self.caisson_width + g.offset
            if g.depth >= self.mound_height or abs(x) > half_base:
                raise ValueError(f"gauges.{k}: lies outside the mound")
        if len({g.name for g in self.gauges}) < len(self.gauges):
            raise ValueError("gauges: names must be distinct")
        if len(self.gauges) < 4:
            raise ValueError("gauges: give at least four (the first four form the gradient square)")
        return self


SCENARIO_MODELS["overtopping_scour"] = OvertoppingScourSpec
