"""The traced firmware step compiled into a real 68000 program (one routine ``step``).

Every slot of the :class:`~emulator.program.Program` becomes a 32-bit variable in
``.data`` (``slot_r<i>`` for real slot i, ``slot_i<i>`` for integer slot i, in
slot order, so a ROM table's entries are consecutive longs); ROM constants and
state start with their power-up words in the chosen number format.  Every
operation becomes exactly the statement its cost was measured with: the inline
sequences and the call statements are given to :func:`step_source` as a table
``{opcode: statement}`` (the measured texts: emulator/costs/statements.py ``INLINE`` and
the format unit's ``call_statements()``), their operands
``in_a, in_b, in_c, in_r, in_s, in_tab`` replaced by the slot variables.  Each
operation starts at a label ``op_<k>`` (so clocks can be attributed to it); the
routine ends in one ``RTS`` at ``step_end``.

The format is reached through its unit: its ``runtime_sources()`` are linked
(ffp: ``firmware/runtime/ffp/*.s``; ieee32: lb1sf68 rewritten for the 68000), and
a format without a 68000 runtime (float64) is refused.

>>> c = compile_step(program, "ffp", statements)     # doctest: +SKIP
>>> Board(c.image).call("step", memory={c.int_address(slot): count})  # doctest: +SKIP
"""
from __future__ import annotations

import dataclasses
import re
from typing import Mapping

import numpy as np

from emulator import ops as O
from emulator.program import C_A, C_B, C_C, C_DST, C_LINE, C_OP, Program

from emulator.iss import toolchain
from emulator.iss.toolchain import Image

__all__ = ["CompiledStep", "split_statement", "step_source",
           "compile_step", "runtime_sources", "real_label", "int_label"]

M32 = 0xFFFFFFFF

# What each placeholder names, per opcode, from the opcode table: (in_a, in_b, in_c, in_r)
# as "r" (real slot), "i" (integer slot) or None.  SINCOS: in_s is the second result (slot c);
# RLOAD: in_tab is the table's first entry (slot a), in_c its length (a constant long).
_KIND = {O.REAL: "r", O.INT: "i"}
_OPERANDS = {code: tuple(_KIND.get(k) for k in spec.operands) + (_KIND[spec.writes],)
             for code, spec in O.SPECS.items()}
_PLACEHOLDER = re.compile(r"\bin_(a|b|c|r|s|tab)\b")
_LOCAL_DEF = re.compile(r"^(\d+):\s*")
_LOCAL_REF = re.compile(r"(?<![\w.$])(\d+)([fb])\b")


def real_label(slot: int) -> str:
    return f"slot_r{slot}"


def int_label(slot: int) -> str:
    return f"slot_i{slot}"


def split_statement(text: str) -> list[str]:
    """A ``"; "``-separated statement (the tables' form) as a list of lines."""
    return [p.strip() for p in text.split(";") if p.strip()]


def _localize(lines: list[str], k: int) -> list[str]:
    """Give the numeric local labels (``1:`` ... ``1f``/``1b``) of op ``k`` unique names.

    GNU as allows ``1:`` to repeat, and a statement's ``1f`` means the next ``1:``;
    unique ``.L<k>_<n>_<i>`` names keep each statement's branches inside it
    whatever follows.
    """
    defs = []                                   # (line index, number, unique name)
    labelled = []
    for i, line in enumerate(lines):
        m = _LOCAL_DEF.match(line)
        if m:
            name = f".Lop{k}_{m.group(1)}_{len(defs)}"
            defs.append((i, m.group(1), name))
            labelled.append((name, line[m.end():]))
        else:
            labelled.append((None, line))

    def target(i, n, way):
        if way == "f":
            hits = [d for d in defs if d[1] == n and d[0] > i]
            return hits[0][2] if hits else None
        hits = [d for d in defs if d[1] == n and d[0] <= i]
        return hits[-1][2] if hits else None

    out = []
    for i, (name, text) in enumerate(labelled):
        def ref(m, i=i):
            t = target(i, m.group(1), m.group(2))
            if t is None:
                raise ValueError(f"op {k}: local label {m.group(0)} has no {m.group(1)}: "
                                 f"{'after' if m.group(2) == 'f' else 'before'} it")
            return t
        if name is not None:
            out.append(f"{name}:")
        if text:
            out.append(_LOCAL_REF.sub(ref, text))
    return out


def _unit(arith):
    """The format unit of ``arith``, refused unless it has a 68000 runtime."""
    from emulator import formats
    unit = formats.get(arith)
    if not unit.has_68000_form:
        raise ValueError(f"arith: {unit.name} is the host's format, not a 68000 one: the step can "
                         f"be compiled for a format with a 68000 runtime only")
    return unit


def _check_format(arith, program: Program) -> None:
    from emulator.errors import ConfigError
    try:
        _unit(arith).check(program)
    except ConfigError as exc:
        raise ValueError(str(exc)) from None


def _words(arith, program: Program) -> tuple[np.ndarray, np.ndarray]:
    """Power-up words of the real slots (encoded in ``arith``) and of the integer slots."""
    from emulator.executor import initial_words
    unit = _unit(arith)
    rw = initial_words(unit, program, unit.prepare(program))
    return np.asarray(rw, np.int64) & M32, np.asarray(program.int_init, np.int64) & M32


def _where(program: Program, k: int) -> str:
    path, line = program.lines[int(program.code[k, C_LINE])]
    return f"{path}:{line}"


