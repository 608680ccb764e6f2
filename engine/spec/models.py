"""Frozen pydantic scenario specs: the one definition of a scenario used by the CLI, the API and the job store.

Conventions: SI units everywhere; vertical is the last coordinate (z). A 2D scenario lives in the x–z
plane, so every vector in a 2D spec has two components (x, z); 3D vectors have three (x, y, z).
"""
from __future__ import annotations

from typing import Annotated, Any, ClassVar, Literal

from pydantic import ConfigDict, Field, Strict, model_validator

from engine.spec.base import Frozen, _tagged
from engine.spec.materials import FailureSpec, FluidMaterial, Material, SolidMaterial
from engine.spec.presets import check_rock_preset, preset

Vector = Annotated[tuple[float, ...], Strict(False)]
"""A point or vector; a JSON/TOML array becomes the tuple (its items stay strict numbers)."""
SAMPLES_PER_OUTPUT = 20  # time-series rows per output interval unless sample_interval says otherwise
ADVANCED = {"x-advanced": True}  # json_schema_extra of a field that forms show under "advanced"


# ---------------------------------------------------------------------------------------------- geometry
class BoxBody(Frozen):
    """An axis-aligned box filled with particles of one material on a cubic lattice of the spacing."""

    shape: Literal["box"] = "box"
    material: str = Field("water", description="Name of a material in the scenario's `materials`.")
    lower: Vector = Field(description="Lower corner [m] (2 components in 2D: x, z; 3 in 3D).")
    upper: Vector = Field(description="Upper corner [m].")
    velocity: Vector | None = Field(None, description="Initial velocity [m/s]; None is at rest.")
    held: bool = Field(False, description="True: a clamp, or with a velocity a driven punch. Its particles keep "
                       "their initial velocity (and move with it) but take part in every sum (a solid clamp "
                       "carries stress and bending moment); the acceleration field of its particles is the "
                       "force the rest of the model puts on it, per unit mass.")
    contact_body: int = Field(0, ge=0, description="Contact body id [-]: solids of different ids meet in a "
                              "frictionless contact that pushes and never pulls (engine.sph.pairs.solid_contact); "
                              "bodies of the same id (default 0) are one continuum.", json_schema_extra=ADVANCED)


class CylinderBody(Frozen):
    """A circular cylinder (a disc in 2D) filled with particles of one material."""

    shape: Literal["cylinder"] = "cylinder"
    material: str = Field("water", description="Name of a material in the scenario's `materials`.")
    center: Vector = Field(description="Centre of the base [m] (2D: centre of the disc).")
    radius: float = Field(gt=0, description="Radius [m].")
    length: float = Field(0.0, ge=0, description="Length along +z [m] (3D only; ignored in 2D).")
    velocity: Vector | None = Field(None, description="Initial velocity [m/s]; None is at rest.")
    held: bool = Field(False, description="True: a clamp (see BoxBody.held).")
    contact_body: int = Field(0, ge=0, description="Contact body id [-]: solids of different ids meet in a "
                              "frictionless contact that pushes and never pulls (engine.sph.pairs.solid_contact); "
                              "bodies of the same id (default 0) are one continuum.", json_schema_extra=ADVANCED)


class SphereBody(Frozen):
    """A ball (a disc in 2D) filled with particles of one material."""

    shape: Literal["sphere"] = "sphere"
    material: str = Field("water", description="Name of a material in the scenario's `materials`.")
    center: Vector = Field(description="Centre [m].")
    radius: float = Field(gt=0, description="Radius [m].")
    velocity: Vector | None = Field(None, description="Initial velocity [m/s]; None is at rest.")
    held: bool = Field(False, description="True: a clamp (see BoxBody.held).")
    contact_body: int = Field(0, ge=0, description="Contact body id [-]: solids of different ids meet in a "
                              "frictionless contact that pushes and never pulls (engine.sph.pairs.solid_contact); "
                              "bodies of the same id (default 0) are one continuum.", json_schema_extra=ADVANCED)


Body = _tagged("box", "shape", BoxBody, CylinderBody, SphereBody)


