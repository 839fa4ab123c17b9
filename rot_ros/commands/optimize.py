"""``rot optimize``: run a study over a node graph started on this machine.

One ``sim_node`` process per scenario and worker, the ``optimizer_node`` and, when the
recording module exists (``rot_ros.recorder_node``), a recorder, all on their own ROS
domain with discovery limited to this host (``--network`` lifts that, for workers on
other machines). A progress bar shows evaluations, generation and the best design; when
the optimizer ends, or on Ctrl-C, every process started here is stopped. DIR receives
``summary.json``, ``checkpoint.json`` and ``logs/<process>.log``.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import sys
import time
from pathlib import Path

import yaml

from rot_ros.errors import ConfigError, UnknownNameError

REFERENCE_ROVERS = ("exomars", "rocker_bogie")
DEFAULT_STUDY = "demo"
RECORDER_MODULE = "rot_ros.recorder_node"
"""Started with ``out``, ``study`` and ``parent_pid`` parameters when it can be imported."""
MAX_RESTARTS = 3
"""Times a sim node that exits on its own is started again during a run."""
EXIT_INTERRUPTED = 130


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``optimize`` subcommand."""
    parser = subparsers.add_parser(
        "optimize",
        help="run a study over ROS 2 nodes (one sim node per scenario and worker)",
        description="Optimize a rover design: start one sim node per scenario and worker, "
                    "the optimizer (and the recorder when installed) as separate ROS 2 "
                    "processes on a private domain, show progress, stop them all at the "
                    "end or on Ctrl-C, and write DIR/summary.json.")
    parser.add_argument("study", nargs="?", metavar="STUDY.yaml",
                        help="study file (default: the reference study of --rover, or the "
                             f"{DEFAULT_STUDY} study)")
    parser.add_argument("--rover", help="run the reference study of a rover: "
                                        f"{', '.join(REFERENCE_ROVERS)}")
    parser.add_argument("--population", type=int, help="designs per generation (>= 2)")
    parser.add_argument("--generations", type=int, help="generations after the nominal (>= 1)")
    parser.add_argument("--workers", type=int, default=1,
                        help="sim nodes per scenario (default 1)")
    parser.add_argument("--seed", type=int, help="optimizer seed (>= 0)")
    parser.add_argument("--out", metavar="DIR",
                        help="output folder (default: rot_out/<study name>)")
    parser.add_argument("--network", action="store_true",
                        help="let discovery reach other hosts (workers started elsewhere on "
                             "the same domain join the run)")
    parser.add_argument("--domain-id", type=int,
                        help="ROS domain id (default: derived from this process id, 1..101)")
    parser.add_argument("--job-timeout", type=float, default=0.0, metavar="S",
                        help="seconds before a job is re-dispatched (default: automatic)")
    parser.add_argument("--resume", action="store_true",
                        help="continue from DIR/checkpoint.json")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(func=run)


def study_path(args: argparse.Namespace) -> Path:
    """The study file the arguments name.

    Raises:
        ConfigError: Both a file and --rover, or a file that does not exist.
        UnknownNameError: An unknown --rover.
    """
    from rot_ros.paths import share_folder

    if args.study and args.rover:
        raise ConfigError("give either STUDY.yaml or --rover, not both")
    if args.study:
        path = Path(args.study)
        if not path.is_file():
            raise ConfigError(f"study file {path} does not exist")
        return path
    if args.rover is not None and args.rover not in REFERENCE_ROVERS:
        raise UnknownNameError("rover", args.rover, REFERENCE_ROVERS)
    folder = share_folder("scenarios/studies")
    name = args.rover or DEFAULT_STUDY
    if folder is None or not (folder / f"{name}.yaml").is_file():
        raise ConfigError(f"the shipped study {name}.yaml is not installed")
    return folder / f"{name}.yaml"


def check_arguments(args: argparse.Namespace) -> None:
    """Reject bad numbers before anything starts.

    Raises:
        ConfigError: A value out of range.
    """
    from rot_ros.ros.processes import MAX_DOMAIN_ID

    if args.workers < 1:
        raise ConfigError(f"--workers must be >= 1, got {args.workers}")
    if args.population is not None and args.population < 2:
        raise ConfigError(f"--population must be >= 2, got {args.population}")
    if args.generations is not None and args.generations < 1:
        raise ConfigError(f"--generations must be >= 1, got {args.generations}")
    if args.seed is not None and args.seed < 0:
        raise ConfigError(f"--seed must be >= 0, got {args.seed}")
    if args.domain_id is not None and not 0 <= args.domain_id <= MAX_DOMAIN_ID:
        raise ConfigError(f"--domain-id must be in 0..{MAX_DOMAIN_ID}, got {args.domain_id}")
    if not args.job_timeout >= 0.0 or args.job_timeout == float("inf"):
        raise ConfigError(f"--job-timeout must be a finite number >= 0, got {args.job_timeout}")


def run(args: argparse.Namespace) -> int:
    """Run ``rot optimize``."""
    check_arguments(args)
    path = study_path(args)
    from rot_ros.optimize import load_study, resolve_design_space

    study = load_study(path)
    overrides = {"population": args.population, "generations": args.generations,
                 "seed": args.seed}
    study = _with_overrides(study, overrides)
    resolve_design_space(study)  # a study that does not fit its rover fails here, not later
    try:
        import rclpy  # noqa: F401
    except ImportError:
        raise ConfigError("rot optimize needs ROS 2 (rclpy); install with `make install` and "
                          "run .venv/bin/rot") from None
    out = Path(args.out) if args.out else Path("rot_out") / study.name
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise ConfigError(f"--out: cannot create {out}: {error}") from None
    return _run_graph(args, path.resolve(), study, out.resolve())


