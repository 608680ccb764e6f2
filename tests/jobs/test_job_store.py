"""Job folders: atomic writes and lookups that cannot leave the folder."""
from __future__ import annotations

import threading
from pathlib import Path

import pytest

from jobs.store import JobStore, write_atomic


def test_a_reader_never_sees_a_half_written_file(tmp_path: Path):
    path = tmp_path / "metrics.json"
    versions = [bytes([65 + k]) * 2_000_000 for k in range(4)]
    write_atomic(path, versions[0])
    stop = threading.Event()

    def writer() -> None:
        k = 0
        while not stop.is_set():
            write_atomic(path, versions[k % len(versions)])
            k += 1

    t = threading.Thread(target=writer)
    t.start()
    try:
        for _ in range(200):
            assert path.read_bytes() in versions
    finally:
        stop.set()
        t.join()
    assert [p.name for p in tmp_path.iterdir()] == ["metrics.json"]  # no temporary files left


def test_prepare_writes_spec_and_logs(tmp_path: Path):
    store = JobStore(tmp_path)
    folder = store.prepare("abc", {"end_time": 1.0})
    store.log("abc", "hello")
    assert (folder / "images").is_dir() and "end_time" in (folder / "spec.json").read_text()
    assert "hello" in store.result_file("abc", "log.txt").read_text()
    store.remove("abc")
    assert not folder.exists()


@pytest.mark.parametrize("name", ["../jobs.db", "..", "/etc/passwd", "images/../../x.png", "a/b.png",
                                  ".hidden.png", "x.png\x00", "spec.json", "outside.png"])
def test_image_names_cannot_escape(tmp_path: Path, name: str):
    store = JobStore(tmp_path / "jobs")
    folder = store.prepare("abc", {})
    (tmp_path / "secret.png").write_bytes(b"secret")
    (folder / "images" / "outside.png").symlink_to(tmp_path / "secret.png")
    (folder / "images" / "ok.png").write_bytes(b"png")
    assert store.image("abc", name) is None
    assert store.image("abc", "ok.png") is not None
    assert [p.name for p in store.images("abc")] == ["ok.png"]


def test_only_known_result_files_and_ids(tmp_path: Path):
    store = JobStore(tmp_path)
    folder = store.prepare("abc", {})
    (folder / "checkpoint.npz").write_bytes(b"x")
    assert store.result_file("abc", "checkpoint.npz") is None
    assert store.result_file("abc", "../abc/spec.json") is None
    assert store.result_file("abc", "spec.json") == (folder / "spec.json").resolve()
    assert store.has_checkpoint("abc")
    with pytest.raises(ValueError):
        store.folder("../x")
