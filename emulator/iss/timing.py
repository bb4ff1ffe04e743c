"""The project's own MC68000 instruction-timing model: clocks and bus cycles, ``n(r/w)``.

Source: the MC68000 user manual (Motorola, M68000UM, section 8 "Instruction
execution times"): Table 8-1 effective-address calculation times, 8-2/8-3
MOVE byte-word/long, 8-4 standard, 8-5 immediate, 8-6 single operand, 8-7
shift/rotate, 8-8 bit manipulation, 8-9 conditional, 8-10 JMP/JSR/LEA/PEA/
MOVEM, 8-11 multiprecision, 8-12 miscellaneous, 8-13 move peripheral, 8-14
exceptions.  Every entry is ``n(r/w)``: ``n`` clocks with zero wait states, of
which ``r`` bus read and ``w`` bus write cycles of 4 clocks each (the rest is
internal); ``n`` already includes the instruction's own prefetch.  The tables
below are transcribed in that notation (:class:`Cost`), so an instruction's clocks
and its bus cycles come from the same entries.  A board whose memory inserts ``k``
wait states adds ``k`` clocks to every bus cycle (:meth:`Timed.clocks`).

Data-dependent times (the manual gives only maxima for some; the bus cycles do
not depend on the data unless said so):

- ``MULU``: 38 + 2n, n = number of ones in the 16-bit source.
- ``MULS``: 38 + 2n, n = number of 10 or 01 bit pairs in the source word with a
  0 appended below bit 0.
- ``DIVU``/``DIVS``: Jorge Cwik's analysis of the 68000 divider (2005; the
  microcode restores or not per quotient bit, 2 clocks per microcycle):
  DIVU overflow (dividend high word >= divisor) 10, otherwise 76..136;
  DIVS 16/18 on overflow of the absolute values, otherwise 120..156
  (:func:`divu_cycles`, :func:`divs_cycles`).  Add the source EA time.  A zero
  divisor takes Table 8-14's divide-by-zero entry, 38(4/3) plus the EA.
- shifts and rotates by a register count: 6 + 2n (byte/word), 8 + 2n (long),
  n = count register mod 64.
- ``BCHG``/``BSET``/``BCLR`` on a data register: the manual's value is the
  maximum; bit numbers 0-15 take 2 clocks fewer (the upper word is left alone).
- ``Bcc``, ``DBcc``, ``Scc``: the condition is evaluated from the SR before the
  instruction; a not-taken ``Bcc.S`` makes one read fewer than a taken one, an
  expiring ``DBcc`` one more.

For a data-dependent instruction, :class:`Timed`'s ``cycles``/``reads``/``writes``
are the ``n(r/w)`` of its slowest execution; the state gives the actual one.

Errata of the manual's tables, taken as the part behaves:

- ``ANDI.L #imm,Dn`` is 16(3/0), not the 14(3/0) of Table 8-5 (a cross-check
  against a second cycle-exact 68000 emulator and the hardware it was measured on).
- ``ADDQ.W #,An`` takes 8 clocks like ``SUBQ.W #,An`` (Table 8-5 prints 4(1/0)*).
- Misprinted bus counts whose structure the rest of the table fixes: ``RTR``
  20(5/0) (printed 20(2/0); it pops a word and a long and refills the prefetch,
  as ``RTE`` 20(5/0) does), ``MOVEM.L`` (An)+ to registers 12+8n(3+2n/0) (printed
  (3+n/0)), ``MOVEM.W`` d16(PC) to registers 16+4n(4+n/0) (printed (4n/0)), and
  ``MOVE.L`` d16(PC),abs.L 32(6/2) (printed 32(5/2); every other d16(PC) entry
  equals d16(An)'s).

:func:`decode` reads an instruction at ``pc`` and returns its :class:`Timed`:
a fixed ``n(r/w)``, or a function of the machine state before the instruction.
An encoding the model does not know (68010+ forms such as ``bsr.l``,
full-format extension words, line-A/F, ``TAS``, illegal mode combinations it
checks) raises :class:`UnknownInstruction`; it never guesses.  :data:`EXCEPTIONS`
is Table 8-14, for the models of exception entry (the timer interrupt).
"""

from __future__ import annotations

import dataclasses
import re
from typing import Callable, Protocol

from smc68k.emulator.formats import clocks68k

__all__ = ["Timed", "Cost", "State", "UnknownInstruction", "decode", "divu_cycles",
           "divs_cycles", "mulu_cycles", "muls_cycles", "condition", "EA_NAMES", "EXCEPTIONS",
           "INTERRUPT"]


class UnknownInstruction(ValueError):
    """The timing model has no entry for this encoding (message names the word and address)."""


class State(Protocol):
    """Machine state before an instruction, as the data-dependent rules need it."""

    def reg(self, n: int) -> int: ...   # 0..7 = D0..D7, 8..15 = A0..A7 (32-bit unsigned)
    def sr(self) -> int: ...
    def r16(self, addr: int) -> int: ...


_NRW = re.compile(r"^(\d+)\((\d+)/(\d+)\)$")


