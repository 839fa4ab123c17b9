"""rot_ros.report."""
