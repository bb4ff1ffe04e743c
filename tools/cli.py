"""The ``smc68k`` command line: the paper's sliding-mode controller on an emulated 8 MHz MC68000."""
from __future__ import annotations

import sys

from emulator.errors import ConfigError

__all__ = ["main", "version", "PASSTHROUGH", "PIPE_CLOSED", "pipe_closed"]


# commands with their own option parsers: (module, help)
PASSTHROUGH = {
    "calibrate": ("tools.calibrate", "measure the cost tables (lb1sf68, inline code, FFP call "
                                     "statements) on the instruction-level 68000 and write them "
                                     "to a user directory"),
    "verify-ffp": ("tools.verify_ffp", "run the FFP runtime on the instruction-level 68000 against "
                                       "its model: result and cycle mismatches"),
    "verify-step": ("tools.verify_step", "run the firmware step compiled to 68000 code on the "
                                         "instruction-level 68000 against the executor: codes, "
                                         "slot words, clocks"),
    "rom": ("tools.rom", "write the complete firmware as burnt into the EPROM: S-records, "
                         "ELF with symbols, the generated assembly"),
    "scale": ("tools.scale", "propose a fixed-point scaling from float64 range logs, check it in "
                             "a fixed run, write it as JSON"),
}


def version() -> str:
    """The installed package's version (pyproject.toml is its one source)."""
    from importlib.metadata import PackageNotFoundError, version as installed
    try:
        return installed("smc68k")
    except PackageNotFoundError:
        return "unknown (not installed: pip install -e .)"


def _parser():
    from tools import commands
    from tools.options import OneLineParser

    parser = OneLineParser(prog="smc68k", description=__doc__)
    parser.add_argument("--version", action="version", version=f"smc68k {version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for name, (help_text, add_args, _) in commands.COMMANDS.items():
        add_args(sub.add_parser(name, help=help_text, description=help_text))
    for name, (_, help_text) in PASSTHROUGH.items():
        sub.add_parser(name, help=help_text, add_help=False)
    return parser


def main(argv=None) -> int:
    import importlib

    from tools import commands
    from tools.options import for_the_command_line, join_negative_values

    argv = join_negative_values(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in PASSTHROUGH:
        try:
            return importlib.import_module(PASSTHROUGH[argv[0]][0]).main(argv[1:])
        except ConfigError as exc:        # one that the command's own parser let through
            sys.stderr.write(f"smc68k {argv[0]}: error: {for_the_command_line(exc)}\n")
            return 2
        except BrokenPipeError:
            return pipe_closed()
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command is None:
        # no command is a usage error (exit 2, like any other), but one that a person
        # mends with the list of commands: the whole help, on stderr
        parser.print_help(sys.stderr)
        return 2
    try:
        return commands.COMMANDS[args.command][2](args)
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
    import os
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    return PIPE_CLOSED


if __name__ == "__main__":
    raise SystemExit(main())