@dataclasses.dataclass(frozen=True)
class Cost:
    """A table entry ``n(r/w)``: ``clocks`` with no wait states, bus ``reads`` and ``writes``.

    Entries add (an instruction's base entry plus its EA calculation time), and
    ``Cost.parse("18(3/1)")`` reads the manual's notation.
    """

    clocks: int
    reads: int
    writes: int

    def __add__(self, other: "Cost") -> "Cost":
        return Cost(self.clocks + other.clocks, self.reads + other.reads,
                    self.writes + other.writes)

    def __str__(self) -> str:
        return f"{self.clocks}({self.reads}/{self.writes})"

    @property
    def bus(self) -> tuple[int, int]:
        """(reads, writes)."""
        return self.reads, self.writes

    @classmethod
    def parse(cls, text: str) -> "Cost":
        """``"n(r/w)"`` -> Cost; ValueError on anything else."""
        m = _NRW.match(text.strip())
        if m is None:
            raise ValueError(f"not an n(r/w) entry: {text!r}")
        return cls(int(m.group(1)), int(m.group(2)), int(m.group(3)))


def _c(text: str) -> Cost:
    return Cost.parse(text)


def _internal(clocks: int) -> Cost:
    """Clocks without a bus cycle (the data-dependent parts, the manual's footnoted +2)."""
    return Cost(clocks, 0, 0)


_NONE = _internal(0)


@dataclasses.dataclass(frozen=True)
class Timed:
    """One decoded instruction: generic ``name`` (e.g. ``ADD.L Dn,Dn``), ``length`` in bytes,
    its clocks ``cycles`` and bus cycles ``reads``/``writes`` (the manual's ``n(r/w)``).

    If ``dynamic`` is not None the clocks of an execution are ``dynamic(state)`` (and
    ``cycles`` is the slowest); if ``bus_dynamic`` is not None its bus cycles are
    ``bus_dynamic(state)`` = (reads, writes).
    """

    name: str
    length: int
    cycles: int
    reads: int
    writes: int
    dynamic: Callable[[State], int] | None = None
    bus_dynamic: Callable[[State], tuple[int, int]] | None = None

    @property
    def cost(self) -> Cost:
        """The slowest execution's ``n(r/w)``."""
        return Cost(self.cycles, self.reads, self.writes)

    def _need(self, state):
        if state is None:
            raise ValueError(f"{self.name}: data-dependent timing needs the machine state")

    def bus(self, state: State | None = None) -> tuple[int, int]:
        """(reads, writes) of this execution (``state`` before the instruction, if dynamic)."""
        if self.bus_dynamic is None:
            return self.reads, self.writes
        self._need(state)
        return self.bus_dynamic(state)

    def clocks(self, state: State | None = None, wait_states: int = 0) -> int:
        """Clock count of this execution (``state`` before the instruction, if dynamic),
        with ``wait_states`` extra clocks on every bus cycle."""
        if self.dynamic is None:
            c = self.cycles
        else:
            self._need(state)
            c = self.dynamic(state)
        if wait_states:
            r, w = self.bus(state)
            c += wait_states * (r + w)
        return c


# --- exception processing (Table 8-14; "+": add the EA calculation time) -------------------
EXCEPTIONS = {name: _c(nrw) for name, nrw in (
    ("address error", "50(4/7)"), ("bus error", "50(4/7)"), ("CHK instruction", "40(4/3)"),
    ("divide by zero", "38(4/3)"), ("illegal instruction", "34(4/3)"),
    ("interrupt", "44(5/3)"), ("privilege violation", "34(4/3)"), ("RESET", "40(6/0)"),
    ("trace", "34(4/3)"), ("TRAP instruction", "34(4/3)"), ("TRAPV instruction", "34(5/3)"))}
# an autovectored or vectored interrupt, the acknowledge cycle taken as 4 clocks (one read)
INTERRUPT = EXCEPTIONS["interrupt"]


# --- effective addresses (Table 8-1) -------------------------------------------------------
DN, AN, IND, POSTINC, PREDEC, D16, D8X, ABSW, ABSL, D16PC, D8PCX, IMM = range(12)
EA_NAMES = ("Dn", "An", "(An)", "(An)+", "-(An)", "d16(An)", "d8(An,Xn)", "abs.W", "abs.L",
            "d16(PC)", "d8(PC,Xn)", "#imm")


def _row(text: str) -> tuple[Cost, ...]:
    return tuple(_c(t) for t in text.split())


# Dn, An, (An), (An)+, -(An), d16(An), d8(An,Xn), abs.W, abs.L, d16(PC), d8(PC,Xn), #imm
_EA_BW = _row("0(0/0) 0(0/0) 4(1/0) 4(1/0)  6(1/0)  8(2/0) 10(2/0)  8(2/0) 12(3/0)  8(2/0) 10(2/0) "
              "4(1/0)")
_EA_L = _row("0(0/0) 0(0/0) 8(2/0) 8(2/0) 10(2/0) 12(3/0) 14(3/0) 12(3/0) 16(4/0) 12(3/0) 14(3/0) "
             "8(2/0)")
_EXT = (0, 0, 0, 0, 0, 1, 1, 1, 2, 1, 1, -1)   # extension words (imm: by size)
MEMORY_ALTERABLE = frozenset((IND, POSTINC, PREDEC, D16, D8X, ABSW, ABSL))
DATA_ALTERABLE = MEMORY_ALTERABLE | {DN}
CONTROL = frozenset((IND, D16, D8X, ABSW, ABSL, D16PC, D8PCX))


def _by_ea(modes, text: str) -> dict[int, Cost]:
    return dict(zip(modes, _row(text)))


