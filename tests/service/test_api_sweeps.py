"""Sweeps over the REST API: POST /v1/sweeps queues one job per point (422 over the cap or for a bad point),
GET gives states and the metrics table (JSON, ?format=csv, /table.csv), DELETE cancels the rest."""
from __future__ import annotations

import csv

from tests.conftest import JOB_TIMEOUT, poll


def test_sweep_cap_and_bad_points_are_422(api, tiny_spec):
    big = {"base": tiny_spec(), "parameters": [{"path": "end_time", "values": [0.01 * k for k in range(1, 18)]},
                                               {"path": "particle_spacing", "values": [0.01 + 0.001 * k for k in range(17)]}]}
    answer = api.post("/v1/sweeps", json=big)
    assert answer.status_code == 422 and "289 points exceed the cap" in answer.text
    bad = {"base": tiny_spec(), "parameters": [{"path": "particle_spacing", "values": [0.01, -1]}]}
    answer = api.post("/v1/sweeps", json=bad)
    assert answer.status_code == 422 and any(e["field"].startswith("points.1") for e in answer.json()["errors"])
    capped = {"base": tiny_spec(), "parameters": [{"path": "end_time", "values": [1.0, 3.0]}]}  # max_end_time 2 s
    assert api.post("/v1/sweeps", json=capped).status_code == 422
    unequal = {"base": tiny_spec(), "mode": "zip", "parameters": [{"path": "end_time", "values": [0.1, 0.2]},
                                                                 {"path": "particle_spacing", "values": [0.01]}]}
    assert api.post("/v1/sweeps", json=unequal).status_code == 422
    assert api.get("/v1/jobs").json()["items"] == []  # nothing was queued
    assert api.get("/v1/sweeps/nope").status_code == 404


def test_delete_cancels_the_rest(api, tiny_spec):
    body = {"base": tiny_spec(), "parameters": [{"path": "end_time", "values": [0.02, 0.03]},
                                                {"path": "particle_spacing", "values": [0.01, 0.02]}]}
    answer = api.post("/v1/sweeps", json=body)
    assert answer.status_code == 202 and answer.json()["total"] == 4
    path = answer.headers["location"]
    assert [p["values"] for p in answer.json()["points"]][:2] == [{"end_time": 0.02, "particle_spacing": 0.01},
                                                                  {"end_time": 0.02, "particle_spacing": 0.02}]
    gone = api.delete(path)
    assert gone.status_code == 202 and gone.json()["counts"]["cancelled"] == 4 and gone.json()["state"] == "finished"
    assert path.rsplit("/", 1)[1] in [s["id"] for s in api.get("/v1/sweeps").json()["items"]]


def test_sweep_runs_and_tabulates(worker_api, tiny_spec):
    with worker_api(workers=2) as client:
        body = {"base": tiny_spec(), "mode": "zip", "metrics": ["run.steps", "run.particles"],
                "parameters": [{"path": "end_time", "values": [0.02, 0.03]},
                               {"path": "particle_spacing", "values": [0.02, 0.01]}]}
        path = client.post("/v1/sweeps", json=body).headers["location"]
        status = poll(lambda: (s := client.get(path).json())["state"] == "finished" and s, JOB_TIMEOUT,
                      "the sweep to finish")
        assert status["counts"]["succeeded"] == 2
        assert status["table"]["columns"] == ["index", "end_time", "particle_spacing", "state", "run.steps",
                                              "run.particles"]
        (_, _, _, _, steps0, n0), (_, _, _, _, steps1, n1) = status["table"]["rows"]
        assert n0 < n1 and steps0 < steps1
        for url in (f"{path}?format=csv", f"{path}/table.csv"):
            answer = client.get(url)
            assert answer.status_code == 200 and answer.headers["content-type"].startswith("text/csv")
            rows = list(csv.DictReader(answer.text.splitlines()))
            assert [r["run.particles"] for r in rows] == [str(n0), str(n1)]
        job = client.get(f"/v1/jobs/{status['points'][0]['job_id']}").json()
        assert job["state"] == "succeeded" and job["spec"]["particle_spacing"] == 0.02
