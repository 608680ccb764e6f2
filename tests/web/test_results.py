"""Results on the page in a real headless Chromium against the real service and workers: two finished tiny
jobs compared side by side (differing inputs and metrics, one plot of both, images next to each other);
a job's animation.gif shown on its page; the uPlot plots answer hover and zoom."""
from __future__ import annotations

import json

import httpx
import pytest
from PIL import Image

from engine.spec import apply_overrides, read_spec_file
from engine.spec.examples import example_path
from service.config import Settings
from tests.conftest import poll
from tests.web.test_page import JOB_S

ANIMATION = "animation.gif"


@pytest.fixture(scope="module")
def two_jobs(api: httpx.Client) -> list[dict]:
    """Two finished tiny tanks, 30 and 50 ms long."""
    tiny = read_spec_file(example_path("tiny_tank_2d"))
    specs = [apply_overrides(tiny, [f"end_time={t}", f"title=tank {t} s"]) for t in (0.03, 0.05)]
    ids = [api.post("/v1/jobs", json=spec).json()["id"] for spec in specs]
    poll(lambda: all(api.get(f"/v1/jobs/{i}").json()["state"] == "succeeded" for i in ids), JOB_S / 1000,
         "the two tiny jobs", interval=0.5)
    return [api.get(f"/v1/jobs/{i}").json() for i in ids]


def test_compare_two_jobs_side_by_side(page, two_jobs: list[dict]):
    page.goto("/")
    for j in two_jobs:
        page.locator(f"tr[data-job='{j['id']}'] input.compare-pick").check()
    page.click("#compare-selected")
    page.wait_for_selector("#compare-metrics")
    # the inputs that differ: end_time (and the title), not particle_spacing
    assert page.locator("#compare-spec tr[data-key='particle_spacing']").count() == 0
    end_time = page.locator("#compare-spec tr[data-key='end_time'] td.num").all_inner_texts()
    assert end_time == ["0.03", "0.05"]
    # metrics: one column per job; a longer run takes more steps, and that row is marked as differing
    steps = page.locator("#compare-metrics tr[data-key='run.steps']")
    a, b = (int(t) for t in steps.locator("td.num").all_inner_texts())
    assert b > a and "differs" in steps.get_attribute("class")
    # one plot with a series per job, and each image of both jobs next to each other (decoded)
    plot = page.locator("#compare-plot figure.plot")
    series = page.evaluate("document.querySelector('#compare-plot figure.plot').uplot.series.length")
    assert series == 3  # x and the two jobs
    assert "tank 0.03 s" in plot.inner_text() and "tank 0.05 s" in plot.inner_text()
    rows = page.locator("#compare-images .compare-row")
    assert rows.count() >= 1
    assert rows.first.locator("img").count() == 2
    rows.first.scroll_into_view_if_needed()
    page.wait_for_function("[...document.querySelector('#compare-images .compare-row')"
                           ".querySelectorAll('img')].every(i => i.complete && i.naturalWidth > 0)")
    page.shot("compare")


def write_animation(path) -> None:
    """A three-frame 120 x 80 GIF standing in for the renderer's animation."""
    frames = [Image.new("RGB", (120, 80), c) for c in ((31, 95, 168), (90, 169, 230), (176, 136, 86))]
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=200, loop=0)


def serve_animation(page, job_id: str, path) -> None:
    """Route the job's image listing and animation through the real service, adding what this branch's
    images endpoint (PNG only) does not list or serve yet: the GIF written in the job's folder."""
    url = f"/v1/jobs/{job_id}/images"

    def listing(route):
        resp = route.fetch()
        body = resp.json()
        if not any(i["name"] == ANIMATION for i in body["items"]):
            body["items"].append({"name": ANIMATION, "url": f"{url}/{ANIMATION}",
                                  "bytes": path.stat().st_size})
        route.fulfill(response=resp, body=json.dumps(body))

    def gif(route):
        resp = route.fetch()
        if resp.ok:
            route.fulfill(response=resp)
        else:
            route.fulfill(status=200, content_type="image/gif", body=path.read_bytes())

    page.route(f"**{url}", listing)
    page.route(f"**{url}/{ANIMATION}", gif)


def test_the_job_page_shows_the_animation_and_plots_answer_hover_and_zoom(page, two_jobs,
                                                                          web_settings: Settings):
    job = two_jobs[1]
    gif = web_settings.jobs_dir / job["id"] / "images" / ANIMATION
    write_animation(gif)
    serve_animation(page, job["id"], gif)
    page.goto(f"/#/jobs/{job['id']}")
    img = page.locator("#animation img")
    img.wait_for()
    assert img.get_attribute("src").endswith(f"/images/{ANIMATION}")
    page.wait_for_function("(i => i.complete && i.naturalWidth === 120)"
                           "(document.querySelector('#animation img'))")
    assert page.locator(f"#images .gallery img[src$='{ANIMATION}']").count() == 0  # not again in the gallery
    # hover: the legend shows the value under the cursor; drag: zoom in on x; double-click: back out
    page.wait_for_selector("#plots figure.plot .u-over")
    over = page.locator("#plots figure.plot .u-over").first
    over.scroll_into_view_if_needed()
    box = over.bounding_box()
    value = page.locator("#plots figure.plot .u-legend .u-series").nth(1).locator(".u-value")
    page.mouse.move(box["x"] + box["width"] * 0.5, box["y"] + box["height"] * 0.5)
    poll(lambda: value.inner_text() not in ("", "—", "--"), 5, "a hover value")
    x_range = "(u => [u.scales.x.min, u.scales.x.max])(document.querySelector('#plots figure.plot').uplot)"
    full = page.evaluate(x_range)
    page.mouse.move(box["x"] + box["width"] * 0.3, box["y"] + box["height"] * 0.5)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] * 0.6, box["y"] + box["height"] * 0.5, steps=5)
    page.mouse.up()
    zoomed = page.evaluate(x_range)
    assert full[0] < zoomed[0] < zoomed[1] < full[1]
    page.shot("job-page-zoomed")
    over.dblclick()
    assert page.evaluate(x_range) == full
    page.shot("job-page")