# MOVE (Tables 8-2, 8-3): 4(1/0) + the source's Table 8-1 time + the destination's part
# below (the tables' Dn-source row less 4(1/0): the write, and the destination's extension
# words; -(An) as a destination costs no more than (An)).
_MOVE_DSTS = (DN, AN, IND, POSTINC, PREDEC, D16, D8X, ABSW, ABSL)
_MOVE_BASE = _c("4(1/0)")
_MOVE_DST_BW = _by_ea(_MOVE_DSTS,
                     "0(0/0) 0(0/0) 4(0/1) 4(0/1) 4(0/1)  8(1/1) 10(1/1)  8(1/1) 12(2/1)")
_MOVE_DST_L = _by_ea(_MOVE_DSTS,
                    "0(0/0) 0(0/0) 8(0/2) 8(0/2) 8(0/2) 12(1/2) 14(1/2) 12(1/2) 16(2/2)")

# Table 8-10 by EA; MOVEM is a base entry plus one per register (word 4(1/0) or 4(0/1),
# long 8(2/0) or 8(0/2)).
_CTL = (IND, D16, D8X, ABSW, ABSL, D16PC, D8PCX)
#                     (An)     d16(An)  d8(An,Xn) abs.W   abs.L    d16(PC)  d8(PC,Xn)
_JMP = _by_ea(_CTL, " 8(2/0)  10(2/0)  14(3/0)   10(2/0) 12(3/0)  10(2/0)  14(3/0)")
_JSR = _by_ea(_CTL, "16(2/2)  18(2/2)  22(2/2)   18(2/2) 20(3/2)  18(2/2)  22(2/2)")
_LEA = _by_ea(_CTL, " 4(1/0)   8(2/0)  12(2/0)    8(2/0) 12(3/0)   8(2/0)  12(2/0)")
_PEA = _by_ea(_CTL, "12(1/2)  16(2/2)  20(2/2)   16(2/2) 20(3/2)  16(2/2)  20(2/2)")
_MOVEM_M2R = _by_ea((IND, POSTINC, D16, D8X, ABSW, ABSL, D16PC, D8PCX),
                    "12(3/0) 12(3/0) 16(4/0) 18(4/0) 16(4/0) 20(5/0) 16(4/0) 18(4/0)")
_MOVEM_R2M = _by_ea((IND, PREDEC, D16, D8X, ABSW, ABSL),
                    "8(2/0) 8(2/0) 12(3/0) 14(3/0) 12(3/0) 16(4/0)")
_MOVEM_PER_REG = {(True, False): _c("4(1/0)"), (True, True): _c("8(2/0)"),
                  (False, False): _c("4(0/1)"), (False, True): _c("8(0/2)")}

# Table 8-8: (dynamic Dn, dynamic memory, static Dn, static memory); memory: + byte EA time.
_BIT = {"BTST": _row("6(1/0) 4(1/0) 10(2/0) 8(2/0)"),
        "BCHG": _row("8(1/0) 8(1/1) 12(2/0) 12(2/1)"),
        "BCLR": _row("10(1/0) 8(1/1) 14(2/0) 12(2/1)"),
        "BSET": _row("8(1/0) 8(1/1) 12(2/0) 12(2/1)")}

# Table 8-12 / 8-13 / 8-14 entries of the instructions with no operand EA
_FIXED = {0x4E70: ("RESET", 2, "132(1/0)"), 0x4E71: ("NOP", 2, "4(1/0)"),
          0x4E72: ("STOP #", 4, "4(0/0)"), 0x4E73: ("RTE", 2, "20(5/0)"),
          0x4E75: ("RTS", 2, "16(4/0)"), 0x4E76: ("TRAPV", 2, "4(1/0)"),
          0x4E77: ("RTR", 2, "20(5/0)")}

_SIZES = ("B", "W", "L")
_CC = ("T", "F", "HI", "LS", "CC", "CS", "NE", "EQ", "VC", "VS", "PL", "MI", "GE", "LT", "GT", "LE")


def condition(cc: int, sr: int) -> bool:
    """Condition ``cc`` (0 T ... 15 LE) evaluated on the CCR bits of ``sr``."""
    c, v, z, n = sr & 1, (sr >> 1) & 1, (sr >> 2) & 1, (sr >> 3) & 1
    if cc < 2:
        return cc == 0
    if cc < 4:
        r = not (c or z)
    elif cc < 6:
        r = not c
    elif cc < 8:
        r = not z
    elif cc < 10:
        r = not v
    elif cc < 12:
        r = not n
    elif cc < 14:
        r = n == v
    else:
        r = (n == v) and not z
    return r if cc % 2 == 0 else not r


# --- data-dependent arithmetic ----------------------------------------------------------
def mulu_cycles(src: int) -> int:
    """MULU.W: 38 + 2 * (ones in the 16-bit source) (emulator.formats.clocks68k)."""
    return int(clocks68k.mulu(src))


def muls_cycles(src: int) -> int:
    """MULS.W: 38 + 2 * (10/01 pairs in the source word with a 0 appended below bit 0)."""
    return int(clocks68k.muls(src))


def divu_cycles(dividend: int, divisor: int) -> int:
    """DIVU.W clocks (register source) after Cwik's analysis of the 68000 divider:
    10 on overflow, else 76..136; a zero divisor traps (38) (emulator.formats.clocks68k)."""
    return int(clocks68k.divu(dividend, divisor))


def divs_cycles(dividend: int, divisor: int) -> int:
    """DIVS.W clocks (register source) after Cwik's analysis of the 68000 divider:
    16 or 18 on overflow, else 120..156; a zero divisor traps (38)
    (emulator.formats.clocks68k)."""
    return int(clocks68k.divs(dividend, divisor))


