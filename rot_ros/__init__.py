"""rot_ros: scenario-oriented design optimization of planetary rovers on ROS 2."""

__version__ = "0.1.0"
