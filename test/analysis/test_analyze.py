"""analyze / compare / paper --out on offline bags: plots, report, one-line errors."""

from __future__ import annotations

import shutil
import struct
from pathlib import Path

import pytest
from rosbags.rosbag2 import StoragePlugin, Writer

from hydraulic_loading.bags.layout import TYPESTORE
from hydraulic_loading.bags.offline_bag import write_run
from hydraulic_loading.cli import main
from hydraulic_loading.runs.offline import simulate
from hydraulic_loading.scenarios import load_scenario

pytestmark = pytest.mark.slow  # whole-run studies (make test runs them, make check does not)


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    root = tmp_path_factory.mktemp("bags")
    out = {}
    for law in ("fixed", "variable"):
        config, _ = load_scenario("step_spectrum", {"duration": 6.0, "outer.damping_mode": law, "safety.enforce": False})
        res = simulate(config)
        out[law] = (write_run(res, root / law), res)
    return out


def _png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", head[16:24])


def test_analyze_gives_the_runs_own_metrics_plots_and_report(bags, tmp_path, capsys):
    bag, res = bags["fixed"]
    assert main(["analyze", str(bag), "--out", str(tmp_path / "rep")]) == 0
    out = capsys.readouterr().out
    assert "report:" in out
    report = (tmp_path / "rep" / "report.md").read_text()
    for name in ("force", "position", "valve", "observer", "estimator", "damping"):
        png = tmp_path / "rep" / f"{name}.png"
        assert png.stat().st_size > 10_000
        assert _png_size(png) == (1000, 600)
        assert f"]({name}.png)" in report
    import json

    metrics = json.loads((tmp_path / "rep" / "metrics.json").read_text())
    for key, value in res.metrics["headline"].items():
        assert metrics["headline"][key] == pytest.approx(value, rel=1e-9, abs=1e-12) if value is not None else True


def test_compare_fixed_and_variable(bags, tmp_path, capsys):
    assert main(["compare", str(bags["fixed"][0]), str(bags["variable"][0]), "--out", str(tmp_path / "cmp")]) == 0
    out = capsys.readouterr().out
    assert "settling_time_s" in out and "change vs 1" in out
    text = (tmp_path / "cmp" / "compare.md").read_text()
    for name in ("force", "force_error", "position", "valve"):
        assert _png_size(tmp_path / "cmp" / f"overlay_{name}.png") == (1000, 600)
        assert f"overlay_{name}.png" in text


def _one_line_error(capsys, argv: list[str], needle: str) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and needle in err and "Traceback" not in err, err


def test_missing_bag(capsys, tmp_path):
    _one_line_error(capsys, ["analyze", str(tmp_path / "nope")], "no bag at")


def test_unfinished_recording_says_recover(capsys, tmp_path):
    d = tmp_path / "bag"
    d.mkdir()
    (d / "recording.mcap").write_bytes(b"\x89MCAP0\r\n")
    _one_line_error(capsys, ["analyze", str(d)], "bag recover")


def test_truncated_bag_file(capsys, bags, tmp_path):
    bag = tmp_path / "trunc"
    shutil.copytree(bags["fixed"][0], bag)
    mcap = next(bag.glob("*.mcap"))
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    _one_line_error(capsys, ["analyze", str(bag)], "cannot read bag")


def _bag_with(path: Path, topic: str, msgtype: str) -> Path:
    w = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
    w.open()
    conn = w.add_connection(topic, msgtype, typestore=TYPESTORE)
    msg = TYPESTORE.types["std_msgs/msg/String"](data="{}") if msgtype.endswith("String") else None
    if msg is not None:
        w.write(conn, 1, TYPESTORE.serialize_cdr(msg, msgtype))
    w.close()
    return path


def test_bag_without_the_contract_topics(capsys, tmp_path):
    bag = _bag_with(tmp_path / "other", "/chatter", "std_msgs/msg/String")
    _one_line_error(capsys, ["analyze", str(bag)], "no run manifest")


def test_bag_with_a_wrong_type(capsys, bags, tmp_path):
    from hydraulic_loading.bags.reader import BagError, bag_series, open_bag

    contents = open_bag(bags["fixed"][0])
    contents.types["/rig/load_cell"] = "std_msgs/msg/String"
    with pytest.raises(BagError, match="contract says geometry_msgs/msg/WrenchStamped"):
        bag_series(contents, 2e-4)
    del contents.raw["/rig/valve_command"]
    with pytest.raises(BagError, match="lacks the contract topics /rig/valve_command"):
        bag_series(contents, 2e-4)


def test_paper_report(tmp_path, capsys):
    assert main(["paper", "--out", str(tmp_path / "paper"), "--set", "duration=0.5", "--json"]) == 0
    import json

    doc = json.loads(capsys.readouterr().out)
    report = Path(doc["report"]).read_text()
    assert "reproduced" in report and "Table 2" in report
    assert len(list((tmp_path / "paper").glob("*_*/bag/metadata.yaml"))) == 20  # 4 cases x 5 runs (PAPER_RUNS)
    assert {c["verdict"] for c in doc["claims"]} <= {"reproduced", "not reproduced", "not measurable"}


def test_analyze_counts_the_cycles_of_the_measured_force(tmp_path, capsys):
    """A realistic sine's bag: analyze --json carries the rainflow count of the recorded load cell (the same as the
    run's own series gives), about the programme's cycles, and the Miner damage of the given S-N curve."""
    import json

    from hydraulic_loading.core.analysis.fatigue import BasquinCurve, fatigue_summary
    from hydraulic_loading.scenarios import rig_profile

    config, _ = load_scenario("sine", {**rig_profile("realistic", "realistic"), "duration": 3.0})
    res = simulate(config)
    bag = write_run(res, tmp_path / "sine")
    assert main(["analyze", str(bag), "--sn-curve", "20000,-0.1", "--json", "--out", str(tmp_path / "rep")]) == 0
    rf = json.loads(capsys.readouterr().out)["rainflow"]
    direct = fatigue_summary(res.series, None, BasquinCurve(20_000.0, -0.1))
    assert rf["cycles_applied"] == direct["cycles_applied"]
    assert rf["damage_applied"] == pytest.approx(direct["damage_applied"], rel=1e-6)
    # 1 Hz for 3 s: 3 cycles of the programme (the last half open) and the first loading from zero, a half cycle
    assert rf["cycles_applied"] == pytest.approx(3.5, abs=0.5)
    assert rf["cycles_programmed"] == pytest.approx(rf["cycles_applied"], abs=0.5)
    assert rf["noise_source"] == "before contact" and 0.5 < rf["noise_n"] < 3.0  # R1's load cell: about 1 N
    assert (tmp_path / "rep" / "rainflow.png").stat().st_size > 10_000
    assert "## Cycles (rainflow of the measured force)" in (tmp_path / "rep" / "report.md").read_text()
    assert main(["analyze", str(bag), "--sn-curve", "20000,0.1"]) == 2
    assert "exponent b must be negative" in capsys.readouterr().err
