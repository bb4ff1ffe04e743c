"""lb1sf68's linked image decoded into the rows :mod:`.replay` interprets.

:func:`build` reads the image's ``objdump`` listing (the rewritten lb1sf68 plus our
``sfconv.s``, ``emulator.iss.lb1sf68.image``) instruction by instruction into a row
of integers: the operation (one of :data:`K_NAMES`, the ~45 this image uses), the
size, both operands' addressing mode, register and value, the condition of a branch,
the next and the branch target's row, and the instruction's clocks and bus cycles as
the project's timing model (:mod:`emulator.iss.timing`, the MC68000 manual's tables)
decodes them.  A data-dependent timing (``Bcc``, ``DBF``, ``BSET Dn,Dn``,
``LSL/LSR.L Dn,Dn`` in this image) is asked of the timing model once per value of what
it depends on (the condition codes; the counter's low word being 0; the bit number;
the shift count) and tabulated, so no timing rule is written twice.  An instruction
outside the known operations stops the build (:class:`UnsupportedInstruction`).
"""
from __future__ import annotations

import re

import numpy as np

__all__ = ["UnsupportedInstruction", "build", "NF", "DYN_KEYS", "K_NAMES", "CONDS",
           "COND_TABLE"]


class UnsupportedInstruction(ValueError):
    """The image holds an instruction the interpreter does not implement."""


# ---- row layout -----------------------------------------------------------------------
# kind, size, src mode, src reg, src value, dst mode, dst reg, dst value, clocks, reads,
# writes, dynamic-table row (-1: static), next pc, condition, next row, branch target's row
# (-1: none), source read from memory, destination's old value read from memory
NF = 18
(F_KIND, F_SIZE, F_SM, F_SR, F_SV, F_DM, F_DR, F_DV, F_CYC, F_RD, F_WR, F_DYN, F_NEXT,
 F_COND, F_NEXTI, F_TGTI, F_SMEM, F_DMEM) = range(NF)

# operand modes
M_NONE, M_D, M_A, M_IND, M_POST, M_PRE, M_DISP, M_ABS, M_IMM, M_LIST = range(10)
_MEMORY = (M_IND, M_POST, M_PRE, M_DISP)

K_NAMES = ("move", "moveq", "movea", "movem", "add", "sub", "and", "or", "eor", "cmp",
           "addx", "subx", "neg", "negx", "not", "clr", "tst", "swap", "exg", "ext",
           "lsl", "lsr", "asl", "asr", "rol", "ror", "roxl", "roxr",
           "btst", "bset", "bclr", "bchg", "bcc", "dbcc", "jmp", "jsr", "rts", "lea", "pea",
           "link", "unlk", "trap", "adda", "suba", "cmpa")
K = {n: i for i, n in enumerate(K_NAMES)}
(K_MOVE, K_MOVEQ, K_MOVEA, K_MOVEM, K_ADD, K_SUB, K_AND, K_OR, K_EOR, K_CMP, K_ADDX,
 K_SUBX, K_NEG, K_NEGX, K_NOT, K_CLR, K_TST, K_SWAP, K_EXG, K_EXT, K_LSL, K_LSR, K_ASL,
 K_ASR, K_ROL, K_ROR, K_ROXL, K_ROXR, K_BTST, K_BSET, K_BCLR, K_BCHG, K_BCC, K_DBCC,
 K_JMP, K_JSR, K_RTS, K_LEA, K_PEA, K_LINK, K_UNLK, K_TRAP, K_ADDA, K_SUBA,
 K_CMPA) = range(len(K_NAMES))

CONDS = ("t", "f", "hi", "ls", "cc", "cs", "ne", "eq", "vc", "vs", "pl", "mi", "ge", "lt",
         "gt", "le")


def _holds(c: str, flags: int) -> bool:
    """Whether condition ``c`` holds for the condition codes ``flags`` (XNZVC, bit 4..0)."""
    n, z, v, cy = flags >> 3 & 1, flags >> 2 & 1, flags >> 1 & 1, flags & 1
    return {"t": True, "f": False, "hi": not cy and not z, "ls": bool(cy or z),
            "cc": not cy, "cs": bool(cy), "ne": not z, "eq": bool(z), "vc": not v,
            "vs": bool(v), "pl": not n, "mi": bool(n), "ge": n == v, "lt": n != v,
            "gt": not z and n == v, "le": bool(z) or n != v}[c]


COND_TABLE = np.array([[_holds(c, f) for f in range(32)] for c in CONDS], np.bool_)
"""Whether each condition (row, :data:`CONDS` order) holds for each XNZVC value (column)."""

_ALIASES = {"andi": "and", "ori": "or", "eori": "eor", "addi": "add", "subi": "sub",
            "cmpi": "cmp", "addq": "add", "subq": "sub", "bra": "bt", "dbra": "dbf"}