class WallBox(Frozen):
    """A solid box of fixed boundary particles (several layers when thick)."""

    shape: Literal["box"] = "box"
    lower: Vector = Field(description="Lower corner of the solid region [m].")
    upper: Vector = Field(description="Upper corner of the solid region [m].")
    condition: Literal["no_slip", "free_slip"] = Field("no_slip", description="Tangential condition.")


class Tank(Frozen):
    """An open-topped tank: floor and side walls of `layers` particle layers around an inner box."""

    shape: Literal["tank"] = "tank"
    inner_lower: Vector = Field(description="Lower corner of the fluid space inside the tank [m].")
    inner_upper: Vector = Field(description="Upper corner of the fluid space [m] (top is open).")
    layers: int = Field(3, ge=1, le=6, description="Wall thickness in particle layers [-] "
                        "(3 covers the kernel support of 2h at h = 1.3 dx).")
    condition: Literal["no_slip", "free_slip"] = Field("no_slip", description="Tangential condition.")


Wall = _tagged("box", "shape", WallBox, Tank)


class SymmetryPlane(Frozen):
    """A mirror plane normal to a coordinate axis; particles on the negative side are mirrored."""

    axis: Literal["x", "y"] = Field(description="Normal axis of the plane (y only in 3D).")
    position: float = Field(0.0, description="Coordinate of the plane [m]; the model lies above it.")


class Probe(Frozen):
    """A named point that records kernel-interpolated pressure and velocity over time."""

    name: str = Field(pattern=r"^[A-Za-z][A-Za-z0-9_]{0,31}$", description="Column prefix in timeseries.csv.")
    position: Vector = Field(description="Probe position [m].")


class AbsorbingLayer(Frozen):
    """A non-reflecting boundary: a sponge layer inside a face of the model that lets waves out
    (engine.boundaries.absorbing). A layer that damps only solids ends in a free face: walls behind its face
    are not built and its dashpot holds the body instead."""

    axis: Literal["x", "y", "z"] = Field(description="Normal axis of the face (y only in 3D).")
    side: Literal["lower", "upper"] = Field(description="'lower': the face bounds the model from below on "
                                            "`axis` (the layer lies above it); 'upper': from above.")
    face: float = Field(description="Coordinate of the face [m].")
    thickness: float = Field(gt=0, description="Layer thickness L [m]; make it at least one wave-pulse length.")
    strength: float = Field(3.0, gt=0, le=100, description="k [-]: peak damping rate k c / L at the face "
                            "(c: P-wave speed normal, S-wave speed tangential to it); 3 matches the Lysmer-"
                            "Kuhlemeyer dashpot rho c per unit area, larger values reflect like a clamped end.")
    materials: list[str] = Field(default_factory=list, description="Names of the damped materials; empty: all.")


class PeriodicAxis(Frozen):
    """A periodic axis: what leaves through one face re-enters through the other (engine.boundaries.periodic)."""

    axis: Literal["x", "y", "z"] = Field(description="The periodic axis (y only in 3D).")
    lower: float = Field(description="Lower face [m].")
    upper: float = Field(description="Upper face [m]; the period is upper - lower, at least two kernel supports.")


class SurfaceLoad(Frozen):
    """A dead surface traction (force per unit area, fixed in magnitude and direction from t = 0) on the body
    particles inside a box, normally one surface row: each carries t dx^(dim-1), its face area times t
    (per unit thickness in 2D), as the applied acceleration t / (rho dx) (engine.scenarios.custom). Axisymmetric:
    each ring's face is 2 pi r dx, exact for a face normal to z; a face normal to r lies at r -+ dx/2, so there
    the force is (r -+ dx/2) / r of the face's."""

    lower: Vector = Field(description="Lower corner of the box whose body particles are loaded [m].")
    upper: Vector = Field(description="Upper corner [m].")
    traction: Vector = Field(description="Traction t on each loaded particle's face [Pa] (e.g. (0, -q) in 2D "
                             "for a pressure q pushing down on a top face).")
    materials: list[str] = Field(default_factory=list, description="Names of the loaded bodies' materials; "
                                 "empty: all (a two-phase soil's skeleton alone, not its pore water, e.g.).")


