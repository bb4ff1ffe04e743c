"""The reference pages of the documentation site, generated from the code.

:func:`cli_page` prints every subcommand's ``--help`` as its parser gives it (the one
table of subcommands, tools.cli.commands); :func:`api_page` lists every public module
(one with ``__all__``) for mkdocstrings to render from its numpydoc docstrings.
"""
from __future__ import annotations

import re
from pathlib import Path

__all__ = ["cli_page", "public_modules", "api_page"]


def cli_page() -> str:
    """The command line's reference: ``smc68k --help`` and each subcommand's."""
    from smc68k.tools.cli.commands import COMMANDS
    from smc68k.tools.cli.entry import parser
    from smc68k.tools.cli.options import OneLineParser
    out = ["# Command line", "",
           "Generated from the parsers at each build of the site.", "",
           "```", parser().format_help().rstrip(), "```", ""]
    for name in sorted(COMMANDS):
        command = COMMANDS[name]
        sub = OneLineParser(prog=f"smc68k {name}", description=command.description or command.help)
        command.add_args(sub)
        out += [f"## smc68k {name}", "", "```", sub.format_help().rstrip(), "```", ""]
    return "\n".join(out)


def public_modules(root: Path, parts) -> list:
    """Dotted names (``smc68k.hostsim.simulate``) of the modules under ``parts`` that
    declare ``__all__``, in order."""
    names = []
    for part in parts:
        for path in sorted((root / part).rglob("*.py")):
            if "__all__" not in path.read_text(encoding="utf-8"):
                continue
            rel = path.relative_to(root).with_suffix("")
            dotted = ".".join(("smc68k",) + rel.parts)
            names.append(re.sub(r"\.__init__$", "", dotted))
    return names


def api_page(root: Path, parts) -> str:
    """The Python API's reference: one mkdocstrings block per public module."""
    out = ["# Python API", "", "Generated from the numpydoc docstrings at each build of the "
           "site: every module that declares `__all__`, by package.", ""]
    for name in public_modules(root, parts):
        out += [f"## `{name}`", "", f"::: {name}", "    options:", "      heading_level: 3",
                "      show_root_heading: false", ""]
    return "\n".join(out)
