"""The web page is served at / from the web folder, without shadowing the API's own 404 and 405 answers;
CORS follows the configured origins."""
from __future__ import annotations

from pathlib import Path

from service.config import Settings
from tests.service.conftest import live_app


def test_web_folder_is_served_at_the_root(tmp_path: Path):
    web = tmp_path / "web"
    web.mkdir()
    (web / "index.html").write_text("<html>jetsph</html>")
    (web / "app.js").write_text("console.log(1)")
    settings = Settings(data_dir=tmp_path / "data", workers=0, web_dir=web, cors_origins=["http://ui.example"])
    with live_app(settings) as client:
        assert "jetsph" in client.get("/").text
        assert client.get("/app.js").headers["content-type"].startswith("text/javascript")
        assert client.get("/nothing.html").headers["content-type"] == "application/problem+json"
        wrong_method = client.put("/v1/jobs")
        assert wrong_method.status_code == 405 and wrong_method.headers["allow"] == "GET, HEAD, POST"  # HEAD wherever GET
        preflight = client.options("/v1/jobs", headers={"Origin": "http://ui.example",
                                                        "Access-Control-Request-Method": "POST"})
        assert preflight.headers["access-control-allow-origin"] == "http://ui.example"


def test_no_web_folder_no_page(tmp_path: Path):
    with live_app(Settings(data_dir=tmp_path, workers=0, web_dir=tmp_path / "absent")) as client:
        assert client.get("/").status_code == 404
