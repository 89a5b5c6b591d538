"""ros2 launch hydraulic_loading rig.launch.py scenario:=constant_force [sensors:=realistic] [valve:=realistic] [bag_path:=/tmp/run1]

Starts the rig's four nodes (bench_simulator, impedance_controller, rbf_observer, position_controller, all
in /rig) with a scenario's params file layered under a sensor and a servo-valve profile and the controller tuning
measured with them (config/tuning), the bag recorder, and robot_state_publisher with config/rig.urdf (the TF of
the frames the messages name, tf:=false leaves it out). On a real rig,
leave out bench_simulator (simulator:=false) and start the hardware driver that publishes the same topics.
This machine has no `launch` package (PyPI ships none); `hydraulic-loading run` does the same job here.
"""

from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution, PythonExpression
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare

from launch import LaunchDescription

PACKAGE = "hydraulic_loading"
RIG_NODES = ("impedance_controller", "rbf_observer", "position_controller")
RECORDER_WINDOW = 500  # hydraulic_loading.runs.graph.RECORDER_WINDOW


def _profile(folder: str, argument: str, prefix: str = "") -> PathJoinSubstitution:
    """share/config/<folder>/<prefix><argument>.yaml; Jazzy's PathJoinSubstitution takes one substitution per path
    part, so the file name is one PythonExpression (a nested list there fails: "Failed to normalize given item")."""
    name = PythonExpression([f"'{prefix}", LaunchConfiguration(argument), ".yaml'"])
    return PathJoinSubstitution([FindPackageShare(PACKAGE), "config", folder, name])


def generate_launch_description() -> LaunchDescription:
    # the hardware profiles, then the controller tuning measured with them (config/tuning: <sensors>, valve-<valve>)
    params = [_profile("scenarios", "scenario"), _profile("sensors", "sensors"), _profile("valve", "valve"),
              _profile("tuning", "sensors"), _profile("tuning", "valve", "valve-")]
    recording = IfCondition(PythonExpression(["'", LaunchConfiguration("bag_path"), "' != ''"]))
    # what `hydraulic-loading run` passes: with a recorder, lockstep waits for it (one more subscriber on every
    # series topic, at most RECORDER_WINDOW samples behind): loss-free recording
    flow = {"extra_subscribers": PythonExpression(["1 if '", LaunchConfiguration("bag_path"), "' != '' else 0"]),
            "recorder_window": PythonExpression([f"{RECORDER_WINDOW} if '", LaunchConfiguration("bag_path"),
                                                 "' != '' else 0"])}
    nodes = [Node(package=PACKAGE, executable=name, name=name, namespace="rig", output="screen", parameters=params)
             for name in RIG_NODES]
    nodes.append(Node(package=PACKAGE, executable="bench_simulator", name="bench_simulator", namespace="rig",
                      output="screen", parameters=[*params, flow],
                      condition=IfCondition(LaunchConfiguration("simulator"))))
    nodes.append(Node(package=PACKAGE, executable="bag_recorder", name="bag_recorder", namespace="rig", output="screen",
                      parameters=[{"bag_path": LaunchConfiguration("bag_path")}], condition=recording))
    # TF of the rig's frames (REP 105): static ones and the piston rod from /rig/joint_states
    urdf = Path(get_package_share_directory(PACKAGE)) / "config" / "rig.urdf"
    nodes.append(Node(package="robot_state_publisher", executable="robot_state_publisher", namespace="rig",
                      output="screen", parameters=[{"robot_description": urdf.read_text()}],
                      condition=IfCondition(LaunchConfiguration("tf"))))
    return LaunchDescription([
        DeclareLaunchArgument("scenario", default_value="constant_force",
                              description="a scenario of config/scenarios (constant_force, stiffness_change, "
                                          "step_spectrum, sine)"),
        DeclareLaunchArgument("sensors", default_value="ideal",
                              description="a sensor profile of config/sensors (ideal, r0.5, realistic, r2)"),
        DeclareLaunchArgument("valve", default_value="ideal",
                              description="a servo-valve profile of config/valve (ideal, realistic, 100hz)"),
        DeclareLaunchArgument("simulator", default_value="true",
                              description="start bench_simulator (false on a real rig with its hardware driver)"),
        DeclareLaunchArgument("tf", default_value="true",
                              description="start robot_state_publisher with config/rig.urdf (the rig's TF)"),
        DeclareLaunchArgument("bag_path", default_value="",
                              description="record the run into this new rosbag2 directory (empty: no recording)"),
        *nodes,
    ])
