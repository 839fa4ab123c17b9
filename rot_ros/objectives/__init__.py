"""rot_ros.objectives."""
