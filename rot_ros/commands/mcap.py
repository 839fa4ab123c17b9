"""``rot mcap``: look into a run's recording, or rebuild one a killed recorder left."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``mcap`` subcommand with its ``info`` and ``recover`` actions."""
    parser = subparsers.add_parser(
        "mcap", help="show or repair an MCAP recording (DIR/run.mcap of rot optimize)",
        description="Inspect a run's MCAP recording, or rebuild the summary and indexes of "
                    "one whose recorder was killed.")
    actions = parser.add_subparsers(dest="action", metavar="ACTION")
    actions.required = True
    info = actions.add_parser("info", help="topics, message counts, schemas and metadata",
                              description="Print the topics (type, messages, latched), the "
                                          "schemas and the metadata records of a recording.")
    info.add_argument("file", metavar="RUN.mcap")
    info.add_argument("--json", action="store_true", help="print JSON")
    info.set_defaults(func=run_info)
    recover = actions.add_parser(
        "recover", help="rebuild a recording whose recorder was killed",
        description="Copy every complete chunk of a truncated recording (a recorder killed "
                    "with SIGKILL) into a new file with summary and indexes.")
    recover.add_argument("file", metavar="IN.mcap")
    recover.add_argument("-o", "--output", metavar="OUT.mcap", required=True,
                         help="the rebuilt file")
    recover.set_defaults(func=run_recover)


def run_info(args: argparse.Namespace) -> int:
    """Run ``rot mcap info``."""
    from rot_ros.record.inspect import describe

    info = describe(Path(args.file))
    duration = (info.end_ns - info.start_ns) * 1e-9 if info.messages else 0.0
    if args.json:
        json.dump({"file": str(info.path), "profile": info.profile,
                   "size_bytes": info.size_bytes, "messages": info.messages,
                   "duration_s": duration, "chunks": info.chunks, "schemas": info.schemas,
                   "metadata": info.metadata,
                   "topics": [{"topic": t.topic, "type": t.type_name, "messages": t.messages,
                               "latched": t.latched, "publishers": t.publishers}
                              for t in info.topics]}, sys.stdout, indent=2)
        print()
        return 0
    print(f"{info.path}: profile {info.profile}, {info.size_bytes / 1e6:.2f} MB, "
          f"{info.messages} messages over {duration:.1f} s, {info.chunks} chunks, "
          f"{len(info.schemas)} schemas; metadata: {', '.join(info.metadata) or 'none'}")
    width = max((len(t.topic) for t in info.topics), default=0)
    for t in info.topics:
        print(f"  {t.topic:<{width}}  {t.type_name:<38} {t.messages:>8}"
              f"{'  latched' if t.latched else ''}")
    return 0


def run_recover(args: argparse.Namespace) -> int:
    """Run ``rot mcap recover``."""
    from rot_ros.record.recover import recover

    result = recover(Path(args.file), Path(args.output))
    how = f"stopped at: {result.truncated}" if result.truncated else "the file was complete"
    print(f"rot mcap recover: {result.messages} messages on {result.channels} channels from "
          f"{result.chunks} chunks into {args.output} ({how})")
    return 0
