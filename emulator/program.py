"""The firmware step as data: a flat, straight-line list of operations.

The firmware is written once in plain arithmetic over :class:`Real` and
:class:`Int` values handed to it by a :class:`Tracer`.  Running it once records
every operation (opcode, operands, result slot, firmware block, source line) in
a :class:`Program`; the executor, the static worst case, the listing and the
range logging all read that one list (docs/ARCHITECTURE.md, "The program").

Reals live in the slots of the active number format, integers in 32-bit
integer slots.  Python control flow on a traced value is refused: a data
dependent choice is an operation (``select``, ``abs``, ``clamp``, ``sgn``).
"""
from __future__ import annotations

import hashlib
import json
import os
import sys
from contextlib import contextmanager
from dataclasses import dataclass, field, replace

import numpy as np
from numba import njit

from smc68k.emulator import ops as O
from smc68k.emulator.errors import integer_within

_FIRMWARE_DIR = os.path.normpath(
    os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "firmware"))

_EMULATOR_DIR = os.path.dirname(os.path.abspath(__file__))

__all__ = ["Program", "Tracer", "Real", "Int", "TraceError", "latched", "SLOT_KINDS",
           "C_OP", "C_DST", "C_A", "C_B", "C_C", "C_BLOCK", "C_LINE"]

# columns of Program.code
C_OP, C_DST, C_A, C_B, C_C, C_BLOCK, C_LINE = range(7)


class TraceError(TypeError):
    """The firmware did something a straight-line 68000 program cannot."""


def _firmware_line():
    """(path, line) of the source line that emitted the current operation.

    The innermost frame in ``firmware/`` (its path relative to the project); for
    code traced from elsewhere (a test, a user's law) the innermost frame outside
    the emulator package (its absolute path).
    """
    f = sys._getframe(1)
    outside = None
    while f is not None:
        path = os.path.normpath(os.path.abspath(f.f_code.co_filename))
        if path.startswith(_FIRMWARE_DIR + os.sep):
            rel = os.path.relpath(path, os.path.dirname(_FIRMWARE_DIR))
            return rel.replace(os.sep, "/"), f.f_lineno
        if outside is None and not path.startswith(_EMULATOR_DIR + os.sep):
            outside = (path, f.f_lineno)
        f = f.f_back
    return outside or ("<unknown>", 0)


class _Value:
    __slots__ = ("tracer", "slot")

    def __init__(self, tracer, slot):
        self.tracer = tracer
        self.slot = slot

    def __bool__(self):
        path, line = _firmware_line()
        raise TraceError(
            f"{path}:{line}: Python control flow on a traced value; the firmware must use "
            f"an operation (select, abs, clamp, sgn) instead of if/while/and/or")

    def __index__(self):
        self.__bool__()

    __int__ = __float__ = __index__


class Real(_Value):
    """A value in the target's REAL format (one slot of the active number format)."""

    def _bin(self, other, opcode, swap=False):
        t = self.tracer
        o = t.real(other)
        a, b = (o, self) if swap else (self, o)
        return t.emit_real(opcode, a.slot, b.slot)

    def __add__(self, o): return self._bin(o, O.ADD)
    def __radd__(self, o): return self._bin(o, O.ADD, swap=True)
    def __sub__(self, o): return self._bin(o, O.SUB)
    def __rsub__(self, o): return self._bin(o, O.SUB, swap=True)
    def __mul__(self, o): return self._bin(o, O.MUL)
    def __rmul__(self, o): return self._bin(o, O.MUL, swap=True)
    def __truediv__(self, o): return self._bin(o, O.DIV)
    def __rtruediv__(self, o): return self._bin(o, O.DIV, swap=True)
    def __neg__(self): return self.tracer.emit_real(O.NEG, self.slot, 0)
    def __abs__(self): return self.tracer.emit_real(O.ABS, self.slot, 0)

    def _refuse(self, *_):
        self.__bool__()

    __lt__ = __le__ = __gt__ = __ge__ = _refuse


class Int(_Value):
    """A 32-bit integer of the 68000 (counts, codes, tick numbers, conditions)."""

    def _bin(self, other, opcode):
        t = self.tracer
        return t.emit_int(opcode, self.slot, t.int_(other).slot)

    def __add__(self, o): return self._bin(o, O.IADD)
    def __sub__(self, o): return self._bin(o, O.ISUB)
    def __and__(self, o): return self._bin(o, O.IAND)
    def __xor__(self, o): return self._bin(o, O.IXOR)

    def _refuse(self, *_):
        self.__bool__()

    __lt__ = __le__ = __gt__ = __ge__ = _refuse


