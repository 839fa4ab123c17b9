"""rot_ros.sim."""
