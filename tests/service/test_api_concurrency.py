"""50 concurrent submissions, some sharing an idempotency key: each distinct one gets exactly one job."""
from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import httpx


def test_concurrent_submissions_get_exactly_one_job_each(api, tiny_spec):
    before = {j["id"] for j in api.get("/v1/jobs", params={"limit": 200}).json()["items"]}
    keys = [f"key-{k % 15}" for k in range(40)] + [None] * 10  # 15 keys used 2-3 times each, 10 unkeyed
    spec = tiny_spec()

    def submit(key: str | None) -> tuple[str | None, httpx.Response]:
        headers = {"Idempotency-Key": key} if key else {}
        with httpx.Client(base_url=api.base_url, timeout=60) as client:
            return key, client.post("/v1/jobs", json=spec, headers=headers)

    with ThreadPoolExecutor(max_workers=50) as pool:
        results = list(pool.map(submit, keys))
    assert all(r.status_code == 202 for _, r in results), [r.text for _, r in results if r.status_code != 202]
    by_key: dict[str, set[str]] = {}
    for key, r in results:
        if key:
            by_key.setdefault(key, set()).add(r.json()["id"])
    assert len(by_key) == 15 and all(len(ids) == 1 for ids in by_key.values())
    unkeyed = {r.json()["id"] for key, r in results if key is None}
    created = {r.json()["id"] for _, r in results}
    assert len(unkeyed) == 10 and len(created) == 25
    after = {j["id"] for j in api.get("/v1/jobs", params={"limit": 200}).json()["items"]} - before
    assert after == created  # none lost, none extra
