"""Free Pascal as the board's Pascal compiler.

- :mod:`.fpc`: Free Pascal 3.2.2 built as a 68000 cross compiler from Debian's packages
  (``smc68k pascal --setup``), and ``glue.s``, what its program start-up would define for
  units linked with the board support package instead.

The paper's law in Pascal, and its build into an EPROM image, are firmware/pascal's.
"""
