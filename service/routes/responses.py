"""OpenAPI descriptions of the problem responses routes share."""
from __future__ import annotations

from typing import Any

from service.problems import MEDIA_TYPE
from service.schemas import Problem


def problems(*codes: int) -> dict[int | str, dict[str, Any]]:
    """`responses=` entries documenting each status in `codes` as problem details."""
    descriptions = {400: "The body could not be parsed (not UTF-8 JSON)", 401: "API key missing or wrong",
                    404: "No such job or file", 409: "The job's state does not allow this",
                    413: "Body too large", 415: "The body is not declared JSON (Content-Type: application/json)",
                    422: "Invalid request; `errors` names each field", 503: "Queue full; retry later"}
    return {code: {"model": Problem, "description": descriptions[code], "content": {MEDIA_TYPE: {}}}
            for code in codes}
