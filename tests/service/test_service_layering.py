"""Layering: the service process never imports Numba (it only validates, queues and reads), and the
engine never imports FastAPI."""
from __future__ import annotations

import subprocess
import sys

from tests.conftest import ROOT

SERVICE = """
import sys, tempfile
from fastapi.testclient import TestClient
from engine.spec import read_spec_file
from engine.spec.examples import example_path
from service.app import create_app
from service.config import Settings
client = TestClient(create_app(Settings(data_dir=tempfile.mkdtemp(), workers=0)), base_url="http://127.0.0.1")
assert client.post("/v1/jobs", json=read_spec_file(example_path("tiny_tank_2d"))).status_code == 202
assert client.get("/openapi.json").status_code == 200
print(sorted(m for m in sys.modules if m.split(".")[0] == "numba"))
"""

ENGINE = """
import sys
import engine.runner, engine.spec, engine.scenarios
print(sorted(m for m in sys.modules if m.split(".")[0] in ("fastapi", "starlette", "uvicorn", "jobs", "service")))
"""


def _modules(code: str) -> str:
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True,
                          timeout=120).stdout.strip()


def test_service_never_imports_numba():
    assert _modules(SERVICE) == "[]"


def test_engine_never_imports_the_web_stack():
    assert _modules(ENGINE) == "[]"
