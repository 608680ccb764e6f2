"""Submit -> run -> succeed -> fetch metrics, a real PNG and result.h5, over HTTP against the running app
with its in-process worker and the real engine."""
from __future__ import annotations

import io
import json

import h5py

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _events(client, path: str) -> list[tuple[str, dict]]:
    events, name = [], None
    with client.stream("GET", path) as stream:
        assert stream.headers["content-type"].startswith("text/event-stream")
        for line in stream.iter_lines():
            if line.startswith("event: "):
                name = line[7:]
            elif line.startswith("data: "):
                events.append((name, json.loads(line[6:])))
    return events


def test_submit_run_and_fetch_every_result(worker_api):
    with worker_api(render=True) as client:
        spec = client.get("/v1/examples/tiny_tank_2d").json()
        submitted = client.post("/v1/jobs", json=spec)
        assert submitted.status_code == 202
        location = submitted.headers["location"]
        assert location == f"/v1/jobs/{submitted.json()['id']}" and submitted.json()["state"] == "queued"

        events = _events(client, f"{location}/events")
        assert events[-1][0] == "end" and events[-1][1]["state"] == "succeeded"
        assert [e for e in events if e[0] == "job" and e[1]["state"] == "running"]  # progress was streamed
        job = client.get(location).json()
        assert job["progress"]["fraction"] == 1.0 and job["attempts"] == 1 and job["error"] is None
        assert job["spec"]["end_time"] == spec["end_time"] and job["timings"]["run_s"] > 0

        metrics = client.get(job["links"]["metrics"])
        assert metrics.headers["content-type"] == "application/json"
        assert metrics.json()["run"]["status"] == "done"

        images = client.get(job["links"]["images"]).json()["items"]
        assert images, "the job rendered no image"
        png = client.get(images[0]["url"])
        assert png.headers["content-type"] == "image/png" and png.content.startswith(PNG_MAGIC)
        assert len(png.content) == images[0]["bytes"]

        h5 = client.get(job["links"]["result"])
        assert h5.headers["content-type"] == "application/x-hdf5"
        with h5py.File(io.BytesIO(h5.content)) as f:
            assert len(f.keys()) > 0

        csv = client.get(job["links"]["timeseries"])
        assert csv.headers["content-type"].startswith("text/csv") and csv.text.count("\n") > 2
        assert "attempt 1 ended: done" in client.get(f"{location}/files/log.txt").text

        listed = client.get("/v1/jobs", params={"status": "succeeded"}).json()["items"]
        assert [j["id"] for j in listed] == [job["id"]]
        assert client.get("/healthz").json()["workers"] == 1

        assert client.delete(location).status_code == 204
        assert client.get(location).status_code == 404
        assert client.get(f"{location}/metrics").status_code == 404



def test_animation_flag_renders_and_serves_a_gif(worker_api):
    """POST /v1/jobs?animation=true: the job says so, renders images/animation.gif, and the images route
    lists it and serves it as image/gif; a job without the flag has no GIF."""
    with worker_api(render=True) as client:
        spec = client.get("/v1/examples/tiny_tank_2d").json()
        spec.update(end_time=0.02, output_interval=0.01)
        location = client.post("/v1/jobs", json=spec, params={"animation": "true"}).headers["location"]
        assert client.get(location).json()["animation"] is True
        assert _events(client, f"{location}/events")[-1][1]["state"] == "succeeded"
        images = {i["name"]: i for i in client.get(f"{location}/images").json()["items"]}
        assert "animation.gif" in images and "cross_section.png" in images
        gif = client.get(images["animation.gif"]["url"])
        assert gif.headers["content-type"] == "image/gif" and gif.content.startswith(b"GIF89a")
        assert len(gif.content) == images["animation.gif"]["bytes"]
        plain = client.post("/v1/jobs", json={**spec, "title": "no animation"}).json()
        assert plain["animation"] is False
