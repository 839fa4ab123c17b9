"""A user's own rover concept: a URDF template with ``${...}`` placeholders and a YAML table.

The YAML file (the concept) reads::

    name: my_rover                      # concept name
    description: one line               # optional
    urdf_template: my_rover.urdf.in     # relative to the YAML file
    parameters:                         # the tunable table, in order
      - {name: wheel_radius, nominal: 0.125, low: 0.08, high: 0.18, unit: m,
         description: wheel outer radius}
    derived:                            # optional named expressions, in order
      leg: wheel_radius + 0.08
    wheels:                             # positions of WHEEL_ORDER (middle pair optional)
      front_left: {link: fl_wheel, drive_joint: fl_drive, steer_joint: fl_steer}
      ...
    passive_joints: [rocker_left_pivot, rocker_right_pivot]   # optional
    gear_pairs: [[rocker_left_pivot, rocker_right_pivot, 1]]  # optional, PyBullet gearRatio
    base_height: wheel_radius + leg     # optional; default: lowest wheel on the ground

Each ``${expression}`` of the template is replaced by the value of an arithmetic
expression of the parameters, derived values and ``pi`` (see
:mod:`rot_ros.rovers.expression`). Mass and centre of mass come from the URDF inertials,
wheel radius and width from each wheel link's cylinder collision, limits from the drive
joints' ``<limit>``.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path

import yaml

from rot_ros.errors import ConfigError, UnknownNameError
from rot_ros.rovers.analysis import analyse
from rot_ros.rovers.concept import RoverConcept, parameter_table
from rot_ros.rovers.expression import CONSTANTS, evaluate
from rot_ros.rovers.model import WHEEL_ORDER, RoverModel, WheelJoints
from rot_ros.rovers.parameter import Parameter

PLACEHOLDER = re.compile(r"\$\{([^{}]*)\}")

TOP_KEYS = ("name", "description", "urdf_template", "parameters", "derived", "wheels",
            "passive_joints", "gear_pairs", "base_height")
PARAMETER_KEYS = ("name", "nominal", "low", "high", "unit", "description")
WHEEL_KEYS = ("link", "drive_joint", "steer_joint")
IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def _require(condition: bool, source: str, message: str) -> None:
    if not condition:
        raise ConfigError(f"{source}: {message}")


def _name(value: object, source: str, what: str) -> str:
    _require(isinstance(value, str) and bool(value), source, f"{what} must be a non-empty text")
    return str(value)


def _expression_text(value: object, source: str, what: str) -> str:
    _require(isinstance(value, str | int | float) and not isinstance(value, bool), source,
             f"{what} must be a number or an arithmetic expression")
    return str(value)


def _check_keys(mapping: Mapping[object, object], known: tuple[str, ...], kind: str) -> None:
    for key in mapping:
        if key not in known:
            raise UnknownNameError(kind, str(key), known)


def _parse_parameters(raw: object, source: str) -> dict[str, Parameter]:
    _require(isinstance(raw, list) and bool(raw), source,
             "'parameters' must be a non-empty list of mappings")
    rows = []
    for index, row in enumerate(raw):  # type: ignore[arg-type]
        where = f"parameter #{index + 1}"
        _require(isinstance(row, dict), source, f"{where} must be a mapping")
        _check_keys(row, PARAMETER_KEYS, "parameter key")
        name = _name(row.get("name"), source, f"{where} 'name'")
        _require(IDENTIFIER.match(name) is not None and name not in CONSTANTS, source,
                 f"parameter name {name!r} must be an identifier other than "
                 f"{', '.join(CONSTANTS)}")
        for key in ("nominal", "low", "high"):
            _require(key in row, source, f"parameter {name!r} lacks {key!r}")
        for key in ("unit", "description"):
            _require(isinstance(row.get(key, ""), str), source,
                     f"parameter {name!r}: {key!r} must be text")
        try:
            rows.append(Parameter(name, row["nominal"], row["low"], row["high"],
                                  row.get("unit", ""), row.get("description", "")))
        except ConfigError as error:
            raise ConfigError(f"{source}: {error}") from None
    return parameter_table(*rows)


class TemplateConcept(RoverConcept):
    """A concept defined by a YAML table and a URDF template (see the module docstring).

    Args:
        path: The YAML file.

    Raises:
        ConfigError: The files are missing or malformed, or the nominal design does not
            give a valid rover (unknown links or joints, wheels out of order, ...).
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        source = str(self.path)
        try:
            data = yaml.safe_load(self.path.read_text(encoding="utf-8"))
        except OSError as error:
            raise ConfigError(f"cannot read rover template {source}: {error.strerror}") from None
        except yaml.YAMLError as error:
            raise ConfigError(f"{source} is not valid YAML: {error}") from None
        _require(isinstance(data, dict), source, "must be a YAML mapping")
        _check_keys(data, TOP_KEYS, "template key")
        self.name = _name(data.get("name"), source, "'name'")
        description = data.get("description", f"user template {self.path.name}")
        _require(isinstance(description, str), source, "'description' must be text")
        self.description = description
        self.parameters = _parse_parameters(data.get("parameters"), source)

        derived = data.get("derived", {}) or {}
        _require(isinstance(derived, dict), source, "'derived' must be a mapping name -> expr")
        self.derived: dict[str, str] = {}
        for key, value in derived.items():
            _require(isinstance(key, str) and IDENTIFIER.match(key) is not None
                     and key not in self.parameters and key not in CONSTANTS, source,
                     f"derived name {key!r} must be a new identifier")
            self.derived[key] = _expression_text(value, source, f"derived {key!r}")

        template = _name(data.get("urdf_template"), source, "'urdf_template'")
        template_path = self.path.parent / template
        try:
            self.template = template_path.read_text(encoding="utf-8")
        except OSError as error:
            raise ConfigError(f"cannot read URDF template {template_path}: "
                              f"{error.strerror}") from None

        wheels = data.get("wheels")
        _require(isinstance(wheels, dict) and bool(wheels), source,
                 "'wheels' must map wheel positions to {link, drive_joint, steer_joint}")
        _check_keys(wheels, WHEEL_ORDER, "wheel position")  # type: ignore[arg-type]
        self.wheels: list[WheelJoints] = []
        for position in WHEEL_ORDER:
            if position not in wheels:  # type: ignore[operator]
                continue
            entry = wheels[position]  # type: ignore[index]
            _require(isinstance(entry, dict), source, f"wheel {position!r} must be a mapping")
            _check_keys(entry, WHEEL_KEYS, "wheel key")
            steer = entry.get("steer_joint")
            self.wheels.append(WheelJoints(
                position,
                _name(entry.get("link"), source, f"wheel {position!r} 'link'"),
                _name(entry.get("drive_joint"), source, f"wheel {position!r} 'drive_joint'"),
                None if steer is None else _name(steer, source, f"wheel {position!r} "
                                                                "'steer_joint'"),
            ))

        passive = data.get("passive_joints", []) or []
        _require(isinstance(passive, list), source, "'passive_joints' must be a list")
        self.passive_joints = [_name(j, source, "a passive joint") for j in passive]

        pairs = data.get("gear_pairs", []) or []
        _require(isinstance(pairs, list), source, "'gear_pairs' must be a list")
        self.gear_pairs: list[tuple[str, str, float]] = []
        for pair in pairs:
            _require(isinstance(pair, list) and len(pair) == 3
                     and isinstance(pair[2], int | float) and not isinstance(pair[2], bool),
                     source, "each gear pair must be [joint_a, joint_b, ratio]")
            self.gear_pairs.append((_name(pair[0], source, "a gear pair joint"),
                                    _name(pair[1], source, "a gear pair joint"), float(pair[2])))

        base_height = data.get("base_height")
        self.base_height = (
            None if base_height is None else _expression_text(base_height, source,
                                                              "'base_height'")
        )
        self.build()  # fail now, not in the middle of an optimization

    def scope(self, design: Mapping[str, float]) -> dict[str, float]:
        """Values of the parameters and derived names for a validated design."""
        names = dict(design)
        for key, expression in self.derived.items():
            names[key] = evaluate(expression, names)
        return names

    def render(self, design: Mapping[str, float]) -> str:
        """The URDF text of a validated design: every ``${expression}`` replaced.

        Raises:
            ConfigError: An expression is invalid or a ``${`` is not closed.
        """
        names = self.scope(design)
        text = PLACEHOLDER.sub(lambda m: format(evaluate(m.group(1), names), ".12g"),
                               self.template)
        if "${" in text:
            raise ConfigError(f"URDF template of {self.path} has an unclosed '${{'")
        return text

    def build(self, values: Mapping[str, object] | None = None) -> RoverModel:
        """Build the rover of a design (see :meth:`RoverConcept.build`)."""
        design = self.validate(values)
        names = self.scope(design)
        base_height = None if self.base_height is None else evaluate(self.base_height, names)
        return analyse(self.name, design, self.render(design), self.wheels,
                       self.passive_joints, self.gear_pairs, base_height=base_height)
