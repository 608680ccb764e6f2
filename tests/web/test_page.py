"""The web page in a real headless Chromium against the real service and workers: submit the shipped tiny
example and follow it to 100 %, read its metrics, image and plot; field errors from the form's own limits
and from the API's 422; cancel a running job; a sweep plotted against its parameter; phone width."""
from __future__ import annotations

import re

import httpx
import pytest

from tests.web.conftest import PHONE, fill_in, open_form

JOB_S = 240_000  # [ms] longest wait for a tiny job (a few seconds warm; a recompile takes minutes)


def test_submit_tiny_example_watch_it_and_read_the_results(page, api: httpx.Client):
    open_form(page, "tiny_tank_2d")
    assert page.locator("form.spec-form").get_attribute("data-scenario") == "custom"
    spacing = page.locator(".field[data-field='particle_spacing']")
    assert spacing.locator("input").input_value() == "10"   # 0.01 m, shown in the readable unit
    assert spacing.locator("select.unit-select option:checked").inner_text() == "mm"
    page.shot("form-filled-from-example")
    page.click("#submit-job")
    page.wait_for_selector(".submit-status a")
    job_id = page.locator(".submit-status a").inner_text()
    row = page.locator(f"tr[data-job='{job_id}']")
    row.wait_for()
    page.shot("submitted")
    # the SSE stream moves the row's progress bar; wait for 100 % and the finished state (as text)
    page.wait_for_function(f"document.querySelector(\"tr[data-job='{job_id}'] .pct\")?.textContent === '100 %'",
                           timeout=JOB_S)
    row.locator("[data-state='succeeded']").wait_for(timeout=JOB_S)
    assert "succeeded" in row.inner_text()
    page.shot("progress-100")

    row.locator("a.job-link").click()
    page.wait_for_selector("#metrics table.metrics-table")
    rows = page.locator("#metrics table.metrics-table tbody tr")
    assert rows.count() > 5
    steps = page.locator("#metrics tr[data-metric='steps']")
    assert int(steps.locator("td.num").inner_text()) > 0
    assert page.locator("#metrics tr[data-metric='wall_time_s'] td.unit").inner_text() == "s"
    # a plot is drawn (uPlot): a line of many points and labelled axes
    plot = page.locator("#plots figure.plot").first
    assert int(plot.get_attribute("data-points")) > 3
    assert "time [ms]" in plot.inner_text()                    # 0.05 s of simulated time, in ms
    # an image is shown (decoded, not a broken icon), when the service renders them
    images = api.get(f"/v1/jobs/{job_id}/images").json()["items"]
    if images:
        img = page.locator("#images img").first
        img.scroll_into_view_if_needed()
        page.wait_for_function("[...document.querySelectorAll('#images img')].every(i => i.complete && i.naturalWidth > 0)")
    else:
        pytest.fail("the job rendered no images (is EGL/Mesa missing?)")
    # download links point at the API's files
    for name in ("result.h5", "metrics.json", "spec.json"):
        href = page.locator(f"a[download='{name}']").get_attribute("href")
        assert api.get(href).status_code == 200
    page.shot("result")
    page.set_viewport_size(PHONE)
    page.shot("result-phone")


