"""rot_ros.terramechanics."""
