"""``python3 -m smc68k``: the ``smc68k`` command line."""
from smc68k.tools.cli.entry import main

if __name__ == "__main__":          # not when a documentation tool imports the package's modules
    raise SystemExit(main())