def _with_overrides(study, overrides: dict[str, int | None]):
    import dataclasses

    changes = {k: v for k, v in overrides.items() if v is not None}
    return dataclasses.replace(study, **changes) if changes else study


def _run_graph(args: argparse.Namespace, path: Path, study, out: Path) -> int:
    from rot_ros.ros.monitor import RunMonitor
    from rot_ros.ros.processes import (
        ProcessGroup,
        default_domain_id,
        graph_environment,
        interrupt_as_exception,
        node_command,
    )

    domain = args.domain_id if args.domain_id is not None else default_domain_id()
    env = graph_environment(domain, network=args.network)
    me = os.getpid()
    constraints = yaml.safe_dump(dict(study.constraints), default_flow_style=True).strip() \
        if study.constraints else ""
    sim_commands = {}
    for spec in study.scenarios:
        for worker in range(args.workers):
            sim_commands[f"sim_{spec.id}_w{worker}"] = node_command("rot_ros.sim_node", {
                "scenario": spec.source, "worker": worker, "constraints": constraints,
                "parent_pid": me})
    optimizer_command = node_command("rot_ros.optimizer_node", {
        "study": str(path), "out": str(out), "population": study.population,
        "generations": study.generations, "seed": study.seed,
        "job_timeout_s": float(args.job_timeout), "resume": bool(args.resume),
        "parent_pid": me})
    total = (1 + study.population * study.generations) * len(study.scenarios)
    print(f"rot optimize: study {study.name} ({study.rover}), {len(study.scenarios)} "
          f"scenarios x {args.workers} worker(s), population {study.population}, "
          f"{study.generations} generation(s); ROS domain {domain}"
          f"{' (network)' if args.network else ' (localhost)'}; output {out}")
    group = ProcessGroup(env, out / "logs")
    monitor = None
    restarts: dict[str, int] = {}
    try:
        with interrupt_as_exception():
            sims = {name: group.start(name, command) for name, command in sim_commands.items()}
            if importlib.util.find_spec(RECORDER_MODULE) is not None:
                group.start("recorder", node_command(RECORDER_MODULE, {
                    "out": str(out), "study": str(path), "parent_pid": me}))
            optimizer = group.start("optimizer", optimizer_command)
            monitor = RunMonitor(study, domain, network=args.network)
            code = _watch(optimizer, sims, group, sim_commands, restarts, monitor, total,
                          quiet=args.quiet or not sys.stdout.isatty())
    except KeyboardInterrupt:
        print("rot optimize: interrupted; stopping the graph", file=sys.stderr)
        optimizer_running = [p for p in group.running() if p.name == "optimizer"]
        group.stop(optimizer_running)  # first, so that it writes the partial summary
        code = EXIT_INTERRUPTED
    finally:
        group.close()
        if monitor is not None:
            monitor.close()
    summary = out / "summary.json"
    if code == 0:
        _print_result(summary)
    elif code != EXIT_INTERRUPTED:
        log = out / "logs" / "optimizer.log"
        print(f"rot optimize: error: the optimizer failed ({_last_error(log)}); see {log}",
              file=sys.stderr)
    if summary.is_file():
        print(f"rot optimize: summary in {summary}")
    return code


def _watch(optimizer, sims: dict, group, commands: dict, restarts: dict, monitor, total: int,
           *, quiet: bool) -> int:
    """Wait for the optimizer, restarting sim nodes that die; show progress. Returns its code."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
    )

    columns = [TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
               TextColumn("evaluations"), TimeElapsedColumn(), TextColumn("{task.fields[best]}")]
    last_generation = -1
    with Progress(*columns, disable=quiet, transient=False) as bar:
        task = bar.add_task("nominal", total=total, best="")
        while optimizer.returncode is None:
            for name, process in list(sims.items()):
                if process.returncode is not None and restarts.get(name, 0) < MAX_RESTARTS:
                    restarts[name] = restarts.get(name, 0) + 1
                    print(f"rot optimize: {name} exited with code {process.returncode}; "
                          f"restarting it", file=sys.stderr)
                    sims[name] = group.start(name, commands[name])
            progress = monitor.snapshot()
            best = (f"best Σf² {progress.best_aggregate:.3g} ({progress.best_design})"
                    if progress.best_aggregate is not None else "")
            front = f", front {progress.pareto_size}" if progress.generation >= 0 else ""
            bar.update(task, completed=progress.evaluations,
                       description=f"gen {max(progress.generation + 1, 0)}", best=best + front)
            if quiet and progress.generation > last_generation:
                last_generation = progress.generation
                print(f"rot optimize: generation {progress.generation} done, "
                      f"{progress.evaluations}/{total} evaluations{front} {best}".rstrip(),
                      flush=True)
            time.sleep(0.2)
        progress = monitor.snapshot()
        bar.update(task, completed=progress.evaluations)
    return optimizer.returncode


def _last_error(log: Path) -> str:
    try:
        lines = log.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        return "no log"
    errors = [line for line in lines if "ERROR" in line or "error:" in line]
    return (errors[-1] if errors else (lines[-1] if lines else "no output")).strip()[:300]


def _print_result(summary: Path) -> None:
    import json

    try:
        data = json.loads(summary.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return
    print(f"rot optimize: {data.get('evaluations')} evaluations in "
          f"{data.get('wall_time_s', 0.0):.1f} s, parallel efficiency "
          f"{data.get('parallel_efficiency', 0.0):.2f}, {len(data.get('pareto', []))} designs "
          f"on the Pareto front")
