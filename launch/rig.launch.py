"""ros2 launch hydraulic_loading rig.launch.py scenario:=constant_force [sensors:=realistic] [valve:=realistic] [bag_path:=/tmp/run1]

Starts the rig's four nodes (bench_simulator, impedance_controller, rbf_observer, position_controller, all
in /rig) with a scenario's params file layered under a sensor and a servo-valve profile, and the bag recorder. On a real rig,
leave out bench_simulator (simulator:=false) and start the hardware driver that publishes the same topics.
This machine has no `launch` package (PyPI ships none); `hydraulic-loading run` does the same job here.
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution, PythonExpression
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare

PACKAGE = "hydraulic_loading"
RIG_NODES = ("impedance_controller", "rbf_observer", "position_controller")


def generate_launch_description() -> LaunchDescription:
    share = FindPackageShare(PACKAGE)
    scenario = PathJoinSubstitution([share, "config", "scenarios", [LaunchConfiguration("scenario"), ".yaml"]])
    sensors = PathJoinSubstitution([share, "config", "sensors", [LaunchConfiguration("sensors"), ".yaml"]])
    valve = PathJoinSubstitution([share, "config", "valve", [LaunchConfiguration("valve"), ".yaml"]])
    params = [scenario, sensors, valve]
    nodes = [Node(package=PACKAGE, executable=name, name=name, output="screen", parameters=params)
             for name in RIG_NODES]
    nodes.append(Node(package=PACKAGE, executable="bench_simulator", name="bench_simulator", output="screen",
                      parameters=params, condition=IfCondition(LaunchConfiguration("simulator"))))
    nodes.append(Node(package=PACKAGE, executable="bag_recorder", name="bag_recorder", output="screen",
                      parameters=[{"bag_path": LaunchConfiguration("bag_path")}],
                      condition=IfCondition(PythonExpression(["'", LaunchConfiguration("bag_path"), "' != ''"]))))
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
        DeclareLaunchArgument("bag_path", default_value="",
                              description="record the run into this new rosbag2 directory (empty: no recording)"),
        *nodes,
    ])
