"""Reading reliefs from .npy, .png, .csv and .npz files, and refusing bad ones."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from rot_ros.errors import ConfigError
from rot_ros.terrain import Relief, relief_from_file

GRID = np.array([[0.0, 0.1, 0.2, 0.3], [0.05, 0.15, 0.25, 0.5], [0.4, 0.3, 0.2, 0.1]])


def test_npy_round_trip_with_cell_scale_and_origin(tmp_path) -> None:
    path = tmp_path / "dem.npy"
    np.save(path, GRID)
    relief = relief_from_file(path, cell=0.2, z_scale=2.0, origin=(1.0, -0.5))
    assert np.allclose(relief.heights, 2.0 * GRID)
    assert relief.cell == 0.2
    assert relief.extent == pytest.approx((1.0, 1.6, -0.5, -0.1))
    # heights[row 1, col 3] sits at x = 1 + 3 * 0.2, y = -0.5 + 1 * 0.2.
    assert relief.height_at(1.6, -0.3) == pytest.approx(1.0)


def test_csv_round_trip(tmp_path) -> None:
    path = tmp_path / "dem.csv"
    path.write_text("# heights [m]\n" + "\n".join(",".join(f"{v}" for v in row) for row in GRID))
    relief = relief_from_file(path, cell=0.5)
    assert np.allclose(relief.heights, GRID)
    assert relief.origin == (0.0, 0.0)


def test_png_8_bit_grey_levels_scale_to_z_scale_with_top_row_at_max_y(tmp_path) -> None:
    levels = np.array([[0, 51, 102], [153, 204, 255]], dtype=np.uint8)  # top row first
    path = tmp_path / "dem.png"
    Image.fromarray(levels, mode="L").save(path)
    relief = relief_from_file(path, cell=1.0, z_scale=0.5)
    # The image's bottom row is the relief's first row (y = origin).
    assert np.allclose(relief.heights, 0.5 * levels[::-1] / 255.0)
    assert relief.height_at(2.0, 0.0) == pytest.approx(0.5)
    assert relief.height_at(0.0, 1.0) == pytest.approx(0.0)


def test_png_16_bit_keeps_the_fine_levels(tmp_path) -> None:
    levels = np.array([[0, 1000], [40000, 65535]], dtype=np.uint16)
    path = tmp_path / "dem16.png"
    Image.fromarray(levels).save(path)
    relief = relief_from_file(path, cell=0.1, z_scale=3.0)
    assert np.allclose(relief.heights, 3.0 * levels[::-1] / 65535.0)


def test_colour_png_uses_luminance(tmp_path) -> None:
    grey = np.array([[10, 200], [90, 255]], dtype=np.uint8)
    path = tmp_path / "dem_rgb.png"
    Image.fromarray(np.stack([grey] * 3, axis=-1), mode="RGB").save(path)
    relief = relief_from_file(path, cell=0.1)
    assert np.allclose(relief.heights, grey[::-1] / 255.0, atol=1 / 255)


def test_npz_keeps_its_cell_and_origin(tmp_path) -> None:
    path = Relief(GRID, 0.25, (3.0, 4.0)).save(tmp_path / "dem.npz")
    relief = relief_from_file(path, z_scale=2.0)
    assert np.allclose(relief.heights, 2.0 * GRID)
    assert (relief.cell, relief.origin) == (0.25, (3.0, 4.0))
    assert relief_from_file(path, origin=(0.0, 1.0)).origin == (0.0, 1.0)
    with pytest.raises(ConfigError, match="stores its own cell"):
        relief_from_file(path, cell=0.25)


def _write(path, content: bytes) -> object:
    path.write_bytes(content)
    return path


@pytest.mark.parametrize(
    ("name", "make", "message"),
    [
        ("missing.npy", None, "does not exist"),
        ("dem.tif", lambda p: _write(p, b"II*"), "unsupported type"),
        ("garbage.npy", lambda p: _write(p, b"not numpy"), "not a readable .npy"),
        ("vector.npy", lambda p: np.save(p, np.arange(5.0)), "2-D grid"),
        ("tiny.npy", lambda p: np.save(p, np.zeros((1, 4))), "2-D grid"),
        ("nan.npy", lambda p: np.save(p, np.array([[0.0, np.nan], [1.0, 2.0]])), "NaN"),
        ("text.npy", lambda p: np.save(p, np.array([["a", "b"], ["c", "d"]])), "numeric"),
        ("garbage.png", lambda p: _write(p, b"\x89PNG broken"), "not a readable image"),
        ("words.csv", lambda p: _write(p, b"a,b\nc,d\n"), "not a numeric"),
        ("ragged.csv", lambda p: _write(p, b"1,2,3\n4,5\n"), "not a numeric"),
        ("inf.csv", lambda p: _write(p, b"1,2\n3,inf\n"), "NaN or infinite"),
    ],
)
def test_bad_files_raise_one_line_config_errors(tmp_path, name, make, message) -> None:
    path = tmp_path / name
    if make is not None:
        make(path)
    with pytest.raises(ConfigError, match=message) as caught:
        relief_from_file(path, cell=0.1)
    assert "\n" not in str(caught.value)
    assert name in str(caught.value)


def test_bare_grids_need_a_cell_and_a_valid_scale(tmp_path) -> None:
    path = tmp_path / "dem.npy"
    np.save(path, GRID)
    with pytest.raises(ConfigError, match="cell"):
        relief_from_file(path)
    with pytest.raises(ConfigError, match="z_scale"):
        relief_from_file(path, cell=0.1, z_scale=0.0)
    with pytest.raises(ConfigError, match="cell"):
        relief_from_file(path, cell=-0.1)