class Domain(Frozen):
    """Box outside which a particle counts as escaped (a stability stop)."""

    lower: Vector = Field(description="Lower corner [m].")
    upper: Vector = Field(description="Upper corner [m].")


class Numerics(Frozen):
    """Discretisation and time-stepping choices."""

    kernel: Literal["cubic_spline", "wendland_c2"] = Field("cubic_spline", description="Smoothing kernel.")
    smoothing_ratio: float = Field(1.3, ge=1.0, le=2.0, description="h / particle spacing [-].")
    cfl: float = Field(0.25, gt=0, le=0.5, description="Courant number for dt = cfl h / (c + |v|) [-].")
    xsph_epsilon: float = Field(0.0, ge=0, le=1, description="XSPH velocity smoothing epsilon [-] "
                                "(paper 004; 0 is off).")
    density_diffusion: float = Field(0.1, ge=0, le=1, description="delta-SPH density diffusion "
                                     "coefficient delta [-] (Molteni & Colagrossi 2009; 0 is off).")
    min_dt: float = Field(1e-12, gt=0, description="dt below this [s] stops the run as a dt collapse.")
    neighbour_skin: float = Field(0.1, ge=0, le=0.5, description="Verlet skin as a fraction of the kernel "
                                  "support 2h [-]: particles are re-sorted by cell (and symmetry or periodic "
                                  "images rebuilt) only once one has moved half the skin since the last sort, "
                                  "the cell search reaching the support plus the skin in between; 0 sorts "
                                  "every step. Results differ only by summation order.")
    damping_rate: float = Field(0.0, ge=0, description="zeta [1/s]: mass-proportional damping dv/dt = -zeta v "
                                "on every dynamic particle, for quasi-static solutions by dynamic relaxation "
                                "(about 2 pi over the slowest period damps it critically); 0 is off.")
    backend: Literal["cpu", "cuda"] = Field("cpu", description="Where the time loop runs: 'cpu' (Numba, "
                                            "parallel over NUMBA_NUM_THREADS) or 'cuda' (an NVIDIA GPU through "
                                            "numba-cuda, `pip install 'jetsph[cuda]'`; every model and boundary the "
                                            "CPU loop has). A run asking for 'cuda' where no GPU is found stops "
                                            "with that error.",
                                            json_schema_extra=ADVANCED)


# ------------------------------------------------------------------------------------------- scenarios
def _default_materials() -> dict[str, Material]:
    return {"water": FluidMaterial()}


def _scenario_schema_extra(schema: dict[str, Any], model: type) -> None:
    schema["x-default-metrics"] = list(model.DEFAULT_METRICS)


