"""The paper's firmware in Pascal, compiled by a real Pascal compiler for the 68000.

- :mod:`.fpc`: Free Pascal 3.2.2 built as a 68000 cross compiler from Debian's packages
  (``smc68k pascal --setup``);
- :mod:`.params`: the constants unit generated from the configuration, each REAL as the
  bits the traced law's format gives it;
- :mod:`.build`: firmware/pascal's units compiled and linked with the board support
  package into an EPROM image (``smc68k pascal --build``), for ``smc68k run --image``;
- :mod:`.blocks`: the image's clocks per firmware block, measured in the closed loop.

Free Pascal is a modern compiler with its own choices (register allocation, temporaries
in an A6 frame, the callee popping arguments), not the one-pass compiler of the early
1980s that ``--code pascal`` reconstructs; the two are compared block by block by
``smc68k pascal --compare``.
"""