# dynamic timing: what the clocks depend on (the key is 0..63)
D_FLAGS, D_COUNTER, D_BIT, D_COUNT = range(4)
DYN_KEYS = 64


def _reg(name: str) -> tuple[int, int]:
    if name in ("%fp", "%sp"):
        return M_A, 6 if name == "%fp" else 7
    m = re.fullmatch(r"%([da])([0-7])", name)
    if not m:
        raise UnsupportedInstruction(f"register {name!r}")
    return (M_D if m.group(1) == "d" else M_A), int(m.group(2))


def _int(s: str) -> int:
    return int(s, 16) if s.lower().startswith(("0x", "-0x")) else int(s)


def _operand(text: str) -> tuple[int, int, int]:
    """(mode, register, value) of one operand in objdump's MIT syntax."""
    s = text.strip()
    if s.startswith("#"):
        return M_IMM, 0, _int(s[1:])
    m = re.fullmatch(r"(%\w+)@(\+|-|\((-?\d+)\))?", s)
    if m and m.group(1) != "%pc":
        _, r = _reg(m.group(1))
        tail = m.group(2)
        if tail is None:
            return M_IND, r, 0
        if tail == "+":
            return M_POST, r, 0
        if tail == "-":
            return M_PRE, r, 0
        return M_DISP, r, int(m.group(3))
    m = re.fullmatch(r"%pc@\(([0-9a-f]+)( <[^>]*>)?\)", s)
    if m:
        return M_ABS, 0, int(m.group(1), 16)
    m = re.fullmatch(r"(0x)?([0-9a-f]+)( <[^>]*>)?", s)
    if m:
        return M_ABS, 0, int(m.group(2), 16)
    if "-" in s or "/" in s:
        mask = 0
        for part in s.split("/"):
            lo, _, hi = part.partition("-")
            (m0, r0), (m1, r1) = _reg(lo), _reg(hi or lo)
            for k in range(r0 + (8 if m0 == M_A else 0), r1 + (8 if m1 == M_A else 0) + 1):
                mask |= 1 << k
        return M_LIST, 0, mask
    if s.startswith("%"):
        mode, r = _reg(s)
        return mode, r, 0
    raise UnsupportedInstruction(f"operand {text!r}")


def _split_operands(text: str) -> list[str]:
    out, depth, cur = [], 0, ""
    for ch in text:
        if ch == "," and depth == 0:
            out.append(cur)
            cur = ""
            continue
        depth += ch == "("
        depth -= ch == ")"
        cur += ch
    if cur:
        out.append(cur)
    return out


def _mnemonic(word: str) -> tuple[int, int, int]:
    """(kind, size in bytes, condition) of an objdump mnemonic such as ``addql`` or ``beqw``."""
    for c in sorted(CONDS, key=len, reverse=True):
        for stem, kind in (("db", K_DBCC), ("b", K_BCC)):
            for suffix in ("", "s", "w", "b", "l"):
                if word == stem + c + suffix and not (stem == "b" and c in ("t", "f") and
                                                      suffix == ""):
                    return kind, 2, CONDS.index(c)
    if word in ("bras", "braw", "bra"):
        return K_BCC, 2, 0
    if word in ("dbf", "dbra"):
        return K_DBCC, 2, 1
    for name in ("btst", "bset", "bclr", "bchg", "swap", "exg", "rts", "jmp", "jsr", "lea",
                 "pea", "unlk", "trap", "moveq"):
        if word == name:
            return K[name], 4, 0
    base, size = word[:-1], {"b": 1, "w": 2, "l": 4}.get(word[-1])
    if size is not None:
        base = _ALIASES.get(base, base)
        if base == "link":
            return K_LINK, 2, 0
        if base in ("movea", "movem", "cmpa", "adda", "suba") or base in K:
            if base in K:
                return K[base], size, 0
    raise UnsupportedInstruction(f"mnemonic {word!r}")


class _Probe:
    """A machine state for asking the timing model about one data-dependent instruction."""

    def __init__(self, sr: int = 0, regs: dict | None = None):
        self._sr, self._regs = sr, regs or {}

    def reg(self, n):
        return self._regs.get(n, 0)

    def sr(self):
        return 0x2700 | self._sr


