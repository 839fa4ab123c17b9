"""Numbers and ``NAME=VALUE`` assignments from command-line text, with one-line errors."""

from __future__ import annotations

import math

from rot_ros.errors import ConfigError


def parse_number(text: str, option: str, *, integer: bool = False) -> float | int:
    """A finite number (or an integer) given to ``option``.

    Raises:
        ConfigError: ``text`` is not a number (an integer), or not finite.
    """
    try:
        value = int(text) if integer else float(text)
    except ValueError:
        kind = "an integer" if integer else "a number"
        raise ConfigError(f"{option} must be {kind}, got {text!r}") from None
    if not math.isfinite(value):
        raise ConfigError(f"{option} must be finite, got {text!r}")
    return value


def parse_assignment(text: str, option: str = "--set") -> tuple[str, float]:
    """Split ``NAME=VALUE`` into a name and a finite number.

    Raises:
        ConfigError: No ``=``, no name, or a value that is not a finite number.
    """
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep or not name:
        raise ConfigError(f"{option} takes NAME=VALUE, got {text!r}")
    try:
        number = float(value)
    except ValueError:
        raise ConfigError(f"{option} {name}: {value!r} is not a number") from None
    if not math.isfinite(number):
        raise ConfigError(f"{option} {name}: value must be finite, got {value!r}")
    return name, number
