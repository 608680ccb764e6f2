"""`jetsph serve` / `jetsph worker` flags and JETSPH_* environment variables become settings."""
from __future__ import annotations

from pathlib import Path

import jobs.cli
import service.cli
from service.config import Settings


def test_serve_flags_override_the_environment(monkeypatch, tmp_path: Path):
    monkeypatch.setenv("JETSPH_WORKERS", "3")
    monkeypatch.setenv("JETSPH_PORT", "9000")
    monkeypatch.setenv("JETSPH_CORS_ORIGINS", "http://a.example, http://b.example")
    monkeypatch.setenv("JETSPH_API_KEY", "k")
    args = service.cli.parser().parse_args(["--host", "0.0.0.0", "--data-dir", str(tmp_path), "--workers", "2"])
    settings = Settings(**{k: v for k, v in vars(args).items() if v is not None})
    assert (settings.host, settings.port, settings.workers, settings.data_dir) == ("0.0.0.0", 9000, 2, tmp_path)
    assert settings.cors_origins == ["http://a.example", "http://b.example"]
    assert settings.api_key.get_secret_value() == "k"


def test_worker_flags(monkeypatch, tmp_path: Path):
    monkeypatch.setenv("JETSPH_LEASE_S", "7")
    settings = jobs.cli.settings_from(jobs.cli.parser().parse_args(["--data-dir", str(tmp_path), "--workers", "4"]))
    assert (settings.workers, settings.lease_s, settings.db_path) == (4, 7.0, tmp_path / "jobs.db")


def test_worker_needs_a_slot(capsys):
    assert jobs.cli.main(["--workers", "0"]) == 2
    assert "at least 1" in capsys.readouterr().err