def step_source(program: Program, arith: str, statements: Mapping[int, str]) -> str:
    """The 68000 assembly of ``step`` and its slot variables (GNU as, ``-m68000``).

    ``statements``: ``{opcode: "instr; instr; ..."}`` with the placeholders
    ``in_a, in_b, in_c, in_r, in_s, in_tab`` (as smc68k calibrate measured them), or
    ``{opcode: f}`` with ``f(program, k)`` giving operation ``k``'s own text (a format
    whose statements differ per operation, as fixed point's shifts do).
    """
    _check_format(arith, program)
    rw, iv = _words(arith, program)
    arith = _unit(arith).name
    text = [f"| step of the traced firmware in {arith}, generated by emulator/codegen.py",
            "\t.text", "\t.globl step, step_end, step_slots, step_slots_end", "step:"]
    lengths = []                      # RLOAD table lengths: (label, n)
    for k, row in enumerate(program.code):
        op, d, a, b, c = (int(row[C_OP]), int(row[C_DST]), int(row[C_A]), int(row[C_B]),
                          int(row[C_C]))
        if op not in statements:
            raise ValueError(f"op {k} ({O.NAMES.get(op, op)}, {_where(program, k)}): "
                             f"no statement for this opcode in the table")
        kinds = _OPERANDS[op]
        names = {}
        for key, kind, slot in zip(("a", "b", "c", "r"), kinds, (a, b, c, d)):
            if kind is not None:
                names[key] = real_label(slot) if kind == "r" else int_label(slot)
        if O.SPECS[op].second == "c":
            names["s"] = real_label(c)
        if op == O.RLOAD:
            names["tab"] = real_label(a)
            names["c"] = f"rload_n{k}"
            lengths.append((names["c"], c))

        def fill(m, k=k, op=op):
            if m.group(1) not in names:
                raise ValueError(f"op {k} ({O.NAMES[op]}): statement uses in_{m.group(1)}, "
                                 f"which is not an operand of {O.NAMES[op]}")
            return names[m.group(1)]

        st = statements[op]
        st = st(program, k) if callable(st) else st       # a statement per operation
        lines = [_PLACEHOLDER.sub(fill, s) for s in split_statement(st)]
        text.append(f"op_{k}:\t| {O.NAMES[op]}  {_where(program, k)}")
        text += [ln if ln.endswith(":") else "\t" + ln for ln in _localize(lines, k)]
    text += ["step_end:", "\trts", "", "\t.data", "\t.balign 4", "step_slots:"]
    for i, w in enumerate(rw):
        kind = "rom" if program.real_is_const[i] else "ram"
        text.append(f"{real_label(i)}:\t.long {int(w):#010x}\t| {kind} {program.real_init[i]!r}")
    for i, w in enumerate(iv):
        text.append(f"{int_label(i)}:\t.long {int(w):#010x}")
    for label, n in lengths:
        text.append(f"{label}:\t.long {int(n)}\t| table length")
    text += ["step_slots_end:", ""]
    return "\n".join(text)


def runtime_sources(arith) -> list:
    """The REAL runtime to link with the step: paths or (name, text) pairs (the format's)."""
    return _unit(arith).runtime_sources()


@dataclasses.dataclass(frozen=True)
class CompiledStep:
    """The step as a linked 68000 image, and where everything is in it.

    ``op_address[k]``: first instruction of operation k; ``end``: the final RTS;
    ``real_base``/``int_base``: addresses of real slot 0 / integer slot 0 (slot i
    is 4 i bytes further); ``slots``/``slots_end``: the slot variables' span.
    """
    arith: str
    program: Program
    source: str
    image: Image
    op_address: np.ndarray
    end: int
    real_base: int
    int_base: int
    slots: int
    slots_end: int

    def real_address(self, slot: int) -> int:
        return self.real_base + 4 * int(slot)

    def int_address(self, slot: int) -> int:
        return self.int_base + 4 * int(slot)

    @property
    def n_real(self) -> int:
        return len(self.program.real_init)

    @property
    def n_int(self) -> int:
        return len(self.program.int_init)

    def split_words(self, words: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(real words, integer words) from the longs of the slot span (as read from RAM)."""
        words = np.asarray(words, np.int64)
        r0 = (self.real_base - self.slots) // 4
        i0 = (self.int_base - self.slots) // 4
        return words[r0:r0 + self.n_real], words[i0:i0 + self.n_int]


def compile_step(program: Program, arith: str, statements: Mapping[int, str],
                 base: int = 0x1000) -> CompiledStep:
    """Assemble ``step`` for ``arith`` and link it with that format's runtime."""
    src = step_source(program, arith, statements)
    arith = _unit(arith).name
    image = toolchain.assemble([*runtime_sources(arith), ("step.s", src)], base=base)
    sym = image.symbols
    op_address = np.array([sym[f"op_{k}"] for k in range(program.n_ops)], np.int64)
    real_base = sym[real_label(0)] if len(program.real_init) else sym["step_slots"]
    int_base = sym[int_label(0)] if len(program.int_init) else sym["step_slots"]
    if len(program.real_init) and sym[real_label(len(program.real_init) - 1)] != \
            real_base + 4 * (len(program.real_init) - 1):
        raise RuntimeError("codegen: real slot variables are not consecutive longs")
    if len(program.int_init) and sym[int_label(len(program.int_init) - 1)] != \
            int_base + 4 * (len(program.int_init) - 1):
        raise RuntimeError("codegen: integer slot variables are not consecutive longs")
    if np.any(np.diff(op_address) <= 0) or (len(op_address) and op_address[0] != sym["step"]):
        raise RuntimeError("codegen: operation labels out of order")
    return CompiledStep(arith=arith, program=program, source=src, image=image,
                        op_address=op_address, end=sym["step_end"], real_base=real_base,
                        int_base=int_base, slots=sym["step_slots"],
                        slots_end=sym["step_slots_end"])
