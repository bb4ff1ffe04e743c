"""The ``smc68k`` command line: the paper's sliding-mode controller on an emulated 8 MHz MC68000."""
from __future__ import annotations

import os
import sys

from smc68k.emulator import jitcache
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.iss import toolchain
from smc68k.tools.cli import commands
from smc68k.tools.cli.options import OneLineParser, for_the_command_line, join_negative_values, summary

__all__ = ["main", "version", "parser", "PIPE_CLOSED", "pipe_closed"]


def version() -> str:
    """The installed package's version (pyproject.toml is its one source)."""
    from importlib.metadata import PackageNotFoundError, version as installed
    try:
        return installed("smc68k")
    except PackageNotFoundError:
        return "unknown (not installed: pip install -e .)"


def parser():
    """The ``smc68k`` parser with every subcommand's (the documentation's reference reads it)."""
    top = OneLineParser(prog="smc68k", description=summary(__doc__))
    top.add_argument("--version", action="version", version=f"smc68k {version()}")
    sub = top.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for name, command in commands.COMMANDS.items():
        command.add_args(sub.add_parser(name, help=command.help,
                                        description=command.description or command.help))
    return top


def main(argv=None) -> int:
    """Run one subcommand of ``smc68k`` (``argv`` without the program name; default the
    process's) and return its exit status."""
    argv = join_negative_values(sys.argv[1:] if argv is None else argv)
    command_line = parser()
    args = command_line.parse_args(argv)
    if args.command is None:
        # no command is a usage error (exit 2, like any other), but one that a person
        # mends with the list of commands: the whole help, on stderr
        command_line.print_help(sys.stderr)
        return 2
    command = commands.COMMANDS[args.command]
    try:
        needs = command.needs(args)
        reason = None if needs is None else toolchain.missing(**needs)
        if reason:
            sys.stderr.write(f"smc68k {args.command}: cannot run: {reason}\n")
            return 2
        jitcache.announce_compiling()      # a cold cache: say why the first run waits
        return command.run(args)
    except ConfigError as exc:
        sys.stderr.write(f"smc68k {args.command}: error: {for_the_command_line(exc)}\n")
        return 2
    except BrokenPipeError:
        return pipe_closed()


#: The exit status when the reader of the output went away (128 + SIGPIPE, as a shell's).
PIPE_CLOSED = 141


def pipe_closed() -> int:
    """The reader of stdout went away (``smc68k listing | head -1``): say nothing more and
    send what is still buffered nowhere, so that the interpreter's exit does not fail."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    return PIPE_CLOSED
