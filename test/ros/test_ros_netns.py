"""A study across hosts: sim nodes in their own network namespaces, joined to the
optimizer's by veth links on a bridge, found only through DDS discovery on that subnet.

Each namespace has its own loopback, so there is no localhost shortcut; Fast DDS's
shared-memory transport (which would cross namespaces through ``/dev/shm``) is switched
off, so every byte goes over the veth links. Skipped only where ``ip netns`` is refused.
"""

from __future__ import annotations

import json
import os
import random
import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest
from ros_helpers import log_text, write_study

from rot_ros.ros.processes import ProcessGroup, graph_environment, node_command

SUBNET = "10.213.{}.{}"
HOSTS = ("C", "D")
"""One sim host per scenario of the study."""


def ip(*args: str, namespace: str | None = None) -> None:
    command = ["ip", *args] if namespace is None else ["ip", "-n", namespace, *args]
    subprocess.run(command, check=True, capture_output=True, text=True, timeout=30)


@pytest.fixture
def network() -> Iterator[dict[str, str]]:
    """Namespaces ``opt`` (with a bridge) and one per sim host, each with an address."""
    if shutil.which("ip") is None:
        pytest.skip("iproute2 (ip) is not installed")
    tag = f"{os.getpid() % 1000}{random.randint(0, 99)}"
    subnet = random.randint(1, 250)
    hosts = {"opt": f"rot{tag}o", **{h: f"rot{tag}{h.lower()}" for h in HOSTS}}
    made: list[str] = []
    try:
        try:
            ip("netns", "add", hosts["opt"])
        except subprocess.CalledProcessError as error:
            pytest.skip(f"ip netns is refused here: {error.stderr.strip()}")
        made.append(hosts["opt"])
        opt = hosts["opt"]
        ip("link", "set", "lo", "up", namespace=opt)
        ip("link", "add", "br0", "type", "bridge", namespace=opt)
        ip("addr", "add", SUBNET.format(subnet, 1) + "/24", "dev", "br0", namespace=opt)
        ip("link", "set", "br0", "up", namespace=opt)
        ip("route", "add", "224.0.0.0/4", "dev", "br0", namespace=opt)
        for index, host in enumerate(HOSTS, start=2):
            name = hosts[host]
            ip("netns", "add", name)
            made.append(name)
            # one veth pair per host: eth0 in the host, its peer on the optimizer's bridge
            ip("link", "add", "eth0", "netns", name, "type", "veth", "peer", "name",
               f"port{index}", "netns", opt)
            ip("link", "set", f"port{index}", "master", "br0", "up", namespace=opt)
            ip("link", "set", "lo", "up", namespace=name)
            ip("addr", "add", SUBNET.format(subnet, index) + "/24", "dev", "eth0",
               namespace=name)
            ip("link", "set", "eth0", "up", namespace=name)
            ip("route", "add", "224.0.0.0/4", "dev", "eth0", namespace=name)
        yield hosts
    finally:
        for name in reversed(made):
            subprocess.run(["ip", "netns", "del", name], capture_output=True, timeout=30)


def run_optimizer(network: dict[str, str], tmp_path: Path, env: dict[str, str],
                  discovery_timeout: float) -> tuple[int, Path, str]:
    """Sim hosts and the optimizer in their namespaces; return (exit code, out, logs)."""
    study = write_study(tmp_path / "hosts.yaml", list(HOSTS), population=4, generations=1,
                        seed=3)
    out = tmp_path / "out"
    group = ProcessGroup(env, tmp_path / "logs")
    try:
        for host in HOSTS:
            group.start(f"sim_{host}", ["ip", "netns", "exec", network[host], *node_command(
                "rot_ros.sim_node", {"scenario": host, "worker": 0})])
        optimizer = group.start("optimizer", ["ip", "netns", "exec", network["opt"],
                                              *node_command("rot_ros.optimizer_node", {
                                                  "study": str(study), "out": str(out),
                                                  "discovery_timeout_s": discovery_timeout})])
        optimizer.popen.wait(timeout=300)
    finally:
        group.close()
    logs = "".join(log_text(p.log_path) for p in group.processes)
    return optimizer.returncode, out, logs


def test_a_study_runs_across_sim_hosts_in_their_own_network_namespaces(
        network, tmp_path: Path, domain_id: int) -> None:
    env = graph_environment(domain_id, network=True)
    env["FASTDDS_BUILTIN_TRANSPORTS"] = "UDPv4"  # no shared memory between the "hosts"
    code, out, logs = run_optimizer(network, tmp_path, env, 60.0)
    assert code == 0, logs
    summary = json.loads((out / "summary.json").read_text())
    assert summary["done"]
    assert summary["evaluations"] == (1 + 4) * len(HOSTS)
    assert summary["workers"] == len(HOSTS)
    assert summary["pareto"]


def test_hosts_do_not_find_each_other_with_localhost_only_discovery(
        network, tmp_path: Path, domain_id: int) -> None:
    env = graph_environment(domain_id, network=False)
    env["FASTDDS_BUILTIN_TRANSPORTS"] = "UDPv4"
    code, out, logs = run_optimizer(network, tmp_path, env, 6.0)
    assert code != 0
    assert "no worker" in logs or "waiting for workers" in logs, logs
    assert not (out / "summary.json").is_file() or not json.loads(
        (out / "summary.json").read_text()).get("done")
