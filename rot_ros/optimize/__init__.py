"""rot_ros.optimize."""
