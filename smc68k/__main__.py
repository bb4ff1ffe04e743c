"""``python3 -m smc68k``: the ``smc68k`` command line."""
from smc68k.tools.cli.entry import main

raise SystemExit(main())