class ScenarioBase(Frozen):
    """Fields every scenario shares. DEFAULT_METRICS (dotted paths into metrics.json, tabulated by sweeps
    unless told otherwise) is published in the JSON Schema as `x-default-metrics`; a field whose schema has
    `x-advanced` is an advanced setting (forms fold it away)."""

    model_config = ConfigDict(json_schema_extra=_scenario_schema_extra)
    DEFAULT_METRICS: ClassVar[tuple[str, ...]] = ("run.particles", "run.steps", "run.simulated_time_s",
                                                  "run.wall_time_s")

    title: str = Field("", max_length=200, description="Free text shown in outputs.")
    dimension: Literal[2, 3, "axisymmetric"] = Field(2, description="2 (x–z plane, plane strain for solids), 3, "
                                                     "or \"axisymmetric\": the (r, z) half-plane x = r >= 0 "
                                                     "of a body of revolution about the z axis, each particle "
                                                     "a ring (engine.sph.axisymmetric).")
    particle_spacing: float = Field(gt=0, description="Lattice spacing dx [m].")
    end_time: float = Field(gt=0, description="Simulated time to reach [s].")
    output_interval: float = Field(gt=0, description="Simulated time between snapshots [s].")
    gravity: float = Field(9.81, ge=0, description="Gravitational acceleration along -z [m/s^2].", json_schema_extra=ADVANCED)
    numerics: Numerics = Field(default_factory=Numerics, description="Numerical settings.", json_schema_extra=ADVANCED)
    probes: list[Probe] = Field(default_factory=list, description="Points recorded every step.", json_schema_extra=ADVANCED)
    outflow: bool = Field(False, description="True: a particle leaving the domain is taken out of the "
                          "simulation (kind 3, counted in metrics); False: it stops the run as `escaped`.")
    sample_interval: float | None = Field(None, gt=0, description="Simulated time between time-series rows "
                                          "(timeseries.csv: totals and probes) [s]; None: output_interval / 20.",
                                          json_schema_extra=ADVANCED)

    @property
    def space_dimension(self) -> int:
        """Coordinates a particle moves in: 2 for plane and axisymmetric models, 3 for 3D."""
        return 3 if self.dimension == 3 else 2

    @property
    def axisymmetric(self) -> bool:
        """True for the (r, z) model of a body of revolution."""
        return self.dimension == "axisymmetric"

    @property
    def ambient_pressure(self) -> float:
        """Pressure every free surface of the model stands at [Pa] (engine.boundaries.confinement); 0 here."""
        return 0.0

    @property
    def resolved_sample_interval(self) -> float:
        """Simulated time between time-series rows [s]."""
        return self.sample_interval or self.output_interval / SAMPLES_PER_OUTPUT

    @model_validator(mode="after")
    def _check_sampling(self) -> ScenarioBase:
        if self.sample_interval is not None and self.sample_interval > self.output_interval:
            raise ValueError("sample_interval: must not exceed output_interval")
        return self

    def vector(self, v: Vector | None, name: str) -> tuple[float, float, float]:
        """A spec vector as (x, y, z) [same unit]; 2D vectors (x, z) get y = 0."""
        if v is None:
            return (0.0, 0.0, 0.0)
        if len(v) != self.space_dimension:
            raise ValueError(f"{name}: needs {self.space_dimension} components, got {len(v)}")
        return (v[0], 0.0, v[1]) if self.space_dimension == 2 else (v[0], v[1], v[2])


