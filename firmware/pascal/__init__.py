"""The paper's firmware in Pascal, for a real Pascal compiler for the 68000.

The units (``*.pas``): ``board`` (the ports), one per block of firmware/step.py
(``sensors``, ``trajectory``, ``errors``, ``regressor``, ``switching``, ``law``,
``output``) and ``smc`` (the timer handler calling them in order), over a unit ``reals``
that is the REAL: ``ffp/reals.pas`` (Motorola FFP on the project's runtime) or
``single/reals.pas`` (Free Pascal's own ``single``).

- :mod:`.params`: the constants unit generated from the configuration, each REAL as the
  bits the traced law's format gives it;
- :mod:`.build`: the units compiled by Free Pascal (emulator.pascal.fpc) and linked with
  the board support package into an EPROM image (``smc68k pascal --build``), for
  ``smc68k run --image``;
- :mod:`.shapes`: one statement per procedure, for the clocks per statement shape.

Free Pascal is a modern compiler with its own choices (register use, temporaries in an A6
frame, the callee popping arguments), not the one-pass compiler of the early 1980s that
``--code pascal`` reconstructs; ``smc68k pascal --compare`` holds the two side by side.
"""
