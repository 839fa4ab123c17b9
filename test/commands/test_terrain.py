"""``rot terrain``: writing rocks and reliefs into a components folder, listing, bad input."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rot_ros.cli import main
from rot_ros.commands import terrain as terrain_command
from rot_ros.terrain import COMPONENTS_PATH_ENV, Relief, load_mesh, make_rock

REPO = Path(__file__).resolve().parents[2]


def rot_terrain(*args: str, components: Path | None = None) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(REPO))
    env.pop(COMPONENTS_PATH_ENV, None)
    if components is not None:
        env[COMPONENTS_PATH_ENV] = str(components)
    return subprocess.run(
        [sys.executable, "-m", "rot_ros.cli", "terrain", *args],
        capture_output=True, text=True, env=env, timeout=60,
    )


def test_rock_is_written_into_the_rocks_folder_of_the_user_folder(tmp_path) -> None:
    result = rot_terrain(
        "rock", "--height", "0.2", "--seed", "5", "--width", "0.3", "--out", "r5.stl",
        components=tmp_path,
    )
    assert result.returncode == 0, result.stderr
    path = tmp_path / "rocks" / "r5.stl"
    assert str(path) in result.stdout
    mesh = load_mesh(path)
    reference = make_rock(0.2, seed=5, width=0.3)
    assert np.allclose(mesh.bounds, reference.bounds, atol=1e-6)
    assert mesh.volume == pytest.approx(reference.volume, rel=1e-5)


def test_existing_files_need_force(tmp_path, capsys) -> None:
    args = ["terrain", "rock", "--height", "0.1", "--seed", "1", "--out", "rocks/a.obj",
            "--components-dir", str(tmp_path)]
    assert main(args) == 0
    first = (tmp_path / "rocks" / "a.obj").read_bytes()
    assert main([*args[:5], "2", *args[6:]]) == 2
    assert "--force" in capsys.readouterr().err
    assert (tmp_path / "rocks" / "a.obj").read_bytes() == first
    assert main([*args[:5], "2", *args[6:], "--force"]) == 0
    assert (tmp_path / "rocks" / "a.obj").read_bytes() != first


def test_relief_npz_keeps_cell_and_origin(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv(COMPONENTS_PATH_ENV, str(tmp_path))
    assert main([
        "terrain", "relief", "ramp", "--length", "3", "--width", "1", "--cell", "0.1",
        "--angle", "10", "--run-in", "1", "--x-start", "-0.5", "--out", "ramp.npz",
    ]) == 0
    relief = Relief.load(tmp_path / "reliefs" / "ramp.npz")
    assert relief.cell == pytest.approx(0.1)
    assert relief.extent == pytest.approx((-0.5, 2.5, -0.5, 0.5))
    assert relief.height_at(2.0, 0.0) == pytest.approx(np.tan(np.radians(10.0)) * 1.5)


def test_relief_steps_npy_with_lanes(tmp_path) -> None:
    out = tmp_path / "steps.npy"  # absolute: written where given
    result = rot_terrain(
        "relief", "steps", "--length", "4", "--width", "2", "--cell", "0.05",
        "--lanes", "-0.6", "0.6", "--step-height", "0.08", "--first-x", "1",
        "--out", str(out),
    )
    assert result.returncode == 0, result.stderr
    assert "cell 0.05" in result.stdout
    relief = Relief(np.load(out), 0.05, (0.0, -1.0))
    # First block (x 1 .. 1.3) under the first lane, the second (1.6 .. 1.9) under the other.
    assert relief.height_at(1.15, [-0.6, 0.6]) == pytest.approx([0.08, 0.0])
    assert relief.height_at(1.75, [-0.6, 0.6]) == pytest.approx([0.0, 0.08])


def test_list_shows_written_components_with_kinds(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.setenv(COMPONENTS_PATH_ENV, str(tmp_path))
    assert main(["terrain", "rock", "--height", "0.1", "--seed", "2", "--out", "pebble.stl"]) == 0
    assert main(["terrain", "relief", "flat", "--length", "1", "--out", "plain.npz"]) == 0
    capsys.readouterr()
    assert main(["terrain", "list", "--components-dir", str(tmp_path)]) == 0
    rows = [line.split() for line in capsys.readouterr().out.splitlines()[1:]]
    assert [(row[0], row[1]) for row in rows] == [
        ("reliefs/plain.npz", "relief"), ("rocks/pebble.stl", "rock"),
    ]


def test_list_includes_the_shipped_components() -> None:
    result = rot_terrain("list")
    assert result.returncode == 0, result.stderr
    assert "rocks/rock_01.stl" in result.stdout


def test_bad_input_from_the_shell_is_one_line_exit_2_no_traceback(tmp_path) -> None:
    result = rot_terrain(
        "relief", "ramp", "--angle", "90", "--out", "r.npz", components=tmp_path
    )
    assert result.returncode == 2
    assert result.stderr == (
        "rot terrain: error: angle_deg must be in (-90, 90), got 90.0\n"
    )
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("rock", "--height", "abc", "--seed", "1", "--out", "x.stl"), "--height must be a"),
        (("rock", "--height", "nan", "--seed", "1", "--out", "x.stl"), "--height must be finite"),
        (("rock", "--height", "-0.1", "--seed", "1", "--out", "x.stl"), "height must be"),
        (("rock", "--height", "0.1", "--seed", "1.5", "--out", "x.stl"), "--seed must be"),
        (("rock", "--height", "0.1", "--seed", "1", "--out", "x.ply"), ".stl or .obj"),
        (("rock", "--height", "0.1", "--seed", "1", "--out", "../x.stl"), "no '..'"),
        (("relief", "flat", "--cell", "0", "--out", "f.npz"), "cell must be > 0"),
        (("relief", "flat", "--cell", "0.0001", "--out", "f.npz"), "use a larger cell"),
        (("relief", "ramp", "--angle", "90", "--out", "r.npz"), "angle_deg must be in"),
        (("relief", "steps", "--lanes", "0", "5", "--out", "s.npz"), "does not fit"),
        (("relief", "steps", "--count", "2.5", "--out", "s.npz"), "--count must be an integer"),
        (("relief", "undulating", "--out", "u.stl"), ".npz or .npy"),
        (("list", "--components-dir", "/nonexistent/folder"), "not a directory"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, monkeypatch, capsys, args, message) -> None:
    monkeypatch.setenv(COMPONENTS_PATH_ENV, str(tmp_path))
    assert main(["terrain", *args]) == 2
    stderr = capsys.readouterr().err
    assert stderr.count("\n") == 1, stderr
    assert stderr.startswith("rot terrain: error: ")
    assert message in stderr
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_help_names_the_components_variable(capsys) -> None:
    assert terrain_command.COMPONENTS_PATH_ENV == COMPONENTS_PATH_ENV
    with pytest.raises(SystemExit) as exited:
        main(["terrain", "rock", "--help"])
    assert exited.value.code == 0
    assert COMPONENTS_PATH_ENV in capsys.readouterr().out
