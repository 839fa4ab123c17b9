"""The terrain marker as serialized bytes, made once per relief and stamped per run.

A sim node publishes its scenario's terrain (:func:`rot_ros.ros.markers.terrain_marker`,
a mesh of some 30,000 points) at the start of every run with telemetry. As rclpy message
objects, the points take some 50 ms to build and as long again to convert at every
publication, most of the cost of replaying a kept run. Here the bytes that the publisher
sends (and a recorder writes) are made from a template that rclpy serializes with one
sentinel point, the mesh's coordinates written in its place as little-endian float64
triplets (the CDR layout of a ``geometry_msgs/Point`` sequence); each run then writes its
stamp and the relief's origin into a copy, at offsets found by sentinels the same way.
"""

from __future__ import annotations

import struct

import numpy as np
from builtin_interfaces.msg import Time
from rclpy.serialization import serialize_message
from visualization_msgs.msg import MarkerArray

from rot_ros.ros.markers import terrain_marker, terrain_vertices
from rot_ros.terrain import Relief

_POINT = (3.0e-300, -7.25e-299, 5.5e-301)
"""Coordinates of the template's one point (values no relief holds)."""
_ORIGIN = (-3.5e-299, 9.75e-300)
_STAMP = (1_577_000_123, 987_654_321)
_LITTLE_ENDIAN_CDR = b"\x00\x01"
"""First two bytes of the encapsulation header of little-endian (plain) CDR."""


def _find_once(data: bytes, pattern: bytes, what: str) -> int:
    at = data.find(pattern)
    if at < 0 or data.find(pattern, at + 1) >= 0:
        raise RuntimeError(f"the serialized terrain template holds its {what} sentinel "
                           f"{'not' if at < 0 else 'more than'} once")
    return at


class TerrainMessage:
    """A relief's terrain ``MarkerArray``, ready to publish as bytes.

    Args:
        relief: Terrain height grid (its origin is written by :meth:`payload`).
        frame_id: Frame of the relief's world coordinates (``odom``).
        soft: Deformable ground (sand colour) rather than rigid (rock grey).
    """

    def __init__(self, relief: Relief, frame_id: str, *, soft: bool) -> None:
        vertices = terrain_vertices(relief)
        template = serialize_message(MarkerArray(markers=[terrain_marker(
            Relief(relief.heights, relief.cell, _ORIGIN), frame_id,
            Time(sec=_STAMP[0], nanosec=_STAMP[1]), soft=soft,
            vertices=np.array([_POINT]))]))
        if template[:2] != _LITTLE_ENDIAN_CDR:
            raise RuntimeError("the terrain template is not little-endian CDR")
        points_at = _find_once(template, struct.pack("<3d", *_POINT), "point")
        # the sequence length (uint32, 4-aligned) precedes the 8-aligned points, maybe
        # with 4 bytes of padding between
        one = struct.pack("<I", 1)
        length_at = points_at - 4 if template[points_at - 4:points_at] == one else points_at - 8
        if template[length_at:length_at + 4] != one:
            raise RuntimeError("no point count before the terrain template's point")
        self._stamp_at = _find_once(template, struct.pack("<iI", *_STAMP), "stamp")
        self._origin_at = _find_once(template, struct.pack("<2d", *_ORIGIN), "origin")
        if max(self._stamp_at, self._origin_at) > length_at:
            raise RuntimeError("the terrain template's stamp or origin follows its points")
        # 24 bytes a point keep the 8-byte alignment of everything after the points
        self._bytes = b"".join([
            template[:length_at], struct.pack("<I", len(vertices)),
            template[length_at + 4:points_at], vertices.astype("<f8").tobytes(),
            template[points_at + 24:]])
        self.points = len(vertices)

    def payload(self, stamp: Time, origin: tuple[float, float]) -> bytes:
        """The serialized message with this header stamp and relief origin."""
        data = bytearray(self._bytes)
        struct.pack_into("<iI", data, self._stamp_at, stamp.sec, stamp.nanosec)
        struct.pack_into("<2d", data, self._origin_at, float(origin[0]), float(origin[1]))
        return bytes(data)
