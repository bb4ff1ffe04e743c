"""Instruction-level MC68000: assemble, run and time 68000 code (the ISS harness).

Used to calibrate and check the cost models; nothing in the executor depends on
it.  Needs machine68k (``pip install 'smc68k[iss]'``) and the m68k cross
binutils (``apt-get install binutils-m68k-linux-gnu gcc-m68k-linux-gnu``).

Harness API
-----------
::

    from smc68k.emulator.iss import toolchain, target

    reason = toolchain.missing()          # None, or why it cannot run + how to install
    img = toolchain.assemble(["ffp.s", ("glue.s", text)], base=0x1000)
    board = target.Board(img)             # 256 KiB RAM, stack at the top
    r = board.call("ffpadd", d=[x, y])    # or stack=[a, b] for C-style arguments
    r.d0, r.d, r.a, r.sr, r.ccr           # registers after the final RTS
    r.cycles                              # exact clocks (emulator.iss.timing), first
                                          #   instruction through RTS, caller's JSR excluded
    r.musashi_cycles, r.instructions      # Musashi's count of the same span; how many ran
    board.call(..., trace=True).trace     # ((pc, clocks), ...) per instruction

- ``toolchain.assemble(sources, base=0x1000, objects=(), defsyms=None, asflags=())``:
  ``sources`` are ``.s`` paths or ``(name, text)`` pairs; assembled with ``-m68000
  --register-prefix-optional`` (``d0`` and ``%d0`` both work; MIT or Motorola
  operand syntax), linked ``.text, .rodata, .data, .bss`` from ``base``.  Returns an
  ``Image`` (``base``, ``data``, ``symbols``, ``sizes``, ``address(name)``,
  ``disassembly``).  Errors: ``ToolchainError`` carrying the assembler/linker message.
- ``target.Board(image, ram_kib=256, strict=False, wait_states=0)``; ``call(target, d=(), a=(),
  stack=(), memory=None, trace=False, max_cycles=2_000_000)`` -> ``CallResult``.
  Each call reloads the image (fresh ``.data``/``.bss``), then stores ``memory``
  ({symbol or address: long}); D/A registers not given are 0, SR = 0x2700.
  ``stack[0]`` is at 4(SP) on entry.  Memory: ``r16/r32/w32/read/write``.
  A 68000 exception in the routine raises ``CPUFault``; an instruction the timing
  model does not know raises ``timing.UnknownInstruction``.  Musashi here has no
  address errors: ``strict=True`` traces data accesses and faults on odd word/long
  addresses (slower).
- ``wait_states=n``: every bus cycle takes ``n`` clocks more; ``r.reads``/``r.writes``
  are the call's bus cycles, so ``r.cycles`` = the 0-wait-state clocks + ``n * (reads + writes)``.
- ``timing.decode(read16, pc) -> Timed`` is the timing model on its own (clocks and the
  manual's bus cycles ``n(r/w)``: ``t.cost``, ``t.bus(state)``, ``t.clocks(state, wait_states)``);
  ``timing.divu_cycles/divs_cycles/mulu_cycles/muls_cycles`` the data-dependent rules.
- ``lb1sf68.image()`` builds GCC's soft-float routines rewritten for the 68000 plus
  our conversions and the call wrappers (see that module); ``lb1sf68.Runtime`` calls them.
"""
