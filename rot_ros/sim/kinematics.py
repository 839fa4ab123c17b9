"""Vectorised rigid-body helpers for the per-step wheel computations (all wheels at once)."""

from __future__ import annotations

import numpy as np


def rotate(quaternions: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """Rotate vectors by unit quaternions, row by row.

    Args:
        quaternions: (n, 4) quaternions in PyBullet order (x, y, z, w).
        vectors: (n, 3) vectors in the rotated frames.

    Returns:
        (n, 3) vectors in the world frame.
    """
    q = quaternions[:, :3]
    w = quaternions[:, 3:4]
    t = 2.0 * cross_rows(q, vectors)
    return vectors + w * t + cross_rows(q, t)


def cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of (n, 3) arrays (np.cross costs ~10x more on small arrays)."""
    return np.column_stack((a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
                            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]))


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
    norms = np.linalg.norm(vectors, axis=1, keepdims=True)
    return vectors / np.maximum(norms, 1e-12)
