"""Vectorised rigid-body helpers for the per-step wheel computations (all wheels at once)."""

from __future__ import annotations

import numpy as np


def rotate_inverse(quaternion: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """Express world vectors in the frame of one quaternion (x, y, z, w).

    Args:
        quaternion: (4,) orientation of the frame.
        vectors: (n, 3) or (3,) world vectors.

    Returns:
        The vectors in that frame, same shape.
    """
    q = -np.asarray(quaternion[:3])
    w = quaternion[3]
    t = 2.0 * np.cross(q, vectors)
    return vectors + w * t + np.cross(q, t)


def normalize_rows(vectors: np.ndarray) -> np.ndarray:
    """Scale each row to unit length (rows of zero length stay zero)."""
    # np.linalg.norm's Python wrapper costs several times the arithmetic on small arrays
    norms = np.sqrt(np.einsum("ij,ij->i", vectors, vectors))
    return vectors / np.maximum(norms, 1e-12)[:, None]


def axis_rotation_map(local_axes: np.ndarray) -> np.ndarray:
    """Coefficients that turn quaternion products into rotated axes.

    For a unit quaternion (x, y, z, w) = (v, w), R a = (w^2 - v.v) a + 2 v (v.a)
    + 2 w (v x a): every component is a quadratic form in the quaternion, so the world
    axes of all links are one batched product of the (4 x 4) outer products q q^T with
    these (16 x 3) maps (see :func:`rotate_axes`).

    Args:
        local_axes: (n, 3) axes in the link frames.

    Returns:
        (n, 16, 3) maps, row ``4 i + j`` for the product q_i q_j.
    """
    maps = np.zeros((len(local_axes), 4, 4, 3))
    for row, a in enumerate(local_axes):
        for k in range(3):
            maps[row, 3, 3, k] += a[k]
            for m in range(3):
                maps[row, m, m, k] -= a[k]
                maps[row, k, m, k] += 2.0 * a[m]
        for k, j, m in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):  # (v x a)_k = v_j a_m - v_m a_j
            maps[row, 3, j, k] += 2.0 * a[m]
            maps[row, 3, m, k] -= 2.0 * a[j]
    return maps.reshape(len(local_axes), 16, 3)


def rotate_axes(quaternions: np.ndarray, maps: np.ndarray) -> np.ndarray:
    """Fixed link axes in the world frame, for all links in one batched product.

    Args:
        quaternions: (n, 4) unit quaternions (x, y, z, w) of the links.
        maps: (n, 16, 3) from :func:`axis_rotation_map` of the links' axes.

    Returns:
        (n, 3) world axes.
    """
    n = len(quaternions)
    products = (quaternions[:, :, None] * quaternions[:, None, :]).reshape(n, 1, 16)
    return (products @ maps).reshape(n, 3)
