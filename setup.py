"""ament_python package setup: console scripts go to lib/hydraulic_loading (ros2 run)."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "hydraulic_loading"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test", "test.*", "bench"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml") + glob("config/*.xml") + glob("config/*.urdf")),
        (f"share/{PACKAGE}/config/scenarios", glob("config/scenarios/*.yaml")),
        (f"share/{PACKAGE}/config/sensors", glob("config/sensors/*.yaml")),
        (f"share/{PACKAGE}/config/valve", glob("config/valve/*.yaml")),
        (f"share/{PACKAGE}/config/tuning", glob("config/tuning/*.yaml")),
        (f"share/{PACKAGE}/config/procedures", glob("config/procedures/*.yaml")),
        (f"share/{PACKAGE}/config/rosdep", glob("config/rosdep/*.yaml")),
        (f"share/{PACKAGE}/msg_defs", glob("msg_defs/*")),
        (f"share/{PACKAGE}/launch", glob("launch/*.launch.py")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="hydraulic_loading developers",
    maintainer_email="dev@hydraulic-loading.local",
    description="Servo-hydraulic loading rig with compliance control (ROS 2 Jazzy)",
    license="Apache-2.0",
    tests_require=["pytest", "pytest-xdist"],
    entry_points={
        "console_scripts": [
            "hydraulic-loading = hydraulic_loading.cli:main",
            "bench_simulator = hydraulic_loading.nodes.bench_simulator:main",
            "rbf_observer = hydraulic_loading.nodes.rbf_observer:main",
            "position_controller = hydraulic_loading.nodes.position_controller:main",
            "impedance_controller = hydraulic_loading.nodes.impedance_controller:main",
            "bag_recorder = hydraulic_loading.nodes.bag_recorder:main",
            "composed = hydraulic_loading.nodes.composed:main",
            "realtime_controller = hydraulic_loading.nodes.realtime_controller:main",
        ],
    },
)
