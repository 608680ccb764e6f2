"""The job form in a real headless Chromium against the real service: values shown in readable units and
sent in SI; ticking "failure" fills the rock preset's criterion; a double click queues one job; labels and
help without Python or CLI wording; the bodies-and-walls editor with its sketch; the job list first on a
phone."""
from __future__ import annotations

import httpx

from tests.conftest import poll
from tests.web.conftest import PHONE, fill_in, form_spec, open_form


def unit_of(form, path: str) -> str:
    return form.locator(f"select[data-unit-for='{path}'] option:checked").inner_text()


def test_units_show_readable_numbers_and_the_form_sends_si(page):
    form = open_form(page, scenario="waterjet")
    end_time = form.locator("[data-path='end_time']")
    assert (end_time.input_value(), unit_of(form, "end_time")) == ("40", "µs")          # 4e-5 s
    for path, shown in (("driving_pressure", ("30", "MPa")), ("nozzle_diameter", ("1", "mm"))):
        assert (form.locator(f"[data-path='{path}']").input_value(), unit_of(form, path)) == shown
    spec = form_spec(page)
    assert (spec["end_time"], spec["driving_pressure"], spec["nozzle_diameter"]) == (4e-5, 3e7, 1e-3)
    # switching the unit re-expresses the same time; typing is in the chosen unit
    form.locator("select[data-unit-for='end_time']").select_option(label="ms")
    assert end_time.input_value() == "0.04"
    assert form_spec(page)["end_time"] == 4e-5
    fill_in(form, "end_time", "60", unit="µs")
    fill_in(form, "driving_pressure", "0.1", unit="GPa")
    spec = form_spec(page)
    assert (spec["end_time"], spec["driving_pressure"]) == (6e-5, 1e8)
    # limits are checked in SI whatever the unit: > 0 holds for 0.001 µm, -1 mm fails
    fill_in(form, "particle_spacing", "-1", unit="mm")
    assert "must be > 0" in form.locator(".field[data-field='particle_spacing'] .field-error").inner_text()
    page.shot("units")


PRESET_DEBRIS = {"debris_friction_angle": 0}  # the preset's failure group also fills its debris friction [deg]


def test_ticking_failure_fills_the_presets_criterion_with_the_criterions_unit(page):
    form = open_form(page, scenario="waterjet")
    group = form.locator("fieldset[data-path='failure']")
    assert "the preset's" in group.locator(":scope > label").inner_text()
    assert "None" not in group.inner_text()
    group.locator("input.group-toggle").check()
    criterion = form.locator("[data-path='failure.criterion']")
    threshold = form.locator("[data-path='failure.threshold']")
    assert (criterion.input_value(), threshold.input_value()) == ("accumulated_strain", "0.06")  # the preset's
    assert form.locator("select[data-unit-for='failure.threshold']").count() == 0  # a strain has no unit
    assert form_spec(page)["failure"] == {"criterion": "accumulated_strain", "threshold": 0.06, **PRESET_DEBRIS}
    # the threshold's unit follows the criterion; a value of another quantity is cleared, not converted
    criterion.select_option("max_principal_stress")
    assert unit_of(form, "failure.threshold") == "Pa"
    fill_in(form, "failure.threshold", "2", unit="MPa")
    assert form_spec(page)["failure"] == {"criterion": "max_principal_stress", "threshold": 2e6, **PRESET_DEBRIS}
    criterion.select_option("travel_distance")                    # another quantity: the stress is cleared
    units = form.locator("select[data-unit-for='failure.threshold'] option").all_inner_texts()
    assert units == ["µm", "mm", "m"]
    assert threshold.input_value() == ""
    fill_in(form, "failure.threshold", "0.5", unit="mm")
    assert form_spec(page)["failure"] == {"criterion": "travel_distance", "threshold": 5e-4, **PRESET_DEBRIS}
    page.shot("failure-from-preset")
    group.locator("input.group-toggle").uncheck()
    assert form_spec(page)["failure"] is None  # back to the preset's