# --- decoding helpers ---------------------------------------------------------------------
def _ea(mode: int, reg: int) -> int:
    if mode < 7:
        return mode
    if reg <= 4:
        return 7 + reg
    return -1


def _ext_bytes(ea: int, size: int) -> int:
    if ea == IMM:
        return 4 if size == 2 else 2
    return 2 * _EXT[ea]


def _eat(ea: int, size: int) -> Cost:
    return _EA_L[ea] if size == 2 else _EA_BW[ea]


def _operand_reader(ea: int, reg: int, ext_pc: int, read16) -> Callable[[State], int]:
    """A function giving the 16-bit source operand of MULx/DIVx at this EA (state before)."""
    if ea == DN:
        return lambda s: s.reg(reg) & 0xFFFF
    if ea == AN:
        return lambda s: s.reg(8 + reg) & 0xFFFF
    if ea == IMM:
        v = read16(ext_pc)
        return lambda s: v
    if ea in (IND, POSTINC):
        return lambda s: s.r16(s.reg(8 + reg))
    if ea == PREDEC:
        return lambda s: s.r16((s.reg(8 + reg) - 2) & 0xFFFFFFFF)
    if ea in (D16, D16PC):
        d = read16(ext_pc)
        d -= (d & 0x8000) << 1
        if ea == D16:
            return lambda s: s.r16((s.reg(8 + reg) + d) & 0xFFFFFFFF)
        addr = (ext_pc + d) & 0xFFFFFFFF
        return lambda s: s.r16(addr)
    if ea in (D8X, D8PCX):
        w = read16(ext_pc)
        if w & 0x0700:
            raise UnknownInstruction(f"full-format extension word {w:#06x} at {ext_pc:#x}")
        disp = (w & 0xFF) - ((w & 0x80) << 1)
        xn, xlong = (w >> 12) & 15, w & 0x0800

        def index(s):
            x = s.reg(xn)
            if not xlong:
                x = (x & 0xFFFF) - ((x & 0x8000) << 1)
            return x
        if ea == D8X:
            return lambda s: s.r16((s.reg(8 + reg) + disp + index(s)) & 0xFFFFFFFF)
        return lambda s: s.r16((ext_pc + disp + index(s)) & 0xFFFFFFFF)
    if ea == ABSW:
        a = read16(ext_pc)
        a = (a - ((a & 0x8000) << 1)) & 0xFFFFFFFF
        return lambda s: s.r16(a)
    if ea == ABSL:
        a = (read16(ext_pc) << 16) | read16(ext_pc + 2)
        return lambda s: s.r16(a)
    raise UnknownInstruction(f"bad source EA {ea}")


def _check_ext(ea: int, ext_pc: int, read16) -> None:
    """Indexed modes on the 68000 take brief extension words only (bits 10-8 zero)."""
    if ea in (D8X, D8PCX):
        w = read16(ext_pc)
        if w & 0x0700:
            raise UnknownInstruction(f"68020 full-format extension word {w:#06x} at {ext_pc:#x} "
                                     f"(the 68000 has only brief d8(An,Xn) extensions)")


class _Decoder:
    def __init__(self, read16, pc):
        self.r = read16
        self.pc = pc
        self.op = read16(pc)

    def fail(self, why: str = "") -> UnknownInstruction:
        return UnknownInstruction(f"opcode {self.op:#06x} at {self.pc:#x}: not a 68000 instruction "
                                  f"the timing model knows{': ' + why if why else ''}")

    def ea_src(self, size, allowed=None, at=2):
        """EA in bits 5-0 as a source: (ea index, extension bytes)."""
        ea = _ea((self.op >> 3) & 7, self.op & 7)
        if ea < 0 or (allowed is not None and ea not in allowed):
            raise self.fail("addressing mode")
        if ea == AN and size == 0:
            raise self.fail("byte access to An")
        _check_ext(ea, self.pc + at, self.r)
        return ea, _ext_bytes(ea, size)

    # each family returns Timed
    def decode(self) -> Timed:
        top = self.op >> 12
        return _FAMILIES[top](self)


def _t(name: str, length: int, cost: Cost, dyn=None, bus_dyn=None) -> Timed:
    return Timed(name, length, cost.clocks, cost.reads, cost.writes, dyn, bus_dyn)


def _t_outcomes(name: str, length: int, select: Callable[[State], Cost],
                outcomes: tuple[Cost, ...]) -> Timed:
    """An instruction whose ``n(r/w)`` is one of ``outcomes``, chosen by ``select(state)``."""
    worst = max(outcomes, key=lambda c: (c.clocks, c.reads + c.writes))
    return _t(name, length, worst, lambda s: select(s).clocks, lambda s: select(s).bus)


# Table 8-5 by kind (ORI ANDI SUBI ADDI - EORI CMPI): (b/w Dn, long Dn, b/w M, long M)
_IMMEDIATE = {0: _row("8(2/0) 16(3/0) 12(2/1) 20(3/2)"),
              # ANDI.L #,Dn: Table 8-5 says 14(3/0), a known erratum; the part takes
              # 16(3/0) like ORI.L and EORI.L (only CMPI.L, which writes nothing back, 14)
              1: _row("8(2/0) 16(3/0) 12(2/1) 20(3/2)"),
              2: _row("8(2/0) 16(3/0) 12(2/1) 20(3/2)"),
              3: _row("8(2/0) 16(3/0) 12(2/1) 20(3/2)"),
              5: _row("8(2/0) 16(3/0) 12(2/1) 20(3/2)"),
              6: _row("8(2/0) 14(3/0) 8(2/0) 12(3/0)")}    # CMPI writes nothing back


