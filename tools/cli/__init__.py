"""The command line: the ``smc68k`` entry, its table of subcommands, the options they share."""
from .entry import PIPE_CLOSED, main, pipe_closed, version

__all__ = ["main", "version", "PIPE_CLOSED", "pipe_closed"]