class CustomSpec(ScenarioBase):
    """Boxes, cylinders and spheres of materials in walls and symmetry planes: the general-purpose scenario.
    A body that crosses a symmetry plane is cut there (its mirror image completes it)."""

    scenario: Literal["custom"] = "custom"
    materials: dict[str, Material] = Field(default_factory=_default_materials,
                                           description="Materials by name.")
    bodies: list[Body] = Field(min_length=1, description="Regions filled with particles.")
    walls: list[Wall] = Field(default_factory=list, description="Fixed boundary-particle regions.")
    symmetry_planes: list[SymmetryPlane] = Field(default_factory=list, description="Mirror planes.", json_schema_extra=ADVANCED)
    domain: Domain | None = Field(None, description="Escape box; None: geometry bounds plus 50 % margin.", json_schema_extra=ADVANCED)
    absorbing_layers: list[AbsorbingLayer] = Field(default_factory=list,
                                                   description="Non-reflecting (sponge) layers at faces.")
    periodic: list[PeriodicAxis] = Field(default_factory=list, description="Periodic axes; bodies and walls "
                                         "must lie between their faces on those axes.")
    surface_loads: list[SurfaceLoad] = Field(default_factory=list, description="Dead surface tractions on "
                                             "body particles.", json_schema_extra=ADVANCED)

    @model_validator(mode="after")
    def _check(self) -> CustomSpec:
        for k, body in enumerate(self.bodies):
            if body.material not in self.materials:
                raise ValueError(f"bodies.{k}.material: unknown material {body.material!r}; "
                                 f"defined: {sorted(self.materials)}")
        vectors = [(f"bodies.{k}.{f}", getattr(b, f)) for k, b in enumerate(self.bodies)
                   for f in ("lower", "upper", "center", "velocity") if getattr(b, f, None) is not None]
        vectors += [(f"walls.{k}.{f}", getattr(w, f)) for k, w in enumerate(self.walls)
                    for f in ("lower", "upper", "inner_lower", "inner_upper") if hasattr(w, f)]
        vectors += [(f"probes.{k}.position", p.position) for k, p in enumerate(self.probes)]
        vectors += [(f"surface_loads.{k}.{f}", getattr(ld, f)) for k, ld in enumerate(self.surface_loads)
                    for f in ("lower", "upper", "traction")]
        if self.domain is not None:
            vectors += [("domain.lower", self.domain.lower), ("domain.upper", self.domain.upper)]
        for name, v in vectors:
            self.vector(v, name)
        for name, lo, hi in ([(f"bodies.{k}", b.lower, b.upper) for k, b in enumerate(self.bodies)
                              if isinstance(b, BoxBody)]
                             + [(f"walls.{k}", getattr(w, "lower", getattr(w, "inner_lower", None)),
                                 getattr(w, "upper", getattr(w, "inner_upper", None)))
                                for k, w in enumerate(self.walls)]
                             + [(f"surface_loads.{k}", ld.lower, ld.upper) for k, ld in enumerate(self.surface_loads)]):
            if any(a >= b for a, b in zip(lo, hi)):
                raise ValueError(f"{name}: lower corner must be below the upper corner in every axis")
        if self.axisymmetric and (any(p.axis == "x" for p in self.symmetry_planes)
                                  or any(p.axis == "x" for p in self.periodic)):
            raise ValueError("symmetry_planes: the axis r = 0 (x = 0) is an axisymmetric model's mirror already; "
                             "no other plane or periodic axis on x")
        if self.space_dimension == 2 and any(p.axis == "y" for p in self.symmetry_planes):
            raise ValueError("symmetry_planes: axis 'y' needs dimension 3")
        for k, load in enumerate(self.surface_loads):
            unknown = sorted(set(load.materials) - set(self.materials))
            if unknown:
                raise ValueError(f"surface_loads.{k}.materials: unknown {unknown}; defined: {sorted(self.materials)}")
        for k, layer in enumerate(self.absorbing_layers):
            if self.space_dimension == 2 and layer.axis == "y":
                raise ValueError(f"absorbing_layers.{k}.axis: 'y' needs dimension 3")
            unknown = sorted(set(layer.materials) - set(self.materials))
            if unknown:
                raise ValueError(f"absorbing_layers.{k}.materials: unknown {unknown}; "
                                 f"defined: {sorted(self.materials)}")
        self._check_periodic()
        if self.output_interval > self.end_time:
            raise ValueError("output_interval: must not exceed end_time")
        return self

    def _check_periodic(self) -> None:
        support = 4.0 * self.numerics.smoothing_ratio * self.particle_spacing  # 2h kernels, both sides
        index = {"x": 0, "y": 1, "z": 2 if self.space_dimension == 3 else 1}
        regions = [(f"bodies.{k}", b.lower, b.upper) for k, b in enumerate(self.bodies) if isinstance(b, BoxBody)]
        regions += [(f"walls.{k}", getattr(w, "lower", getattr(w, "inner_lower", None)),
                     getattr(w, "upper", getattr(w, "inner_upper", None))) for k, w in enumerate(self.walls)]
        for k, p in enumerate(self.periodic):
            name = f"periodic.{k}"
            if self.space_dimension == 2 and p.axis == "y":
                raise ValueError(f"{name}.axis: 'y' needs dimension 3")
            if any(s.axis == p.axis for s in self.symmetry_planes) or [q.axis for q in self.periodic].count(p.axis) > 1:
                raise ValueError(f"{name}.axis: {p.axis!r} already has a symmetry plane or periodic axis")
            if p.upper - p.lower < support:
                raise ValueError(f"{name}.upper: the period must be at least {support:g} m (two kernel supports)")
            if p.axis == "z" and self.gravity > 0.0 and self.numerics.density_diffusion > 0.0:
                raise ValueError(f"{name}.axis: periodic along gravity needs numerics.density_diffusion = 0 (its "
                                 "hydrostatic correction assumes a free surface above)")
            a = index[p.axis]
            if self.domain is not None and (self.domain.lower[a] > p.lower - 0.5 * support
                                            or self.domain.upper[a] < p.upper + 0.5 * support):
                raise ValueError(f"domain: must reach one kernel support ({0.5 * support:g} m) beyond the faces "
                                 f"of periodic.{k}, where the images lie")
            for region, lo, hi in regions:
                if lo[a] < p.lower - 1e-12 or hi[a] > p.upper + 1e-12:
                    raise ValueError(f"{region}: lies outside periodic.{k} [{p.lower:g}, {p.upper:g}] m on {p.axis}")


