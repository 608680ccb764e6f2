"""Fixtures of the browser tests: the real service (uvicorn in a thread, in-process workers, the real web/
folder) on a free loopback port, and Debian's Chromium driven headless by playwright (never downloaded).
Screenshots go to test-artifacts/web/."""
from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from service.config import Settings
from tests.conftest import ROOT
from tests.service.conftest import FAST, FRESH_CONNECTIONS, live_app

CHROMIUM = Path("/usr/bin/chromium")
ARTIFACTS = ROOT / "test-artifacts" / "web"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
DESKTOP = {"width": 1366, "height": 900}
PHONE = {"width": 390, "height": 844}


@pytest.fixture(scope="module")
def web_settings(tmp_path_factory: pytest.TempPathFactory) -> Settings:
    """Settings of the service below: two in-process workers, small caps (its job folders: .jobs_dir)."""
    return Settings(data_dir=tmp_path_factory.mktemp("web"), workers=2, max_particles=50_000,
                    max_end_time=5.0, **FAST)


@pytest.fixture(scope="module")
def service(warm_engine, web_settings: Settings) -> Iterator[str]:
    """Base URL of a real service with two in-process workers, serving web/ at /."""
    with live_app(web_settings, run_workers=True) as client:
        yield str(client.base_url).rstrip("/")


@pytest.fixture(scope="module")
def api(service: str) -> Iterator[httpx.Client]:
    with httpx.Client(base_url=service, timeout=30, limits=FRESH_CONNECTIONS) as client:
        yield client


@pytest.fixture(scope="session")
def browser():
    assert CHROMIUM.exists(), "Debian's chromium is not installed (.ci/setup-system installs it)"
    from playwright import sync_api
    with sync_api.sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS, headless=True)
        yield b
        b.close()


@pytest.fixture(scope="session")
def artifacts() -> Path:
    shutil.rmtree(ARTIFACTS, ignore_errors=True)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS


@pytest.fixture
def page(browser, service: str, artifacts: Path, request: pytest.FixtureRequest):
    """A fresh page at desktop width; `page.shot(name)` saves a full-page screenshot; console errors fail."""
    context = browser.new_context(viewport=DESKTOP, base_url=service)
    p = context.new_page()
    errors: list[str] = []
    p.on("pageerror", lambda exc: errors.append(str(exc)))
    counter = iter(range(1, 100))

    def shot(name: str, full_page: bool = True) -> Path:
        path = artifacts / f"{request.node.name}-{next(counter):02d}-{name}.png"
        p.screenshot(path=str(path), full_page=full_page)
        return path

    p.shot = shot
    p.set_default_timeout(30_000)
    yield p
    context.close()
    assert not errors, f"JavaScript errors on the page: {errors}"


def open_form(page, example: str | None = None, scenario: str | None = None):
    """The job form at /, for `scenario` or filled from the shipped `example`."""
    page.goto("/")
    page.wait_for_selector("form.spec-form")
    if scenario:
        page.select_option("#scenario", scenario)
    if example:
        page.select_option("#example", example)
        page.wait_for_function("document.querySelector('form.spec-form').dataset.scenario && "
                               "document.querySelector('[data-path=\"title\"]').value !== ''")
    return page.locator("form.spec-form")


def fill_in(form, path: str, text: str, unit: str | None = None) -> None:
    """Type `text` into the field at spec `path`, first choosing its display `unit` (e.g. "s", "mm")."""
    if unit is not None:
        form.locator(f"select[data-unit-for='{path}']").select_option(label=unit)
    form.locator(f"[data-path='{path}'][data-kind]").fill(text)


def form_spec(page) -> dict:
    """The spec the form would submit now (the page's own readForm, in SI)."""
    return page.evaluate("readForm(document.querySelector('form.spec-form')).spec")
