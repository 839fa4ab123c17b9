"""Simulation speed of the nominal ExoMars rover, as JSON figures.

Figures: real-time factor of the soft-soil scenario C on one core; cost of one soft-soil
physics step against one rigid-ground step of the same rover (same time step, same
run); wall time of all seven scenarios of one design. Targets from issue 3: C >= 100x
real time, soft step <= 2x rigid step, seven scenarios <= 2 s.

Wall-clock figures are what the targets name; on a machine shared with other work they
stretch, so the same figures from the process's CPU time are printed beside them.

Usage: ``python benchmarks/bench_sim.py [--json] [--repeat N]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import time

from rot_ros.rovers import get_concept
from rot_ros.scenario.loader import load_scenario, scenario_files
from rot_ros.scenario.model import TerrainType
from rot_ros.sim import runner
from rot_ros.sim.evaluate import default_components, evaluate
from rot_ros.sim.world import World


def step_cost_us(terrain: TerrainType, steps: int) -> float:
    """Microseconds per physics step driving scenario C's ground, soft or rigid."""
    scenario = load_scenario("C")
    if terrain is TerrainType.RIGID:
        scenario = dataclasses.replace(scenario, terrain=TerrainType.RIGID, soil=None)
    model = get_concept("exomars").build({})
    world = World(scenario, model, default_components())
    try:
        soft = runner._soft_contact(world)
        p = world.client
        for _ in range(100):
            if soft:
                soft.apply()
            p.stepSimulation()
        world.drive(0.15)
        started = time.perf_counter()
        for _ in range(steps):
            if soft:
                soft.apply()
            p.stepSimulation()
        return (time.perf_counter() - started) / steps * 1e6
    finally:
        world.close()


def main() -> None:
    """Run the benchmark and print its figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    evaluate("exomars", {}, "C")  # warm caches (imports, scenario files)
    c_factors, c_cpu_factors = [], []
    for _ in range(args.repeat):
        cpu = time.process_time()
        result = evaluate("exomars", {}, "C")
        cpu = time.process_time() - cpu
        c_factors.append(result.sim_time_s / result.wall_time_s)
        c_cpu_factors.append(result.sim_time_s / cpu)
    soft = statistics.median(step_cost_us(TerrainType.DEFORMABLE, 500) for _ in range(args.repeat))
    rigid = statistics.median(step_cost_us(TerrainType.RIGID, 500) for _ in range(args.repeat))
    seven, seven_cpu = [], []
    for _ in range(args.repeat):
        started, cpu = time.perf_counter(), time.process_time()
        for scenario_id in sorted(scenario_files()):
            evaluate("exomars", {}, scenario_id)
        seven.append(time.perf_counter() - started)
        seven_cpu.append(time.process_time() - cpu)
    figures = {
        "scenario_C_real_time_factor": round(statistics.median(c_factors), 1),
        "scenario_C_real_time_factor_cpu": round(statistics.median(c_cpu_factors), 1),
        "scenario_C_target": 100.0,
        "soft_step_us": round(soft, 1),
        "rigid_step_us": round(rigid, 1),
        "soft_over_rigid_step": round(soft / rigid, 2),
        "soft_over_rigid_target": 2.0,
        "seven_scenarios_wall_s": round(statistics.median(seven), 3),
        "seven_scenarios_cpu_s": round(statistics.median(seven_cpu), 3),
        "seven_scenarios_target_s": 2.0,
    }
    figures["targets_met"] = {
        "scenario_C": figures["scenario_C_real_time_factor"] >= 100.0,
        "soft_vs_rigid": figures["soft_over_rigid_step"] <= 2.0,
        "seven_scenarios": figures["seven_scenarios_wall_s"] <= 2.0,
    }
    if args.json:
        print(json.dumps(figures, indent=2))
    else:
        for key, value in figures.items():
            print(f"{key}: {value}")


if __name__ == "__main__":
    main()
