"""fflight_ros: extended formation flight of two Boeing 747s, leader and follower in its wake.

Reproduces and extends "Optimal Control for Minimum Thrust Demand in Extended
Formation Flight" (Stellenbosch thesis). ``models`` holds the physics, ``control``
the commands, ``sim`` the wiring of ticks, ``nodes`` the ROS 2 side and
``cli`` the ``fflight`` command.
"""
__version__ = "0.1.0"