SCENARIO_MODELS: dict[str, type[ScenarioBase]] = {"custom": CustomSpec}
"""Every scenario kind by its `scenario` tag; later scenarios register here."""


class SaturationSpec(Frozen):
    """Pore water of the rock block (paper 000 §2.3, §3.2, Fig. 2), on the two-phase model of the soils
    (paper 004 §2, engine.sph.pairs.two_phase): the rock's stress is the skeleton's (effective) stress, and
    water acts on it through Darcy's drag and the pore pressure gradient's push, weighted by the degree of
    saturation S_r (Bishop's 1959 chi).

    Lives on the waterjet scenario, not on ElasticMaterial: placing pore water needs the rock block's lattice
    cells and a second material (water), which the scenario builder owns; an ElasticMaterial is a pointwise
    constitutive model that a custom body of any shape also uses.

    'saturated' puts one ordinary-water particle (Tait EOS, the jet's water) at the centre of rock lattice
    cells: 'bcc' at every cell (the body centre of each cube of 8 rock particles in 3D, of each square of 4
    in 2D), 'checkered' at alternating cells (half as many). As in a two-phase soil, a pore particle has the
    volume of its cell, dx^dim, at the water's density rho_w(initial_pore_pressure), and stands for the pore
    water of that cell, porosity x dx^dim: 'bcc' fills the pores (S_r = 1), 'checkered' half of them (S_r ~ 0.5).
    Rock particles keep their mass rho_rock dx^dim (rho_rock = the preset's density, taken as the skeleton's).
    """

    state: Literal["dry", "saturated"] = Field("dry", description="'dry': no pore water; 'saturated': pore "
                                               "water placed by `pattern`.")
    pattern: Literal["bcc", "checkered"] = Field("bcc", description="Pore-water placement (paper 000 Fig. 2): "
                                                 "'bcc' every lattice-cell centre, 'checkered' alternating cells.")
    porosity: float = Field(0.2, gt=0, lt=1, description="Pore volume fraction n [-] of the rock. FLAG: paper "
                            "000 gives none; 0.2 is a literature-order value for Kimachi sandstone (to verify).")
    permeability: float = Field(
        1.0e-7, gt=0, description="Hydraulic conductivity k [m/s] of the rock (Darcy's law, the drag "
        "gamma_w n / k of paper 004 eq. 28). FLAG: paper 000 gives none; 1e-7 m/s (intrinsic permeability about "
        "1e-14 m^2) is an order-of-magnitude value for a porous sandstone, not a Kimachi measurement. Over a "
        "jet impact's microseconds the pore water then moves a fraction of a particle spacing (about 20 um in "
        "15 us at 30 MPa across 1 mm); below about 3e-8 m/s (dx 0.1 mm) the drag shortens the time step "
        "(dt <= 1 / drag rate; metrics name the binding limit).")
    initial_pore_pressure: float = Field(0.0, ge=0, description="Gauge pressure of the pore water at t = 0 "
                                         "[Pa] (its density from the Tait EOS); rock starts unstressed.")


PHYSICAL_WATER_SOUND_SPEED = 1480.0  # [m/s], water at 20 °C (paper 003 Table 2: C = 1480 m/s)


