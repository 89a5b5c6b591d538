"""Packaging a Jazzy user relies on: rosdep keys that resolve, and a launch file that names what is installed."""

import ast
import re
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# keys of rosdistro's rosdep/python.yaml used here (checked against ros/rosdistro, 2026-08-22: mcap-ros2-support is a
# pip key whose package requires mcap); every other dependency is a ROS package of the distribution
ROSDEP_PYTHON_KEYS = {"python3-numpy", "python3-yaml", "python3-matplotlib", "python3-rosbags-pip", "python3-pytest",
                      "python3-pytest-xdist", "mcap-ros2-support"}
ROS_PACKAGES = {"rclpy", "std_msgs", "sensor_msgs", "geometry_msgs", "diagnostic_msgs", "std_srvs", "rcl_interfaces",
                "builtin_interfaces", "rosgraph_msgs", "launch", "launch_ros", "ament_index_python",
                "robot_state_publisher"}


def _own_keys() -> dict:
    """The keys the package ships for rosdep (config/rosdep/hydraulic_loading.yaml), each a pip package."""
    import yaml

    return yaml.safe_load((ROOT / "config" / "rosdep" / "hydraulic_loading.yaml").read_text())


def test_every_package_xml_key_resolves():
    root = ET.parse(ROOT / "package.xml").getroot()
    keys = {e.text.strip() for e in root if e.tag.endswith("depend")}
    known = ROSDEP_PYTHON_KEYS | ROS_PACKAGES | set(_own_keys())
    assert keys <= known, keys - known


def test_the_shipped_rosdep_keys_name_what_requirements_installs():
    """Each key of our own resolves to a pip package that requirements.txt pins (what this machine tests with)."""
    reqs = {re.split(r"[=<>\[]", line)[0].strip().lower()
            for line in (ROOT / "requirements.txt").read_text().splitlines() if line and not line.startswith("#")}
    for key, rule in _own_keys().items():
        assert key.endswith("-pip")
        for os_name in ("ubuntu", "debian"):
            assert set(rule[os_name]["pip"]["packages"]) <= reqs, (key, os_name)


def test_launch_file_names_installed_executables_and_files():
    text = (ROOT / "launch" / "rig.launch.py").read_text()
    tree = ast.parse(text)  # it parses (launch itself is not on PyPI: it cannot run here)
    setup = (ROOT / "setup.py").read_text()
    scripts = set(re.findall(r'"(\w+) = hydraulic_loading', setup))
    named = {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and isinstance(n.value, str)}
    for exe in ("bench_simulator", "impedance_controller", "rbf_observer", "position_controller", "bag_recorder"):
        assert exe in named and exe in scripts, exe
    assert "launch/*.launch.py" in setup  # installed to share/hydraulic_loading/launch
    for default in ("constant_force", "ideal"):
        assert default in named
    assert (ROOT / "config" / "scenarios" / "constant_force.yaml").is_file()
    assert (ROOT / "config" / "sensors" / "ideal.yaml").is_file()
    assert 'config/sensors/*.yaml' in setup
    assert (ROOT / "config" / "valve" / "ideal.yaml").is_file() and 'config/valve/*.yaml' in setup
    assert (ROOT / "config" / "tuning" / "paper.yaml").is_file() and 'config/tuning/*.yaml' in setup


def test_launch_path_parts_are_single_substitutions():
    """Jazzy's PathJoinSubstitution takes one substitution (or text) per path part: a nested list there fails with
    "Failed to normalize given item of type list" (what the first launch file did). Checked on the syntax tree, since
    `launch` has no wheel here; the file ran under the jazzy launch / launch_ros sources (docs/nodes.md)."""
    tree = ast.parse((ROOT / "launch" / "rig.launch.py").read_text())
    calls = [n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", "") == "PathJoinSubstitution"]
    assert calls
    for call in calls:
        (parts,) = call.args
        assert isinstance(parts, ast.List) and not any(isinstance(p, ast.List) for p in parts.elts)


def test_the_urdf_holds_every_frame_the_messages_name():
    """config/rig.urdf (installed; robot_state_publisher in the launch file): one tree from rig_base, every contract
    frame_id a link of it, and the joint /rig/joint_states names a prismatic joint along the stroke (x)."""
    from hydraulic_loading.contract import topics

    robot = ET.parse(ROOT / "config" / "rig.urdf").getroot()
    links = {link.get("name") for link in robot.iter("link")}
    joints = {j.get("name"): j for j in robot.iter("joint")}
    children = {j.find("child").get("link"): j.find("parent").get("link") for j in joints.values()}
    for link in links - {"rig_base"}:  # every link reaches the root
        seen = link
        while seen != "rig_base":
            seen = children[seen]
    frames = {t.name: t.frame_id for t in topics() if t.frame_id}
    assert {"/rig/load_cell", "/rig/pressure_a", "/rig/joint_states"} <= set(frames)
    assert set(frames.values()) <= links
    piston = joints["piston"]
    assert piston.get("type") == "prismatic" and piston.find("axis").get("xyz") == "1 0 0"
    launch = (ROOT / "launch" / "rig.launch.py").read_text()
    assert "robot_state_publisher" in launch and '"config" / "rig.urdf"' in launch
    assert 'glob("config/*.urdf")' in (ROOT / "setup.py").read_text()
