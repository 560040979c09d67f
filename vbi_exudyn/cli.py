"""The ``vbi`` command line.

Each sub-command lives in its own module under :mod:`vbi_exudyn.commands`
and provides ``register(subparsers)``, which adds an ``argparse`` parser
whose ``func(args) -> int`` runs the command.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from .errors import VbiError

__all__ = ["main", "build_parser"]

# One module per topic; each adds its sub-commands.
_COMMAND_MODULES = (
    "vbi_exudyn.commands.run",
    "vbi_exudyn.commands.vehicle",
    "vbi_exudyn.commands.road",
    "vbi_exudyn.commands.study",
    "vbi_exudyn.commands.bridge",
    "vbi_exudyn.commands.cross",
    "vbi_exudyn.commands.ride",
    "vbi_exudyn.commands.rail",
    "vbi_exudyn.commands.train",
    "vbi_exudyn.commands.stability",
    "vbi_exudyn.commands.crosswind",
)


def build_parser() -> argparse.ArgumentParser:
    """Return the ``vbi`` argument parser with every sub-command registered."""
    parser = argparse.ArgumentParser(
        prog="vbi",
        description="Vehicle-bridge interaction on Exudyn (SI units throughout).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for mod in _COMMAND_MODULES:
        importlib.import_module(mod).register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``vbi`` command line; return the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except VbiError as exc:
        print(f"vbi {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"vbi {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
