"""Soil parameters of the Bekker-Wong model and the shipped soil database.

The database is ``soils.yaml`` next to this module: a header states the units, every
field name carries its unit, and each entry names its source.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import yaml

from rot_ros.errors import ConfigError, UnknownNameError

DATABASE_PATH = Path(__file__).with_name("soils.yaml")
DEFAULT_ALIAS = "default"
"""Soil name that :func:`get_soil` resolves to the database's ``default`` entry."""

# YAML field -> Soil attribute, for the fields every entry must give.
_REQUIRED_FIELDS: dict[str, str] = {
    "k_c_N_per_m_n1": "k_c",
    "k_phi_N_per_m_n2": "k_phi",
    "n": "n",
    "c_Pa": "c",
    "phi_deg": "phi_deg",
    "K_m": "K",
    "c1": "c1",
    "c2": "c2",
}
# YAML field -> Soil attribute, for the fields that fall back to the `defaults` block.
_DEFAULTED_FIELDS: dict[str, str] = {
    "density_kg_m3": "density_kg_m3",
    "reload_stiffness_Pa_per_m": "reload_stiffness_Pa_m",
    "rear_angle_ratio": "rear_angle_ratio",
}
# Optional lateral shear modulus k_y = lateral_K_m + lateral_K_per_rad_m |beta|; without
# them k_y is the longitudinal K.
_LATERAL_FIELDS = ("lateral_K_m", "lateral_K_per_rad_m")


@dataclass(frozen=True)
class Soil:
    """One soil of the Bekker-Wong / Janosi-Hanamoto model.

    Attributes:
        name: Database key, e.g. ``"dry_sand"``.
        k_c: Cohesive modulus [N/m^(n+1)].
        k_phi: Frictional modulus [N/m^(n+2)].
        n: Sinkage exponent [-].
        c: Cohesion [Pa].
        phi_deg: Internal friction angle [deg].
        K: Shear deformation modulus of the Janosi-Hanamoto law [m].
        c1: Stress-peak coefficient: theta_m = (c1 + c2 s) theta_1 [-].
        c2: Slip coefficient of the stress-peak angle [-].
        density_kg_m3: Bulk density used for bulldozing [kg/m^3].
        reload_stiffness_Pa_m: Unload/reload stiffness K_u of soil already compacted by
            an earlier pass (SCM-style elastic stiffness) [Pa/m].
        source: Where the values come from.
        lateral_K: Lateral shear modulus at zero slip angle, k_y(0) [m].
        lateral_K_per_rad: Growth of k_y with the slip angle magnitude [m/rad].
        rear_angle_ratio: lambda of the rear contact angle
            theta_2 = -acos(1 - lambda h / r), in [0, 1] [-].
        density_is_default: True when ``density_kg_m3`` is the database default, not a
            measured value of this soil.
    """

    name: str
    k_c: float
    k_phi: float
    n: float
    c: float
    phi_deg: float
    K: float
    c1: float
    c2: float
    density_kg_m3: float
    reload_stiffness_Pa_m: float  # noqa: N815 - unit spelled as in the database
    source: str
    lateral_K: float  # noqa: N815 - K is the symbol of the shear modulus
    lateral_K_per_rad: float  # noqa: N815
    rear_angle_ratio: float = 0.0
    density_is_default: bool = False

    def __post_init__(self) -> None:
        numbers = {
            "k_c": self.k_c,
            "k_phi": self.k_phi,
            "n": self.n,
            "c": self.c,
            "phi_deg": self.phi_deg,
            "K": self.K,
            "c1": self.c1,
            "c2": self.c2,
            "density_kg_m3": self.density_kg_m3,
            "reload_stiffness_Pa_m": self.reload_stiffness_Pa_m,
            "lateral_K": self.lateral_K,
            "lateral_K_per_rad": self.lateral_K_per_rad,
            "rear_angle_ratio": self.rear_angle_ratio,
        }
        for field_name, value in numbers.items():
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ConfigError(
                    f"soil {self.name!r}: {field_name} must be a number, got {value!r}"
                )
            if not math.isfinite(value):
                raise ConfigError(f"soil {self.name!r}: {field_name} must be finite")
        non_negative = ("k_c", "k_phi", "c", "c1", "c2", "lateral_K_per_rad")
        positive = ("n", "K", "density_kg_m3", "reload_stiffness_Pa_m", "lateral_K")
        for field_name in non_negative:
            if numbers[field_name] < 0.0:
                raise ConfigError(f"soil {self.name!r}: {field_name} must be >= 0")
        for field_name in positive:
            if numbers[field_name] <= 0.0:
                raise ConfigError(f"soil {self.name!r}: {field_name} must be > 0")
        if self.k_c == 0.0 and self.k_phi == 0.0:
            raise ConfigError(f"soil {self.name!r}: k_c and k_phi cannot both be 0")
        if not 0.0 <= self.phi_deg < 90.0:
            raise ConfigError(f"soil {self.name!r}: phi_deg must be in [0, 90)")
        if not 0.0 <= self.rear_angle_ratio <= 1.0:
            raise ConfigError(f"soil {self.name!r}: rear_angle_ratio must be in [0, 1]")

    @property
    def phi(self) -> float:
        """Internal friction angle [rad]."""
        return math.radians(self.phi_deg)

    def pressure_modulus(self, width: float) -> float:
        """Bekker modulus k = k_c / b + k_phi of a footprint of width ``width`` [m].

        Returns:
            k [N/m^(n+2)], so that the pressure at sinkage z is k z^n [Pa].
        """
        return self.k_c / width + self.k_phi


