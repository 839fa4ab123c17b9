"""``rot scenarios``: list the known scenarios and the objectives each yields."""

from __future__ import annotations

import argparse
import json
import sys

from rot_ros.scenario.loader import SCENARIOS_PATH_ENV, list_scenarios


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``scenarios`` subcommand."""
    parser = subparsers.add_parser(
        "scenarios",
        help="list the scenarios and their objectives",
        description="List every scenario file found (the shipped A-G and those in "
                    f"${SCENARIOS_PATH_ENV}) with its terrain and objectives.")
    parser.add_argument("--json", action="store_true", help="print a JSON list")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``rot scenarios``."""
    scenarios = list_scenarios()
    if args.json:
        json.dump([{"id": s.id, "name": s.name, "kind": str(s.kind), "terrain": str(s.terrain),
                    "soil": s.soil, "objectives": list(s.objectives), "file": s.source}
                   for s in scenarios], sys.stdout, indent=2)
        print()
        return 0
    for s in scenarios:
        terrain = f"{s.terrain} ({s.soil})" if s.soil else str(s.terrain)
        print(f"{s.id}  {s.name:<36} {terrain:<28} {', '.join(s.objectives)}")
    return 0
