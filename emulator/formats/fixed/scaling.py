"""A scaling: one fraction length per real slot of a program, proposed from observed ranges.

The proposal follows the established tools: a value whose largest magnitude is
``M`` needs ``I = floor(log2 M) + 1`` integer bits (so ``|v| < 2^I``); with a
safety margin of ``m`` bits its fraction length in a ``w``-bit signed word is
``w - 1 - I - m``.  Constants get no margin (their value is known).  Slots that
inline code copies word for word (``RMOV``, ``RSEL``, ``RLOAD``: a move of a
REAL word, no rescaling) must share a format, so they are grouped and the
group takes the smallest fraction length of its members; a zero constant is
left out of the groups (the word 0 is 0 in every format).  Sine and cosine
results are held to ``w - 2`` fraction bits (the table's ±1 must fit).
"""
from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass

import numpy as np

from emulator import ops as O
from emulator.errors import ConfigError, require

from .specialize import FRAC_MAX_WORDS, FRAC_MIN_WORDS

__all__ = ["Scaling", "fingerprint", "copy_groups", "propose", "integer_bits"]


def fingerprint(program) -> str:
    """Names the program a scaling belongs to (its code and its slots' power-up values)."""
    h = hashlib.sha256(np.ascontiguousarray(program.code).tobytes())
    h.update(np.ascontiguousarray(program.real_init, np.float64).tobytes())
    return h.hexdigest()[:16]


@dataclass(frozen=True)
class Scaling:
    """Fraction lengths per real slot for one program (``fingerprint``) and word length."""
    word_bits: int
    frac: tuple
    fingerprint: str
    margin_bits: int = 0

    def check(self, program) -> None:
        fp = fingerprint(program)
        if fp != self.fingerprint or len(self.frac) != len(program.real_init):
            raise ConfigError("scaling", f"a scaling of this program (fingerprint {fp}, "
                                         f"{len(program.real_init)} real slots; run smc68k scale "
                                         f"again)", f"{self.fingerprint}, {len(self.frac)} slots")

    def to_json(self) -> dict:
        return {"word_bits": self.word_bits, "margin_bits": self.margin_bits,
                "fingerprint": self.fingerprint, "frac": list(self.frac)}

    @classmethod
    def from_json(cls, doc: dict) -> "Scaling":
        try:
            return cls(int(doc["word_bits"]), tuple(int(f) for f in doc["frac"]),
                       str(doc["fingerprint"]), int(doc.get("margin_bits", 0)))
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError("scaling", "a scaling file written by smc68k scale "
                                         "(word_bits, frac, fingerprint)", repr(exc)) from None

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


def propose(program, max_abs, word_bits: int = 32, margin_bits: int = 2) -> Scaling:
    """The fraction length of each real slot from its largest magnitude ``max_abs``."""
    require(word_bits in (16, 32), "word_bits", "16 or 32", word_bits)
    require(isinstance(margin_bits, int) and 0 <= margin_bits < word_bits - 1, "margin_bits",
            f"an integer 0 .. {word_bits - 2}", margin_bits)
    max_abs = np.asarray(max_abs, float)
    n = len(program.real_init)
    require(max_abs.shape == (n,), "ranges", f"one magnitude per real slot ({n})", max_abs.shape)
    lo, hi = FRAC_MIN_WORDS * word_bits, FRAC_MAX_WORDS * word_bits
    frac = []
    for s in range(n):
        const = bool(program.real_is_const[s])
        m = 0 if const else margin_bits
        f = word_bits - 1 - integer_bits(max_abs[s]) - m
        frac.append(min(max(f, lo), hi))
    trig = set()
    for op, d, a, b, c in program.code[:, :5]:
        if op == O.SINCOS:
            trig.update((int(d), int(c)))
    groups = copy_groups(program)
    best = {}
    for s, g in enumerate(groups):
        f = min(frac[s], word_bits - 2) if s in trig else frac[s]
        best[g] = min(best.get(g, f), f)
    frac = [best[g] for g in groups]
    return Scaling(word_bits, tuple(frac), fingerprint(program), margin_bits)

