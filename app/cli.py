"""The ``geodetics`` command line."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

__all__ = ["build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="geodetics",
        description=(
            "Incompressible test bodies and gyroscopes moving on a sphere "
            "(Kovalchuk, Golubowska & Rozko). Without a subcommand: start the viewer."
        ),
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    view = sub.add_parser("view", help="start the interactive web viewer (the default)")
    add_view_arguments(view)
    return parser


def add_view_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--host", default="127.0.0.1", help="interface to serve on (default 127.0.0.1; 0.0.0.0 opens it to the network)"
    )
    p.add_argument("--port", type=int, default=8080, help="port (default 8080; the next free one is taken if busy)")


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    if not argv or argv[0].startswith("--host") or argv[0].startswith("--port"):
        argv = ["view", *argv]
    args = parser.parse_args(argv)
    if args.command == "view":
        from .viewer import serve

        return serve(host=args.host, port=args.port)
    parser.print_help()
    return 2


if __name__ == "__main__":
    raise SystemExit(main())
