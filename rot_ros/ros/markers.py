"""Terrain and ruts as ``visualization_msgs/MarkerArray`` (RViz, Foxglove).

The terrain is one ``TRIANGLE_LIST`` marker of the relief's closed mesh
(:meth:`rot_ros.terrain.Relief.to_trimesh`), decimated to a bounded triangle count. Ruts
come from the soil grid when the caller has it (a ``CUBE_LIST`` of the rutted cells at
their depth) or else from the wheels' contact points while they sink (a ``LINE_STRIP``
per wheel).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker

from rot_ros.terrain import Relief
from rot_ros.terramechanics import SoilGrid

MAX_TERRAIN_TRIANGLES = 20_000
"""The terrain marker keeps under this many triangles (larger grids are subsampled)."""
MIN_RUT_DEPTH = 1e-3
"""Cells shallower than this [m] are not drawn as ruts."""

TERRAIN_RIGID = ColorRGBA(r=0.55, g=0.52, b=0.50, a=1.0)
TERRAIN_SOFT = ColorRGBA(r=0.76, g=0.60, b=0.42, a=1.0)
RUT_COLOR = ColorRGBA(r=0.35, g=0.22, b=0.12, a=1.0)


def _points(rows: np.ndarray) -> list[Point]:
    return [Point(x=x, y=y, z=z) for x, y, z in np.asarray(rows, dtype=float).tolist()]


def coarsened(relief: Relief, max_triangles: int = MAX_TERRAIN_TRIANGLES) -> Relief:
    """The relief subsampled by the smallest integer stride whose top surface fits.

    Args:
        relief: The full-resolution relief.
        max_triangles: Bound on the top-surface triangles (2 per cell).

    Returns:
        The relief itself when it fits, else every ``k``-th node along x and y.
    """
    ny, nx = relief.shape
    stride = 1
    while 2 * (math.ceil(nx / stride) - 1) * (math.ceil(ny / stride) - 1) > max_triangles:
        stride += 1
    if stride == 1:
        return relief
    return Relief(relief.heights[::stride, ::stride], relief.cell * stride, relief.origin)


def terrain_vertices(relief: Relief) -> np.ndarray:
    """The relief's closed mesh as a triangle list: (3 x triangles, 3) vertices [m], relative
    to the relief's origin, under :data:`MAX_TERRAIN_TRIANGLES` on top."""
    mesh = coarsened(Relief(relief.heights, relief.cell)).to_trimesh()
    return np.asarray(mesh.vertices[mesh.faces.reshape(-1)], dtype=float)


def terrain_marker(relief: Relief, frame_id: str, stamp: Time, *, soft: bool,
                   vertices: np.ndarray | None = None) -> Marker:
    """The relief as a closed triangle mesh.

    Args:
        relief: Terrain height grid.
        frame_id: Frame of the relief's world coordinates (``odom``).
        stamp: Header stamp.
        soft: Deformable ground (sand colour) rather than rigid (rock grey).
        vertices: The triangle list's points, when made already
            (:func:`terrain_vertices`).

    Returns:
        A ``TRIANGLE_LIST`` marker, namespace ``terrain``. Its points are relative to the
        relief's origin, which is the marker's pose: the same heights at another origin
        (a design's own placement of the scenario) are the same points in another pose.
    """
    marker = Marker(ns="terrain", id=0, type=Marker.TRIANGLE_LIST, action=Marker.ADD)
    marker.header.frame_id = frame_id
    marker.header.stamp = stamp
    marker.pose.position.x, marker.pose.position.y = relief.origin
    marker.pose.orientation.w = 1.0
    marker.scale.x = marker.scale.y = marker.scale.z = 1.0
    marker.color = TERRAIN_SOFT if soft else TERRAIN_RIGID
    marker.points = _points(terrain_vertices(relief) if vertices is None else vertices)
    return marker


def rut_grid_marker(grid: SoilGrid, relief: Relief, frame_id: str, stamp: Time) -> Marker:
    """Rutted cells of a soil grid as flat boxes at the bottom of the ruts.

    Args:
        grid: Soil grid of the run.
        relief: Undisturbed surface (the ruts are below it).
        frame_id: Frame of the world coordinates.
        stamp: Header stamp.

    Returns:
        A ``CUBE_LIST`` marker, namespace ``ruts``, id 0 (empty when there is no rut).
    """
    depth = grid.rut_depth
    rows, columns = np.nonzero(depth > MIN_RUT_DEPTH)
    x = grid.origin[0] + (columns + 0.5) * grid.cell
    y = grid.origin[1] + (rows + 0.5) * grid.cell
    z = relief.height_at(x, y) - depth[rows, columns]
    marker = Marker(ns="ruts", id=0, type=Marker.CUBE_LIST, action=Marker.ADD)
    marker.header.frame_id = frame_id
    marker.header.stamp = stamp
    marker.pose.orientation.w = 1.0
    marker.scale.x = marker.scale.y = grid.cell
    marker.scale.z = 0.2 * grid.cell
    marker.color = RUT_COLOR
    marker.points = _points(np.column_stack([x, y, z]))
    return marker


def rut_track_markers(tracks: Sequence[np.ndarray], widths: Sequence[float], frame_id: str,
                      stamp: Time) -> list[Marker]:
    """The bottom of each wheel's rut along its path.

    Args:
        tracks: Per wheel, (k, 3) contact points where the wheel sank [m].
        widths: Per wheel, the line width (the wheel width) [m].
        frame_id: Frame of the world coordinates.
        stamp: Header stamp.

    Returns:
        One ``LINE_STRIP`` per wheel with at least two points (namespace ``ruts``, id =
        wheel index).
    """
    markers = []
    for index, (track, width) in enumerate(zip(tracks, widths, strict=True)):
        if len(track) < 2:
            continue
        marker = Marker(ns="ruts", id=index, type=Marker.LINE_STRIP, action=Marker.ADD)
        marker.header.frame_id = frame_id
        marker.header.stamp = stamp
        marker.pose.orientation.w = 1.0
        marker.scale.x = float(width)
        marker.color = RUT_COLOR
        marker.points = _points(track)
        markers.append(marker)
    return markers


def delete_all(frame_id: str, stamp: Time, namespace: str) -> Marker:
    """A marker that clears every marker of the topic (start of a new run)."""
    marker = Marker(ns=namespace, id=0, action=Marker.DELETEALL)
    marker.header.frame_id = frame_id
    marker.header.stamp = stamp
    return marker
