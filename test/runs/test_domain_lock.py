"""The run's domain lock: private to the user, never written through a link, exclusive."""

from __future__ import annotations

import os

import pytest

from hydraulic_loading.runs.launch import GraphError, lock_directory, reserved_domain


def test_a_planted_link_is_never_written_through(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    link = lock_directory() / "domain_231.lock"
    link.unlink(missing_ok=True)
    link.symlink_to(victim)
    try:
        with pytest.raises(GraphError, match="231 is busy"), reserved_domain(231):
            pass
    finally:
        link.unlink()
    assert victim.read_text() == "precious"


def test_a_domain_is_held_by_one_run_at_a_time_whatever_its_tmpdir(monkeypatch, tmp_path):
    with reserved_domain(230) as dom:
        assert dom == 230
        monkeypatch.setenv("TMPDIR", str(tmp_path))  # another temp directory: the same locks
        import tempfile

        monkeypatch.setattr(tempfile, "tempdir", None)
        with pytest.raises(GraphError, match="230 is busy"), reserved_domain(230):
            pass


def test_a_lock_directory_open_to_others_is_refused():
    path = lock_directory()
    os.chmod(path, 0o777)
    try:
        with pytest.raises(GraphError, match="not a private directory"):
            lock_directory()
    finally:
        os.chmod(path, 0o700)
