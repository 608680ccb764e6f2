"""/docs renders in a real browser with every request outside the service refused: Swagger UI comes
from the package's own assets, not a CDN, and shows the API's operations."""
from __future__ import annotations

from urllib.parse import urlparse


def test_docs_render_offline(browser, service: str, artifacts):
    context = browser.new_context(base_url=service)
    page = context.new_page()
    own = urlparse(service).netloc
    refused: list[str] = []

    def route(r):
        if urlparse(r.request.url).netloc == own:
            r.continue_()
        else:
            refused.append(r.request.url)
            r.abort()

    page.route("**/*", route)
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.goto("/docs")
    page.locator(".swagger-ui .info .title").wait_for(timeout=30_000)
    assert "jetsph" in page.locator(".swagger-ui .info .title").inner_text()
    page.locator(".opblock-summary-path", has_text="/v1/estimate").first.wait_for(timeout=30_000)
    page.screenshot(path=str(artifacts / "docs-offline.png"))
    context.close()
    assert refused == [] and errors == [], (refused, errors)
