"""Publish the engine's scenario spec JSON Schema as the request body of POST /v1/jobs in the OpenAPI
document (the route reads the raw body itself so the engine's parse_spec stays the one validator)."""
from __future__ import annotations

import json
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi

from engine.spec import json_schema
from service.problems import MEDIA_TYPE

SPEC_SCHEMA = "ScenarioSpec"
SPEC_BODY: dict[str, Any] = {"requestBody": {"required": True, "content": {"application/json": {
    "schema": {"$ref": f"#/components/schemas/{SPEC_SCHEMA}"}}}}}
"""`openapi_extra` of the submit route."""


def _spec_components() -> dict[str, Any]:
    """The spec schema and its $defs as OpenAPI components (refs rewritten to #/components/schemas)."""
    text = json.dumps(json_schema()).replace('"#/$defs/', '"#/components/schemas/')
    schema = json.loads(text)
    defs = schema.pop("$defs", {})
    return {**defs, SPEC_SCHEMA: schema}


UNSERVED_HOST = "The Host header names a host this service does not answer to (JETSPH_ALLOWED_HOSTS)"


def _document_host_check(doc: dict[str, Any]) -> None:
    """Every operation may answer 400 from the Host check (service/guards.py), which runs before routing."""
    problem = {"schema": {"$ref": "#/components/schemas/Problem"}}
    for operations in doc.get("paths", {}).values():
        for operation in operations.values():
            known = operation.setdefault("responses", {}).get("400")
            if known is None:
                operation["responses"]["400"] = {"description": UNSERVED_HOST, "content": {MEDIA_TYPE: problem}}
            elif UNSERVED_HOST not in known["description"]:
                known["description"] += f"; or: {UNSERVED_HOST}"


def install(app: FastAPI) -> None:
    """Make `app.openapi()` include the spec components and the Host check's 400 on every operation."""
    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            doc = get_openapi(title=app.title, version=app.version, description=app.description,
                              routes=app.routes)
            schemas = doc.setdefault("components", {}).setdefault("schemas", {})
            extra = _spec_components()
            clash = set(extra) & set(schemas)
            if clash:
                raise RuntimeError(f"spec schema names clash with API schemas: {sorted(clash)}")
            schemas.update(extra)
            _document_host_check(doc)
            app.openapi_schema = doc
        return app.openapi_schema

    app.openapi = openapi
