"""Finding a rover concept by name (built-in) or by path (a user template YAML)."""

from __future__ import annotations

from pathlib import Path

from rot_ros.errors import ConfigError, UnknownNameError
from rot_ros.rovers.concept import RoverConcept
from rot_ros.rovers.exomars import ExoMarsConcept
from rot_ros.rovers.rocker_bogie import RockerBogieConcept
from rot_ros.rovers.template import TemplateConcept

BUILT_IN: dict[str, type[RoverConcept]] = {
    ExoMarsConcept.name: ExoMarsConcept,
    RockerBogieConcept.name: RockerBogieConcept,
}

TEMPLATE_SUFFIXES = (".yaml", ".yml")


def concept_names() -> list[str]:
    """Names of the built-in concepts."""
    return list(BUILT_IN)


def get_concept(name_or_path: str | Path) -> RoverConcept:
    """A rover concept by built-in name or template path.

    Args:
        name_or_path: ``"exomars"``, ``"rocker_bogie"``, or the path of a template YAML
            (see :mod:`rot_ros.rovers.template`).

    Returns:
        The concept.

    Raises:
        UnknownNameError: Neither a built-in name nor a YAML path.
        ConfigError: The template file is missing or invalid.
    """
    text = str(name_or_path)
    if text in BUILT_IN:
        return BUILT_IN[text]()
    path = Path(text)
    if path.suffix.lower() in TEMPLATE_SUFFIXES:
        if not path.is_file():
            raise ConfigError(f"rover template {text} does not exist")
        return TemplateConcept(path)
    raise UnknownNameError("rover", text, [*BUILT_IN, "<template>.yaml"])