def _fam0(D: _Decoder) -> Timed:
    op = D.op
    if op & 0x0100:
        if (op >> 3) & 7 == 1:  # MOVEP (Table 8-13), bit 7: register to memory
            size = "L" if op & 0x40 else "W"
            to_mem = bool(op & 0x80)
            cost = {("W", True): "16(2/2)", ("W", False): "16(4/0)",
                    ("L", True): "24(2/4)", ("L", False): "24(6/0)"}[size, to_mem]
            return _t(f"MOVEP.{size}", 4, _c(cost))
        return _bitop(D, dynamic=True)
    kind = (op >> 9) & 7
    if kind == 4:
        return _bitop(D, dynamic=False)
    if kind == 7:
        raise D.fail()
    size = (op >> 6) & 3
    name = ("ORI", "ANDI", "SUBI", "ADDI", None, "EORI", "CMPI")[kind]
    if name is None:
        raise D.fail()
    if op & 0x3F == 0x3C and kind in (0, 1, 5) and size in (0, 1):
        return _t(f"{name} to {'CCR' if size == 0 else 'SR'}", 4, _c("20(3/0)"))
    if size == 3:
        raise D.fail()
    imm = 4 if size == 2 else 2
    ea, ext = D.ea_src(size, DATA_ALTERABLE, at=2 + imm)
    length = 2 + imm + ext
    sz = _SIZES[size]
    long = size == 2
    reg_bw, reg_l, mem_bw, mem_l = _IMMEDIATE[kind]
    if ea == DN:
        return _t(f"{name}.{sz} #,Dn", length, reg_l if long else reg_bw)
    return _t(f"{name}.{sz} #,{EA_NAMES[ea]}", length,
              (mem_l if long else mem_bw) + _eat(ea, size))


def _bitop(D: _Decoder, dynamic: bool) -> Timed:
    op = D.op
    kind = (op >> 6) & 3
    name = ("BTST", "BCHG", "BCLR", "BSET")[kind]
    at = 2 if dynamic else 4
    ea = _ea((op >> 3) & 7, op & 7)
    ok = (DATA_ALTERABLE | ({D16PC, D8PCX, IMM} if kind == 0 and dynamic else set())
          | ({D16PC, D8PCX} if kind == 0 else set()))
    if ea < 0 or ea not in ok:
        raise D.fail("addressing mode")
    _check_ext(ea, D.pc + at, D.r)
    length = at + _ext_bytes(ea, 0)
    src = "Dn" if dynamic else "#"
    dyn_reg, dyn_mem, static_reg, static_mem = _BIT[name]
    if ea == DN:
        # Long on a register; BCHG/BSET/BCLR: the manual's maximum for bits 16-31,
        # 2 clocks less for bits 0-15 (same bus cycles).
        top = dyn_reg if dynamic else static_reg
        if kind == 0:
            return _t(f"{name} {src},Dn", length, top)
        if dynamic:
            sreg = (op >> 9) & 7
            return _t(f"{name} Dn,Dn", length, top,
                      lambda s, sreg=sreg, c=top.clocks: c - (2 if (s.reg(sreg) & 31) < 16 else 0))
        bit = D.r(D.pc + 2) & 31
        return _t(f"{name} #,Dn", length, top + _internal(-2 if bit < 16 else 0))
    return _t(f"{name} {src},{EA_NAMES[ea]}", length,
              (dyn_mem if dynamic else static_mem) + _EA_BW[ea])


def _move(D: _Decoder) -> Timed:
    op = D.op
    size = {1: 0, 3: 1, 2: 2}[op >> 12]
    src, sext = D.ea_src(size)
    dst = _ea((op >> 6) & 7, (op >> 9) & 7)
    if dst not in _MOVE_DST_BW or (dst == AN and size == 0):
        raise D.fail("MOVE destination")
    _check_ext(dst, D.pc + 2 + sext, D.r)
    length = 2 + sext + _ext_bytes(dst, size)
    sz = _SIZES[size]
    cost = _MOVE_BASE + _eat(src, size) + (_MOVE_DST_L if size == 2 else _MOVE_DST_BW)[dst]
    name = "MOVEA" if dst == AN else "MOVE"
    return _t(f"{name}.{sz} {EA_NAMES[src]},{EA_NAMES[dst]}", length, cost)


