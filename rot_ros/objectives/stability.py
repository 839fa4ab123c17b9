"""Static stability margin of a rover: the tip-over angle about its support polygon."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial import ConvexHull, QhullError


def stability_margin_deg(contacts: ArrayLike, com: ArrayLike, gravity: ArrayLike) -> float:
    """Smallest tip-over angle about an edge of the support polygon.

    For each edge of the convex hull of the ground contact points (seen along gravity),
    the angle between the perpendicular from the edge to the centre of mass and the
    upward vertical, both in the plane normal to the edge: the rotation about that edge
    that brings the centre of mass above it. Negative when the centre of mass is
    already outside the polygon.

    Args:
        contacts: (k, 3) ground contact points [m], k >= 3.
        com: (3,) centre of mass [m].
        gravity: (3,) gravity vector (any length, pointing down).

    Returns:
        The margin [deg]; -90 when fewer than three points span a polygon.
    """
    points = np.asarray(contacts, dtype=float)
    centre = np.asarray(com, dtype=float)
    down = np.asarray(gravity, dtype=float)
    down = down / np.linalg.norm(down)
    # 2-D frame of the plane normal to gravity
    helper = np.array([1.0, 0.0, 0.0]) if abs(down[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(down, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(down, e1)
    flat = np.column_stack((points @ e1, points @ e2))
    try:
        hull = ConvexHull(flat)
    except (QhullError, ValueError):
        return -90.0
    order = hull.vertices  # counter-clockwise in (e1, e2)
    up = -down
    margin = math.inf
    centre_flat = np.array([centre @ e1, centre @ e2])
    for i, j in zip(order, np.roll(order, -1), strict=True):
        axis = points[j] - points[i]
        axis /= np.linalg.norm(axis)
        lever = centre - points[i]
        lever -= (lever @ axis) * axis
        up_perp = up - (up @ axis) * axis
        angle = math.atan2(np.linalg.norm(np.cross(lever, up_perp)), lever @ up_perp)
        edge = flat[j] - flat[i]
        to_com = centre_flat - flat[i]
        inside = edge[0] * to_com[1] - edge[1] * to_com[0]
        # the hull is counter-clockwise in (e1, e2): the inside is left of every edge
        margin = min(margin, angle if inside >= 0 else -angle)
    return math.degrees(margin)
