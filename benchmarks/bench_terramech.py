"""Cost per simulation step of the terramechanics contact for a six-wheeled rover.

Run ``python benchmarks/bench_terramech.py`` for one line, ``--json`` for one JSON object.
Each figure is the median over repeats of the mean time per call in a timed batch; the
fastest batch is reported too, since other processes on the machine inflate the median.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import timeit
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from rot_ros.terramechanics import (
    DEFAULT_NODES,
    SoilGrid,
    WheelSoilContact,
    default_soil_name,
    get_soil,
)

TARGET_US = 30.0
N_WHEELS = 6


def _microseconds_per_call(call, number: int, repeats: int) -> tuple[float, float]:
    """Median and minimum over the repeats of the time per call [us]."""
    call()  # warm up
    times = timeit.repeat(call, number=number, repeat=repeats)
    return statistics.median(times) / number * 1e6, min(times) / number * 1e6


def measure(number: int = 500, repeats: int = 41) -> dict[str, object]:
    """Time forces() (virgin soil and in ruts), the rut look-up and the imprint."""
    soil = get_soil(default_soil_name())
    radius, width = np.full(N_WHEELS, 0.145), np.full(N_WHEELS, 0.12)
    contact = WheelSoilContact(soil, radius, width)
    rng = np.random.default_rng(1)
    sinkage = rng.uniform(0.005, 0.04, N_WHEELS)
    slip = rng.uniform(-0.3, 0.6, N_WHEELS)
    slip_angle = rng.uniform(-0.3, 0.3, N_WHEELS)
    rut = np.where(np.arange(N_WHEELS) < 2, 0.0, 0.6 * sinkage)  # front pair on virgin soil

    grid = SoilGrid((-5.0, -5.0), 0.02, (500, 500))
    x, y = rng.uniform(-1.0, 1.0, N_WHEELS), rng.uniform(-1.0, 1.0, N_WHEELS)
    heading = rng.uniform(-np.pi, np.pi, N_WHEELS)
    depth = contact.plastic_depth(sinkage)

    forces_virgin = _microseconds_per_call(
        lambda: contact.forces(sinkage, slip, slip_angle), number, repeats
    )
    forces_rut = _microseconds_per_call(
        lambda: contact.forces(sinkage, slip, slip_angle, rut), number, repeats
    )
    plastic = _microseconds_per_call(lambda: contact.plastic_depth(sinkage, rut), number, repeats)
    lookup = _microseconds_per_call(lambda: grid.rut_depth_at(x, y), number, repeats)
    imprint = _microseconds_per_call(
        lambda: grid.imprint(x, y, heading, width, 0.04, depth), number // 4, repeats
    )
    return {
        "soil": soil.name,
        "n_wheels": N_WHEELS,
        "nodes_per_region": DEFAULT_NODES,
        "numpy": np.__version__,
        "forces_us": round(forces_rut[0], 2),
        "forces_min_us": round(forces_rut[1], 2),
        "forces_virgin_soil_us": round(forces_virgin[0], 2),
        "forces_virgin_soil_min_us": round(forces_virgin[1], 2),
        "plastic_depth_us": round(plastic[0], 2),
        "rut_depth_at_us": round(lookup[0], 2),
        "imprint_us": round(imprint[0], 2),
        "target_forces_us": TARGET_US,
        "target_met": forces_rut[0] <= TARGET_US,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--number", type=int, default=500, help="calls per timed batch")
    parser.add_argument("--repeats", type=int, default=41, help="timed batches")
    args = parser.parse_args(argv)
    result = measure(max(args.number, 4), max(args.repeats, 1))
    if args.json:
        print(json.dumps(result))
    else:
        verdict = "met" if result["target_met"] else "NOT met"
        print(
            f"forces() for {N_WHEELS} wheels: {result['forces_us']} us in ruts (fastest "
            f"{result['forces_min_us']}), {result['forces_virgin_soil_us']} us on virgin soil; "
            f"target {TARGET_US} us {verdict}; rut_depth_at {result['rut_depth_at_us']} us, "
            f"imprint {result['imprint_us']} us, plastic_depth {result['plastic_depth_us']} us"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
