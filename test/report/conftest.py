"""Fixtures of the report tests: two tiny recorded runs and one report built from them.

Recording the runs takes real evaluations (about 6 s each), so they are made once per
session; the report (with re-simulation, pictures and the comparison) once per session too.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import pytest
from report_fixture import EXOMARS_STUDY, ROCKER_BOGIE_STUDY, record_study, write_study

from rot_ros.report import Report, build_report


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "slow: takes more than about 30 s; deselect with "
                                       "-m 'not slow'")


@dataclass(frozen=True)
class RecordedRun:
    """A run file and the summary of the optimization that produced it."""

    path: Path
    summary: dict


@pytest.fixture(scope="session")
def runs_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("runs")


@pytest.fixture(scope="session")
def exomars_run(runs_dir: Path) -> RecordedRun:
    path = runs_dir / "exomars.mcap"
    summary = record_study(write_study(runs_dir, "exomars", EXOMARS_STUDY), path)
    return RecordedRun(path, summary)


@pytest.fixture(scope="session")
def rocker_bogie_run(runs_dir: Path) -> RecordedRun:
    path = runs_dir / "rocker_bogie.mcap"
    summary = record_study(write_study(runs_dir, "rocker_bogie", ROCKER_BOGIE_STUDY), path)
    return RecordedRun(path, summary)


@dataclass(frozen=True)
class BuiltReport:
    """A report and how long it took to build [s]."""

    report: Report
    seconds: float


@pytest.fixture(scope="session")
def built_report(tmp_path_factory: pytest.TempPathFactory, exomars_run: RecordedRun,
                 rocker_bogie_run: RecordedRun) -> BuiltReport:
    out = tmp_path_factory.mktemp("report")
    started = time.perf_counter()
    report = build_report(exomars_run.path, out, compare_path=rocker_bogie_run.path)
    return BuiltReport(report, time.perf_counter() - started)
