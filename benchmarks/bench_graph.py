"""Cost of the ROS 2 node graph: per-evaluation overhead and parallel efficiency.

Run ``python benchmarks/bench_graph.py`` for a short report, ``--json`` for one JSON object,
``--reference`` to also time the reference ExoMars study (population 40 x 25 generations,
1000 designs x 7 scenarios; about 20 minutes on 2 cores).

- *overhead*: the same design simulated in this process (``evaluate``) and through a sim
  node process (Evaluate action round trip seen by a client), medians over repeats; once
  with nobody listening to the telemetry and once with a subscriber on every telemetry
  topic (then the messages are built and sent). And *pipelined*, as the optimizer uses a
  worker: the next goal is sent while one runs, so it waits at the worker and starts when
  the running one ends; the figure is the time per evaluation of a block of such goals
  against a block of in-process evaluations (blocks alternate).
- *parallel*: ``rot optimize`` on a one-scenario study with two workers and the reference
  study's population (40), without telemetry and with the default policy; its
  ``parallel_efficiency`` is the sum of evaluation wall times over wall time x
  min(workers, cores).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections import deque
from collections.abc import Callable
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import rclpy
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.action import ActionClient
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.context import Context
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from sensor_msgs.msg import Imu, JointState
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from rot_interfaces.action import Evaluate
from rot_interfaces.msg import Design
from rot_ros.ros import names, qos
from rot_ros.ros.processes import (
    DISCOVERY_RANGE_ENV,
    ProcessGroup,
    default_domain_id,
    graph_environment,
    node_command,
)
from rot_ros.sim.evaluate import evaluate

OVERHEAD_TARGET = 0.05
EFFICIENCY_TARGET = 0.9
REFERENCE_TARGET_S = 20 * 60.0
ROOT = Path(__file__).resolve().parents[1]


class _InGroup:
    """Runs calls in one callback group of the executor, the action client's.

    rclpy's action client files a request's future after sending it, without a lock: a
    response handled by an executor thread in between is dropped. Sending from the client's
    own (mutually exclusive) group closes that gap.
    """

    def __init__(self, node: Node) -> None:
        self.group = MutuallyExclusiveCallbackGroup()
        self._calls: deque[tuple[Callable[[], object], list, threading.Event]] = deque()
        self._guard = node.create_guard_condition(self._run, callback_group=self.group)

    def _run(self) -> None:
        while self._calls:
            call, returned, done = self._calls.popleft()
            returned.append(call())
            done.set()

    def __call__(self, call: Callable[[], object]):
        returned: list = []
        done = threading.Event()
        self._calls.append((call, returned, done))
        self._guard.trigger()
        if not done.wait(10.0):
            raise TimeoutError("the executor did not run the call")
        return returned[0]


def _wait(future, timeout: float):
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    if not done.wait(timeout):
        raise TimeoutError("no answer from the sim node")
    return future.result()


def _subscribe_telemetry(node: Node, namespace: str) -> list:
    counts: list = []
    topics = [(Odometry, "odom"), (JointState, "joint_states"), (Imu, "imu"),
              (TFMessage, "tf"), (MarkerArray, "ruts")]
    subscriptions = [node.create_subscription(kind, f"{namespace}/{topic}", counts.append,
                                              qos.telemetry(100)) for kind, topic in topics]
    subscriptions += [node.create_subscription(WrenchStamped, f"{namespace}/wheel_forces/{w}",
                                               counts.append, qos.telemetry(100))
                      for w in ("front_left", "front_right", "middle_left", "middle_right",
                                "rear_left", "rear_right")]
    subscriptions.append(node.create_subscription(MarkerArray, f"{namespace}/terrain",
                                                  counts.append, qos.latched()))
    return subscriptions


def measure_overhead(scenario: str, repeats: int, domain_id: int) -> dict[str, object]:
    """Evaluation in process vs through a sim node's action, medians over ``repeats``.

    In-process evaluations alternate with the round trips, so that a change of load on
    the machine affects both alike.
    """
    design = Design(id="nominal", concept="exomars")
    plain = Evaluate.Goal(design=design, scenario=scenario)
    # a goal with telemetry publishes at the sim node's rate to whoever listens
    watched = Evaluate.Goal(design=design, scenario=scenario, telemetry=True)
    evaluate("exomars", {}, scenario)  # warm the caches like the node's first goal does
    env = graph_environment(domain_id)
    os.environ[DISCOVERY_RANGE_ENV] = env[DISCOVERY_RANGE_ENV]
    context = Context()
    rclpy.init(context=context, domain_id=domain_id)
    with tempfile.TemporaryDirectory() as logs, ProcessGroup(env, Path(logs)) as group:
        group.start("sim", node_command("rot_ros.sim_node", {"scenario": scenario}))
        node = Node("bench_graph", context=context)
        executor = MultiThreadedExecutor(context=context)
        executor.add_node(node)
        thread = threading.Thread(target=executor.spin, daemon=True)
        thread.start()
        in_group = _InGroup(node)
        client = ActionClient(node, Evaluate, names.evaluate_action(scenario, 0),
                              callback_group=in_group.group)
        if not client.wait_for_server(timeout_sec=60.0):
            raise TimeoutError("the sim node did not start")
        # until the node has discovered this client too, its goal requests are dropped: a
        # probe (a scenario the node does not serve: an error result at once) is repeated
        # until one is answered
        probe = Evaluate.Goal(design=design, scenario="__probe__")
        for _ in range(20):
            with contextlib.suppress(TimeoutError):
                _wait(in_group(lambda: client.send_goal_async(probe)), 3.0)
                break

        def round_trips(goal: Evaluate.Goal) -> tuple[list[float], list[float], list[float]]:
            trips, served, local = [], [], []
            for number in range(repeats + 1):  # the first round trip warms the node up
                started = time.perf_counter()
                handle = _wait(in_group(lambda: client.send_goal_async(goal)), 60.0)
                response = _wait(in_group(handle.get_result_async), 600.0)
                if number:
                    trips.append(time.perf_counter() - started)
                    served.append(response.result.result.wall_time)
                    local.append(evaluate("exomars", {}, scenario).wall_time_s)
            return trips, served, local

        def pipelined(goal: Evaluate.Goal, count: int) -> float:
            """Seconds per evaluation with one goal waiting at the worker (it holds two)."""
            started = time.perf_counter()
            results = []
            for number in range(count):
                if number >= 2:
                    _wait(results[number - 2], 600.0)
                handle = _wait(in_group(lambda: client.send_goal_async(goal)), 60.0)
                results.append(in_group(handle.get_result_async))
            for result in results[-2:]:
                _wait(result, 600.0)
            return (time.perf_counter() - started) / count

        def in_process(count: int) -> float:
            started = time.perf_counter()
            for _ in range(count):
                evaluate("exomars", {}, scenario)
            return (time.perf_counter() - started) / count

        quiet_trips, quiet_served, quiet_local = round_trips(plain)
        blocks = [(in_process(repeats), pipelined(plain, repeats)) for _ in range(3)]
        subscriptions = _subscribe_telemetry(node, names.sim_namespace(scenario, 0))
        time.sleep(1.0)  # discovery of the new subscriptions
        busy_trips, busy_served, busy_local = round_trips(watched)
        executor.shutdown(timeout_sec=2.0)  # first: no callback may run on what is destroyed
        for subscription in subscriptions:
            node.destroy_subscription(subscription)
        client.destroy()
        node.destroy_node()
    context.try_shutdown()

    def figures(trips: list[float], served: list[float], local: list[float]
                ) -> dict[str, float]:
        trip, in_process = statistics.median(trips), statistics.median(local)
        return {"in_process_s": in_process, "round_trip_s": trip,
                "node_evaluation_s": statistics.median(served),
                "transport_s": statistics.median(t - s for t, s in zip(trips, served,
                                                                        strict=True)),
                "overhead_fraction": (trip - in_process) / in_process}

    local_s = statistics.median(local for local, _ in blocks)
    pipelined_s = statistics.median(through for _, through in blocks)
    return {"scenario": scenario, "repeats": repeats,
            "no_subscribers": figures(quiet_trips, quiet_served, quiet_local),
            "pipelined": {"in_process_s": local_s, "per_evaluation_s": pipelined_s,
                          "overhead_fraction": pipelined_s / local_s - 1.0},
            "telemetry_subscribed": figures(busy_trips, busy_served, busy_local),
            "target_fraction": OVERHEAD_TARGET}


def _rot_optimize(args: list[str], domain_id: int, out: Path) -> dict:
    env = graph_environment(domain_id)
    command = [sys.executable, "-m", "rot_ros.cli", "optimize", *args, "--out", str(out),
               "--domain-id", str(domain_id), "--quiet"]
    subprocess.run(command, env=env, check=True, capture_output=True, cwd=ROOT)
    return json.loads((out / "summary.json").read_text(encoding="utf-8"))


def measure_parallel(domain_id: int, population: int, generations: int) -> dict[str, object]:
    """``rot optimize`` with two workers of one scenario, without telemetry (what the
    figure is about: keeping the workers busy) and with the default policy (whose nominal
    and replay each run on one worker while the other waits)."""
    figures: dict[str, object] = {}
    with tempfile.TemporaryDirectory() as folder:
        study = Path(folder) / "parallel.yaml"
        study.write_text(yaml.safe_dump({
            "name": "parallel", "rover": "exomars",
            "parameters": {"wheel_radius": {"low": 0.11, "high": 0.14},
                           "vehicle_track": {"low": 0.9, "high": 1.1}},
            "scenarios": ["C"], "population": population, "generations": generations,
            "seed": 1}), encoding="utf-8")
        for policy in ("none", "nominal+best"):
            summary = _rot_optimize([str(study), "--workers", "2", "--telemetry", policy],
                                    domain_id, Path(folder) / f"out_{policy}")
            if not figures:
                figures = {"scenario": "C", "workers": summary["workers"],
                           "cpu_cores": summary["cpu_cores"], "population": population,
                           "generations": generations, "telemetry": policy,
                           "evaluations": summary["evaluations"],
                           "dispatched": summary["dispatched"],
                           "wall_time_s": summary["wall_time_s"],
                           "parallel_efficiency": summary["parallel_efficiency"],
                           "target": EFFICIENCY_TARGET}
            else:
                figures["parallel_efficiency_default_telemetry"] = \
                    summary["parallel_efficiency"]
    return figures


def measure_reference(domain_id: int) -> dict[str, object]:
    """The reference ExoMars study at population 40 x 25 generations."""
    with tempfile.TemporaryDirectory() as folder:
        started = time.monotonic()
        summary = _rot_optimize(["--rover", "exomars", "--population", "40", "--generations",
                                 "25"], domain_id, Path(folder) / "out")
        elapsed = time.monotonic() - started
    return {"evaluations": summary["evaluations"], "dispatched": summary["dispatched"],
            "wall_time_s": summary["wall_time_s"], "total_time_s": elapsed,
            "parallel_efficiency": summary["parallel_efficiency"],
            "pareto_size": len(summary["pareto"]), "target_s": REFERENCE_TARGET_S}


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--reference", action="store_true",
                        help="also time the reference ExoMars study (about 20 minutes)")
    parser.add_argument("--scenario", default="C", help="scenario of the overhead figure")
    parser.add_argument("--repeats", type=int, default=9, help="round trips per variant")
    parser.add_argument("--population", type=int, default=40,
                        help="population of the parallel-efficiency study (the reference "
                             "study's)")
    parser.add_argument("--generations", type=int, default=3,
                        help="generations of the parallel-efficiency study")
    args = parser.parse_args(argv)
    domain = default_domain_id()
    report: dict[str, object] = {
        "overhead": measure_overhead(args.scenario, args.repeats, domain),
        "parallel": measure_parallel(domain, args.population, args.generations),
    }
    if args.reference:
        report["reference_study"] = measure_reference(domain)
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    overhead, parallel = report["overhead"], report["parallel"]
    print(f"overhead per evaluation ({overhead['scenario']}): in process "
          f"{overhead['no_subscribers']['in_process_s']:.3f} s, through the action "
          f"{overhead['no_subscribers']['round_trip_s']:.3f} s "
          f"({overhead['no_subscribers']['overhead_fraction']:+.1%}), with telemetry "
          f"subscribers {overhead['telemetry_subscribed']['round_trip_s']:.3f} s "
          f"({overhead['telemetry_subscribed']['overhead_fraction']:+.1%}); pipelined as the "
          f"optimizer sends jobs {overhead['pipelined']['per_evaluation_s']:.3f} s per "
          f"evaluation ({overhead['pipelined']['overhead_fraction']:+.1%}); target "
          f"<= {OVERHEAD_TARGET:.0%}")
    print(f"parallel efficiency, {parallel['workers']} workers on {parallel['cpu_cores']} "
          f"cores: {parallel['parallel_efficiency']:.2f} ({parallel['evaluations']} "
          f"evaluations in {parallel['wall_time_s']:.1f} s); target >= {EFFICIENCY_TARGET}")
    if "reference_study" in report:
        reference = report["reference_study"]
        print(f"reference study: {reference['evaluations']} evaluations in "
              f"{reference['total_time_s'] / 60.0:.1f} min; target <= "
              f"{REFERENCE_TARGET_S / 60.0:.0f} min")
    return 0


if __name__ == "__main__":
    sys.exit(main())
