"""rot_ros.rovers."""