def _number(entry: dict[str, Any], field: str, where: str) -> float:
    value = entry[field]
    if isinstance(value, str):
        raise ConfigError(
            f"{where}: {field} must be a number, got the string {value!r} "
            "(YAML reads 1.5e3 as text; write 1.5e+3)"
        )
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"{where}: {field} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise ConfigError(f"{where}: {field} must be finite, got {value!r}")
    return float(value)


def _parse_soil(name: str, entry: Any, defaults: dict[str, float], origin: str) -> Soil:
    where = f"{origin}: soil {name!r}"
    if not isinstance(entry, dict):
        raise ConfigError(f"{where} must be a mapping of fields")
    known = {*_REQUIRED_FIELDS, *_DEFAULTED_FIELDS, *_LATERAL_FIELDS, "source"}
    unknown = sorted(set(entry) - known)
    if unknown:
        raise ConfigError(
            f"{where}: unknown field {unknown[0]!r}; known: {', '.join(sorted(known))}"
        )
    missing = sorted(set(_REQUIRED_FIELDS) - set(entry))
    if missing:
        raise ConfigError(f"{where}: missing field {missing[0]!r}")
    source = entry.get("source")
    if not isinstance(source, str) or not source.strip():
        raise ConfigError(f"{where}: source must be a non-empty string naming the reference")
    values: dict[str, Any] = {
        attribute: _number(entry, field, where) for field, attribute in _REQUIRED_FIELDS.items()
    }
    for field, attribute in _DEFAULTED_FIELDS.items():
        values[attribute] = _number(entry if field in entry else defaults, field, where)
    values["lateral_K"] = (
        _number(entry, "lateral_K_m", where) if "lateral_K_m" in entry else values["K"]
    )
    values["lateral_K_per_rad"] = (
        _number(entry, "lateral_K_per_rad_m", where) if "lateral_K_per_rad_m" in entry else 0.0
    )
    return Soil(
        name=name,
        source=" ".join(source.split()),
        density_is_default="density_kg_m3" not in entry,
        **values,
    )


@dataclass(frozen=True)
class _Database:
    soils: dict[str, Soil]
    default: str


def _read_database(path: Path) -> _Database:
    origin = path.name
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise ConfigError(f"cannot read soil database {path}: {error.strerror}") from error
    try:
        document = yaml.safe_load(text)
    except yaml.YAMLError as error:
        first_line = str(error).splitlines()[0]
        raise ConfigError(f"{origin}: not valid YAML ({first_line})") from error
    if not isinstance(document, dict):
        raise ConfigError(f"{origin}: must be a mapping with 'soils', 'defaults' and 'default'")
    for key in ("soils", "defaults", "default"):
        if key not in document:
            raise ConfigError(f"{origin}: missing top-level key {key!r}")
    soils_block, defaults_block = document["soils"], document["defaults"]
    if not isinstance(soils_block, dict) or not soils_block:
        raise ConfigError(f"{origin}: 'soils' must be a non-empty mapping of name -> fields")
    if not isinstance(defaults_block, dict):
        raise ConfigError(f"{origin}: 'defaults' must be a mapping")
    missing = sorted(set(_DEFAULTED_FIELDS) - set(defaults_block))
    if missing:
        raise ConfigError(f"{origin}: 'defaults' is missing {missing[0]!r}")
    defaults = {
        field: _number(defaults_block, field, f"{origin}: defaults") for field in _DEFAULTED_FIELDS
    }
    if DEFAULT_ALIAS in soils_block:
        raise ConfigError(f"{origin}: {DEFAULT_ALIAS!r} is reserved and cannot name a soil")
    soils = {
        str(name): _parse_soil(str(name), entry, defaults, origin)
        for name, entry in soils_block.items()
    }
    default = document["default"]
    if not isinstance(default, str) or default not in soils:
        raise ConfigError(
            f"{origin}: default {default!r} is not one of the soils: {', '.join(sorted(soils))}"
        )
    return _Database(soils=soils, default=default)


@lru_cache(maxsize=8)
def _read_database_version(path: Path, modified_ns: int) -> _Database:
    # modified_ns is part of the cache key only: an edited file is parsed again.
    return _read_database(path)


def _database(path: Path | None) -> _Database:
    """The parsed database, re-read whenever the file changes."""
    resolved = Path(path or DATABASE_PATH).resolve()
    try:
        modified_ns = resolved.stat().st_mtime_ns
    except OSError as error:
        raise ConfigError(f"cannot read soil database {resolved}: {error.strerror}") from error
    return _read_database_version(resolved, modified_ns)


def load_soil_database(path: Path | None = None) -> dict[str, Soil]:
    """Read a soil database file.

    Args:
        path: YAML file in the format of the shipped ``soils.yaml``; the shipped one
            when None.

    Returns:
        Soil name -> soil.

    Raises:
        ConfigError: The file is missing, not YAML, or has a malformed entry.
    """
    return dict(_database(path).soils)


def get_soil(name: str, path: Path | None = None) -> Soil:
    """Look up one soil by name.

    Args:
        name: Database key, e.g. ``"lete_sand"``, or ``"default"`` for the database's
            default soil.
        path: Database file; the shipped one when None.

    Raises:
        UnknownNameError: No soil of that name; the message lists the known ones.
    """
    database = _database(path)
    key = database.default if name == DEFAULT_ALIAS else name
    try:
        return database.soils[key]
    except (KeyError, TypeError):
        raise UnknownNameError("soil", str(name), [*database.soils, DEFAULT_ALIAS]) from None


def default_soil_name(path: Path | None = None) -> str:
    """Name of the soil the scenarios use when none is given (the database ``default``)."""
    return _database(path).default
