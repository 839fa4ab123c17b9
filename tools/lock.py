"""Print a pin for every distribution installed in the running environment.

Usage: ``.venv/bin/python tools/lock.py > tools/requirements.lock`` after installing
tools/requirements.in into a fresh venv. Only real distributions (``*.dist-info``) are
listed: the ROS wheels also ship ``*.egg-info`` folders of packages that are not on PyPI.
"""

import importlib.metadata

SKIP = {"pip", "setuptools", "wheel", "rot-ros", "rot_ros"}


def main() -> None:
    """Print the pins, sorted by name."""
    pins = {}
    for dist in importlib.metadata.distributions():
        if not str(getattr(dist, "_path", "")).endswith(".dist-info"):
            continue
        name = dist.metadata["Name"]
        if name.lower() not in SKIP:
            pins[name.lower()] = f"{name}=={dist.version}"
    print("# Pinned set for tools/requirements.in (Python 3.11, x86_64); see tools/lock.py.")
    print("\n".join(pins[key] for key in sorted(pins)))


if __name__ == "__main__":
    main()