@njit(cache=True)
def latched(value, bits):
    """An input as a latch stores it: a copy, or sign-extended from ``bits`` bits."""
    if bits:
        value &= (1 << bits) - 1
        if value >= 1 << (bits - 1):
            value -= 1 << bits
    return value


# what a slot is (Program.real_kind / int_kind)
SLOT_KINDS = ("const", "table", "state", "input", "value")


@dataclass
class Program:
    """A traced firmware step.

    ``code`` is an int32 array with one row per operation and the columns
    ``C_OP, C_DST, C_A, C_B, C_C, C_BLOCK, C_LINE``.  Real slots and integer
    slots are numbered separately; ``real_init``/``int_init`` give every slot's
    value at power-up (constants and initial state).  Per slot: its kind
    (:data:`SLOT_KINDS`), the index into ``lines`` of the firmware line that
    made it (-1 for none), and a name where the firmware gave one (a probe, an
    input, :meth:`Tracer.name`).  ``capabilities``: what the tracer was allowed
    to use (``"sincos"``: the runtime's own routine).  ``real_range``/``int_range``:
    each slot's observed (min, max) after a run with range logging
    (:meth:`with_ranges`), else None.
    """
    code: np.ndarray
    real_init: np.ndarray          # float64, one per real slot
    int_init: np.ndarray           # int64, one per integer slot
    real_is_const: np.ndarray      # bool
    inputs: dict                   # name -> integer slot written by the board each sample
    outputs: dict                  # name -> integer slot read by the board after the step
    probes: dict                   # name -> ("real"|"int", slot) recorded in the trace
    latches: dict                  # state slot -> (input slot, sign bits) set at power-up
    blocks: list                   # block names, indexed by C_BLOCK
    lines: list                    # (path, line) indexed by C_LINE
    capabilities: frozenset = frozenset()
    real_kind: list = field(default_factory=list)
    int_kind: list = field(default_factory=list)
    real_line: np.ndarray = None   # int32 index into lines, -1 for none
    int_line: np.ndarray = None
    names: dict = field(default_factory=dict)   # ("real"|"int", slot) -> name
    real_range: np.ndarray = None  # (n_real, 2) float64
    int_range: np.ndarray = None   # (n_int, 2) int64
    code_profile: str = "gcc"      # the code it is priced as (emulator.costs.profiles key)

    def __post_init__(self):
        self.capabilities = frozenset(self.capabilities)
        if self.real_line is None:
            self.real_line = np.full(len(self.real_init), -1, np.int32)
        if self.int_line is None:
            self.int_line = np.full(len(self.int_init), -1, np.int32)
        if not self.real_kind:
            self.real_kind = ["const" if c else "value" for c in self.real_is_const]
        if not self.int_kind:
            self.int_kind = ["value"] * len(self.int_init)

    @property
    def native_sincos(self) -> bool:
        return "sincos" in self.capabilities

    def power_up(self, iv) -> None:
        """The board's initialisation: set the latched state from the inputs in ``iv``."""
        for dst, (src, bits) in self.latches.items():
            iv[dst] = latched(int(iv[src]), bits)

    @property
    def n_ops(self) -> int:
        return int(self.code.shape[0])

    def opcode_counts(self) -> dict:
        names, counts = np.unique(self.code[:, C_OP], return_counts=True)
        return {O.NAMES[int(n)]: int(c) for n, c in zip(names, counts)}

    def where(self, line_index: int) -> str:
        """``path:line`` of an index into ``lines`` (``-`` for none)."""
        if line_index < 0:
            return "-"
        path, line = self.lines[int(line_index)]
        return f"{path}:{line}"

    def slot_name(self, kind: str, slot: int) -> str:
        """The firmware's name of a slot, or its kind and line (``value@firmware/law.py:31``)."""
        name = self.names.get((kind, int(slot)))
        if name:
            return name
        kinds = self.real_kind if kind == "real" else self.int_kind
        line = (self.real_line if kind == "real" else self.int_line)[int(slot)]
        return f"{kinds[int(slot)]}@{self.where(line)}"

    def fingerprint(self) -> str:
        """Names the program: 16 hex digits of the hash of its code and its real slots'
        power-up values (a scaling or a range log belongs to the program it names)."""
        h = hashlib.sha256(np.ascontiguousarray(self.code).tobytes())
        h.update(np.ascontiguousarray(self.real_init, np.float64).tobytes())
        return h.hexdigest()[:16]

    def with_ranges(self, real_lo, real_hi, int_lo, int_hi) -> "Program":
        """A copy carrying each slot's observed range (constants: their value)."""
        rr = np.stack([np.asarray(real_lo, float), np.asarray(real_hi, float)], axis=1)
        ir = np.stack([np.asarray(int_lo, np.int64), np.asarray(int_hi, np.int64)], axis=1)
        never = rr[:, 0] > rr[:, 1]                     # never written: its power-up value
        rr[never] = self.real_init[never, None]
        inever = ir[:, 0] > ir[:, 1]
        ir[inever] = self.int_init[inever, None]
        return replace(self, real_range=rr, int_range=ir)

    # -- a file of plain arrays (Trace.save) -----------------------------------
    def to_arrays(self, prefix: str = "program.") -> dict:
        """numpy arrays (no objects) and one JSON string that :meth:`from_arrays` reads back."""
        meta = {"inputs": self.inputs, "outputs": self.outputs,
                "probes": {k: list(v) for k, v in self.probes.items()},
                "latches": [[int(d), int(s), int(b)] for d, (s, b) in self.latches.items()],
                "blocks": self.blocks, "lines": [list(x) for x in self.lines],
                "capabilities": sorted(self.capabilities),
                "real_kind": self.real_kind, "int_kind": self.int_kind,
                "names": [[k, int(sl), n] for (k, sl), n in self.names.items()],
                "code_profile": self.code_profile}
        out = {"code": self.code, "real_init": self.real_init, "int_init": self.int_init,
               "real_is_const": self.real_is_const, "real_line": self.real_line,
               "int_line": self.int_line, "meta": np.array(json.dumps(meta, sort_keys=True))}
        if self.real_range is not None:
            out["real_range"], out["int_range"] = self.real_range, self.int_range
        return {prefix + k: v for k, v in out.items()}

    @classmethod
    def from_arrays(cls, arrays, prefix: str = "program.") -> "Program":
        get = lambda k: arrays[prefix + k]  # noqa: E731
        meta = json.loads(str(get("meta")))
        has_range = (prefix + "real_range") in arrays
        return cls(code=np.asarray(get("code"), np.int32), real_init=np.asarray(get("real_init")),
                   int_init=np.asarray(get("int_init"), np.int64),
                   real_is_const=np.asarray(get("real_is_const"), bool),
                   inputs=meta["inputs"], outputs=meta["outputs"],
                   probes={k: tuple(v) for k, v in meta["probes"].items()},
                   latches={d: (s, b) for d, s, b in meta["latches"]},
                   blocks=meta["blocks"], lines=[tuple(x) for x in meta["lines"]],
                   capabilities=frozenset(meta["capabilities"]), real_kind=meta["real_kind"],
                   int_kind=meta["int_kind"], real_line=np.asarray(get("real_line"), np.int32),
                   int_line=np.asarray(get("int_line"), np.int32),
                   names={(k, sl): n for k, sl, n in meta["names"]},
                   real_range=np.asarray(get("real_range")) if has_range else None,
                   int_range=np.asarray(get("int_range"), np.int64) if has_range else None,
                   code_profile=meta.get("code_profile", "gcc"))


