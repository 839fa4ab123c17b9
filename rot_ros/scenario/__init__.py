"""rot_ros.scenario."""
