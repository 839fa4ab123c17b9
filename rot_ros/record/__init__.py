"""rot_ros.record."""
