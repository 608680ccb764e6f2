"""Property-based fuzz of the published OpenAPI (schemathesis, bounded): no request makes the service fail
(no 5xx) and every answer conforms to the documented statuses, media types and schemas.

The coverage phase (boundary and invalid values of every schema keyword) runs on every operation but
POST /v1/jobs: that body is the scenario spec of POST /v1/estimate, whose coverage phase walks the same
schema (about 6000 requests, 40 s on 2 cores; the two took 100 s of CI)."""
from __future__ import annotations

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.config import SchemathesisConfig

from service.config import Settings
from tests.service.conftest import live_app

KEY = "fuzz-key"  # the API key is set, so the fuzz also checks that wrong or missing keys are refused


@pytest.fixture(scope="module")
def fuzzed(tmp_path_factory: pytest.TempPathFactory):
    settings = Settings(data_dir=tmp_path_factory.mktemp("fuzz"), workers=0, max_particles=50_000, api_key=KEY)
    with live_app(settings) as client:
        yield client


@pytest.fixture
def api_schema(fuzzed):
    config = SchemathesisConfig.from_dict({"operations": [
        {"include-name": "POST /v1/jobs", "phases": {"coverage": {"enabled": False}}}]})
    return schemathesis.openapi.from_url(f"{fuzzed.base_url}/openapi.json", config=config)


schema = schemathesis.pytest.from_fixture("api_schema")


@schema.parametrize()
@settings(max_examples=4, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.function_scoped_fixture])
def test_openapi_fuzz_finds_no_server_error(case):
    # Excluded: schema-valid specs may still get 422 (cross-field rules such as output_interval <= end_time,
    # and the service's caps, are not expressible in JSON Schema), and negative data rejection stays off
    # as before.
    case.call_and_validate(headers={"X-API-Key": KEY}, timeout=10,
                          excluded_checks=[schemathesis.checks.positive_data_acceptance,
                                           schemathesis.checks.negative_data_rejection])
