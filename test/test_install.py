"""The installed environment: ROS 2 wheels, built interfaces, ament index and CLI entry point."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

VENV = Path(sys.prefix)


def test_interfaces_serialize_round_trip() -> None:
    rclpy_serialization = pytest.importorskip("rclpy.serialization")
    from geometry_msgs.msg import TransformStamped
    from tf2_msgs.msg import TFMessage

    from rot_interfaces.msg import Design, EvaluationResult

    design = Design(id="g001-003", generation=1, concept="exomars",
                    parameter_names=["wheel_radius"], parameter_values=[0.14])
    data = rclpy_serialization.serialize_message(design)
    back = rclpy_serialization.deserialize_message(data, Design)
    assert back.parameter_values.tolist() == [0.14]
    assert back.id == "g001-003"
    assert EvaluationResult.STATUS_DIVERGED == "diverged"

    tf = TFMessage(transforms=[TransformStamped(child_frame_id="wheel_fl")])
    tf_back = rclpy_serialization.deserialize_message(
        rclpy_serialization.serialize_message(tf), TFMessage)
    assert tf_back.transforms[0].child_frame_id == "wheel_fl"


def test_ament_index_finds_package_like_ros2run() -> None:
    """ros2run resolves <prefix of the package>/lib/<package>/<executable>."""
    env = dict(os.environ, AMENT_PREFIX_PATH=str(VENV))
    code = (
        "from ament_index_python.packages import get_package_prefix, get_package_share_directory;"
        "print(get_package_prefix('rot_ros')); print(get_package_share_directory('rot_ros'))"
    )
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         check=True).stdout.split()
    assert Path(out[0]) == VENV
    assert (Path(out[1]) / "package.xml").is_file()
    assert (VENV / "lib" / "rot_ros").is_dir()


def test_rot_help_lists_subcommands() -> None:
    result = subprocess.run([str(VENV / "bin" / "rot"), "--help"], capture_output=True,
                            text=True)
    assert result.returncode == 0
    assert "terramech" in result.stdout
