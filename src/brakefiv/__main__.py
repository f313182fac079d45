"""Command dispatcher: ``python -m brakefiv <command> [options]``.

Commands are registered in :data:`COMMANDS` as ``name -> (module, help)``; the
module must provide ``main(argv, prog) -> int``. Adding a command is one line.
A named :class:`brakefiv.errors.BrakefivError` ends the command with exit status 2
and a one-line message ``error: <ErrorClass>: <message>`` on stderr.
"""

from __future__ import annotations

import importlib
import sys

from brakefiv.errors import BrakefivError

__all__ = ["COMMANDS", "usage", "main"]

COMMANDS: dict[str, tuple[str, str]] = {
    "identify": (
        "brakefiv.identify.cli",
        "identify a friction law (eq. (1) or a selected law) from a CSV file",
    ),
}


def usage() -> str:
    lines = ["usage: python -m brakefiv <command> [options]", "", "commands:"]
    lines += [f"  {name:<12} {help_}" for name, (_, help_) in COMMANDS.items()]
    lines += ["", "python -m brakefiv <command> --help shows the options of a command."]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        sys.stdout.write(usage())
        return 0 if argv else 2
    name, rest = argv[0], argv[1:]
    if name not in COMMANDS:
        sys.stderr.write(f"error: unknown command {name!r}\n\n" + usage())
        return 2
    module = importlib.import_module(COMMANDS[name][0])
    try:
        return int(module.main(rest, prog=f"python -m brakefiv {name}"))
    except BrakefivError as exc:
        sys.stderr.write(f"error: {type(exc).__name__}: {exc}\n")
        return 2


if __name__ == "__main__":
    sys.exit(main())
