"""The project's own MC68000 instruction-timing model (exact clock counts).

Source: the MC68000 user manual (Motorola, M68000UM, section 8 "Instruction
execution times"): Table 8-1 effective-address calculation times, 8-2/8-3
MOVE byte-word/long, 8-4 standard, 8-5 immediate, 8-6 single operand, 8-7
shift/rotate, 8-8 bit manipulation, 8-9 conditional, 8-10 JMP/JSR/LEA/PEA/
MOVEM, 8-11 multiprecision, 8-12 miscellaneous, 8-14 exceptions.  Clock counts
are for a 68000 with no wait states; every table entry already includes the
instruction's own prefetch.

Data-dependent times (the manual gives only maxima for some):

- ``MULU``: 38 + 2n, n = number of ones in the 16-bit source.
- ``MULS``: 38 + 2n, n = number of 10 or 01 bit pairs in the source word with a
  0 appended below bit 0.
- ``DIVU``/``DIVS``: Jorge Cwik's analysis of the 68000 divider (2005; the
  microcode restores or not per quotient bit, 2 clocks per microcycle):
  DIVU overflow (dividend high word >= divisor) 10, otherwise 76..136;
  DIVS 16/18 on overflow of the absolute values, otherwise 120..156
  (:func:`divu_cycles`, :func:`divs_cycles`).  Add the source EA time.
- shifts and rotates by a register count: 6 + 2n (byte/word), 8 + 2n (long),
  n = count register mod 64.
- ``BCHG``/``BSET``/``BCLR`` on a data register: the manual's value is the
  maximum; bit numbers 0-15 take 2 clocks fewer (the upper word is left alone).
- ``Bcc``, ``DBcc``, ``Scc``: the condition is evaluated from the SR before the
  instruction.

Errata of the manual's tables, taken as the part behaves:

- ``ANDI.L #imm,Dn`` is 16(3/0), not the 14(3/0) of Table 8-5 (a cross-check
  against a second cycle-exact 68000 emulator and the hardware it was measured on).

:func:`decode` reads an instruction at ``pc`` and returns its :class:`Timed`:
a fixed clock count, or a function of the machine state before the
instruction.  An encoding the model does not know (68010+ forms such as
``bsr.l``, full-format extension words, line-A/F, ``TAS``, illegal mode
combinations it checks) raises :class:`UnknownInstruction`; it never guesses.
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Protocol

__all__ = ["Timed", "State", "UnknownInstruction", "decode", "divu_cycles", "divs_cycles",
           "mulu_cycles", "muls_cycles", "condition", "EA_NAMES"]


class UnknownInstruction(ValueError):
    """The timing model has no entry for this encoding (message names the word and address)."""


class State(Protocol):
    """Machine state before an instruction, as the data-dependent rules need it."""

    def reg(self, n: int) -> int: ...   # 0..7 = D0..D7, 8..15 = A0..A7 (32-bit unsigned)
    def sr(self) -> int: ...
    def r16(self, addr: int) -> int: ...


@dataclasses.dataclass(frozen=True)
class Timed:
    """One decoded instruction: generic ``name`` (e.g. ``ADD.L Dn,Dn``), ``length`` in bytes,
    and its clocks: ``cycles`` if ``dynamic`` is None, else ``dynamic(state)``."""

    name: str
    length: int
    cycles: int
    dynamic: Callable[[State], int] | None = None

    def clocks(self, state: State | None = None) -> int:
        """Clock count of this execution (``state`` before the instruction, if dynamic)."""
        if self.dynamic is None:
            return self.cycles
        if state is None:
            raise ValueError(f"{self.name}: data-dependent timing needs the machine state")
        return self.dynamic(state)


# --- effective addresses (Table 8-1) -------------------------------------------------------
DN, AN, IND, POSTINC, PREDEC, D16, D8X, ABSW, ABSL, D16PC, D8PCX, IMM = range(12)
EA_NAMES = ("Dn", "An", "(An)", "(An)+", "-(An)", "d16(An)", "d8(An,Xn)", "abs.W", "abs.L",
            "d16(PC)", "d8(PC,Xn)", "#imm")
_EA_BW = (0, 0, 4, 4, 6, 8, 10, 8, 12, 8, 10, 4)
_EA_L = (0, 0, 8, 8, 10, 12, 14, 12, 16, 12, 14, 8)
_EXT = (0, 0, 0, 0, 0, 1, 1, 1, 2, 1, 1, -1)   # extension words (imm: by size)
MEMORY_ALTERABLE = frozenset((IND, POSTINC, PREDEC, D16, D8X, ABSW, ABSL))
DATA_ALTERABLE = MEMORY_ALTERABLE | {DN}
CONTROL = frozenset((IND, D16, D8X, ABSW, ABSL, D16PC, D8PCX))

# MOVE destination write times (Tables 8-2, 8-3 are 4 + source EA + these).
_MOVE_DST_BW = {DN: 0, AN: 0, IND: 4, POSTINC: 4, PREDEC: 4, D16: 8, D8X: 10, ABSW: 8, ABSL: 12}
_MOVE_DST_L = {DN: 0, AN: 0, IND: 8, POSTINC: 8, PREDEC: 8, D16: 12, D8X: 14, ABSW: 12, ABSL: 16}

# Table 8-10 by EA.
_JMP = {IND: 8, D16: 10, D8X: 14, ABSW: 10, ABSL: 12, D16PC: 10, D8PCX: 14}
_JSR = {IND: 16, D16: 18, D8X: 22, ABSW: 18, ABSL: 20, D16PC: 18, D8PCX: 22}
_LEA = {IND: 4, D16: 8, D8X: 12, ABSW: 8, ABSL: 12, D16PC: 8, D8PCX: 12}
_PEA = {IND: 12, D16: 16, D8X: 20, ABSW: 16, ABSL: 20, D16PC: 16, D8PCX: 20}
_MOVEM_M2R = {IND: 12, POSTINC: 12, D16: 16, D8X: 18, ABSW: 16, ABSL: 20, D16PC: 16, D8PCX: 18}
_MOVEM_R2M = {IND: 8, PREDEC: 8, D16: 12, D8X: 14, ABSW: 12, ABSL: 16}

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
    """MULU.W: 38 + 2 * (ones in the 16-bit source)."""
    return 38 + 2 * bin(src & 0xFFFF).count("1")


def muls_cycles(src: int) -> int:
    """MULS.W: 38 + 2 * (10/01 pairs in the source word with a 0 appended below bit 0)."""
    s = src & 0xFFFF
    return 38 + 2 * bin((s ^ (s << 1)) & 0xFFFF).count("1")


def divu_cycles(dividend: int, divisor: int) -> int:
    """DIVU.W clocks (register source) after Cwik's analysis of the 68000 divider.

    Overflow (quotient wider than 16 bits) is detected at once: 10 clocks.  Otherwise
    the microcode runs 15 shift-and-subtract steps after a fixed part of 38
    microcycles; a step costs 0 extra microcycles when the shift carries out (the
    subtraction is unconditional), 1 when the trial subtraction succeeds and 2 when
    it fails.  A microcycle is 2 clocks: 76..136 clocks.  A zero divisor traps
    (38 clocks of exception processing).
    """
    dividend &= 0xFFFFFFFF
    divisor &= 0xFFFF
    if divisor == 0:
        return 38
    if dividend >> 16 >= divisor:
        return 10
    micro = 38
    rem = dividend
    hdiv = divisor << 16
    for _ in range(15):
        carry = rem & 0x80000000
        rem = (rem << 1) & 0xFFFFFFFF
        if carry:
            rem = (rem - hdiv) & 0xFFFFFFFF
        elif rem >= hdiv:
            rem -= hdiv
            micro += 1
        else:
            micro += 2
    return 2 * micro


def divs_cycles(dividend: int, divisor: int) -> int:
    """DIVS.W clocks (register source) after Cwik's analysis of the 68000 divider.

    6 microcycles, +1 for a negative dividend; if the absolute quotient does not fit
    in 16 bits the instruction stops 2 microcycles later (16 or 18 clocks).  Otherwise
    55 more, -1 for divisor >= 0 and dividend >= 0, +1 for divisor >= 0 and
    dividend < 0, plus one per zero among the top 15 bits of the 16-bit absolute
    quotient: 120..156 clocks.  A zero divisor traps (38 clocks).
    """
    n = dividend & 0xFFFFFFFF
    n = n - (1 << 32) if n & 0x80000000 else n
    d = divisor & 0xFFFF
    d = d - (1 << 16) if d & 0x8000 else d
    if d == 0:
        return 38
    micro = 6 + (1 if n < 0 else 0)
    if abs(n) >> 16 >= abs(d):
        return 2 * (micro + 2)
    q = abs(n) // abs(d)
    micro += 55
    if d >= 0:
        micro += -1 if n >= 0 else 1
    for i in range(15):
        if not (q >> (15 - i)) & 1:
            micro += 1
    return 2 * micro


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


def _eat(ea: int, size: int) -> int:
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


def _t(name, length, cycles, dyn=None):
    return Timed(name, length, cycles, dyn)


def _fam0(D: _Decoder) -> Timed:
    op = D.op
    if op & 0x0100:
        if (op >> 3) & 7 == 1:  # MOVEP
            size = "L" if op & 0x40 else "W"
            return _t(f"MOVEP.{size}", 4, 24 if size == "L" else 16)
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
        return _t(f"{name} to {'CCR' if size == 0 else 'SR'}", 4, 20)
    if size == 3:
        raise D.fail()
    imm = 4 if size == 2 else 2
    ea, ext = D.ea_src(size, DATA_ALTERABLE if kind != 6 else DATA_ALTERABLE, at=2 + imm)
    length = 2 + imm + ext
    sz = _SIZES[size]
    if ea == DN:
        if size < 2:
            c = 8
        else:
            # ANDI.L #,Dn: the user manual's Table 8-5 says 14(3/0), a known erratum;
            # the part takes 16(3/0) like ORI.L and EORI.L (only CMPI.L, which writes
            # nothing back, takes 14)
            c = {0: 16, 1: 16, 2: 16, 3: 16, 5: 16, 6: 14}[kind]
        return _t(f"{name}.{sz} #,Dn", length, c)
    if kind == 6:
        c = (8 if size < 2 else 12) + _eat(ea, size)
    else:
        c = (12 if size < 2 else 20) + _eat(ea, size)
    return _t(f"{name}.{sz} #,{EA_NAMES[ea]}", length, c)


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
    if ea == DN:
        # Long on a register; BCHG/BSET/BCLR: the manual's maximum for bits 16-31,
        # 2 clocks less for bits 0-15.
        if kind == 0:
            return _t(f"{name} {src},Dn", length, 6 if dynamic else 10)
        top = (8, 10, 8)[kind - 1] + (0 if dynamic else 4)
        if dynamic:
            sreg = (op >> 9) & 7
            return _t(f"{name} Dn,Dn", length, top,
                      lambda s, sreg=sreg, top=top: top - (2 if (s.reg(sreg) & 31) < 16 else 0))
        bit = D.r(D.pc + 2) & 31
        return _t(f"{name} #,Dn", length, top - (2 if bit < 16 else 0))
    if kind == 0:
        c = (4 if dynamic else 8) + _EA_BW[ea]
    else:
        c = (8 if dynamic else 12) + _EA_BW[ea]
    return _t(f"{name} {src},{EA_NAMES[ea]}", length, c)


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
    if size == 2:
        c = 4 + _EA_L[src] + _MOVE_DST_L[dst]
    else:
        c = 4 + _EA_BW[src] + _MOVE_DST_BW[dst]
    name = "MOVEA" if dst == AN else "MOVE"
    return _t(f"{name}.{sz} {EA_NAMES[src]},{EA_NAMES[dst]}", length, c)


def _fam4(D: _Decoder) -> Timed:
    op = D.op
    if op & 0x0100:
        if (op >> 6) & 7 == 7:  # LEA
            ea, ext = D.ea_src(2, CONTROL)
            return _t(f"LEA {EA_NAMES[ea]},An", 2 + ext, _LEA[ea])
        if (op >> 6) & 7 == 6:  # CHK (no trap)
            ea, ext = D.ea_src(1, DATA_ALTERABLE | {D16PC, D8PCX, IMM})
            return _t(f"CHK {EA_NAMES[ea]},Dn", 2 + ext, 10 + _EA_BW[ea])
        raise D.fail()
    sub = (op >> 8) & 0xF
    size = (op >> 6) & 3
    if sub in (0, 2, 4, 6) and size < 3:  # NEGX CLR NEG NOT
        name = {0: "NEGX", 2: "CLR", 4: "NEG", 6: "NOT"}[sub]
        ea, ext = D.ea_src(size, DATA_ALTERABLE)
        if ea == DN:
            c = 6 if size == 2 else 4
        else:
            c = (12 if size == 2 else 8) + _eat(ea, size)
        return _t(f"{name}.{_SIZES[size]} {EA_NAMES[ea]}", 2 + ext, c)
    if sub == 0 and size == 3:  # MOVE from SR
        ea, ext = D.ea_src(1, DATA_ALTERABLE)
        return _t(f"MOVE SR,{EA_NAMES[ea]}", 2 + ext, 6 if ea == DN else 8 + _EA_BW[ea])
    if sub in (4, 6) and size == 3:  # MOVE to CCR / SR
        ea, ext = D.ea_src(1, DATA_ALTERABLE | {D16PC, D8PCX, IMM})
        return _t(f"MOVE {EA_NAMES[ea]},{'CCR' if sub == 4 else 'SR'}", 2 + ext, 12 + _EA_BW[ea])
    if sub == 8:
        mode = (op >> 3) & 7
        if size == 0:  # NBCD
            ea, ext = D.ea_src(0, DATA_ALTERABLE)
            return _t(f"NBCD {EA_NAMES[ea]}", 2 + ext, 6 if ea == DN else 8 + _EA_BW[ea])
        if size == 1:
            if mode == 0:
                return _t("SWAP Dn", 2, 4)
            ea, ext = D.ea_src(2, CONTROL)
            return _t(f"PEA {EA_NAMES[ea]}", 2 + ext, _PEA[ea])
        if mode == 0:
            return _t(f"EXT.{'W' if size == 2 else 'L'} Dn", 2, 4)
        return _movem(D, to_regs=False)
    if sub == 0xA:
        if op == 0x4AFC:
            raise D.fail("ILLEGAL")
        if size == 3:
            raise D.fail("TAS (timing not modelled)")
        ea, ext = D.ea_src(size, DATA_ALTERABLE)
        return _t(f"TST.{_SIZES[size]} {EA_NAMES[ea]}", 2 + ext, 4 + _eat(ea, size))
    if sub == 0xC and size >= 2:
        return _movem(D, to_regs=True)
    if sub == 0xE:
        if 0x4E40 <= op <= 0x4E4F:
            return _t("TRAP #", 2, 34)
        if 0x4E50 <= op <= 0x4E57:
            return _t("LINK An,#", 4, 16)
        if 0x4E58 <= op <= 0x4E5F:
            return _t("UNLK An", 2, 12)
        if 0x4E60 <= op <= 0x4E6F:
            return _t("MOVE USP", 2, 4)
        fixed = {0x4E70: ("RESET", 2, 132), 0x4E71: ("NOP", 2, 4), 0x4E72: ("STOP #", 4, 4),
                 0x4E73: ("RTE", 2, 20), 0x4E75: ("RTS", 2, 16), 0x4E76: ("TRAPV", 2, 4),
                 0x4E77: ("RTR", 2, 20)}
        if op in fixed:
            return _t(*fixed[op])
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
    c = table[ea] + (8 if long else 4) * n
    where = f"{EA_NAMES[ea]},regs" if to_regs else f"regs,{EA_NAMES[ea]}"
    return _t(f"MOVEM.{'L' if long else 'W'} {where}", 4 + 2 * _EXT[ea], c)


def _fam5(D: _Decoder) -> Timed:
    op = D.op
    size = (op >> 6) & 3
    if size == 3:
        cc = (op >> 8) & 15
        if (op >> 3) & 7 == 1:  # DBcc
            reg = op & 7

            def dbcc(s, cc=cc, reg=reg):
                if condition(cc, s.sr()):
                    return 12
                return 14 if s.reg(reg) & 0xFFFF == 0 else 10
            return _t(f"DB{_CC[cc]}", 4, 14, dbcc)
        ea, ext = D.ea_src(0, DATA_ALTERABLE)
        if ea == DN:
            return _t(f"S{_CC[cc]} Dn", 2, 6,
                      lambda s, cc=cc: 6 if condition(cc, s.sr()) else 4)
        return _t(f"S{_CC[cc]} {EA_NAMES[ea]}", 2 + ext, 8 + _EA_BW[ea])
    name = "SUBQ" if op & 0x100 else "ADDQ"
    ea, ext = D.ea_src(size, DATA_ALTERABLE | {AN})
    if ea == DN:
        c = 8 if size == 2 else 4
    elif ea == AN:
        c = 8
    else:
        c = (12 if size == 2 else 8) + _eat(ea, size)
    return _t(f"{name}.{_SIZES[size]} #,{EA_NAMES[ea]}", 2 + ext, c)


def _fam6(D: _Decoder) -> Timed:
    op = D.op
    cc = (op >> 8) & 15
    disp = op & 0xFF
    if disp == 0xFF:
        raise D.fail("32-bit branch displacement (68020+ B{cc}.L)".format(cc=_CC[cc]))
    length = 4 if disp == 0 else 2
    w = "W" if disp == 0 else "B"
    if cc == 0:
        return _t(f"BRA.{w}", length, 10)
    if cc == 1:
        return _t(f"BSR.{w}", length, 18)
    not_taken = 12 if disp == 0 else 8
    return _t(f"B{_CC[cc]}.{w}", length, 10,
              lambda s, cc=cc, nt=not_taken: 10 if condition(cc, s.sr()) else nt)


def _fam7(D: _Decoder) -> Timed:
    if D.op & 0x100:
        raise D.fail()
    return _t("MOVEQ #,Dn", 2, 4)


def _arith(D: _Decoder, name: str) -> Timed:
    """OR, SUB, CMP/EOR, AND, ADD families with the generic <ea>,Dn / Dn,<ea> forms."""
    op = D.op
    opmode = (op >> 6) & 7
    size = opmode & 3
    to_mem = bool(opmode & 4)
    sz = _SIZES[size]
    if name == "CMP" and to_mem:  # EOR
        ea, ext = D.ea_src(size, DATA_ALTERABLE)
        if ea == DN:
            return _t(f"EOR.{sz} Dn,Dn", 2, 8 if size == 2 else 4)
        return _t(f"EOR.{sz} Dn,{EA_NAMES[ea]}", 2 + ext,
                  (12 if size == 2 else 8) + _eat(ea, size))
    if to_mem:
        ea, ext = D.ea_src(size, MEMORY_ALTERABLE)
        return _t(f"{name}.{sz} Dn,{EA_NAMES[ea]}", 2 + ext,
                  (12 if size == 2 else 8) + _eat(ea, size))
    allowed = None if name in ("ADD", "SUB", "CMP") else (DATA_ALTERABLE | {D16PC, D8PCX, IMM})
    ea, ext = D.ea_src(size, allowed)
    if name == "CMP":
        c = (6 if size == 2 else 4) + _eat(ea, size)
    elif size == 2:
        c = 6 + _EA_L[ea] + (2 if ea in (DN, AN, IMM) else 0)
    else:
        c = 4 + _EA_BW[ea]
    return _t(f"{name}.{sz} {EA_NAMES[ea]},Dn", 2 + ext, c)


def _addr_arith(D: _Decoder, name: str) -> Timed:
    """ADDA, SUBA, CMPA."""
    op = D.op
    long = bool(op & 0x100)
    size = 2 if long else 1
    ea, ext = D.ea_src(size)
    if name == "CMPA":
        c = 6 + _eat(ea, size)
    elif long:
        c = 6 + _EA_L[ea] + (2 if ea in (DN, AN, IMM) else 0)
    else:
        c = 8 + _EA_BW[ea]
    return _t(f"{name}.{'L' if long else 'W'} {EA_NAMES[ea]},An", 2 + ext, c)


def _extended(D: _Decoder, name: str) -> Timed:
    """ADDX, SUBX, ABCD, SBCD (register or -(An),-(An) forms)."""
    op = D.op
    mem = bool(op & 8)
    if name in ("ABCD", "SBCD"):
        return _t(f"{name} {'-(An),-(An)' if mem else 'Dn,Dn'}", 2, 18 if mem else 6)
    size = (op >> 6) & 3
    long = size == 2
    c = (30 if long else 18) if mem else (8 if long else 4)
    return _t(f"{name}.{_SIZES[size]} {'-(An),-(An)' if mem else 'Dn,Dn'}", 2, c)


def _muldiv(D: _Decoder, name: str) -> Timed:
    op = D.op
    ea, ext = D.ea_src(1, DATA_ALTERABLE | {D16PC, D8PCX, IMM})
    length = 2 + ext
    src = _operand_reader(ea, op & 7, D.pc + 2, D.r)
    eat = _EA_BW[ea]
    dreg = (op >> 9) & 7
    label = f"{name} {EA_NAMES[ea]},Dn"
    if name == "MULU":
        fn = lambda s: mulu_cycles(src(s)) + eat
        worst = 70 + eat
    elif name == "MULS":
        fn = lambda s: muls_cycles(src(s)) + eat
        worst = 70 + eat
    elif name == "DIVU":
        fn = lambda s: divu_cycles(s.reg(dreg), src(s)) + eat
        worst = 136 + eat
    else:
        fn = lambda s: divs_cycles(s.reg(dreg), src(s)) + eat
        worst = 156 + eat
    if ea == IMM and name.startswith("MUL"):
        v = D.r(D.pc + 2)
        return _t(label, length, (mulu_cycles if name == "MULU" else muls_cycles)(v) + eat)
    return _t(label, length, worst, fn)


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
        return _t(f"CMPM.{_SIZES[size]}", 2, 20 if size == 2 else 12)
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
        return _t("EXG", 2, 6)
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
        return _t(f"{_SHIFT_NAMES[kind]}{direction}.W {EA_NAMES[ea]}", 2 + ext, 8 + _EA_BW[ea])
    kind = (op >> 3) & 3
    base = 8 if size == 2 else 6
    name = f"{_SHIFT_NAMES[kind]}{direction}.{_SIZES[size]}"
    cnt = (op >> 9) & 7
    if op & 0x20:  # count in a register, mod 64
        return _t(f"{name} Dn,Dn", 2, base + 126,
                  lambda s, cnt=cnt, base=base: base + 2 * (s.reg(cnt) & 63))
    n = cnt or 8
    return _t(f"{name} #,Dn", 2, base + 2 * n)


def _line(D: _Decoder) -> Timed:
    raise D.fail("line-A/line-F opcode")


_FAMILIES = (_fam0, _move, _move, _move, _fam4, _fam5, _fam6, _fam7,
             _fam8, _fam9, _line, _famb, _famc, _famd, _fame, _line)


def decode(read16: Callable[[int], int], pc: int) -> Timed:
    """Decode the instruction at ``pc`` (``read16(addr)`` gives memory words) into its timing."""
    return _Decoder(read16, pc).decode()