def _fam4(D: _Decoder) -> Timed:
    op = D.op
    if op & 0x0100:
        if (op >> 6) & 7 == 7:  # LEA
            ea, ext = D.ea_src(2, CONTROL)
            return _t(f"LEA {EA_NAMES[ea]},An", 2 + ext, _LEA[ea])
        if (op >> 6) & 7 == 6:  # CHK (no trap)
            ea, ext = D.ea_src(1, DATA_ALTERABLE | {D16PC, D8PCX, IMM})
            return _t(f"CHK {EA_NAMES[ea]},Dn", 2 + ext, _c("10(1/0)") + _EA_BW[ea])
        raise D.fail()
    sub = (op >> 8) & 0xF
    size = (op >> 6) & 3
    if sub in (0, 2, 4, 6) and size < 3:  # NEGX CLR NEG NOT (Table 8-6)
        name = {0: "NEGX", 2: "CLR", 4: "NEG", 6: "NOT"}[sub]
        ea, ext = D.ea_src(size, DATA_ALTERABLE)
        long = size == 2
        if ea == DN:
            cost = _c("6(1/0)" if long else "4(1/0)")
        else:
            cost = _c("12(1/2)" if long else "8(1/1)") + _eat(ea, size)
        return _t(f"{name}.{_SIZES[size]} {EA_NAMES[ea]}", 2 + ext, cost)
    if sub == 0 and size == 3:  # MOVE from SR
        ea, ext = D.ea_src(1, DATA_ALTERABLE)
        cost = _c("6(1/0)") if ea == DN else _c("8(1/1)") + _EA_BW[ea]
        return _t(f"MOVE SR,{EA_NAMES[ea]}", 2 + ext, cost)
    if sub in (4, 6) and size == 3:  # MOVE to CCR / SR
        ea, ext = D.ea_src(1, DATA_ALTERABLE | {D16PC, D8PCX, IMM})
        to = "CCR" if sub == 4 else "SR"
        return _t(f"MOVE {EA_NAMES[ea]},{to}", 2 + ext,
                  _c("12(1/0)" if to == "CCR" else "12(2/0)") + _EA_BW[ea])
    if sub == 8:
        mode = (op >> 3) & 7
        if size == 0:  # NBCD
            ea, ext = D.ea_src(0, DATA_ALTERABLE)
            cost = _c("6(1/0)") if ea == DN else _c("8(1/1)") + _EA_BW[ea]
            return _t(f"NBCD {EA_NAMES[ea]}", 2 + ext, cost)
        if size == 1:
            if mode == 0:
                return _t("SWAP Dn", 2, _c("4(1/0)"))
            ea, ext = D.ea_src(2, CONTROL)
            return _t(f"PEA {EA_NAMES[ea]}", 2 + ext, _PEA[ea])
        if mode == 0:
            return _t(f"EXT.{'W' if size == 2 else 'L'} Dn", 2, _c("4(1/0)"))
        return _movem(D, to_regs=False)
    if sub == 0xA:
        if op == 0x4AFC:
            raise D.fail("ILLEGAL")
        if size == 3:
            raise D.fail("TAS (timing not modelled)")
        ea, ext = D.ea_src(size, DATA_ALTERABLE)
        return _t(f"TST.{_SIZES[size]} {EA_NAMES[ea]}", 2 + ext, _c("4(1/0)") + _eat(ea, size))
    if sub == 0xC and size >= 2:
        return _movem(D, to_regs=True)
    if sub == 0xE:
        if 0x4E40 <= op <= 0x4E4F:
            return _t("TRAP #", 2, EXCEPTIONS["TRAP instruction"])
        if 0x4E50 <= op <= 0x4E57:
            return _t("LINK An,#", 4, _c("16(2/2)"))
        if 0x4E58 <= op <= 0x4E5F:
            return _t("UNLK An", 2, _c("12(3/0)"))
        if 0x4E60 <= op <= 0x4E6F:
            return _t("MOVE USP", 2, _c("4(1/0)"))
        if op in _FIXED:
            name, length, cost = _FIXED[op]
            return _t(name, length, _c(cost))
        if size in (2, 3):
            ea, ext = D.ea_src(2, CONTROL)
            if size == 2:
                return _t(f"JSR {EA_NAMES[ea]}", 2 + ext, _JSR[ea])
            return _t(f"JMP {EA_NAMES[ea]}", 2 + ext, _JMP[ea])
    raise D.fail()


def _movem(D: _Decoder, to_regs: bool) -> Timed:
    op = D.op
    long = bool(op & 0x40)
    mask = D.r(D.pc + 2)
    n = bin(mask).count("1")
    table = _MOVEM_M2R if to_regs else _MOVEM_R2M
    ea = _ea((op >> 3) & 7, op & 7)
    if ea not in table:
        raise D.fail("MOVEM addressing mode")
    _check_ext(ea, D.pc + 4, D.r)
    per = _MOVEM_PER_REG[to_regs, long]
    cost = table[ea] + Cost(n * per.clocks, n * per.reads, n * per.writes)
    where = f"{EA_NAMES[ea]},regs" if to_regs else f"regs,{EA_NAMES[ea]}"
    return _t(f"MOVEM.{'L' if long else 'W'} {where}", 4 + 2 * _EXT[ea], cost)


# Table 8-9
_DB_TRUE, _DB_LOOP, _DB_EXPIRED = _row("12(2/0) 10(2/0) 14(3/0)")
_B_TAKEN, _B_NOT_S, _B_NOT_W = _row("10(2/0) 8(1/0) 12(2/0)")


