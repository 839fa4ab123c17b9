"""Bekker pressure-sinkage of a flat plate: the building block of the wheel model."""

from __future__ import annotations

import math

from rot_ros.errors import ConfigError
from rot_ros.terramechanics.soil import Soil


def _positive(value: float, what: str) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ConfigError(f"{what} must be a positive finite number, got {value!r}")
    return value


def plate_pressure(soil: Soil, width: float, sinkage: float) -> float:
    """Pressure under a plate pressed into virgin soil, p = (k_c / b + k_phi) z^n.

    Args:
        soil: The soil.
        width: Smaller side b of the plate [m].
        sinkage: Sinkage z [m]; 0 or less gives 0.

    Returns:
        The pressure [Pa].
    """
    width = _positive(width, "plate width")
    return soil.pressure_modulus(width) * max(float(sinkage), 0.0) ** soil.n


def plate_sinkage(soil: Soil, width: float, length: float, load: float) -> float:
    """Sinkage of a rectangular plate carrying ``load``, z = (W / (A k))^(1/n).

    Args:
        soil: The soil.
        width: One side of the plate [m].
        length: The other side [m]; Bekker's b is the smaller of the two.
        load: Normal load W [N].

    Returns:
        The sinkage z [m].

    Raises:
        ConfigError: A dimension or the load is not a positive finite number.
    """
    width = _positive(width, "plate width")
    length = _positive(length, "plate length")
    load = _positive(load, "load")
    area = width * length
    return (load / (area * soil.pressure_modulus(min(width, length)))) ** (1.0 / soil.n)
