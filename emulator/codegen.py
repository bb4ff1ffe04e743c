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

In a structured code profile (``pascal``, emulator/costs/profiles.py) the variables
are addressed ``d16(A5)`` (negative offsets from ``step_slots_end``, the value A5 holds
when ``step`` is called: :attr:`CompiledStep.registers_a`), and the step is a
procedure (``LINK A6`` ... ``UNLK A6``) calling one procedure per firmware block
(``JSR``; ``LINK``, ``MOVEM`` save, the block's operations, ``MOVEM`` restore,
``UNLK``, ``RTS``).  :attr:`CompiledStep.region_start` / ``region_op`` say which
operation each instruction's clocks belong to: a procedure's call and entry to its
first operation, its exit to its last, the step's entry to operation 0 and its exit
to the last (as the executor charges them, emulator.costs.profiles.frame_cycles).

>>> c = compile_step(program, "ffp", statements)     # doctest: +SKIP
>>> Board(c.image).call("step", memory={c.int_address(slot): count})  # doctest: +SKIP
"""
from __future__ import annotations

import dataclasses
import re
from typing import Mapping

import numpy as np

from smc68k.emulator import ops as O
from smc68k.emulator.program import C_A, C_B, C_C, C_DST, C_LINE, C_OP, Program

from smc68k.emulator.iss import toolchain
from smc68k.emulator.iss.toolchain import Image

__all__ = ["CompiledStep", "split_statement", "step_source", "fill_operands", "FRAME",
           "operation_lines",
           "compile_step", "locate", "slot_words", "runtime_sources", "real_label", "int_label"]

M32 = 0xFFFFFFFF

# What each placeholder names, per opcode, from the opcode table: (in_a, in_b, in_c, in_r)
# as "r" (real slot), "i" (integer slot) or None.  SINCOS: in_s is the second result (slot c);
# RLOAD: in_tab is the table's first entry (slot a), in_c its length (a constant long).
_KIND = {O.REAL: "r", O.INT: "i"}
_OPERANDS = {code: tuple(_KIND.get(k) for k in spec.operands) + (_KIND[spec.writes],)
             for code, spec in O.SPECS.items()}
_PLACEHOLDER = re.compile(r"\bin_(a|b|c|r|s|tab)\b(?:\+(\d+))?")
FRAME = -2             # region_op of the step's final RTS (the caller's, not an operation's)
_LOCAL_DEF = re.compile(r"^(\d+):\s*")
_LOCAL_REF = re.compile(r"(?<![\w.$])(\d+)([fb])\b")


def real_label(slot: int) -> str:
    return f"slot_r{slot}"


def int_label(slot: int) -> str:
    return f"slot_i{slot}"


def fill_operands(text: str, names: Mapping[str, tuple], profile=None, where: str = "") -> str:
    """``text`` with its placeholders ``in_a`` ... (``in_a+3``: a byte of it) replaced:
    ``names[key] = (label, offset from the base register or None)``, written as the code
    ``profile`` addresses variables (absolute ``label`` in gcc, ``offset(a5)`` in pascal)."""
    from smc68k.emulator.costs import profiles
    profile = profile or profiles.get()

    def fill(m):
        if m.group(1) not in names:
            raise ValueError(f"{where}statement uses in_{m.group(1)}, which is not one of its "
                             f"operands")
        label, offset = names[m.group(1)]
        return profile.operand(label, offset, int(m.group(2) or 0))
    return _PLACEHOLDER.sub(fill, text)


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
    from smc68k.emulator import formats
    unit = formats.get(arith)
    if not unit.has_68000_form:
        raise ValueError(f"arith: {unit.name} is the host's format, not a 68000 one: the step can "
                         f"be compiled for a format with a 68000 runtime only")
    return unit


def _check_format(arith, program: Program) -> None:
    from smc68k.emulator.errors import ConfigError
    try:
        _unit(arith).check(program)
    except ConfigError as exc:
        raise ValueError(str(exc)) from None


def slot_words(arith, program: Program) -> tuple[np.ndarray, np.ndarray]:
    """Power-up words of the real slots (encoded in ``arith``) and of the integer slots."""
    from smc68k.emulator.executor import initial_words
    unit = _unit(arith)
    rw = initial_words(unit, program, unit.prepare(program))
    return np.asarray(rw, np.int64) & M32, np.asarray(program.int_init, np.int64) & M32


def _where(program: Program, k: int) -> str:
    path, line = program.lines[int(program.code[k, C_LINE])]
    return f"{path}:{line}"


def _layout(program: Program) -> tuple:
    """Offsets of the variables from the globals' base (A5 = ``step_slots_end``): real slots,
    integer slots, RLOAD lengths (by operation), in the order ``.data`` holds them."""
    rloads = [k for k in range(program.n_ops) if int(program.code[k, C_OP]) == O.RLOAD]
    n_real, n_int = len(program.real_init), len(program.int_init)
    n = n_real + n_int + len(rloads)
    return ([4 * (i - n) for i in range(n_real)], [4 * (n_real + i - n) for i in range(n_int)],
            {k: 4 * (n_real + n_int + j - n) for j, k in enumerate(rloads)})


def operation_lines(program: Program, k: int, statements: Mapping[int, str], profile=None,
                    layout=None, procs=None) -> list[str]:
    """The 68000 lines operation ``k`` is priced and compiled as in code ``profile``: its
    statement with its operands named (and, in a structured profile, the entry of the
    procedure it opens and the exit of the one it closes)."""
    from smc68k.emulator.costs import profiles
    profile = profile or profiles.get()
    layout = _layout(program) if layout is None else layout
    real_off, int_off, len_off = layout
    row = program.code[k]
    op, d, a, b, c = (int(row[C_OP]), int(row[C_DST]), int(row[C_A]), int(row[C_B]),
                      int(row[C_C]))
    if op not in statements:
        raise ValueError(f"op {k} ({O.NAMES.get(op, op)}, {_where(program, k)}): "
                         f"no statement for this opcode in the table")
    names = {}
    for key, kind, slot in zip(("a", "b", "c", "r"), _OPERANDS[op], (a, b, c, d)):
        if kind is not None:
            names[key] = ((real_label(slot), real_off[slot]) if kind == "r"
                          else (int_label(slot), int_off[slot]))
    if O.SPECS[op].second == "c":
        names["s"] = (real_label(c), real_off[c])
    if op == O.RLOAD:
        names["tab"] = (real_label(a), real_off[a])
        names["c"] = (f"rload_n{k}", len_off[k])
    st = statements[op]
    st = st(program, k) if callable(st) else st       # a statement per operation
    lines = [fill_operands(s_, names, profile, f"op {k} ({O.NAMES[op]}): ")
             for s_ in split_statement(st)]
    if profile.structured:
        procs = profiles.procedures(program) if procs is None else procs
        if any(k0 == k for _, k0, _ in procs):
            lines = split_statement(profiles.PROC_ENTRY.split("; ", 1)[1]) + lines
        if any(k1 == k for _, _, k1 in procs):
            lines = lines + split_statement(profiles.PROC_EXIT)
    return lines


def step_source(program: Program, arith: str, statements: Mapping[int, str],
                profile=None) -> str:
    """The 68000 assembly of ``step`` and its slot variables (GNU as, ``-m68000``).

    ``statements``: ``{opcode: "instr; instr; ..."}`` with the placeholders
    ``in_a, in_b, in_c, in_r, in_s, in_tab`` (as smc68k calibrate measured them), or
    ``{opcode: f}`` with ``f(program, k)`` giving operation ``k``'s own text (a format
    whose statements differ per operation, as fixed point's shifts do).  ``profile``:
    the code profile (emulator.costs.profiles; default gcc): how variables are addressed
    and whether the step is made of procedures.
    """
    from smc68k.emulator.costs import profiles
    profile = profile or profiles.get()
    _check_format(arith, program)
    rw, iv = slot_words(arith, program)
    arith = _unit(arith).name
    layout = _layout(program)
    if profile.structured and layout[0] + layout[1] and min(layout[0] + layout[1]) < -32768:
        raise ValueError("codegen: the variables are beyond d16(A5)'s 32 KB")
    procs = profiles.procedures(program) if profile.structured else []
    text = [f"| step of the traced firmware in {arith}, code profile {profile.label}, "
            f"generated by emulator/codegen.py",
            "\t.text", "\t.globl step, step_end, step_slots, step_slots_end, step_code_end",
            "step:"]
    if profile.structured:
        text += [f"\t{profiles.STEP_ENTRY}"]
        for i, (name, _k0, _k1) in enumerate(procs):
            text += [f"call_{i}:\t| {name}", f"\tjsr proc_{i}"]
        text += ["step_exit:", f"\t{profiles.STEP_EXIT}", "step_end:", "\trts"]
    first = {k0: i for i, (_, k0, _) in enumerate(procs)}
    lengths = []                      # RLOAD table lengths: (label, n)
    for k, row in enumerate(program.code):
        op = int(row[C_OP])
        if op == O.RLOAD:
            lengths.append((f"rload_n{k}", int(row[C_C])))
        if k in first:
            text.append(f"proc_{first[k]}:")
        text.append(f"op_{k}:\t| {O.NAMES[op]}  {_where(program, k)}")
        lines = operation_lines(program, k, statements, profile, layout, procs)
        text += [ln if ln.endswith(":") else "\t" + ln for ln in _localize(lines, k)]
    if not profile.structured:
        text += ["step_end:", "\trts"]
    text += ["step_code_end:", "", "\t.data", "\t.balign 4", "step_slots:"]
    for i, w in enumerate(rw):
        kind = "rom" if program.real_is_const[i] else "ram"
        text.append(f"{real_label(i)}:\t.long {int(w):#010x}\t| {kind} {program.real_init[i]!r}")
    for i, w in enumerate(iv):
        text.append(f"{int_label(i)}:\t.long {int(w):#010x}")
    for label, n in lengths:
        text.append(f"{label}:\t.long {int(n)}\t| table length")
    text += ["step_slots_end:", ""]
    return "\n".join(text)


def runtime_sources(arith, profile=None) -> list:
    """The REAL runtime to link with the step: paths or (name, text) pairs (the format's,
    and the code ``profile``'s entries to it)."""
    extra = profile.runtime_sources(_unit(arith)) if profile is not None else []
    return [*_unit(arith).runtime_sources(), *extra]


@dataclasses.dataclass(frozen=True)
class CompiledStep:
    """The step as a linked 68000 image, and where everything is in it.

    ``op_address[k]``: first instruction of operation k; ``end``: the final RTS;
    ``real_base``/``int_base``: addresses of real slot 0 / integer slot 0 (slot i
    is 4 i bytes further); ``slots``/``slots_end``: the slot variables' span.
    ``region_start``/``region_op``: the step's code from ``code_start`` to ``code_end`` in
    regions (sorted start addresses) and the operation each one's clocks belong to
    (:data:`FRAME` for the final RTS); ``registers_a``: A0.. as ``step`` expects them
    (pascal: A5 the globals' base); ``profile``: the code profile.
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
    region_start: np.ndarray = None
    region_op: np.ndarray = None
    code_start: int = 0
    code_end: int = 0
    registers_a: tuple = ()
    profile: object = None

    def region_of(self, pcs: np.ndarray) -> np.ndarray:
        """The operation (or :data:`FRAME`) each address of the step's code belongs to;
        -1 outside it (the runtime's routines)."""
        pcs = np.asarray(pcs, np.int64)
        i = np.searchsorted(self.region_start, pcs, side="right") - 1
        inside = (pcs >= self.code_start) & (pcs < self.code_end) & (i >= 0)
        return np.where(inside, self.region_op[np.maximum(i, 0)], -1)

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
                 base: int = 0x1000, profile=None) -> CompiledStep:
    """Assemble ``step`` for ``arith`` in code ``profile`` (default gcc) and link it with
    that format's runtime."""
    from smc68k.emulator.costs import profiles
    profile = profile or profiles.get()
    src = step_source(program, arith, statements, profile)
    image = toolchain.assemble([*runtime_sources(arith, profile), ("step.s", src)], base=base)
    return locate(program, arith, src, image, profile)


def locate(program: Program, arith: str, src: str, image: Image, profile=None) -> CompiledStep:
    """Where the step of ``src`` (:func:`step_source`) is in a linked ``image`` (the
    flat one of :func:`compile_step`, or a whole firmware's, emulator.rom)."""
    from smc68k.emulator.costs import profiles
    profile = profile or profiles.get()
    arith = _unit(arith).name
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
    straight = not profile.structured
    if np.any(np.diff(op_address) <= 0) or (straight and len(op_address)
                                            and op_address[0] != sym["step"]):
        raise RuntimeError("codegen: operation labels out of order")
    n = program.n_ops
    regions = [(int(a), k) for k, a in enumerate(op_address)] + [(sym["step_end"], FRAME)]
    if not straight and n:        # the step's body: entry, the calls, exit (see the module doc)
        procs = profiles.procedures(program)
        regions += [(sym["step"], 0), (sym["step_exit"], n - 1)]
        regions += [(sym[f"call_{i}"], k0) for i, (_, k0, _) in enumerate(procs)]
    regions.sort()
    return CompiledStep(arith=arith, program=program, source=src, image=image,
                        op_address=op_address, end=sym["step_end"], real_base=real_base,
                        int_base=int_base, slots=sym["step_slots"],
                        slots_end=sym["step_slots_end"],
                        region_start=np.array([a for a, _ in regions], np.int64),
                        region_op=np.array([k for _, k in regions], np.int64),
                        code_start=sym["step"], code_end=sym["step_code_end"],
                        registers_a=(() if straight else (0, 0, 0, 0, 0, sym["step_slots_end"])),
                        profile=profile)
