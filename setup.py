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
        ],
    },
)