def _dyn_rows(t, kind: int, row: list) -> tuple[int, np.ndarray]:
    """(what the clocks depend on, (DYN_KEYS, 3) clocks/reads/writes) of decoded ``t``."""
    out = np.zeros((DYN_KEYS, 3), np.int64)
    if kind == K_BCC:
        what = D_FLAGS
        probes = [_Probe(sr=k & 31) for k in range(DYN_KEYS)]
    elif kind == K_DBCC:
        what = D_COUNTER                 # key 0: the counter's low word is 0 (it expires)
        probes = [_Probe(regs={row[F_SR]: 0 if k == 0 else 1}) for k in range(DYN_KEYS)]
    elif kind in (K_BSET, K_BCLR, K_BCHG, K_BTST) and row[F_SM] == M_D:
        what = D_BIT
        probes = [_Probe(regs={row[F_SR]: k}) for k in range(DYN_KEYS)]
    elif kind in (K_LSL, K_LSR, K_ASL, K_ASR, K_ROL, K_ROR, K_ROXL, K_ROXR) and row[F_SM] == M_D:
        what = D_COUNT
        probes = [_Probe(regs={row[F_SR]: k}) for k in range(DYN_KEYS)]
    else:
        raise UnsupportedInstruction(f"{t.name}: data-dependent timing of a kind not tabulated")
    for k, p in enumerate(probes):
        out[k] = (t.clocks(p), *t.bus(p))
    return what, out


def build(image, stop: int | None = None):
    """Decode ``image`` (code below ``stop``, default its ``writable`` address) into rows.

    Returns ``(rows, dyn, pcs)``: int64 rows (n, NF) in address order, the tabulated
    data-dependent timings (n_dyn, 1 + DYN_KEYS * 3: what it depends on, then
    clocks/reads/writes per key), and the instruction addresses.
    """
    from smc68k.emulator.iss import timing

    data, base = image.data, image.base
    stop = image.writable if stop is None else stop

    def read16(a):
        o = a - base
        return (data[o] << 8) | data[o + 1]

    rows, dyn, pcs = [], [], []
    for line in image.disassembly.splitlines():
        parts = line.split("\t")
        if len(parts) < 3 or not parts[0].strip().endswith(":"):
            continue
        pc = int(parts[0].strip()[:-1], 16)
        if pc >= stop or not parts[2].strip():
            continue
        text = " ".join(parts[2].split())
        word, _, rest = text.partition(" ")
        kind, size, cond = _mnemonic(word)
        ops = [_operand(o) for o in _split_operands(rest)] if rest else []
        row = [0] * NF
        row[F_KIND], row[F_SIZE], row[F_COND] = kind, size, cond
        if kind in (K_BTST, K_BSET, K_BCLR, K_BCHG):
            row[F_SIZE] = 4 if ops[1][0] == M_D else 1      # bit ops: long on Dn, byte in memory
        if kind == K_MOVEA or (kind in (K_ADD, K_SUB, K_CMP) and len(ops) == 2 and ops[1][0] == M_A):
            kind = {K_MOVEA: K_MOVEA, K_ADD: K_ADDA, K_SUB: K_SUBA, K_CMP: K_CMPA}[kind]
            row[F_KIND] = kind
        if len(ops) >= 1:
            row[F_SM], row[F_SR], row[F_SV] = ops[0]
        if len(ops) == 2:
            row[F_DM], row[F_DR], row[F_DV] = ops[1]
        if len(ops) > 2:
            raise UnsupportedInstruction(text)
        if kind == K_ASL or (K_LSL <= kind <= K_ROXR and len(ops) != 2):
            # not in lb1sf68: ASL's overflow flag and the memory shifts are not interpreted
            raise UnsupportedInstruction(f"{text}: not interpreted")
        t = timing.decode(read16, pc)
        row[F_CYC], row[F_RD], row[F_WR] = t.cycles, t.reads, t.writes
        row[F_NEXT] = pc + t.length
        row[F_DYN] = -1
        if t.dynamic is not None or t.bus_dynamic is not None:
            what, table = _dyn_rows(t, kind, row)
            row[F_DYN] = len(dyn)
            dyn.append(np.concatenate([[what], table.ravel()]))
        rows.append(row)
        pcs.append(pc)
    index = {pc: i for i, pc in enumerate(pcs)}
    for row in rows:
        kind = row[F_KIND]
        row[F_NEXTI] = index.get(row[F_NEXT], -1)
        target = row[F_SV] if kind == K_BCC else row[F_DV] if kind == K_DBCC else None
        row[F_TGTI] = -1 if target is None else index.get(target, -1)
        address_only = kind in (K_LEA, K_PEA, K_JMP, K_JSR, K_BCC, K_DBCC, K_MOVEM)
        row[F_SMEM] = int(not address_only and (row[F_SM] in _MEMORY or row[F_SM] == M_ABS))
        row[F_DMEM] = int((row[F_DM] in _MEMORY or row[F_DM] == M_ABS) and kind not in (
            K_MOVE, K_MOVEM, K_CLR, K_BCC, K_DBCC, K_MOVEA, K_LEA))
    dyn_arr = (np.array(dyn, np.int64) if dyn else np.zeros((0, 1 + DYN_KEYS * 3), np.int64))
    return np.array(rows, np.int64), dyn_arr, np.array(pcs, np.int64)


