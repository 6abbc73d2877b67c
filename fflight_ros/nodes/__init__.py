"""Thin rclpy nodes: each wraps one component of sim/components.py (or control/) and speaks ROS.

A node subscribes raw CDR, decodes with sim/topics.py, pairs its inputs by tick,
calls its component and publishes the encoded outputs. Nothing here computes
physics or control.
"""
