"""``rot evaluate --gui``: a PyBullet window on a display, a clear error without one."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

SHORT_DRIVE = {
    "id": "SHORT", "kind": "drive", "objectives": ["traveled_distance", "stability"],
    "terrain": {"type": "rigid", "friction": 0.8,
                "relief": {"generator": "flat", "length": 3.0, "width": 2.6, "cell": 0.1}},
    "drive": {"speed": 0.15, "duration": 1.0},
    "sim": {"time_step": 0.02, "solver_iterations": 15, "settle_time": 0.3},
}


def rot_evaluate(args: list[str], env: dict[str, str], prefix: list[str] | None = None
                 ) -> subprocess.CompletedProcess:
    command = [*(prefix or []), sys.executable, "-m", "rot_ros.cli", "evaluate", *args]
    return subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)


def test_gui_without_a_display_is_a_one_line_error() -> None:
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    result = rot_evaluate(["--scenario", "C", "--gui"], env)
    assert result.returncode == 2
    assert result.stderr.strip() == ("rot evaluate: error: --gui needs a display: DISPLAY is "
                                     "not set (run without --gui, or under X11 / xvfb-run)")


def test_gui_with_an_unreachable_display_is_a_one_line_error() -> None:
    result = rot_evaluate(["--scenario", "C", "--gui"], {**os.environ, "DISPLAY": ":97"})
    assert result.returncode == 2
    assert result.stderr.strip() == "rot evaluate: error: --gui cannot open the display ':97'"


@pytest.fixture
def virtual_display():
    """An Xvfb server of this test's own; its display name (``:N``).

    Started here rather than by ``xvfb-run``, so that the command's own exit code and
    output are what the test sees (in a CI run where the window failed to open, xvfb-run
    exited 5, "problem while cleaning up temporary directory", hiding them).
    """
    read_end, write_end = os.pipe()
    server = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write_end), "-screen", "0", "800x600x24", "-nolisten", "tcp"],
        pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(write_end)
    try:
        # Xvfb writes the display number it took once it accepts connections
        with os.fdopen(read_end) as ready:
            number = ready.readline().strip()
        assert number.isdigit(), server.stderr.read().decode(errors="replace") if (
            server.poll() is not None) else "Xvfb gave no display number"
        yield f":{number}"
    finally:
        server.terminate()
        try:
            server.wait(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()


@pytest.mark.skipif(shutil.which("Xvfb") is None,
                    reason="Xvfb missing (tools/install_test_tools.sh installs it)")
def test_gui_run_on_a_virtual_display_gives_the_direct_mode_result(tmp_path: Path,
                                                                   virtual_display) -> None:
    scenario = tmp_path / "short.yaml"
    scenario.write_text(yaml.safe_dump(SHORT_DRIVE))
    args = ["--scenario", str(scenario), "--json"]
    direct = rot_evaluate(args, dict(os.environ))
    shown = rot_evaluate([*args, "--gui"], {**os.environ, "DISPLAY": virtual_display})
    assert direct.returncode == 0, direct.stderr
    assert shown.returncode == 0, shown.stderr
    direct_result = json.loads(direct.stdout)["scenarios"]["SHORT"]
    shown_result = json.loads(shown.stdout)["scenarios"]["SHORT"]
    assert shown_result["status"] == "ok"
    assert shown_result["objectives"] == direct_result["objectives"]
