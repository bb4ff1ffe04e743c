"""Code profiles: which 68000 code the traced step is priced (and compiled) as.

A profile names the shape of the code a compiler makes of the same firmware: the
text of every inline operation, the statement around every runtime call, the
structure of the step (its entry and exit, the firmware's blocks as procedures).
Every tool takes it as ``--code PROFILE``; ``smc68k calibrate`` measures each
profile's texts on the instruction-level 68000 into its own tables (one file per
profile: ``m68000_inline.json`` and ``m68000_inline.pascal.json`` ...), the
executor charges them, ``emulator.codegen`` emits them and ``smc68k verify-step``
runs them.

``gcc``
    The statements as ``m68k-linux-gnu-gcc -m68000 -O2`` emits them for variables at
    absolute long addresses, operands in D0/D1 (FFP) or pushed (lb1sf68), no frame,
    no register saves, one straight-line routine.  The default: every figure and
    test made before the profiles exist is this profile's.
``pascal``
    The code shape of a one-pass Pascal compiler of the early 1980s for the same
    program (``--range-checks on|off`` as Pascal's ``{$R+}``/``{$R-}``, on by
    default).  The documented conventions found are Apple's for Lisa/Macintosh Pascal
    on the 68000 (cited below); no documentation of Oregon Software's Pascal-2,
    Motorola's or Sun's Pascal code generation was at hand, so where Apple's does not
    decide a choice it is named an assumption.  The choices and where they come from:

    - *Variables.*  The controller's variables (state kept from step to step,
      constants, the values one block hands to the next) are the program's globals,
      addressed ``d16(A5)`` (negative offsets from A5, set once at start-up); each
      procedure's own frame is ``LINK A6``.  Apple's documented classic 68K
      conventions for Pascal and C (Inside Macintosh: Mac OS Runtime Architectures,
      ch. 10-11): "global variables ... referenced with negative offsets from A5",
      A6 the frame pointer.  Not an A6 frame for the variables: a procedure per
      block re-links A6, so one frame cannot hold the variables of all blocks and
      the state that outlives the step; they are globals.  ``d16(A5)`` and
      ``d16(A6)`` cost the same clocks (the manual's d16(An) row).
    - *Procedures.*  Each firmware block (``Tracer.block``: sensors, trajectory,
      errors, regressor, switching, law, output; ``runtime`` operations belong to
      the block they run in) is a parameterless procedure the step calls
      (``JSR``), entered with ``LINK A6,#0`` and ``MOVEM.L`` of the registers its
      statements use (D0-D1/A0), left with the reverse ``MOVEM.L``, ``UNLK A6``,
      ``RTS``.  The step itself is a procedure (``LINK A6,#0`` ... ``UNLK A6``; its
      final ``RTS`` is the caller's, not priced, as in ``gcc``).  Callee-saves of
      every register used: an assumption (Apple's convention lets D0-D2/A0-A1 be
      changed; a compiler that saves them is the costlier reading, so the safer
      one for a worst case).
    - *Runtime calls.*  REAL operands pushed left to right (``MOVE.L d16(A5),-(SP)``;
      Apple: "the caller ... passes parameters from left to right"), ``JSR`` an
      entry of the runtime for the Pascal convention, result in D0, the caller
      pops the arguments (``ADDQ.L #8,SP`` / ``LEA 12(SP),SP``: the 68000 has no
      ``RTD``).  Apple's Pascal convention has the callee pop them and the result
      returned on the stack; result in D0 and caller clean-up are this profile's
      choice (an assumption as to any one compiler; the clocks differ by a few
      per call).  SINCOS is a procedure ``sincos(x; var s, c)``: the addresses of
      s and c pushed (``PEA``).  The entry (``emulator/costs/pascal/*.s``, our own
      68000 code) saves with ``MOVEM.L`` every register the routine changes besides
      the result, takes the arguments off the stack and calls the routine.
    - *Range checks.*  Where the firmware indexes a ROM table (RLOAD), ``{$R+}``
      adds ``CHK #n-1,D0`` on the index before it is scaled (the 68000's bound
      check, made for this: MC68000 user manual, CHK; an array index is checked
      against its index type: an index outside it is an error in ISO 7185, indexed-variables).  The firmware's own clamp comes
      first, so the check never traps.  Nothing else is indexed.
    - *Inline integer statements* keep the ``gcc`` instruction shape with the
      operands at ``d16(A5)`` (a one-pass compiler evaluates ``r := a op b`` into
      D0 the same way; an assumption).

    Held against a real compiler, Free Pascal 3.2.2's code for the same law
    (firmware/pascal, ``smc68k pascal --compare``, docs/explanation/pascal.md): a few
    clocks more per call statement, more where FPC calls operators out of line or
    indexes arrays; the profile keeps the one-pass compiler's shape.

>>> p = get("pascal", range_checks=False)      # doctest: +SKIP
>>> p.key, p.sequence(ops.RLOAD)               # doctest: +SKIP
"""
from __future__ import annotations

