"""The terrain marker made as bytes is what rclpy makes of the marker's message objects."""

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from rclpy.serialization import deserialize_message, serialize_message
from visualization_msgs.msg import MarkerArray

from rot_ros.ros.markers import terrain_marker
from rot_ros.ros.terrain_message import TerrainMessage
from rot_ros.terrain import Relief


def _decoded(message: TerrainMessage, stamp: Time, origin: tuple[float, float]):
    return deserialize_message(message.payload(stamp, origin), MarkerArray).markers[0]


@pytest.mark.parametrize("soft", [True, False])
def test_payload_is_the_serialized_marker_of_message_objects(soft) -> None:
    heights = np.random.default_rng(3).normal(0.0, 0.02, (31, 57))
    relief = Relief(heights, 0.05, (-1.25, 0.75))
    stamp = Time(sec=1_800_000_000, nanosec=123_456_789)
    expected = terrain_marker(relief, "odom", stamp, soft=soft)
    message = TerrainMessage(relief, "odom", soft=soft)
    # compared decoded: the padding bytes of rclpy's serialization are left as they come
    through_rclpy = deserialize_message(serialize_message(MarkerArray(markers=[expected])),
                                        MarkerArray)
    assert _decoded(message, stamp, relief.origin) == through_rclpy.markers[0]
    assert message.points == len(expected.points) > 3000


def test_one_message_serves_every_stamp_and_origin() -> None:
    relief = Relief(np.zeros((11, 21)), 0.1)
    message = TerrainMessage(relief, "odom", soft=True)
    first = _decoded(message, Time(sec=10, nanosec=5), (0.0, 0.0))
    moved = _decoded(message, Time(sec=20, nanosec=999_999_999), (0.4, -0.3))
    assert (moved.header.stamp.sec, moved.header.stamp.nanosec) == (20, 999_999_999)
    assert (moved.pose.position.x, moved.pose.position.y) == (0.4, -0.3)
    assert (first.header.stamp.sec, first.pose.position.x) == (10, 0.0)
    assert moved.points == first.points and moved.color == first.color
