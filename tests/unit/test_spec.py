"""Spec contract: frozen, unknown fields rejected with the field named, overrides, schema export."""
import numpy as np
import pytest
from pydantic import ValidationError

from engine.spec import apply_overrides, format_validation_error, json_schema, parse_spec

BASE = {"particle_spacing": 0.01, "end_time": 0.1, "output_interval": 0.01,
        "bodies": [{"lower": [0.0, 0.0], "upper": [0.1, 0.1]}]}


def _fields(data):
    with pytest.raises(ValidationError) as info:
        parse_spec(data)
    return {e["field"]: e["reason"] for e in format_validation_error(info.value)}


def _text(data):
    """Every error as "field: reason" in one string (a model check's message may name the field)."""
    return " ".join(f"{k}: {v}" for k, v in _fields(data).items())


def test_defaults_fill_in_and_spec_is_frozen():
    spec = parse_spec(BASE)
    assert spec.scenario == "custom" and spec.dimension == 2 and spec.materials["water"].density == 1000.0
    with pytest.raises(ValidationError):
        spec.end_time = 1.0


@pytest.mark.parametrize("change, field", [
    ({"bogus": 1}, "bogus"),
    ({"particle_spacing": -1.0}, "particle_spacing"),
    ({"numerics": {"cfl": 2.0}}, "numerics.cfl"),
    ({"materials": {"rock": {"model": "elastic", "poisson_ratio": 0.5}}}, "materials.rock.elastic.poisson_ratio"),
])
def test_bad_fields_are_named(change, field):
    assert field in _fields({**BASE, **change})


def test_cross_field_errors_name_the_field():
    fields = _fields({**BASE, "bodies": [{"material": "lava", "lower": [0, 0], "upper": [1, 1]}]})
    assert "bodies.0.material" in fields, fields  # a model check's "name: reason" names the field
    fields = _fields({**BASE, "bodies": [{"lower": [0, 0, 0], "upper": [1, 1]}]})
    assert "bodies.0.lower" in fields, fields


def test_absorbing_layer_errors_name_the_field():
    layer = {"axis": "y", "side": "upper", "face": 0.1, "thickness": 0.01}
    reasons = _text({**BASE, "absorbing_layers": [layer]})
    assert "absorbing_layers.0.axis" in reasons
    reasons = _text({**BASE, "absorbing_layers": [{**layer, "axis": "x", "materials": ["lava"]}]})
    assert "absorbing_layers.0.materials" in reasons
    assert "absorbing_layers.0.thickness" in _fields({**BASE, "absorbing_layers": [{**layer, "thickness": 0}]})
    reasons = _text({"scenario": "waterjet", "absorbing_thickness": 3e-3})
    assert "absorbing_thickness" in reasons


def test_overrides_use_dotted_paths_and_json_values():
    data = apply_overrides(BASE, ["end_time=0.5", "bodies.0.material=\"water\"", "numerics.kernel=wendland_c2"])
    spec = parse_spec(data)
    assert spec.end_time == 0.5 and spec.numerics.kernel == "wendland_c2"
    assert BASE["end_time"] == 0.1  # the input is not mutated


def test_schema_documents_units():
    schema = json_schema()
    props = schema["properties"] if "properties" in schema else schema["$defs"]["CustomSpec"]["properties"]
    assert "[m]" in props["particle_spacing"]["description"]
    assert "[s]" in props["end_time"]["description"]


def test_a_sphere_body_is_a_ball_of_lattice_points_cut_at_the_symmetry_planes():
    """SphereBody: the lattice points within the radius; a body crossing a symmetry plane is cut there (the
    model lies above it; its mirror image completes the ball): a ball centred on both planes of a quarter
    model keeps a quarter of its points."""
    from engine.scenarios import build

    run = {"end_time": 1e-6, "output_interval": 1e-6}
    ball = {"shape": "sphere", "material": "water", "center": [0.0, 0.0, 0.0], "radius": 1.0e-3}
    whole = build(parse_spec({"dimension": 3, "particle_spacing": 1e-4, "bodies": [ball], "gravity": 0.0, **run}))
    quarter = build(parse_spec({"dimension": 3, "particle_spacing": 1e-4, "bodies": [ball], "gravity": 0.0, **run,
                                "symmetry_planes": [{"axis": "x"}, {"axis": "y"}]}))
    volume = 4.0 / 3.0 * 3.141592653589793 * 1e-9 / 1e-12  # lattice cells in the ball
    assert abs(whole.n / volume - 1.0) < 0.03, whole.n
    assert quarter.n == whole.n // 4


def test_axisymmetric_dimension():
    """dimension = "axisymmetric" (issue 18): (r, z) vectors, rings of mass 2 pi r rho dx^2 about the mirror
    x = 0, and no second plane on x; particle_jet does not offer it."""
    from engine.particles.fields import ROW
    from engine.scenarios import build
    spec = parse_spec({**BASE, "dimension": "axisymmetric", "gravity": 0.0})
    assert spec.axisymmetric and spec.space_dimension == 2 and spec.vector((0.1, 0.2), "v") == (0.1, 0.0, 0.2)
    state = build(spec)
    n, real = state.n, state.buffers.real
    x = real[ROW["position"], :n]
    assert x.min() > 0.0 and list(state.geometry.symmetry.axis) == [0]
    mass = real[ROW["mass"], :n]
    assert mass == pytest.approx(2 * np.pi * x * 1000.0 * 0.01 ** 2)
    assert state.resolved["axisymmetric"]["dynamic_mass_kg"] == pytest.approx(np.pi * 0.1 ** 2 * 0.1 * 1000.0)
    assert "symmetry_planes" in _text({**BASE, "dimension": "axisymmetric",
                                       "symmetry_planes": [{"axis": "x", "position": 0.0}]})
    pj = {"scenario": "particle_jet", "dimension": "axisymmetric", "particle_spacing": 1e-4, "end_time": 1e-5,
          "output_interval": 1e-5}
    assert "not offered for particle_jet" in _text(pj)
