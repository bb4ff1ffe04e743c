"""The command line: the ``smc68k`` entry (:mod:`.entry`), its table of subcommands
(:mod:`.commands`), and the options, paths and progress bars the commands share.

The package itself imports nothing, so a command's module can take the shared options
without importing the table of every command."""
