"""Errors as problem details: a table of bad specs -> 422 naming the field; 404, 409, 413, 401, 503."""
from __future__ import annotations

import pytest

from service.config import Settings
from tests.service.conftest import live_app

PROBLEM = "application/problem+json"
BAD_SPECS = [  # (change to the tiny example, a field the 422 must name), by what is wrong
    pytest.param({"colour": "blue"}, "colour", id="unknown-field"),
    pytest.param({"particle_spacing": -0.01}, "particle_spacing", id="negative-spacing"),
    pytest.param({"end_time": 0}, "end_time", id="zero-end-time"),
    pytest.param({"dimension": 4}, "dimension", id="bad-dimension"),
    pytest.param({"numerics": {"cfl": 2.0}}, "numerics.cfl", id="cfl-out-of-range"),
    pytest.param({"materials": {"water": {}, "rock": {"model": "elastic", "poisson_ratio": 0.5}}},
                 "poisson_ratio", id="poisson-ratio-0.5"),
    pytest.param({"materials": {"water": {"density": -1}}}, "density", id="negative-density"),
    pytest.param({"end_time": 5.0, "output_interval": 1.0}, "end_time", id="over-time-cap"),  # cap 2 s
    pytest.param({"particle_spacing": 0.0001}, "particle_spacing", id="over-particle-cap"),  # cap 50 000
    pytest.param({"bodies": []}, "bodies", id="no-bodies"),
    pytest.param({"gravity": "strong"}, "gravity", id="wrong-type"),
    pytest.param({"scenario": "volcano"}, "scenario", id="unknown-scenario"),
]


def _problem(response, status: int) -> dict:
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == PROBLEM
    body = response.json()
    assert body["status"] == status and body["title"]
    return body


@pytest.mark.parametrize("change, field", BAD_SPECS)
def test_bad_spec_is_422_naming_the_field(api, tiny_spec, change, field):
    body = _problem(api.post("/v1/jobs", json={**tiny_spec(), **change}), 422)
    assert any(field in e["field"] for e in body["errors"]), body["errors"]


def test_unphysical_combination_names_the_fields(api, tiny_spec):
    spec = {**tiny_spec(), "output_interval": 0.1}  # longer than end_time
    body = _problem(api.post("/v1/jobs", json=spec), 422)
    assert any("output_interval" in e["field"] + e["reason"] for e in body["errors"])


@pytest.mark.parametrize("content", [b"{not json", b"[1, 2]", b"\"spec\"", b"[" * 30_000 + b"]" * 30_000],
                         ids=["broken", "list", "string", "deeply-nested"])
def test_non_object_bodies_are_422(api, content):
    response = api.post("/v1/jobs", content=content, headers={"content-type": "application/json"})
    assert _problem(response, 422)["errors"]


def test_oversized_bodies_are_413(api, tiny_spec):
    big = {**tiny_spec(), "title": "x" * 100_000}
    _problem(api.post("/v1/jobs", json=big), 413)

    def chunks():  # no Content-Length: counted while streamed
        for _ in range(100):
            yield b" " * 1024
    _problem(api.post("/v1/jobs", content=chunks(), headers={"content-type": "application/json"}), 413)


@pytest.mark.parametrize("path", ["/v1/jobs/nope", "/v1/jobs/nope/metrics", "/v1/jobs/nope/images",
                                  "/v1/jobs/nope/events", "/v1/jobs/nope/files/result.h5", "/v1/examples/nope"])
def test_unknown_things_are_404(api, path):
    _problem(api.get(path), 404)


def test_state_conflicts_are_409_and_names_are_checked(api, tiny_spec):
    path = api.post("/v1/jobs", json=tiny_spec()).headers["location"]
    assert "queued" in _problem(api.delete(path), 409)["detail"]
    _problem(api.get(f"{path}/metrics"), 409)  # not there yet
    _problem(api.get(f"{path}/files/result.h5"), 409)
    for name in ["..%2F..%2Fjobs.db", "spec.json", ".hidden.png", "x.txt"]:
        _problem(api.get(f"{path}/images/{name}"), 404)
    _problem(api.get(f"{path}/files/checkpoint.npz"), 404)  # not a served file name
    api.post("/v1/jobs", json=tiny_spec(), headers={"Idempotency-Key": "k1"})
    _problem(api.post("/v1/jobs", json={**tiny_spec(), "title": "other"}, headers={"Idempotency-Key": "k1"}), 409)
    api.post(f"{path}/cancel")
    assert api.delete(path).status_code == 204


def test_bad_query_parameters_are_422(api):
    body = _problem(api.get("/v1/jobs", params={"status": "sleeping", "limit": 0}), 422)
    assert {"query.status.0", "query.limit"} <= {e["field"] for e in body["errors"]}


def test_api_key_guards_v1_only(tmp_path, tiny_spec):
    with live_app(Settings(data_dir=tmp_path, workers=0, api_key="s3cret")) as client:
        _problem(client.get("/v1/jobs"), 401)
        _problem(client.get("/v1/jobs", headers={"X-API-Key": "wrong"}), 401)
        assert client.get("/v1/jobs", headers={"X-API-Key": "s3cret"}).status_code == 200
        assert client.get("/v1/presets", headers={"Authorization": "Bearer s3cret"}).status_code == 200
        assert client.get("/healthz").status_code == 200


def test_full_queue_is_503(tmp_path, tiny_spec):
    with live_app(Settings(data_dir=tmp_path, workers=0, max_queue=1)) as client:
        assert client.post("/v1/jobs", json=tiny_spec()).status_code == 202
        response = client.post("/v1/jobs", json=tiny_spec())
        _problem(response, 503)
        assert response.headers["retry-after"] == "30"


def test_catalogue(api):
    assert "custom" in api.get("/v1/scenarios").json()
    water = {p["name"]: p for p in api.get("/v1/presets").json()}["water"]
    assert water["sources"] and water["parameters"]["density"] == 1000.0
    assert "tiny_tank_2d" in api.get("/v1/examples").json()
    assert "ScenarioSpec" in api.get("/openapi.json").json()["components"]["schemas"]
