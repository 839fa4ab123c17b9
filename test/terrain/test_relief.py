"""Relief: interpolation, slopes, mesh export and the .npz format."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rot_ros.errors import ConfigError
from rot_ros.terrain import Relief


def plane_relief(a: float = 0.3, b: float = -0.2, c: float = 1.5) -> Relief:
    """h = a x + b y + c sampled on a 9 x 6 grid of 0.25 m cells starting at (-1, 2)."""
    cell, origin = 0.25, (-1.0, 2.0)
    xs = origin[0] + cell * np.arange(9)
    ys = origin[1] + cell * np.arange(6)
    gx, gy = np.meshgrid(xs, ys)
    return Relief(a * gx + b * gy + c, cell, origin)


def test_extent_and_shape_follow_the_grid_convention() -> None:
    relief = plane_relief()
    assert relief.shape == (6, 9)
    assert relief.extent == pytest.approx((-1.0, 1.0, 2.0, 3.25))


def test_bilinear_interpolation_is_exact_for_a_plane() -> None:
    relief = plane_relief()
    rng = np.random.default_rng(0)
    x = rng.uniform(-1.0, 1.0, 200)
    y = rng.uniform(2.0, 3.25, 200)
    assert np.allclose(relief.height_at(x, y), 0.3 * x - 0.2 * y + 1.5, atol=1e-12)


def test_height_is_vectorised_over_broadcast_shapes() -> None:
    relief = plane_relief()
    heights = relief.height_at(np.array([[-0.5], [0.5]]), np.array([2.1, 2.2, 2.3]))
    assert heights.shape == (2, 3)
    assert heights[1, 2] == pytest.approx(0.3 * 0.5 - 0.2 * 2.3 + 1.5)


def test_bilinear_interpolation_of_a_twisted_cell() -> None:
    # One cell with corner heights 0, 1, 2, 4: h = x + 2y + x*y on the unit square.
    relief = Relief(np.array([[0.0, 1.0], [2.0, 4.0]]), 1.0)
    for x, y in [(0.5, 0.5), (0.2, 0.9), (1.0, 0.3)]:
        assert relief.height_at(x, y) == pytest.approx(x + 2 * y + x * y)
        dhdx, dhdy = relief.gradient_at(x, y)
        assert (dhdx, dhdy) == pytest.approx((1 + y, 2 + x))


def test_height_is_clamped_outside_the_grid() -> None:
    relief = plane_relief()
    assert relief.height_at(-5.0, 2.5) == pytest.approx(relief.height_at(-1.0, 2.5))
    assert relief.height_at(7.0, 99.0) == pytest.approx(relief.height_at(1.0, 3.25))
    dhdx, dhdy = relief.gradient_at(-5.0, 2.5)
    assert dhdx == 0.0
    assert dhdy == pytest.approx(-0.2)


def test_normals_of_a_plane_are_unit_and_perpendicular() -> None:
    relief = plane_relief(a=0.3, b=-0.2)
    normals = relief.normal_at([0.0, 0.6], [2.5, 3.0])
    expected = np.array([-0.3, 0.2, 1.0]) / math.sqrt(0.3**2 + 0.2**2 + 1.0)
    assert normals.shape == (2, 3)
    assert np.allclose(normals, expected)


@pytest.mark.parametrize(
    ("heights", "cell", "origin"),
    [
        (np.zeros(5), 0.1, (0.0, 0.0)),
        (np.zeros((1, 5)), 0.1, (0.0, 0.0)),
        (np.array([[0.0, np.nan], [0.0, 0.0]]), 0.1, (0.0, 0.0)),
        (np.zeros((2, 2)), 0.0, (0.0, 0.0)),
        (np.zeros((2, 2)), math.inf, (0.0, 0.0)),
        (np.zeros((2, 2)), 0.1, (0.0, math.nan)),
        (np.zeros((2, 2)), 0.1, (0.0,)),
    ],
)
def test_invalid_reliefs_are_refused(heights: np.ndarray, cell: float, origin: tuple) -> None:
    with pytest.raises(ConfigError):
        Relief(heights, cell, origin)


def test_heights_are_copied_and_read_only() -> None:
    source = np.zeros((3, 3))
    relief = Relief(source, 0.5)
    source[1, 1] = 9.0
    assert relief.height_at(0.5, 0.5) == 0.0
    with pytest.raises(ValueError):
        relief.heights[0, 0] = 1.0


def test_trimesh_is_a_closed_solid_whose_top_is_the_relief() -> None:
    relief = plane_relief()
    mesh = relief.to_trimesh(base_depth=0.2)
    assert mesh.is_watertight
    assert mesh.is_winding_consistent
    # Volume of the prism under a plane = mean height above the floor x footprint.
    xmin, xmax, ymin, ymax = relief.extent
    floor = relief.heights.min() - 0.2
    mean_height = relief.height_at((xmin + xmax) / 2, (ymin + ymax) / 2)
    assert mesh.volume == pytest.approx((mean_height - floor) * (xmax - xmin) * (ymax - ymin))
    top = mesh.vertices[mesh.vertices[:, 2] > floor + 1e-9]
    assert np.allclose(top[:, 2], relief.height_at(top[:, 0], top[:, 1]))


def test_npz_round_trip(tmp_path) -> None:
    relief = plane_relief()
    path = relief.save(tmp_path / "plane.npz")
    back = Relief.load(path)
    assert np.array_equal(back.heights, relief.heights)
    assert back.cell == relief.cell
    assert back.origin == relief.origin


def test_save_requires_npz_suffix(tmp_path) -> None:
    with pytest.raises(ConfigError, match=r"\.npz"):
        plane_relief().save(tmp_path / "plane.npy")


def test_load_reports_missing_unreadable_and_incomplete_files(tmp_path) -> None:
    with pytest.raises(ConfigError, match="does not exist"):
        Relief.load(tmp_path / "missing.npz")
    garbage = tmp_path / "garbage.npz"
    garbage.write_bytes(b"not a zip archive")
    with pytest.raises(ConfigError, match="not a readable"):
        Relief.load(garbage)
    incomplete = tmp_path / "incomplete.npz"
    np.savez(incomplete, heights=np.zeros((3, 3)), cell=0.1)
    with pytest.raises(ConfigError, match="lacks origin"):
        Relief.load(incomplete)
    bad_heights = tmp_path / "nan.npz"
    np.savez(bad_heights, heights=np.full((3, 3), np.nan), cell=0.1, origin=[0.0, 0.0])
    with pytest.raises(ConfigError, match="NaN"):
        Relief.load(bad_heights)