def test_field_errors_from_the_form_limits_and_from_the_api(page, api: httpx.Client):
    before = len(api.get("/v1/jobs").json()["items"])
    form = open_form(page, scenario="waterjet")
    spacing = form.locator(".field[data-field='particle_spacing']")
    assert spacing.locator("input").input_value() == "100"          # default filled: 0.0001 m in µm
    assert spacing.locator("select.unit-select option:checked").inner_text() == "µm"
    assert "> 0" in spacing.locator(".help").inner_text()           # limit shown
    spacing.locator("input").fill("-1")
    page.click("#submit-job")
    assert "must be > 0" in spacing.locator(".field-error").inner_text()
    assert "particle_spacing" in form.locator(".form-errors").inner_text()
    page.shot("client-side-limit")
    assert len(api.get("/v1/jobs").json()["items"]) == before      # nothing was sent

    # a value within the field's own limits that the engine rejects: the API's 422 lands on the field
    spacing.locator("input").fill("100")
    standoff = form.locator(".field[data-field='standoff']")
    fill_in(form, "standoff", "0.1", unit="mm")
    page.click("#submit-job")
    error = standoff.locator(".field-error")
    error.wait_for()
    assert "at least 3 particle spacings" in error.inner_text()
    assert "rejected" in form.locator(".form-errors").inner_text()
    assert spacing.locator(".field-error").inner_text() == ""
    page.shot("server-422-on-field")
    assert len(api.get("/v1/jobs").json()["items"]) == before

    # the service's own cap (JETSPH_MAX_END_TIME) names end_time
    fill_in(form, "standoff", "5", unit="mm")
    fill_in(form, "end_time", "9", unit="s")
    fill_in(form, "output_interval", "1", unit="s")
    page.click("#submit-job")
    form.locator(".field[data-field='end_time'] .field-error").wait_for()
    assert "exceeds the cap" in form.locator(".field[data-field='end_time'] .field-error").inner_text()
    page.shot("server-cap-on-field")


def test_cancel_a_running_job(page, api: httpx.Client):
    form = open_form(page, "tiny_tank_2d")
    form.locator("[data-path='title']").fill("long tank to cancel")
    fill_in(form, "end_time", "4", unit="s")
    fill_in(form, "output_interval", "0.5", unit="s")
    page.click("#submit-job")
    page.wait_for_selector(".submit-status a")
    job_id = page.locator(".submit-status a").inner_text()
    row = page.locator(f"tr[data-job='{job_id}']")
    row.locator("[data-state='running']").wait_for(timeout=JOB_S)
    page.wait_for_function(f"parseInt(document.querySelector(\"tr[data-job='{job_id}'] .pct\")?.textContent) >= 1",
                           timeout=JOB_S)
    page.shot("running")
    row.locator("button.cancel").click()
    row.locator("[data-state='cancelled']").wait_for(timeout=30_000)
    assert api.get(f"/v1/jobs/{job_id}").json()["state"] == "cancelled"
    assert row.locator("button.cancel").count() == 0
    page.shot("cancelled")
    page.set_viewport_size(PHONE)
    page.shot("jobs-phone")


def test_sweep_plots_the_metric_against_the_parameter(page, api: httpx.Client):
    has_route = api.post("/v1/sweeps", json={}).status_code not in (404, 405)
    page.goto("/#/sweeps")
    page.wait_for_selector("form.spec-form")
    page.select_option("#example", "tiny_tank_2d")
    page.wait_for_function("document.querySelector('[data-path=\"title\"]').value !== ''")
    page.wait_for_function("[...document.querySelectorAll('#sweep-param option')].some(o => o.value === 'end_time')")
    page.select_option("#sweep-param", "end_time")
    page.select_option("select[data-unit-for='sweep-values']", label="s")
    page.fill("#sweep-values", "0.02, 0.04")
    page.shot("sweep-form")
    page.click("#submit-job")
    page.wait_for_url(re.compile(r"#/sweeps/.+"))
    page.wait_for_function("document.querySelectorAll('.sweep-table tbody tr[data-state=succeeded]').length === 2",
                           timeout=2 * JOB_S)  # two points at once: both may recompile a changed engine
    page.select_option("#sweep-metric", "run.steps")
    plot = page.locator("#sweep-plot figure.plot")
    assert plot.get_attribute("data-points") == "2"
    assert "end_time" in plot.inner_text()
    cells = page.locator(".sweep-table tbody tr td:nth-child(3)").all_inner_texts()
    assert int(cells[1]) > int(cells[0])                            # twice the time, more steps
    if not has_route:
        assert "separate jobs" in page.locator("#sweep").inner_text()
    page.shot("sweep-result")
