"""Issue 12: strict JSON, one-line errors for bad paths and domain IDs, and the analysis of imperfect bags."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hydraulic_loading.cli import main

ROOT = Path(__file__).resolve().parent.parent


def _strict(text: str):
    def refuse(token):
        raise AssertionError(f"non-JSON token {token}")

    return json.loads(text, parse_constant=refuse)


def test_simulate_json_is_strict_json_with_nan_trips(capsys):
    """A NaN fault makes trips whose value is NaN: the JSON says null; the load cell's invalid readings stop the
    run, and the exit code says it ended early (3)."""
    assert main(["simulate", "constant_force", "--duration", "1.1", "--set", "fault.kind=nan_value",
                 "--json"]) == 3
    doc = _strict(capsys.readouterr().out)
    assert any(t["value"] is None for t in doc["trips"])


def test_steady_state_error_of_a_too_short_run_is_null(capsys):
    assert main(["simulate", "constant_force", "--duration", "1.0", "--json"]) == 0
    doc = _strict(capsys.readouterr().out)
    assert doc["headline"]["steady_state_error_n"] is None  # the 1 s window would hold the approach


@pytest.mark.parametrize("kind", ["file", "under_file", "unwritable"])
def test_bad_out_paths_are_one_line(tmp_path, capsys, kind):
    f = tmp_path / "a_file"
    f.write_text("x")
    out = {"file": f, "under_file": f / "sub", "unwritable": Path("/proc/1/hl_out")}[kind]
    for cmd in (["simulate", "constant_force", "--duration", "0.01"], ["paper", "--set", "duration=0.01"]):
        assert main([*cmd, "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "--out" in err, err


@pytest.mark.parametrize("domain", ["-1", "300"])
def test_domain_id_out_of_range_is_one_line(domain):
    p = subprocess.run([sys.executable, "-m", "hydraulic_loading", "run", "constant_force", "--duration", "0.01",
                        "--domain-id", domain], capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert p.returncode == 2 and "outside 0-232" in p.stderr and "Traceback" not in p.stderr


def test_busy_pinned_domain_says_busy():
    from hydraulic_loading.runs.launch import reserved_domain

    with reserved_domain() as dom:  # any free one: a fixed ID may be another session's
        p = subprocess.run([sys.executable, "-m", "hydraulic_loading", "run", "constant_force", "--duration", "0.01",
                            "--domain-id", str(dom)], capture_output=True, text=True, timeout=60, cwd=ROOT)
    assert p.returncode == 2 and f"{dom} is busy" in p.stderr


@pytest.fixture(scope="module")
def offline_bag(tmp_path_factory):
    from hydraulic_loading.bags.offline_bag import write_run
    from hydraulic_loading.runs.offline import simulate
    from hydraulic_loading.scenarios import load_scenario

    config, _ = load_scenario("constant_force", {"duration": 0.4})
    return write_run(simulate(config), tmp_path_factory.mktemp("b") / "run")


def _rewrite(src: Path, dst: Path, keep) -> Path:
    """A copy of bag ``src`` with only the messages ``keep(topic, index)`` accepts (rosbags Writer)."""
    from rosbags.highlevel import AnyReader
    from rosbags.rosbag2 import StoragePlugin, Writer

    from hydraulic_loading.bags.layout import TYPESTORE

    w = Writer(dst, version=9, storage_plugin=StoragePlugin.MCAP)
    w.open()
    with AnyReader([src], default_typestore=TYPESTORE) as r:
        conns = {}
        seen: dict[str, int] = {}
        for c, t, raw in r.messages():
            i = seen[c.topic] = seen.get(c.topic, -1) + 1
            if keep(c.topic, i):
                if c.id not in conns:
                    conns[c.id] = w.add_connection(c.topic, c.msgtype, typestore=TYPESTORE)
                w.write(conns[c.id], t, raw)
    w.close()
    return dst


def test_a_gap_is_reported_and_the_rest_analysed(offline_bag, tmp_path):
    from hydraulic_loading.analysis.analyze import analyze_bag

    bag = _rewrite(offline_bag, tmp_path / "gap", lambda topic, i: not (topic == "/rig/state_estimate" and 100 <= i < 138))
    s = analyze_bag(bag)["summary"]
    assert s["loss"]["gaps_s"] == [[pytest.approx(0.02), pytest.approx(0.0276)]]
    assert s["loss"]["samples_complete"] == 2000 - 138  # the longest gap-free stretch, after the gap
    assert any("gap" in w for w in s["warnings"])


def test_a_bag_without_manifest_is_analysed_with_a_warning(offline_bag, tmp_path):
    from hydraulic_loading.analysis.analyze import analyze_bag

    bag = _rewrite(offline_bag, tmp_path / "noman", lambda topic, i: topic != "/rig/run_manifest")
    assert "manifest" not in (bag / "metadata.yaml").read_text()
    s = analyze_bag(bag)["summary"]
    assert s["control_period_s"] == pytest.approx(2e-4)
    assert any("no run manifest" in w for w in s["warnings"])
    assert np.isfinite(s["headline"]["overshoot_pct"])


def test_a_ros1_bag_is_refused_in_one_line(offline_bag, tmp_path):
    ros1 = tmp_path / "ros1.bag"
    exe = Path(sys.executable).with_name("rosbags-convert")  # what a user converting our bag to ROS 1 runs
    subprocess.run([str(exe), "--src", str(offline_bag), "--dst", str(ros1), "--include-topic", "/rig/load_cell"],
                   check=True, capture_output=True, timeout=120)
    p = subprocess.run([sys.executable, "-m", "hydraulic_loading", "analyze", str(ros1)], capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 2 and "ROS 1 bag" in p.stderr and "Traceback" not in p.stderr
