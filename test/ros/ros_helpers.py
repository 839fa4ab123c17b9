"""Helpers of the ROS tests: a node of the test process, process logs, tiny studies."""

from __future__ import annotations

import contextlib
import os
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
import rclpy
import yaml
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node

PYTHON = sys.executable


def wait_for(predicate: Callable[[], object], timeout: float, what: str) -> object:
    """Poll ``predicate`` until it is truthy; fail the test after ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.02)
    pytest.fail(f"timed out after {timeout:g} s waiting for {what}")


class RosHarness:
    """An rclpy node of the test process, spun by a background executor.

    Args:
        domain_id: ROS domain to join.
    """

    def __init__(self, domain_id: int) -> None:
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = Node("test_harness", context=self.context)
        self.executor = MultiThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        with contextlib.suppress(ExternalShutdownException):
            self.executor.spin()

    wait_for = staticmethod(wait_for)

    def wait_future(self, future, timeout: float, what: str):
        """Wait for an rclpy future spun by the background executor; return its result."""
        self.wait_for(future.done, timeout, what)
        return future.result()

    def close(self) -> None:
        self.executor.shutdown(timeout_sec=2.0)
        self.node.destroy_node()
        self.context.try_shutdown()
        self._thread.join(timeout=2.0)


@contextlib.contextmanager
def localhost_harness(domain_id: int) -> Iterator[RosHarness]:
    """A :class:`RosHarness` on ``domain_id`` with discovery limited to this host."""
    from rot_ros.ros.processes import DISCOVERY_RANGE_ENV

    previous = os.environ.get(DISCOVERY_RANGE_ENV)
    os.environ[DISCOVERY_RANGE_ENV] = "LOCALHOST"
    harness = RosHarness(domain_id)
    try:
        yield harness
    finally:
        harness.close()
        if previous is None:
            os.environ.pop(DISCOVERY_RANGE_ENV, None)
        else:
            os.environ[DISCOVERY_RANGE_ENV] = previous


def log_text(path: Path | None) -> str:
    """The end of a process log, for failure messages."""
    if path is None or not path.is_file():
        return "(no log)"
    return path.read_text(encoding="utf-8", errors="replace")[-3000:]


def write_study(path: Path, scenarios: list[str], *, population: int = 4, generations: int = 2,
                seed: int = 3) -> Path:
    """Write a small ExoMars study varying two parameters."""
    path.write_text(yaml.safe_dump({
        "name": path.stem, "rover": "exomars",
        "parameters": {"wheel_radius": {"low": 0.11, "high": 0.14},
                       "vehicle_track": {"low": 0.9, "high": 1.1}},
        "scenarios": scenarios, "population": population, "generations": generations,
        "seed": seed}), encoding="utf-8")
    return path


def evaluate_goal(scenario: str, design_id: str = "nominal", concept: str = "exomars",
                  parameters: dict[str, float] | None = None, *, telemetry: bool = False):
    """An Evaluate goal for a design (nominal when no parameters), with or without telemetry."""
    from rot_interfaces.action import Evaluate
    from rot_interfaces.msg import Design

    values = parameters or {}
    return Evaluate.Goal(design=Design(id=design_id, generation=0, concept=concept,
                                       parameter_names=list(values),
                                       parameter_values=list(values.values())),
                         scenario=scenario, telemetry=telemetry)


def run_goal(ros: RosHarness, client, goal, timeout: float = 120.0):
    """Send a goal and wait for its result; return (accepted goal handle, result response)."""
    handle = ros.wait_future(client.send_goal_async(goal), 30.0, "the goal response")
    assert handle.accepted, "the goal was rejected"
    response = ros.wait_future(handle.get_result_async(), timeout, "the goal result")
    return handle, response
