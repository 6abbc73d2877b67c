"""Control components: autopilots, formation-hold, complementary filter, gain design (no rclpy)."""