def _fam5(D: _Decoder) -> Timed:
    op = D.op
    size = (op >> 6) & 3
    if size == 3:
        cc = (op >> 8) & 15
        if (op >> 3) & 7 == 1:  # DBcc
            reg = op & 7

            def dbcc(s, cc=cc, reg=reg):
                if condition(cc, s.sr()):
                    return _DB_TRUE
                return _DB_EXPIRED if s.reg(reg) & 0xFFFF == 0 else _DB_LOOP
            return _t_outcomes(f"DB{_CC[cc]}", 4, dbcc, (_DB_TRUE, _DB_LOOP, _DB_EXPIRED))
        ea, ext = D.ea_src(0, DATA_ALTERABLE)
        if ea == DN:  # Table 8-6: false 4(1/0), true 6(1/0)
            return _t(f"S{_CC[cc]} Dn", 2, _c("6(1/0)"),
                      lambda s, cc=cc: 6 if condition(cc, s.sr()) else 4)
        return _t(f"S{_CC[cc]} {EA_NAMES[ea]}", 2 + ext, _c("8(1/1)") + _EA_BW[ea])
    name = "SUBQ" if op & 0x100 else "ADDQ"
    ea, ext = D.ea_src(size, DATA_ALTERABLE | {AN})
    long = size == 2
    if ea == DN:
        cost = _c("8(1/0)" if long else "4(1/0)")
    elif ea == AN:
        cost = _c("8(1/0)")   # both sizes (Table 8-5 prints 4 for ADDQ.W, see the errata)
    else:
        cost = _c("12(1/2)" if long else "8(1/1)") + _eat(ea, size)
    return _t(f"{name}.{_SIZES[size]} #,{EA_NAMES[ea]}", 2 + ext, cost)


def _fam6(D: _Decoder) -> Timed:
    op = D.op
    cc = (op >> 8) & 15
    disp = op & 0xFF
    if disp == 0xFF:
        raise D.fail("32-bit branch displacement (68020+ B{cc}.L)".format(cc=_CC[cc]))
    length = 4 if disp == 0 else 2
    w = "W" if disp == 0 else "B"
    if cc == 0:
        return _t(f"BRA.{w}", length, _B_TAKEN)
    if cc == 1:
        return _t(f"BSR.{w}", length, _c("18(2/2)"))
    not_taken = _B_NOT_W if disp == 0 else _B_NOT_S
    return _t_outcomes(f"B{_CC[cc]}.{w}", length,
                       lambda s, cc=cc, nt=not_taken: _B_TAKEN if condition(cc, s.sr()) else nt,
                       (_B_TAKEN, not_taken))


def _fam7(D: _Decoder) -> Timed:
    if D.op & 0x100:
        raise D.fail()
    return _t("MOVEQ #,Dn", 2, _c("4(1/0)"))


# Table 8-4: the base time of 6 for a long <ea>,Dn/An is 8 with a register or immediate source
_REG_OR_IMM_LONG = _internal(2)


def _arith(D: _Decoder, name: str) -> Timed:
    """OR, SUB, CMP/EOR, AND, ADD families with the generic <ea>,Dn / Dn,<ea> forms."""
    op = D.op
    opmode = (op >> 6) & 7
    size = opmode & 3
    to_mem = bool(opmode & 4)
    sz = _SIZES[size]
    long = size == 2
    if name == "CMP" and to_mem:  # EOR
        ea, ext = D.ea_src(size, DATA_ALTERABLE)
        if ea == DN:
            return _t(f"EOR.{sz} Dn,Dn", 2, _c("8(1/0)" if long else "4(1/0)"))
        return _t(f"EOR.{sz} Dn,{EA_NAMES[ea]}", 2 + ext,
                  _c("12(1/2)" if long else "8(1/1)") + _eat(ea, size))
    if to_mem:
        ea, ext = D.ea_src(size, MEMORY_ALTERABLE)
        return _t(f"{name}.{sz} Dn,{EA_NAMES[ea]}", 2 + ext,
                  _c("12(1/2)" if long else "8(1/1)") + _eat(ea, size))
    allowed = None if name in ("ADD", "SUB", "CMP") else (DATA_ALTERABLE | {D16PC, D8PCX, IMM})
    ea, ext = D.ea_src(size, allowed)
    if name == "CMP":
        cost = _c("6(1/0)" if long else "4(1/0)") + _eat(ea, size)
    elif long:
        cost = (_c("6(1/0)") + _EA_L[ea]
                + (_REG_OR_IMM_LONG if ea in (DN, AN, IMM) else _NONE))
    else:
        cost = _c("4(1/0)") + _EA_BW[ea]
    return _t(f"{name}.{sz} {EA_NAMES[ea]},Dn", 2 + ext, cost)


def _addr_arith(D: _Decoder, name: str) -> Timed:
    """ADDA, SUBA, CMPA."""
    op = D.op
    long = bool(op & 0x100)
    size = 2 if long else 1
    ea, ext = D.ea_src(size)
    if name == "CMPA":
        cost = _c("6(1/0)") + _eat(ea, size)
    elif long:
        cost = (_c("6(1/0)") + _EA_L[ea]
                + (_REG_OR_IMM_LONG if ea in (DN, AN, IMM) else _NONE))
    else:
        cost = _c("8(1/0)") + _EA_BW[ea]
    return _t(f"{name}.{'L' if long else 'W'} {EA_NAMES[ea]},An", 2 + ext, cost)


def _extended(D: _Decoder, name: str) -> Timed:
    """ADDX, SUBX, ABCD, SBCD (register or -(An),-(An) forms; Table 8-11)."""
    op = D.op
    mem = bool(op & 8)
    form = "-(An),-(An)" if mem else "Dn,Dn"
    if name in ("ABCD", "SBCD"):
        return _t(f"{name} {form}", 2, _c("18(3/1)" if mem else "6(1/0)"))
    size = (op >> 6) & 3
    long = size == 2
    cost = ("30(5/2)" if long else "18(3/1)") if mem else ("8(1/0)" if long else "4(1/0)")
    return _t(f"{name}.{_SIZES[size]} {form}", 2, _c(cost))


