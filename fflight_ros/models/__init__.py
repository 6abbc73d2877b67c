"""Physics components: atmosphere, airframe, engines, actuators, wake, turbulence, trim.

Pure Python (numpy / scipy); nothing here imports rclpy.
"""
