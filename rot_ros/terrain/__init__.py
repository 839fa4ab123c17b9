"""rot_ros.terrain."""
