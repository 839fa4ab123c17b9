"""The load of the issue: 4 workers per scenario (28 sim processes) and a 2000-evaluation
study, then one sim node over 1000 simulations (benchmarks/bench_load.py does both)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

pytest.importorskip("rclpy")

BENCHMARK = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_load.py"
OPTIMIZER_RSS_LIMIT_MB = 1024.0


def _benchmark():
    spec = importlib.util.spec_from_file_location("bench_load", BENCHMARK)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_28_workers_and_2000_evaluations_lose_and_duplicate_nothing(tmp_path, domain_id) -> None:
    load = _benchmark().run_graph_load(tmp_path, population=22, generations=13, workers=4,
                                       domain_id=domain_id)
    assert load.exit_code == 0
    assert load.expected == load.summary_evaluations >= 2000
    assert load.lost == 0 and load.duplicated == 0
    assert 0.0 < load.optimizer_rss_mb["peak"] < OPTIMIZER_RSS_LIMIT_MB


@pytest.mark.slow
def test_a_sim_node_s_memory_is_flat_over_1000_simulations(tmp_path, domain_id) -> None:
    memory = _benchmark().run_sim_memory(tmp_path, evaluations=1000, warmup=50,
                                         domain_id=domain_id)
    assert memory.exit_code == 0
    assert memory.evaluations - memory.warmup_evaluations >= 950
    assert memory.growth < 0.10, memory
