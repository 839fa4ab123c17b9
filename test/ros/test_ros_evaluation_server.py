"""The evaluation server's heartbeat tells a hung evaluation from a long one."""

from __future__ import annotations

import threading
import time

from rclpy.node import Node
from ros_helpers import evaluate_goal

from rot_interfaces.action import Evaluate
from rot_interfaces.msg import WorkerStatus
from rot_ros.ros import names, qos
from rot_ros.ros.evaluation_server import EvaluationServer
from rot_ros.scenario.loader import load_scenario
from rot_ros.sim.evaluate import evaluate
from rot_ros.sim.result import EvaluationResult

HEARTBEAT = 0.1
STALL = 0.6


def test_heartbeat_stops_while_an_evaluation_hangs_and_resumes_after(ros) -> None:
    release = threading.Event()
    moving = threading.Event()

    def hanging_then_moving(*args, **kwargs) -> EvaluationResult:
        # stuck without a sample (a deadlock), then a real run once released
        release.wait(30.0)
        moving.set()
        return evaluate(*args, **kwargs)

    node = Node("hanging_worker", namespace="/rot/test/hang", context=ros.context)
    server = EvaluationServer(node, load_scenario("C"), 0, constraints=None, telemetry=None,
                              heartbeat_period=HEARTBEAT, stall_timeout=STALL,
                              evaluator=hanging_then_moving)
    ros.executor.add_node(node)
    beats: list[tuple[float, str]] = []
    subscription = ros.node.create_subscription(
        WorkerStatus, names.WORKERS_TOPIC,
        lambda msg: beats.append((time.monotonic(), msg.state))
        if msg.node_name == node.get_fully_qualified_name() else None,
        qos.latched())
    client = ros.action_client(Evaluate, "/rot/test/hang/evaluate")
    try:
        assert client.wait_for_server(timeout_sec=20.0)
        ros.wait_for(lambda: beats, 10.0, "the first heartbeat")
        handle = ros.send_goal(client, evaluate_goal("C"), 10.0)
        assert handle.accepted
        ros.wait_for(lambda: any(state == "busy" for _, state in beats), 5.0, "busy")
        # a long hang: after the stall timeout nothing more is heard of the worker
        time.sleep(STALL + 1.5)
        last = beats[-1][0]
        time.sleep(1.0)
        assert beats[-1][0] == last, "the heartbeat went on while the evaluation hung"
        assert time.monotonic() - last > 1.0
        # once it moves again, the worker is heard again and the result comes
        release.set()
        response = ros.goal_result(handle, 60.0)
        assert response.result.result.status == "ok"
        assert moving.is_set()
        ros.wait_for(lambda: beats[-1][0] > last + 0.5 and beats[-1][1] == "idle", 10.0,
                     "the heartbeat after the hang")
    finally:
        release.set()
        client.destroy()
        ros.node.destroy_subscription(subscription)
        ros.executor.remove_node(node)
        server.close(timeout=5.0)
        node.destroy_node()
