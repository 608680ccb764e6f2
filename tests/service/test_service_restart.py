"""Restarting the service (`jetsph serve`): queued jobs are still there and run, the running one is
handed back and finished, nothing runs twice."""
from __future__ import annotations

import signal
from pathlib import Path

import httpx

from tests.conftest import JOB_TIMEOUT, poll
from tests.service.conftest import free_port


def test_restart_keeps_and_runs_queued_jobs(serve_process, tiny_spec, tmp_path: Path):
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    first = serve_process(tmp_path, port)
    ids = [httpx.post(f"{base}/v1/jobs", json=tiny_spec(f"end_time={t}")).json()["id"] for t in (0.4, 0.05, 0.05)]
    poll(lambda: httpx.get(f"{base}/v1/jobs/{ids[0]}").json()["progress"]["fraction"] > 0.05, JOB_TIMEOUT,
         "the first job to run")
    first.send_signal(signal.SIGTERM)
    first.wait(timeout=30)

    serve_process(tmp_path, port)
    states = httpx.get(f"{base}/v1/jobs").json()["items"]
    assert sorted(j["id"] for j in states) == sorted(ids)  # nothing lost
    assert {j["id"]: j["state"] for j in states}[ids[1]] == "queued"
    jobs = [poll(lambda i=i: (j := httpx.get(f"{base}/v1/jobs/{i}").json())["state"] == "succeeded" and j, JOB_TIMEOUT,
                 "the job to succeed") for i in ids]
    assert [j["attempts"] for j in jobs] == [1, 1, 1]  # the handed-back job did not use up an attempt
    log = httpx.get(f"{base}/v1/jobs/{ids[0]}/files/log.txt").text
    assert "attempt 1 ended: interrupted" in log and "resuming from checkpoint" in log
    assert log.count("ended: done") == 1 and log.count("started on") == 2
