"""ament_python package fflight_ros: `colcon build` + `ros2 run fflight_ros <node>` on a ROS 2 install;
console scripts in the venv here (scripts/setup.sh)."""
from glob import glob

from setuptools import find_packages, setup

package_name = "fflight_ros"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(include=["fflight_ros", "fflight_ros.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
        ("share/" + package_name + "/config/scenarios", glob("config/scenarios/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="fflight_ros developers",
    maintainer_email="fflight@example.com",
    description="Extended formation flight of two Boeing 747s: wake, autopilots, extremum seeking.",
    license="MIT",
    entry_points={
        "console_scripts": [
            "fflight = fflight_ros.cli:main",
            # one executable per node, for `ros2 run fflight_ros <node>`
            "clock = fflight_ros.nodes.clock:clock_main",
            "turbulence = fflight_ros.nodes.environment:turbulence_main",
            "state_link = fflight_ros.nodes.environment:state_link_main",
            "leader = fflight_ros.nodes.aircraft:leader_main",
            "follower = fflight_ros.nodes.aircraft:follower_main",
            "formation_hold = fflight_ros.nodes.control:formation_hold_main",
            "complementary_filter = fflight_ros.nodes.control:complementary_filter_main",
            "es_supervisor = fflight_ros.nodes.control:es_supervisor_main",
            "recorder = fflight_ros.nodes.recorder:recorder_main",
            "composed = fflight_ros.nodes.composed:composed_main",
            "player = fflight_ros.nodes.player:player_main",
        ],
    },
)
