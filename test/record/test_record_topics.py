"""Which topics are recorded, names in a replay, and the run's metadata record."""

from __future__ import annotations

import pytest

from rot_ros.errors import ConfigError
from rot_ros.record.metadata import run_metadata
from rot_ros.record.topics import (
    recorded,
    replay_topic,
    scenario_namespace_prefix,
    sim_namespace_of,
)


@pytest.mark.parametrize("topic, expected", [
    ("/rot/results", True), ("/rot/sim/C/w0/wheel_forces/front_left", True),
    ("/rot/sim/C/w0/evaluate/_action/feedback", False), ("/rosout", False),
    ("/parameter_events", False), ("/rotation", False), ("/tf", False)])
def test_recorded_topics(topic, expected) -> None:
    assert recorded(topic) is expected


def test_sim_namespaces_and_replay_names() -> None:
    assert sim_namespace_of("/rot/sim/my_slope/w12/wheel_forces/rear_left") == (
        "/rot/sim/my_slope/w12", "wheel_forces/rear_left")
    assert sim_namespace_of("/rot/results") is None
    assert scenario_namespace_prefix("my-slope") == "/rot/sim/my_slope/w"
    assert [replay_topic(n) for n in ("tf", "tf_static", "robot_description", "odom")] == [
        "/tf", "/tf_static", "/robot_description", "/rover/odom"]


def test_run_metadata_names_the_study(tmp_path) -> None:
    study = tmp_path / "s.yaml"
    study.write_text("name: s\nrover: exomars\nparameters: {wheel_radius: {low: 0.11, "
                     "high: 0.14}}\nscenarios: [C]\n", encoding="utf-8")
    data = run_metadata(str(study), "all")
    assert data["study_yaml"] == study.read_text() and data["concept"] == "exomars"
    assert data["study_path"] == str(study.resolve()) and data["telemetry_policy"] == "all"
    assert set(data) == {"study_yaml", "study_path", "concept", "telemetry_policy",
                         "rot_ros_version"}
    assert run_metadata("", "none")["study_yaml"] == ""
    with pytest.raises(ConfigError, match="telemetry policy 'some'"):
        run_metadata("", "some")
    with pytest.raises(ConfigError, match="cannot read the study"):
        run_metadata(str(tmp_path / "missing.yaml"), "all")