class WaterjetSpec(ScenarioBase):
    """A continuous waterjet from a nozzle onto a rock block (paper 000 §3.4, dry rock).

    Geometry: rock surface at z = 0 (the block fills -rock_depth <= z <= 0), jet axis at x = 0 (and y = 0 in
    3D), nozzle exit at z = standoff, jet along -z. The model is a half (2D, symmetry plane x = 0) or a
    quarter (3D, planes x = 0 and y = 0): only x >= 0 (and y >= 0) is simulated; metrics are for the full
    jet. Fixed wall particles hold the block's bottom and far sides.
    """

    scenario: Literal["waterjet"] = "waterjet"
    DEFAULT_METRICS: ClassVar[tuple[str, ...]] = (
        "scenario.crater_depth_m", "scenario.entrance_diameter_m", "scenario.crater_volume",
        "scenario.peak_impact_pressure_pa", "run.wall_time_s")
    particle_spacing: float = Field(1.0e-4, gt=0, description="Lattice spacing dx [m].")
    end_time: float = Field(4.0e-5, gt=0, description="Simulated time to reach [s].")
    output_interval: float = Field(5.0e-6, gt=0, description="Simulated time between snapshots [s].")
    outflow: bool = Field(True, description="True: splash and fragments leaving the domain are taken out "
                          "(kind 3, counted in metrics); False: they stop the run as `escaped`.")
    nozzle_diameter: float = Field(1.0e-3, gt=0, description="Nozzle (jet) diameter d [m] (paper 000: 1 mm).")
    driving_pressure: float | None = Field(
        30.0e6, gt=0, description="Pump pressure p [Pa] (paper 000: 30 MPa); the jet speed is "
        "v = Cd sqrt(2 p / rho_water) (Bernoulli). Give this or jet_velocity, not both.")
    jet_velocity: float | None = Field(None, gt=0, description="Jet speed v [m/s]; when given, "
                                       "driving_pressure must be null.")
    discharge_coefficient: float = Field(
        1.0, gt=0, le=1, description="Velocity (discharge) coefficient Cd [-] of the Bernoulli conversion. "
        "1.0 gives 244.9 m/s at 30 MPa, which paper 000 rounds to 250 m/s; real nozzles 0.9-0.98.", json_schema_extra=ADVANCED)
    standoff: float = Field(5.0e-3, gt=0, description="Nozzle exit to rock surface distance [m] (paper 000: 5 mm).")
    jet_duration: float | None = Field(None, gt=0, description="Time the nozzle feeds water [s]; "
                                       "None: the whole run.", json_schema_extra=ADVANCED)
    prefill_column: bool = Field(True, description="Start with the jet column already between the nozzle and "
                                 "2 dx above the rock (saves standoff / v of run time); the nozzle feeds it "
                                 "continuously either way.", json_schema_extra=ADVANCED)
    rock_width: float | None = Field(None, gt=0, description="Full width of the rock block across the jet [m] "
                                     "(square in 3D); None: 8 nozzle diameters.")
    rock_depth: float | None = Field(None, gt=0, description="Depth of the rock block below the surface [m]; "
                                     "None: 5 nozzle diameters.")
    absorbing_thickness: float = Field(0.0, ge=0, description="Thickness [m] of the non-reflecting (sponge) "
                                       "layer inside the block's far side(s) and bottom, ending in a "
                                       "free face (no walls are built behind it; its dashpot holds the "
                                       "block), so the impact's stress waves leave as from a semi-infinite "
                                       "rock; 0: walls hold the block and reflect them.")
    rock: str = Field("kimachi_sandstone", description="Name of a rock preset (jetsph presets): an elastic one "
                      "(kimachi_sandstone, granite, marble, limestone) or a Holmquist-Johnson-Cook one that "
                      "crushes in compression (kimachi_sandstone_hjc, granite_hjc).")
    rock_overrides: dict[str, float | str | dict] = Field(
        default_factory=dict, description="Fields of the rock preset to override (SI, e.g. young_modulus).", json_schema_extra=ADVANCED)
    failure: FailureSpec | None = Field(None, description="Failure criterion of the rock; None: the preset's.")
    water_compressibility: Literal["physical", "weakly_compressible"] = Field(
        "physical", description="'physical': the jet's water has the sound speed of real water, 1480 m/s "
        "(Tait, gamma = 7: within 1 % of the Mie–Gruneisen water of paper 003 up to 300 MPa), so the "
        "first-contact water hammer on rock is the real one; 'weakly_compressible': 10 x the jet speed "
        "(Mach 0.1, the usual WCSPH rule; it overstates the water hammer). water_sound_speed overrides both.", json_schema_extra=ADVANCED)
    water_sound_speed: float | None = Field(
        None, gt=0, description="Water sound speed c0 [m/s]; None: set by water_compressibility (1480 m/s "
        "physical, or 10 x the jet speed).", json_schema_extra=ADVANCED)
    repulsion_strength: float | None = Field(
        None, ge=0, description="D of paper 000 eq. 19 [m^2/s^2], a force per unit mass times length; None: "
        "the jet speed squared, Monaghan's (1994) rule for Lennard-Jones-type boundary forces (D of the order "
        "of the square of the largest speed); 0 switches the repulsion off.", json_schema_extra=ADVANCED)
    repulsion_range: float | None = Field(
        None, gt=0, description="r0 of paper 000 eq. 19 [m], the 'beginning distance' of two particles; "
        "None: the initial particle spacing dx (q1 = 4, q2 = 2 fixed).", json_schema_extra=ADVANCED)
    wall_layers: int = Field(3, ge=1, le=6, description="Layers of fixed wall particles under and beside "
                             "the rock [-] (3 covers the kernel support 2h at h = 1.3 dx).", json_schema_extra=ADVANCED)
    saturation: SaturationSpec = Field(default_factory=SaturationSpec, description="Pore water of the rock "
                                       "(paper 000 §2.3, §3.2): dry, or saturated in the bcc/checkered pattern (two-phase coupling).")

    @property
    def resolved_jet_velocity(self) -> float:
        """Jet speed [m/s]: given, or Cd sqrt(2 p / rho_water) (Bernoulli), rho_water = 1000 kg/m^3."""
        if self.jet_velocity is not None:
            return self.jet_velocity
        return self.discharge_coefficient * (2.0 * self.driving_pressure / 1000.0) ** 0.5

    @property
    def resolved_water_sound_speed(self) -> float:
        """Water sound speed c0 [m/s]: given, 1480 (physical) or 10 x the jet speed (weakly compressible)."""
        if self.water_sound_speed is not None:
            return self.water_sound_speed
        return PHYSICAL_WATER_SOUND_SPEED if self.water_compressibility == "physical" else 10.0 * self.resolved_jet_velocity

    @property
    def resolved_rock_width(self) -> float:
        """Full block width [m]."""
        return self.rock_width if self.rock_width is not None else 8.0 * self.nozzle_diameter

    @property
    def resolved_rock_depth(self) -> float:
        """Block depth [m]."""
        return self.rock_depth if self.rock_depth is not None else 5.0 * self.nozzle_diameter

    @model_validator(mode="after")
    def _check(self) -> WaterjetSpec:
        if (self.driving_pressure is None) == (self.jet_velocity is None):
            raise ValueError("driving_pressure, jet_velocity: give exactly one (set the other to null)")
        dx = self.particle_spacing
        if self.nozzle_diameter < 4.0 * dx:
            raise ValueError(f"nozzle_diameter: {self.nozzle_diameter} m is under 4 particle spacings "
                             f"({4 * dx} m); refine particle_spacing")
        if self.standoff < 3.0 * dx:
            raise ValueError("standoff: must be at least 3 particle spacings")
        if self.resolved_rock_width < 2.0 * self.nozzle_diameter:
            raise ValueError("rock_width: must be at least 2 nozzle diameters")
        if self.resolved_rock_depth < 6.0 * dx:
            raise ValueError("rock_depth: must be at least 6 particle spacings")
        if self.absorbing_thickness >= 0.5 * min(0.5 * self.resolved_rock_width, self.resolved_rock_depth):
            raise ValueError("absorbing_thickness: must be under half the rock depth and a quarter of its width")
        v = self.resolved_jet_velocity
        if v > 2000.0:
            raise ValueError(f"jet speed {v:.0f} m/s: above 2000 m/s is outside this model (hypervelocity)")
        if self.water_sound_speed is not None and self.water_sound_speed < 5.0 * v:
            raise ValueError(f"water_sound_speed: {self.water_sound_speed} m/s is under 5 x the jet speed "
                             f"{v:.1f} m/s; the weakly compressible model needs Mach <= 0.2")
        if self.output_interval > self.end_time:
            raise ValueError("output_interval: must not exceed end_time")
        for k, p in enumerate(self.probes):
            self.vector(p.position, f"probes.{k}.position")
        check_rock_preset(self.rock, self.rock_overrides)
        return self

    def rock_material(self) -> SolidMaterial:
        """The rock preset with overrides and the failure spec applied."""
        extra = {"failure": self.failure.model_dump()} if self.failure is not None else {}
        return preset(self.rock, **{**self.rock_overrides, **extra})


SCENARIO_MODELS["waterjet"] = WaterjetSpec