def test_a_double_click_on_submit_queues_one_job_in_si(page, api: httpx.Client):
    before = {j["id"] for j in api.get("/v1/jobs").json()["items"]}
    form = open_form(page, "tiny_tank_2d")
    form.locator("[data-path='title']").fill("double click")
    page.dblclick("#submit-job")
    page.wait_for_selector(".submit-status a")
    page.wait_for_timeout(2500)  # past the button's cool-down, where a late second click would land
    page.click("#submit-job", trial=True)              # the button is enabled again (trial: no click)
    new = [j for j in api.get("/v1/jobs").json()["items"] if j["id"] not in before]
    assert len(new) == 1, [j["title"] for j in new]
    spec = api.get(f"/v1/jobs/{new[0]['id']}").json()["spec"]
    assert (spec["particle_spacing"], spec["end_time"]) == (0.01, 0.05)  # shown as 10 mm and 50 ms


def test_labels_and_help_read_as_plain_text(page):
    form = open_form(page, scenario="waterjet")
    form.locator("details.advanced > summary").click()
    assert form.locator(".field[data-field='numerics.cfl'] label").inner_text().strip() == "CFL"
    assert form.locator(".field[data-field='numerics.min_dt'] label").inner_text().strip() == "Min dt"
    assert form.locator(".field[data-field='failure.criterion'] label").inner_text().strip() == "Criterion"
    helps = " ".join(form.locator(".help").all_inner_texts())
    for word in ("None", "`", "jetsph presets", "True:", "False:"):
        assert word not in helps, word
    assert "blank: the whole run" in form.locator(".field[data-field='jet_duration'] .help").inner_text()


def test_the_geometry_editor_edits_bodies_and_walls_with_a_sketch(page):
    form = open_form(page, "tiny_tank_2d")
    bodies = form.locator("fieldset[data-list='bodies']")
    assert bodies.locator(".list-item").count() == 1
    assert form.locator("[data-path='bodies.0.upper']").input_value() == "200, 100"          # mm
    sketch = form.locator("#geometry-sketch svg")
    assert sketch.locator("rect[data-kind='body']").count() == 1
    assert sketch.locator("rect[data-kind='wall']").count() == 3  # the tank: floor and two sides
    bodies.locator("button[data-add='cylinder']").click()
    fill_in(form, "bodies.1.center", "100, 150", unit="mm")
    fill_in(form, "bodies.1.radius", "20", unit="mm")
    sketch.locator("circle[data-kind='body']").wait_for()
    page.shot("geometry-editor")
    cylinder = form_spec(page)["bodies"][1]
    assert (cylinder["shape"], cylinder["center"], cylinder["radius"]) == ("cylinder", [0.1, 0.15], 0.02)
    bodies.locator(".list-item").first.locator("button.remove").click()
    spec = form_spec(page)
    assert [b["shape"] for b in spec["bodies"]] == ["cylinder"] and spec["bodies"][0]["radius"] == 0.02
    assert form.locator("[data-path='bodies.0.radius']").input_value() == "20"                # renumbered
    assert form.locator("textarea[data-path='bodies'], textarea[data-path='walls']").count() == 0
    # a rock preset added to the materials, then used by the body: drawn as a solid
    form.locator("select.preset-picker").select_option("kimachi_sandstone")
    materials = form_spec(page)["materials"]
    assert set(materials) == {"water", "kimachi_sandstone"}
    assert materials["kimachi_sandstone"]["model"] == "elastic"
    assert "kimachi_sandstone" in page.locator("datalist#material-names").inner_html()
    form.locator("[data-path='bodies.0.material']").fill("kimachi_sandstone")
    assert sketch.locator("circle[data-kind='body']").get_attribute("fill") == "#b08856"


def test_on_a_phone_the_job_list_comes_before_the_form(page, api: httpx.Client, tiny_spec):
    job = api.post("/v1/jobs", json=tiny_spec("title=on a phone")).json()
    page.set_viewport_size(PHONE)
    open_form(page, scenario="waterjet")
    jobs, form = page.locator("#jobs").bounding_box(), page.locator("#new-job").bounding_box()
    assert jobs["y"] < form["y"]
    button = page.locator(f"tr[data-job='{job['id']}'] td.actions button")
    assert button.bounding_box()["height"] < 40, "the Cancel/Delete button wraps"
    page.click("nav.jump a[href='#new-job']")
    poll(lambda: page.evaluate("window.scrollY") > 0, 5, "the jump to the form")
    page.shot("phone-form")

