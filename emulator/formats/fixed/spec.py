"""FixedSpec: one fixed-point format (word length, fraction length, rounding, overflow)."""
from __future__ import annotations

from dataclasses import dataclass

from smc68k.emulator.errors import require

from .specialize import FRAC_MAX_WORDS, FRAC_MIN_WORDS, OVERFLOW, ROUNDING

__all__ = ["FixedSpec", "WORD_BITS"]

#: Word lengths: the 68000's byte, word and long.
WORD_BITS = (8, 16, 32)


def _is_int(x) -> bool:
    return isinstance(x, int) and not isinstance(x, bool)


@dataclass(frozen=True)
class FixedSpec:
    """A two's-complement (or unsigned) word of ``word_bits`` with ``frac_bits`` fraction bits.

    A word ``w`` (held as the integer value of the word) stands for
    ``w · 2^-frac_bits``.  Results put into this format are rounded per
    ``rounding`` and fitted per ``overflow`` (emulator.formats.fixed.specialize).

    Parameters
    ----------
    word_bits : int
        8, 16 or 32.
    frac_bits : int
        Fraction length, ``-word_bits .. 2 * word_bits`` (negative: the lsb is
        ``2^-frac_bits`` > 1; above ``word_bits``: every value is below 1/2).
    signed : bool
        Two's complement (default) or unsigned.
    rounding : str
        ``"floor"``, ``"zero"``, ``"nearest"`` (ties away from zero), ``"even"``.
    overflow : str
        ``"saturate"`` or ``"wrap"``.
    """

    word_bits: int
    frac_bits: int
    signed: bool = True
    rounding: str = "nearest"
    overflow: str = "saturate"

    def __post_init__(self):
        require(_is_int(self.word_bits) and self.word_bits in WORD_BITS, "word_bits",
                "one of 8, 16, 32", self.word_bits)
        lo, hi = FRAC_MIN_WORDS * self.word_bits, FRAC_MAX_WORDS * self.word_bits
        require(_is_int(self.frac_bits) and lo <= self.frac_bits <= hi, "frac_bits",
                f"an integer {lo} .. {hi} for {self.word_bits}-bit words", self.frac_bits)
        require(isinstance(self.signed, bool), "signed", "True or False", self.signed)
        require(self.rounding in ROUNDING, "rounding", "one of " + ", ".join(ROUNDING), self.rounding)
        require(self.overflow in OVERFLOW, "overflow", "one of " + ", ".join(OVERFLOW), self.overflow)

    @property
    def min_word(self) -> int:
        return -(1 << (self.word_bits - 1)) if self.signed else 0

    @property
    def max_word(self) -> int:
        return (1 << (self.word_bits - 1)) - 1 if self.signed else (1 << self.word_bits) - 1

    @property
    def lsb(self) -> float:
        """The value of one unit in the last place, ``2^-frac_bits`` (exact)."""
        return 2.0 ** -self.frac_bits

    @property
    def min_value(self) -> float:
        return self.min_word * self.lsb

    @property
    def max_value(self) -> float:
        return self.max_word * self.lsb

    @property
    def rounding_code(self) -> int:
        return ROUNDING[self.rounding]

    @property
    def overflow_code(self) -> int:
        return OVERFLOW[self.overflow]

    @property
    def out_args(self) -> tuple:
        """``(wo, fo, so, rnd, ovf)``: this format as the kernels take an output format."""
        return (self.word_bits, self.frac_bits, int(self.signed), self.rounding_code,
                self.overflow_code)

    def words_what(self) -> str:
        return f"words of {self}: integers {self.min_word} .. {self.max_word}"

    def __str__(self) -> str:
        kind = "" if self.signed else "u"
        return f"{kind}fix{self.word_bits}.{self.frac_bits} ({self.rounding}, {self.overflow})"