import dataclasses
import functools
from pathlib import Path

import numpy as np

from smc68k.emulator import ops
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.program import C_BLOCK, C_C, C_LINE

__all__ = ["PROFILES", "DEFAULT", "RANGE_CHECKS", "CodeProfile", "get", "of_program",
           "from_key", "attach", "call_statements", "procedures", "frame_cycles", "machine_code", "C_FRAME", "PASCAL_DIR",
           "BASE_REGISTER", "PROC_ENTRY", "PROC_EXIT", "STEP_ENTRY", "STEP_EXIT", "SAVED"]

PROFILES = ("gcc", "pascal")
DEFAULT = "gcc"
RANGE_CHECKS = ("on", "off")
PASCAL_DIR = Path(__file__).resolve().parent / "pascal"
C_FRAME = C_LINE + 1        # the column machine_code appends: each operation's frame clocks

BASE_REGISTER = "a5"        # the globals' base (pascal)
SAVED = "d0-d1/a0"          # the registers the pascal statements use: what a procedure saves
STEP_ENTRY = "link a6,#0"
STEP_EXIT = "unlk a6"
PROC_ENTRY = f"jsr {{proc}}; link a6,#0; movem.l {SAVED},-(sp)"     # the call, then the callee
PROC_EXIT = f"movem.l (sp)+,{SAVED}; unlk a6; rts"
_NOT_PROCEDURES = ("main", "runtime")   # blocks whose operations run in the enclosing procedure


@dataclasses.dataclass(frozen=True)
class CodeProfile:
    """One code profile: its name and (pascal) whether array indices are checked."""
    name: str = DEFAULT
    range_checks: bool = False

    @property
    def key(self) -> str:
        """The name a program and a trace carry: ``gcc``, ``pascal``, ``pascal-unchecked``."""
        if self.name == "pascal" and not self.range_checks:
            return "pascal-unchecked"
        return self.name

    @property
    def label(self) -> str:
        """For headers: ``gcc`` or ``pascal, range checks on``."""
        if self.name == "gcc":
            return "gcc"
        return f"{self.name}, range checks {'on' if self.range_checks else 'off'}"

    @property
    def structured(self) -> bool:
        """True when the step has procedures and a frame (its operations carry frame clocks)."""
        return self.name == "pascal"

    # -- texts ------------------------------------------------------------------
    def sequence(self, op: int, c: int = 0) -> str:
        """The 68000 text of inline ``op`` (placeholders ``in_a`` ...; IDIFF: port width c)."""
        from smc68k.emulator.costs import statements
        return self._checked(op, statements.sequence(op, c))

    def _checked(self, op: int, text: str) -> str:
        """RLOAD's text with ``{$R+}``'s bound check on the index (``{bound}``: n - 1)."""
        if op == ops.RLOAD and self.range_checks:
            text = text.replace("2: lsl.l #2,d0", "2: chk #{bound},d0; lsl.l #2,d0")
        return text

    def inline(self) -> dict:
        """``{opcode: (text, paths)}`` as ``statements.INLINE`` for this profile (RLOAD's
        check bound: the calibration table's, length 4)."""
        from smc68k.emulator.costs.statements import INLINE
        return {op: (self._checked(op, text).replace("{bound}", "3"), paths)
                for op, (text, paths) in INLINE.items()}

    def table_name(self, default: str) -> str:
        """The file name of a cost table of this profile (``ffp_calls.pascal.json``); the
        call-statement tables have no range-check variant."""
        if self.name == "gcc":
            return default
        stem, ext = default.rsplit(".", 1)
        key = self.key if stem == "m68000_inline" else self.name
        return f"{stem}.{key}.{ext}"

    def operand(self, label: str, offset: int | None, plus: int = 0) -> str:
        """How a statement names a variable: ``label+plus`` (gcc) or ``offset+plus(a5)``."""
        if self.name == "gcc" or offset is None:
            return f"{label}+{plus}" if plus else label
        return f"{offset + plus}({BASE_REGISTER})"

    def statements(self, unit) -> dict:
        """``{opcode: text or f(program, k)}``: every statement the step of ``unit`` is made
        of in this profile (the inline texts and the unit's call statements)."""
        out = {op: self.sequence(op) for op in self.inline()}
        out[ops.IDIFF] = lambda program, k: self.sequence(ops.IDIFF, int(program.code[k, C_C]))
        if self.range_checks:
            out[ops.RLOAD] = lambda program, k: self.sequence(ops.RLOAD).replace(
                "{bound}", str(int(program.code[k, C_C]) - 1))
        out.update(call_statements(unit, self))
        return out

    def runtime_sources(self, unit) -> list:
        """What a compiled step links besides the format's runtime (pascal: its entries)."""
        if self.name == "gcc":
            return []
        return [PASCAL_DIR / f"{unit.name}_entries.s"]


