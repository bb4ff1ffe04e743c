"""A scaling: a word and fraction length per real slot of a program, proposed from ranges.

The proposal follows the established tools: a value whose largest magnitude is
``M`` needs ``I = floor(log2 M) + 1`` integer bits (so ``|v| < 2^I``); with a
safety margin of ``m`` bits its fraction length in a ``w``-bit signed word is
``w - 1 - I - m``.  Constants get no margin (their value is known).  Slots that
inline code copies word for word (``RMOV``, ``RSEL``, ``RLOAD``: a move of a
REAL word, no rescaling) must share a format, so they are grouped and the
group takes the smallest fraction length of its members; a zero constant is
left out of the groups (the word 0 is 0 in every format).  Sine and cosine
results are held to ``w - 2`` fraction bits (the table's ±1 must fit).  The word
length is one for every slot, or chosen per slot (:func:`propose`: 16 bits unless the
value needs 32).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np

from smc68k.emulator import ops as O
from smc68k.emulator.errors import ConfigError, require

from .native import common_fraction
from .specialize import FRAC_MAX_WORDS, FRAC_MIN_WORDS, OVERFLOW, ROUNDING

__all__ = ["Scaling", "fingerprint", "copy_groups", "propose", "integer_bits", "CONST_REL_16",
           "SAFE_MARGIN_BITS"]


def fingerprint(program) -> str:
    """Names the program a scaling belongs to (its code and its slots' power-up values)."""
    return program.fingerprint()


@dataclass(frozen=True)
class Scaling:
    """Per real slot of one program (``fingerprint``): word length, fraction length, and
    optionally rounding, overflow action and whether its code checks for overflow.

    ``words`` may be given as one word length for every slot.  Empty ``rounding`` /
    ``overflow`` / ``saturates`` leave those to the format unit; ``why`` says, per slot,
    why the proposal chose its word length.
    """
    words: tuple
    frac: tuple
    fingerprint: str
    margin_bits: int = 0
    rounding: tuple = ()
    overflow: tuple = ()
    saturates: tuple = ()
    why: tuple = ()

    def __post_init__(self):
        if isinstance(self.words, int):
            object.__setattr__(self, "words", (self.words,) * len(self.frac))
        object.__setattr__(self, "words", tuple(int(w) for w in self.words))
        n = len(self.frac)
        for name in ("words", "rounding", "overflow", "saturates", "why"):
            got = getattr(self, name)
            if name != "words" and not got:
                continue
            require(len(got) == n, name, f"one entry per real slot ({n})", len(got))
        bad = [w for w in self.words if w not in (16, 32)]
        require(not bad, "words", "word lengths of 16 or 32", bad[:1])
        bad = [r for r in self.rounding if r not in ROUNDING]
        require(not bad, "rounding", "one of " + ", ".join(ROUNDING), bad[:1])
        bad = [o for o in self.overflow if o not in OVERFLOW]
        require(not bad, "overflow", "one of " + ", ".join(OVERFLOW), bad[:1])

    @property
    def word_bits(self):
        """The one word length of every slot, or None for a mixed scaling."""
        kinds = set(self.words)
        return kinds.pop() if len(kinds) == 1 else None

    def check(self, program) -> None:
        fp = fingerprint(program)
        if fp != self.fingerprint or len(self.frac) != len(program.real_init):
            raise ConfigError("scaling", f"a scaling of this program (fingerprint {fp}, "
                                         f"{len(program.real_init)} real slots; run smc68k scale "
                                         f"again)", f"{self.fingerprint}, {len(self.frac)} slots")

    def to_json(self) -> dict:
        out = {"words": list(self.words), "margin_bits": self.margin_bits,
               "fingerprint": self.fingerprint, "frac": list(self.frac)}
        for name in ("rounding", "overflow", "saturates", "why"):
            if getattr(self, name):
                out[name] = list(getattr(self, name))
        return out

    @classmethod
    def from_json(cls, doc: dict) -> "Scaling":
        try:
            frac = tuple(int(f) for f in doc["frac"])
            words = doc["words"] if "words" in doc else int(doc["word_bits"])
            return cls(words, frac, str(doc["fingerprint"]), int(doc.get("margin_bits", 0)),
                       tuple(str(r) for r in doc.get("rounding", ())),
                       tuple(str(o) for o in doc.get("overflow", ())),
                       tuple(bool(v) for v in doc.get("saturates", ())),
                       tuple(str(w) for w in doc.get("why", ())))
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError("scaling", "a scaling file written by smc68k scale "
                                         "(words, frac, fingerprint)", repr(exc)) from None

    @classmethod
    def load(cls, path) -> "Scaling":
        try:
            with open(path) as f:
                doc = json.load(f)
        except (OSError, ValueError) as exc:
            raise ConfigError("scaling", "a readable JSON file written by smc68k scale",
                              f"{path}: {exc}") from None
        return cls.from_json(doc.get("scaling", doc))


def integer_bits(m: float) -> int:
    """Integer bits ``I`` of a signed word holding magnitudes up to ``m`` (``m < 2^I``)."""
    if not m > 0 or not math.isfinite(m):
        return 0 if m == 0 else 64
    return math.floor(math.log2(m)) + 1


class _Groups:
    def __init__(self, n):
        self.parent = list(range(n))

    def find(self, i):
        while self.parent[i] != i:
            self.parent[i] = self.parent[self.parent[i]]
            i = self.parent[i]
        return i

    def union(self, i, j):
        self.parent[self.find(i)] = self.find(j)


def copy_groups(program) -> list:
    """The group (a representative slot) of every real slot: slots copied word for word."""
    g = _Groups(len(program.real_init))
    zero = {s for s in range(len(program.real_init))
            if program.real_is_const[s] and program.real_init[s] == 0.0}
    for op, d, a, b, c in program.code[:, :5]:
        if op == O.RMOV:
            members = [a]
        elif op == O.RSEL:
            members = [b, c]
        elif op == O.RLOAD:
            members = list(range(a, a + c))
        else:
            continue
        for s in members:
            if s not in zero:
                g.union(int(s), int(d))
    return [g.find(s) for s in range(len(program.real_init))]


#: Margin bits from which the proposal rules overflow out (its code needs no saturation check).
SAFE_MARGIN_BITS = 1
#: A constant whose 16-bit word would be off by more than this share of its value takes 32.
CONST_REL_16 = 2.0 ** -12


def _frac(m, w, margin):
    """The fraction length that holds magnitudes up to ``m`` in ``w`` bits with ``margin``."""
    return w - 1 - integer_bits(m) - margin


def _word_frac(m, w, margin):
    """:func:`_frac` within the fraction lengths a ``w``-bit word admits (specialize item 5)."""
    return min(max(_frac(m, w, margin), FRAC_MIN_WORDS * w), FRAC_MAX_WORDS * w)


def _counts(program, max_abs, margins) -> dict:
    """Real slots that carry an integer exactly: an I2F result whose integer a 16-bit word
    cannot hold to one unit, and what a chain of constant gains and offsets makes of it
    (a sensor reading in radians, a speed).  ``{slot: why}``."""
    const = program.real_is_const
    out = {}
    for k, (op, d, a, b, c) in enumerate(program.code[:, :5]):
        d, a, b = int(d), int(a), int(b)
        if op == O.I2F and _frac(max_abs[d], 16, int(margins[d])) < 0:
            out[d] = f"the integer of op {k} (i2f) to one unit: 32 bits"
        elif op in (O.MUL, O.ADD, O.SUB):
            for x, y in ((a, b), (b, a)):
                if x in out and const[y]:
                    out[d] = f"op {k} ({O.NAMES[int(op)]}) of a count by a constant: 32 bits"
                    break
    return out


def _word_lengths(program, max_abs, margins) -> tuple:
    """The proposal's word length of each slot and why (see :func:`propose`), with
    ``margins[s]`` margin bits for slot ``s``."""
    counts = _counts(program, max_abs, margins)
    words, why = [], []
    for s in range(len(program.real_init)):
        m = float(max_abs[s])
        if s in counts:
            words.append(32), why.append(counts[s])
        elif program.real_is_const[s] and m > 0:
            f = _word_frac(m, 16, 0)
            err = abs(round(m * 2.0 ** f) * 2.0 ** -f - m) / m
            if err > CONST_REL_16:
                words.append(32), why.append(f"a constant 16 bits hold to {err:.1e} of its value")
            else:
                words.append(16), why.append("a constant 16 bits hold")
        elif _frac(m, 16, int(margins[s])) < 16 * FRAC_MIN_WORDS:
            words.append(32), why.append("a range beyond a 16-bit word's fraction lengths")
        else:
            words.append(16), why.append(f"the range and {int(margins[s])} margin bits fit "
                                         f"16 bits")
    return words, why


def _shared(frac, groups) -> list:
    """Each copy group's smallest fraction length, for every member."""
    best = {}
    for s, g in enumerate(groups):
        best[g] = min(best.get(g, frac[s]), frac[s])
    return [best[g] for g in groups]


def _sums_in_a_long(program, max_abs, words, frac, groups, proved) -> list:
    """Fraction lengths with which every sum into a proved value fits its 32-bit register.

    The code adds at the operands' common fraction ``g`` (:func:`.native.common_fraction`)
    before it rescales to the result's: a result that fits its word can still have
    overflowed the long there, and a proved value's code checks nothing.  So where
    ``2^(31 - g)`` does not exceed the result's magnitude, the finer operands give up
    fraction bits (a guard bit, as a programmer keeps one) until it does.
    """
    frac = list(frac)
    rows = [(int(d), int(a), int(b)) for op, d, a, b in program.code[:, :4].tolist()
            if op in (O.ADD, O.SUB) and proved[int(d)]]
    changed = True
    while changed:
        changed = False
        for d, a, b in rows:
            g, _, _ = common_fraction(frac[a], words[a], frac[b], words[b])
            room = 31 - integer_bits(float(max_abs[d]))
            if g > room:
                for x in (a, b):
                    if frac[x] > room:
                        frac[x] = room
                frac = _shared(frac, groups)
                changed = True
    return frac


def propose(program, max_abs, word_bits=None, margin_bits: int = 2, rounding=None,
            overflow=None, proved=False, words=None) -> Scaling:
    """The word and fraction length of each real slot from its largest magnitude ``max_abs``.

    ``word_bits`` 16 or 32 gives every slot that word; None (mixed) gives 16 bits where
    the value's range with the margin fits and its resolution suffices, 32 where it does
    not: the values that carry an encoder count (an integer a 16-bit word cannot hold to
    one unit, and its images under constant gains and offsets: the sensor readings),
    constants a 16-bit word holds to less than 2^-12 of their value, ranges beyond a
    word's fraction lengths.  Slots copied word for word share one format (the longer
    word, the smaller fraction length).  ``rounding``/``overflow``: one mode for every
    slot, recorded in the scaling (None: left to the unit).  With at least
    :data:`SAFE_MARGIN_BITS` margin bits the logged ranges rule overflow out, so the
    values' code needs no saturation check (``saturates`` False); so do ``proved``
    magnitudes (bounds of every value the format can compute: static ranges plus the
    round-off), with no margin: ``proved`` is one flag, or one per real slot.  ``words``
    sets each slot's word length instead (a word-length search's choice).
    """
    require(word_bits in (None, 16, 32), "word_bits", "16, 32 or None (per value)", word_bits)
    top = 30 if word_bits is None else word_bits - 2
    require(isinstance(margin_bits, int) and 0 <= margin_bits <= top, "margin_bits",
            f"an integer 0 .. {top}", margin_bits)
    max_abs = np.asarray(max_abs, float)
    n = len(program.real_init)
    require(max_abs.shape == (n,), "ranges", f"one magnitude per real slot ({n})", max_abs.shape)
    proved = np.broadcast_to(np.asarray(proved, bool), (n,))
    margins = np.where(proved | np.asarray(program.real_is_const, bool), 0, margin_bits)
    if words is not None:
        require(word_bits is None and len(words) == n and set(words) <= {16, 32}, "words",
                f"16 or 32 for each of the {n} real slots, with no one word length", words)
        words, why = [int(w) for w in words], [f"chosen: {w} bits" for w in words]
    elif word_bits is None:
        words, why = _word_lengths(program, max_abs, margins)
    else:
        words, why = [word_bits] * n, [f"--word-bits {word_bits}"] * n
    groups = copy_groups(program)
    widest = {}
    for s, g in enumerate(groups):
        widest[g] = max(widest.get(g, 16), words[s])
    for s, g in enumerate(groups):
        if words[s] != widest[g]:
            words[s], why[s] = widest[g], f"copied word for word with slot {g}: its word"
    trig = set()
    for op, d, a, b, c in program.code[:, :5]:
        if op == O.SINCOS:
            trig.update((int(d), int(c)))
    frac = []
    for s in range(n):
        w = words[s]
        f = _word_frac(max_abs[s], w, int(margins[s]))
        frac.append(min(f, w - 2) if s in trig else f)
    frac = _shared(frac, groups)
    if proved.any():
        frac = _sums_in_a_long(program, max_abs, words, frac, groups, proved)
    # a value with margin bits is at most half its word's range in the logged runs: its code
    # need not check for overflow (an overflow there wraps, and is counted)
    saturates = tuple(bool(margin_bits < SAFE_MARGIN_BITS and not proved[s]) for s in range(n))
    why = [w.replace("and 0 margin bits", "(proved)") if proved[s] else w
           for s, w in enumerate(why)]
    return Scaling(tuple(words), tuple(frac), fingerprint(program), margin_bits,
                   (rounding,) * n if rounding else (), (overflow,) * n if overflow else (),
                   saturates, tuple(why))
