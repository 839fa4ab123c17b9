"""User rover concepts from a URDF template and a YAML parameter table."""

from __future__ import annotations

import math
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pybullet
import pytest
import yaml

from rot_ros.errors import ConfigError, UnknownNameError
from rot_ros.rovers import TemplateConcept, check_constraints, get_concept

EXAMPLE = Path(__file__).parents[2] / "scenarios" / "rovers" / "four_wheel_rocker.yaml"


def copy_example(tmp_path: Path, change=None) -> Path:
    """Copy the shipped example to tmp_path, optionally editing its YAML data."""
    shutil.copy(EXAMPLE.with_name("four_wheel_rocker.urdf.in"), tmp_path)
    data = yaml.safe_load(EXAMPLE.read_text())
    if change is not None:
        change(data)
    path = tmp_path / "rover.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_shipped_example_loads_builds_and_is_feasible():
    concept = get_concept(EXAMPLE)
    assert concept.name == "four_wheel_rocker"
    model = concept.build()
    assert check_constraints(model) == []
    assert [w.name for w in model.wheels] == ["front_left", "front_right", "rear_left",
                                              "rear_right"]
    assert model.gear_pairs == [("rocker_left_pivot", "rocker_right_pivot", 1.0)]
    assert model.passive_joints == ["rocker_left_pivot", "rocker_right_pivot"]
    assert model.steer_joints == []
    assert model.max_drive_torque == 40.0 and model.max_wheel_speed == 2.0
    assert model.wheelbase_m == pytest.approx(1.2) and model.track_m == pytest.approx(0.9)
    assert model.base_height_m == pytest.approx(0.15 + 0.25 + 0.175)
    # masses from the inertials: body, tube + differential, 2 rockers (+ electronics),
    # 4 legs (+ drive actuators), 4 hollow wheels
    wheel = 2700 * math.pi * (0.15**2 - 0.145**2) * 0.12
    expected = (150 + 2700 * 0.05**2 * 0.87 + 1.82 + 2 * (2700 * 1.2 * 0.03 * 0.04 + 2.61)
                + 4 * (2700 * 0.03**2 * 0.25 + 2.6) + 4 * wheel)
    assert model.mass_kg == pytest.approx(expected)
    assert sum(model.mass_breakdown.values()) == pytest.approx(model.mass_kg)


def test_example_urdf_loads_in_pybullet_and_stands(load_rover):
    model = get_concept(EXAMPLE).build({"wheelbase": 1.4, "wheel_radius": 0.18})
    rover = load_rover(model)
    assert len(rover.joint_index) == len(list(ET.fromstring(model.urdf).iter("joint"))) == 11
    assert rover.total_mass() == pytest.approx(model.mass_kg, rel=1e-9)
    for wheel in model.wheels:
        x, _, z = rover.link_frame_position(wheel.link)
        assert z - 0.18 == pytest.approx(0.0, abs=1e-3)
        assert x == pytest.approx(0.7 if wheel.name.startswith("front") else -0.7, abs=1e-6)
    for name in model.passive_joints:
        info = pybullet.getJointInfo(rover.body, rover.joint_index[name],
                                     physicsClientId=rover.client)
        assert info[2] == pybullet.JOINT_REVOLUTE
    height, roll, pitch = rover.stand(model)
    assert height == pytest.approx(model.base_height_m, abs=0.01)
    assert abs(roll) < 0.02 and abs(pitch) < 0.02


def test_parameters_flow_into_the_urdf_and_are_validated():
    concept = get_concept(EXAMPLE)
    radii = {float(c.get("radius")) for c in ET.fromstring(
        concept.build({"wheel_radius": 0.12}).urdf).iter("cylinder")}
    assert radii == {0.12}
    with pytest.raises(ConfigError, match=r"wheel_radius.*\[0\.1, 0\.2\] m"):
        concept.build({"wheel_radius": 0.3})
    with pytest.raises(UnknownNameError, match="unknown parameter 'rocker_length'"):
        concept.build({"rocker_length": 1.0})


def test_a_wrong_base_height_leaves_wheels_off_the_ground(tmp_path):
    def lift(data):
        data["base_height"] = "wheel_radius + leg_length + 0.225"

    model = TemplateConcept(copy_example(tmp_path, lift)).build()
    reasons = check_constraints(model)
    assert "wheel front_left rests 0.050 m above the ground (tolerance 0.001 m)" in reasons


def test_without_base_height_the_wheels_are_put_on_the_ground(tmp_path):
    def drop(data):
        del data["base_height"]

    model = TemplateConcept(copy_example(tmp_path, drop)).build()
    assert model.base_height_m == pytest.approx(0.15 + 0.25 + 0.175)


def test_a_part_inside_the_body_is_reported(tmp_path):
    path = copy_example(tmp_path)
    template = tmp_path / "four_wheel_rocker.urdf.in"
    text = template.read_text().replace('<origin xyz="0 0 -0.175" rpy="0 0 0"/>',
                                        '<origin xyz="0 0 -0.1" rpy="0 0 0"/>')
    template.write_text(text)
    model = TemplateConcept(path).build()
    assert "suspension part pivot_tube intersects the body (base_link)" in check_constraints(model)


@pytest.mark.parametrize(("change", "message"), [
    (lambda d: d.update(colour="red"), "unknown template key 'colour'"),
    (lambda d: d["wheels"]["front_left"].update(link="nowhere"), "no link 'nowhere'"),
    (lambda d: d["wheels"].pop("rear_right"), "front and rear wheel pairs"),
    (lambda d: d["wheels"].update(centre={"link": "a", "drive_joint": "b"}),
     "unknown wheel position 'centre'"),
    (lambda d: d["derived"].update(tube_length="vehicle_track.real"), "may only use numbers"),
    (lambda d: d["derived"].update(tube_length="open('x')"), "may only use numbers"),
    (lambda d: d.update(passive_joints=["front_left_leg_mount"]), "passive joint .* is fixed"),
    (lambda d: d.update(gear_pairs=[["rocker_left_pivot", "rocker_right_pivot"]]),
     r"\[joint_a, joint_b, ratio\]"),
    (lambda d: d["parameters"][0].update(low=2.0), "low < high"),
    (lambda d: d["parameters"].append(dict(d["parameters"][0])), "defined twice"),
    (lambda d: d.update(urdf_template="missing.urdf.in"), "cannot read URDF template"),
])
def test_broken_templates_fail_at_load_with_a_reason(tmp_path, change, message):
    with pytest.raises(ConfigError, match=message):
        TemplateConcept(copy_example(tmp_path, change))


def test_unclosed_placeholder_and_bad_xml_are_reported(tmp_path):
    path = copy_example(tmp_path)
    template = tmp_path / "four_wheel_rocker.urdf.in"
    original = template.read_text()
    template.write_text(original.replace("${wheel_mass}", "${wheel_mass", 1))
    with pytest.raises(ConfigError, match="unclosed"):
        TemplateConcept(path)
    template.write_text(original.replace("</robot>", ""))
    with pytest.raises(ConfigError, match="not well-formed XML"):
        TemplateConcept(path)
    (tmp_path / "rover.yaml").write_text("name: [unclosed")
    with pytest.raises(ConfigError, match="not valid YAML"):
        TemplateConcept(path)