def call_statements(unit, profile: CodeProfile) -> dict:
    """The format unit's call statements in ``profile`` (a unit's ``call_statements`` may
    take the profile; one that does not has the gcc texts only)."""
    import inspect
    fn = unit.call_statements
    if "profile" in inspect.signature(fn).parameters:
        return fn(profile=profile)
    if profile.name != "gcc":
        raise ConfigError("code", f"gcc (format {unit.name} has no {profile.name} call "
                                  f"statements)", profile.name)
    return fn()


@functools.lru_cache(maxsize=8)
def get(name: str = DEFAULT, range_checks=None) -> CodeProfile:
    """The profile ``name`` (:data:`PROFILES`); ``range_checks`` True/False or "on"/"off",
    None: the profile's default (pascal on, gcc off; gcc has none to switch on)."""
    if name not in PROFILES:
        raise ConfigError("code", f"one of {', '.join(PROFILES)}", name)
    if isinstance(range_checks, str):
        if range_checks not in RANGE_CHECKS:
            raise ConfigError("range_checks", "on or off", range_checks)
        range_checks = range_checks == "on"
    if range_checks is None:
        range_checks = name == "pascal"
    if name == "gcc" and range_checks:
        raise ConfigError("range_checks", "off with --code gcc (the C statements check no "
                                          "index; use --code pascal)", "on")
    return CodeProfile(name, bool(range_checks))


def from_key(key: str) -> CodeProfile:
    """The profile a program or trace names (:attr:`CodeProfile.key`)."""
    if key == "pascal-unchecked":
        return get("pascal", False)
    return get(key)


def attach(program, profile: CodeProfile):
    """``program`` priced in ``profile`` (a copy naming it; the same object for gcc)."""
    if getattr(program, "code_profile", DEFAULT) == profile.key:
        return program
    return dataclasses.replace(program, code_profile=profile.key)


def of_program(program) -> CodeProfile:
    """The profile ``program`` is priced in (``gcc`` for a program that names none)."""
    return from_key(getattr(program, "code_profile", DEFAULT) or DEFAULT)


# -- the procedures of a step and their clocks ------------------------------------------------
def procedures(program) -> list:
    """``[(block name, first op, last op), ...]``: the procedures of a pascal step, in order.

    Consecutive operations of one firmware block are one procedure; operations of
    ``main`` and ``runtime`` belong to the procedure they run in (the one before them,
    or the first if none comes before).
    """
    if program.n_ops == 0:
        return []
    names = [program.blocks[int(b)] for b in program.code[:, C_BLOCK]]
    owner, current = [], None
    for n in names:
        if n not in _NOT_PROCEDURES:
            current = n
        owner.append(current)
    first = next((o for o in owner if o is not None), "main")
    owner = [first if o is None else o for o in owner]
    out, start = [], 0
    for k in range(1, len(owner) + 1):
        if k == len(owner) or owner[k] != owner[start]:
            out.append((owner[start], start, k - 1))
            start = k
    return out


def frame_cycles(program, profile: CodeProfile | None = None, table=None) -> np.ndarray:
    """int64 clocks per operation of the step's structure: a procedure's call and entry on
    its first operation, its exit on its last, the step's entry on operation 0 and its
    exit on the last (zeros for ``gcc``).  ``table``: the inline table's ``frame`` section
    (default: the profile's measured table)."""
    profile = of_program(program) if profile is None else profile
    out = np.zeros(program.n_ops, np.int64)
    if not profile.structured or program.n_ops == 0:
        return out
    if table is None:
        from smc68k.emulator.costs import inline
        table = inline.load_json(profile=profile)["frame"]
    for _name, k0, k1 in procedures(program):
        out[k0] += table["proc_entry"]["cycles"]
        out[k1] += table["proc_exit"]["cycles"]
    out[0] += table["step_entry"]["cycles"]
    out[-1] += table["step_exit"]["cycles"]
    return out


def machine_code(program, timed: bool = True) -> np.ndarray:
    """The code array the executor runs: the program's (gcc, or a format that costs no
    68000 time: ``timed`` False), or with a column :data:`C_FRAME` of frame clocks per
    operation (a structured profile)."""
    code = np.ascontiguousarray(program.code)
    profile = of_program(program)
    if not profile.structured or not timed:
        return code
    return np.ascontiguousarray(np.column_stack([code, frame_cycles(program, profile)
                                                 .astype(code.dtype)]))