@dataclass
class Tracer:
    """Records the firmware's operations into a :class:`Program`.

    ``capabilities``: what the target's REAL runtime offers beyond the primitive
    operations (the number format's ``capabilities``); ``"sincos"`` means it has
    its own sine/cosine routine (one ``SINCOS`` call), otherwise the firmware's
    runtime library builds them from the primitives.
    """
    capabilities: frozenset = frozenset()
    _code: list = field(default_factory=list)
    _real_init: list = field(default_factory=list)
    _real_const: list = field(default_factory=list)
    _int_init: list = field(default_factory=list)
    _real_consts: dict = field(default_factory=dict)
    _int_consts: dict = field(default_factory=dict)
    _inputs: dict = field(default_factory=dict)
    _outputs: dict = field(default_factory=dict)
    _probes: dict = field(default_factory=dict)
    _latches: dict = field(default_factory=dict)
    _blocks: list = field(default_factory=lambda: ["main"])
    _block: int = 0
    _lines: dict = field(default_factory=dict)
    _real_kind: list = field(default_factory=list)
    _int_kind: list = field(default_factory=list)
    _real_line: list = field(default_factory=list)
    _int_line: list = field(default_factory=list)
    _names: dict = field(default_factory=dict)

    def __post_init__(self):
        self.capabilities = frozenset(self.capabilities)

    @property
    def native_sincos(self) -> bool:
        """True when the runtime has its own sine/cosine routine."""
        return "sincos" in self.capabilities

    # -- slots -------------------------------------------------------------
    def _line_index(self) -> int:
        where = _firmware_line()
        return self._lines.setdefault(where, len(self._lines))

    def _new_real(self, init=0.0, const=False, kind=None) -> Real:
        self._real_init.append(float(init))
        self._real_const.append(const)
        self._real_kind.append(kind or ("const" if const else "value"))
        self._real_line.append(-1 if const else self._line_index())
        return Real(self, len(self._real_init) - 1)

    def _new_int(self, init=0, kind="value") -> Int:
        self._int_init.append(int(init))
        self._int_kind.append(kind)
        self._int_line.append(-1 if kind in ("const", "input") else self._line_index())
        return Int(self, len(self._int_init) - 1)

    def name(self, value, name: str):
        """Give ``value`` a name (shown by the listing, the range log and the scaling); returns it."""
        if isinstance(value, Real):
            self._names.setdefault(("real", value.slot), name)
        elif isinstance(value, Int):
            self._names.setdefault(("int", value.slot), name)
        return value

    def real(self, x) -> Real:
        """A traced real, or a ROM constant for a Python number."""
        if isinstance(x, Real):
            if x.tracer is not self:
                raise TraceError("value from another trace")
            return x
        if isinstance(x, Int):
            return self.to_real(x)
        if isinstance(x, (int, float, np.floating, np.integer)) and not isinstance(x, bool):
            key = float(x)
            key_bits = np.float64(key).tobytes()
            if key_bits not in self._real_consts:
                self._real_consts[key_bits] = self._new_real(key, const=True)
            return self._real_consts[key_bits]
        raise TraceError(f"cannot use {type(x).__name__} as a REAL")

    def int_(self, n) -> Int:
        """A traced integer, or a ROM constant for a Python int."""
        if isinstance(n, Int):
            return n
        if isinstance(n, (int, np.integer)) and not isinstance(n, bool):
            n = int(n)
            if not -2**31 <= n < 2**31:
                raise TraceError(f"integer constant {n} does not fit 32 bits")
            if n not in self._int_consts:
                self._int_consts[n] = self._new_int(n, kind="const")
            return self._int_consts[n]
        raise TraceError(f"cannot use {type(n).__name__} as an integer")

    const = real
    iconst = int_

    # -- the board's side of the program ----------------------------------
    def input(self, name: str) -> Int:
        """An integer the board writes before each step (a port or the tick count)."""
        if name in self._inputs:
            return Int(self, self._inputs[name])
        v = self._new_int(0, kind="input")
        self._inputs[name] = v.slot
        self._names[("int", v.slot)] = name
        return v

    def output(self, name: str, value: Int) -> None:
        """An integer the board reads after the step (a D/A code)."""
        self._outputs[name] = self.int_(value).slot

    def probe(self, name: str, value) -> None:
        """Record ``value`` in the trace each sample (no cost: the host reads RAM)."""
        if isinstance(value, (float, np.floating)):
            value = self.real(value)                 # a constant, e.g. a set point
        if isinstance(value, Real):
            self._probes[name] = ("real", value.slot)
        else:
            value = self.int_(value)
            self._probes[name] = ("int", value.slot)
        self.name(value, name)

    def state_int(self, init: int = 0, latch: str | None = None, signed_bits: int = 0) -> Int:
        """A RAM integer that keeps its value from one step to the next.

        With ``latch``, the board's initialisation sets it at power-up from that
        input (the encoder reading taken before the first sample): a copy, or with
        ``signed_bits`` the reading sign-extended from that many bits.
        """
        v = self._new_int(init, kind="state")
        if latch is not None:
            self._latches[v.slot] = (self.input(latch).slot, int(signed_bits))
        return v

    def state_real(self, init: float = 0.0) -> Real:
        """A RAM real that keeps its value from one step to the next."""
        return self._new_real(init, kind="state")

    def store(self, state, value) -> None:
        """``state := value`` (a copy into a persistent variable)."""
        if isinstance(state, Real):
            self._emit(O.RMOV, state.slot, self.real(value).slot)
        else:
            self._emit(O.IMOV, state.slot, self.int_(value).slot)

    @contextmanager
    def block(self, name: str):
        """Attribute the operations inside to the firmware block ``name``."""
        if name not in self._blocks:
            self._blocks.append(name)
        saved, self._block = self._block, self._blocks.index(name)
        try:
            yield
        finally:
            self._block = saved

    # -- operations ----------------------------------------------------------
    def _emit(self, opcode, dst, a=0, b=0, c=0):
        self._code.append((opcode, dst, a, b, c, self._block, self._line_index()))

    def emit_real(self, opcode, a, b) -> Real:
        r = self._new_real()
        self._emit(opcode, r.slot, a, b)
        return r

    def emit_int(self, opcode, a, b, c=0) -> Int:
        r = self._new_int()
        self._emit(opcode, r.slot, a, b, c)
        return r

    def cmp(self, a, b) -> Int:
        """-1, 0 or 1 as a < b, a = b, a > b (one runtime compare)."""
        r = self._new_int()
        self._emit(O.CMP, r.slot, self.real(a).slot, self.real(b).slot)
        return r

    def lt(self, a, b) -> Int:
        """1 if a < b else 0."""
        return self.negative(self.cmp(a, b))

    def negative(self, n) -> Int:
        """1 if the integer n is < 0 else 0."""
        return self.emit_int(O.ILT, self.int_(n).slot, 0)

    def is_zero(self, n) -> Int:
        """1 if the integer n is 0 else 0."""
        return self.emit_int(O.IEQ0, self.int_(n).slot, 0)

    def select(self, cond, a, b) -> Real:
        """``a`` if the integer ``cond`` is non-zero, else ``b`` (a branch and a move)."""
        r = self._new_real()
        self._emit(O.RSEL, r.slot, self.int_(cond).slot, self.real(a).slot, self.real(b).slot)
        return r

    def to_real(self, n) -> Real:
        """Integer -> REAL (runtime conversion)."""
        r = self._new_real()
        self._emit(O.I2F, r.slot, self.int_(n).slot)
        return r

    def to_int(self, x) -> Int:
        """REAL -> integer, truncated toward zero, saturated to 32 bits (runtime conversion)."""
        r = self._new_int()
        self._emit(O.F2I, r.slot, self.real(x).slot)
        return r

    def diff(self, new, old, bits: int) -> Int:
        """(new - old) mod 2^bits sign-extended: the wrap-safe difference of ``bits``-wide
        counts (8 to 32; the 68000 text of each width: emulator.costs.statements)."""
        from smc68k.emulator.peripherals import ENCODER_BITS
        integer_within("bits", bits, *ENCODER_BITS)
        return self.emit_int(O.IDIFF, self.int_(new).slot, self.int_(old).slot, int(bits))

    def count_difference(self, new, old) -> Int:
        """The wrap-safe difference of two readings of the paper's 16-bit encoder port
        (:meth:`diff` for any width)."""
        return self.diff(new, old, 16)

    def clamp(self, n, lo: int, hi: int) -> Int:
        """min(max(n, lo), hi) on integers."""
        return self.emit_int(O.ICLAMP, self.int_(n).slot, self.int_(lo).slot, self.int_(hi).slot)

    def rom_table(self, values):
        """A table of REAL constants in consecutive ROM words; index it with :meth:`lookup`."""
        values = [float(v) for v in values]
        if not values:
            raise TraceError("empty ROM table")
        base = len(self._real_init)
        for v in values:
            self._new_real(v, const=True, kind="table")
        return (base, len(values))

    def lookup(self, table, index) -> Real:
        """``table[index]``, the index clamped to the table (an indexed MOVE.L from ROM)."""
        base, n = table
        r = self._new_real()
        self._emit(O.RLOAD, r.slot, base, self.int_(index).slot, n)
        return r

    def sincos(self, x):
        """(sin x, cos x) by the runtime's own routine (one call)."""
        s, c = self._new_real(), self._new_real()
        self._emit(O.SINCOS, s.slot, self.real(x).slot, 0, c.slot)
        return s, c

    # -- result ------------------------------------------------------------
    def program(self) -> Program:
        code = np.array(self._code, dtype=np.int32).reshape(-1, 7)
        lines = [None] * len(self._lines)
        for where, i in self._lines.items():
            lines[i] = where
        return Program(
            code=code,
            real_init=np.array(self._real_init, dtype=np.float64),
            int_init=np.array(self._int_init, dtype=np.int64),
            real_is_const=np.array(self._real_const, dtype=bool),
            inputs=dict(self._inputs), outputs=dict(self._outputs),
            probes=dict(self._probes), latches=dict(self._latches), blocks=list(self._blocks),
            lines=lines, capabilities=self.capabilities, real_kind=list(self._real_kind),
            int_kind=list(self._int_kind), real_line=np.array(self._real_line, np.int32),
            int_line=np.array(self._int_line, np.int32), names=dict(self._names))