_MUL_DIV_BASE = _c("0(1/0)")   # Table 8-4: (1/0) + the word EA; the clocks are data dependent


def _muldiv(D: _Decoder, name: str) -> Timed:
    op = D.op
    ea, ext = D.ea_src(1, DATA_ALTERABLE | {D16PC, D8PCX, IMM})
    length = 2 + ext
    src = _operand_reader(ea, op & 7, D.pc + 2, D.r)
    eat = _EA_BW[ea]
    base = _MUL_DIV_BASE + eat
    dreg = (op >> 9) & 7
    label = f"{name} {EA_NAMES[ea]},Dn"
    if ea == IMM and name.startswith("MUL"):
        v = D.r(D.pc + 2)
        return _t(label, length, base + _internal((mulu_cycles if name == "MULU"
                                                    else muls_cycles)(v)))
    e = eat.clocks
    if name in ("MULU", "MULS"):
        rule = mulu_cycles if name == "MULU" else muls_cycles
        return _t(label, length, base + _internal(70), lambda s: rule(src(s)) + e)
    rule, worst = (divu_cycles, 136) if name == "DIVU" else (divs_cycles, 156)
    # a zero divisor: Table 8-14's divide by zero, 38(4/3) + the EA (the clocks rule gives 38)
    trap = EXCEPTIONS["divide by zero"] + eat
    return _t(label, length, base + _internal(worst), lambda s: rule(s.reg(dreg), src(s)) + e,
              lambda s: trap.bus if src(s) == 0 else base.bus)


def _fam8(D: _Decoder) -> Timed:
    op = D.op
    opmode = (op >> 6) & 7
    if opmode == 3:
        return _muldiv(D, "DIVU")
    if opmode == 7:
        return _muldiv(D, "DIVS")
    if opmode == 4 and (op >> 4) & 3 == 0:
        return _extended(D, "SBCD")
    return _arith(D, "OR")


def _fam9(D: _Decoder) -> Timed:
    op = D.op
    opmode = (op >> 6) & 7
    if opmode in (3, 7):
        return _addr_arith(D, "SUBA")
    if opmode >= 4 and (op >> 4) & 3 == 0:
        return _extended(D, "SUBX")
    return _arith(D, "SUB")


def _famb(D: _Decoder) -> Timed:
    op = D.op
    opmode = (op >> 6) & 7
    if opmode in (3, 7):
        return _addr_arith(D, "CMPA")
    if opmode >= 4 and (op >> 3) & 7 == 1:
        size = opmode & 3
        return _t(f"CMPM.{_SIZES[size]}", 2, _c("20(5/0)" if size == 2 else "12(3/0)"))
    return _arith(D, "CMP")


def _famc(D: _Decoder) -> Timed:
    op = D.op
    opmode = (op >> 6) & 7
    if opmode == 3:
        return _muldiv(D, "MULU")
    if opmode == 7:
        return _muldiv(D, "MULS")
    if opmode == 4 and (op >> 4) & 3 == 0:
        return _extended(D, "ABCD")
    if (op >> 3) & 0x3F in (0x28, 0x29, 0x31):  # EXG Dx,Dy / Ax,Ay / Dx,Ay
        return _t("EXG", 2, _c("6(1/0)"))
    return _arith(D, "AND")


def _famd(D: _Decoder) -> Timed:
    op = D.op
    opmode = (op >> 6) & 7
    if opmode in (3, 7):
        return _addr_arith(D, "ADDA")
    if opmode >= 4 and (op >> 4) & 3 == 0:
        return _extended(D, "ADDX")
    return _arith(D, "ADD")


_SHIFT_NAMES = ("AS", "LS", "ROX", "RO")


def _fame(D: _Decoder) -> Timed:
    op = D.op
    size = (op >> 6) & 3
    direction = "L" if op & 0x100 else "R"
    if size == 3:  # memory, by one, word
        kind = (op >> 9) & 7
        if kind > 3:
            raise D.fail("68020 bit-field instruction")
        ea, ext = D.ea_src(1, MEMORY_ALTERABLE)
        return _t(f"{_SHIFT_NAMES[kind]}{direction}.W {EA_NAMES[ea]}", 2 + ext,
                  _c("8(1/1)") + _EA_BW[ea])
    kind = (op >> 3) & 3
    base = _c("8(1/0)" if size == 2 else "6(1/0)")   # Table 8-7: 6+2n(1/0), long 8+2n(1/0)
    name = f"{_SHIFT_NAMES[kind]}{direction}.{_SIZES[size]}"
    cnt = (op >> 9) & 7
    if op & 0x20:  # count in a register, mod 64
        return _t(f"{name} Dn,Dn", 2, base + _internal(126),
                  lambda s, cnt=cnt, b=base.clocks: b + 2 * (s.reg(cnt) & 63))
    n = cnt or 8
    return _t(f"{name} #,Dn", 2, base + _internal(2 * n))


def _line(D: _Decoder) -> Timed:
    raise D.fail("line-A/line-F opcode")


_FAMILIES = (_fam0, _move, _move, _move, _fam4, _fam5, _fam6, _fam7,
             _fam8, _fam9, _line, _famb, _famc, _famd, _fame, _line)


def decode(read16: Callable[[int], int], pc: int) -> Timed:
    """Decode the instruction at ``pc`` (``read16(addr)`` gives memory words) into its timing."""
    return _Decoder(read16, pc).decode()
