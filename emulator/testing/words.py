"""Strategies for words of the number formats, their special classes drawn on purpose."""
from __future__ import annotations

from hypothesis import strategies as st

from smc68k.emulator.errors import require
from smc68k.emulator.formats.ffp import LARGEST as FFP_LARGEST
from smc68k.emulator.formats.fixed import FixedSpec
from smc68k.emulator.formats.fixed.spec import WORD_BITS as FIXED_WORD_BITS
from smc68k.emulator.formats.fixed.specialize import FRAC_MAX_WORDS, FRAC_MIN_WORDS, OVERFLOW, ROUNDING
from smc68k.emulator.formats.ieee32 import DEFAULT_NAN

__all__ = ["ffp_words", "ieee32_words", "fixed_specs", "fixed_words", "FFP_KINDS",
           "IEEE32_KINDS"]

#: Classes of FFP words :func:`ffp_words` draws from.
FFP_KINDS = ("zero", "extreme", "smallest_exponent", "largest_exponent", "general")
#: Classes of binary32 words :func:`ieee32_words` draws from.
IEEE32_KINDS = ("zero", "subnormal", "normal", "infinity", "nan", "extreme")

_FFP_MANT = st.integers(1 << 23, (1 << 24) - 1)       # top bit set: 0.5 <= m / 2^24 < 1
_SIGN = st.sampled_from([0, 1])


def _kinds(name, kinds, allowed):
    kinds = tuple(kinds)
    require(bool(kinds) and set(kinds) <= set(allowed), name,
            f"a non-empty selection of {', '.join(allowed)}", kinds)
    return kinds


def _ffp(mant, sign, exp):
    return (mant << 8) | (sign << 7) | exp


def ffp_words(kinds=FFP_KINDS):
    """Motorola FFP words (ints 0 .. 2^32 - 1), each of the chosen classes drawn on purpose.

    ``zero``: the one zero, 0; ``extreme``: the largest magnitudes (``0xFFFFFF7F`` and its
    negative) and the smallest (mantissa 2^23, exponent 0: ±2^-65); ``smallest_exponent``
    and ``largest_exponent``: any mantissa and sign at exponent 0 and 1, 126 and 127 (where
    results underflow and overflow); ``general``: any well-formed word (mantissa top bit
    set).  Only well-formed words are drawn (FFP has no other zero, no NaN, no infinity).

    Parameters
    ----------
    kinds : sequence of str
        A selection of :data:`FFP_KINDS`.

    Returns
    -------
    SearchStrategy of int

    Examples
    --------
    >>> from hypothesis import given
    >>> from smc68k.emulator.formats import ffp
    >>> @given(ffp_words(kinds=("general",)))
    ... def test_negation_is_exact(w):
    ...     assert ffp.decode(ffp.neg(w)) == -ffp.decode(w)
    >>> test_negation_is_exact()
    """
    kinds = _kinds("kinds", kinds, FFP_KINDS)
    table = {
        "zero": st.just(0),
        "extreme": st.sampled_from([FFP_LARGEST, FFP_LARGEST | 0x80, _ffp(1 << 23, 0, 0),
                                    _ffp(1 << 23, 1, 0)]),
        "smallest_exponent": st.builds(_ffp, _FFP_MANT, _SIGN, st.sampled_from([0, 1])),
        "largest_exponent": st.builds(_ffp, _FFP_MANT, _SIGN, st.sampled_from([126, 127])),
        "general": st.builds(_ffp, _FFP_MANT, _SIGN, st.integers(0, 127)),
    }
    return st.one_of([table[k] for k in kinds])


#: (exponent field, fraction) of the largest finite, the smallest normal, the largest and
#: the smallest subnormal magnitude.
_B32_EXTREMES = [(254, (1 << 23) - 1), (1, 0), (0, (1 << 23) - 1), (0, 1)]


def _b32(sign, exp, frac):
    return (sign << 31) | (exp << 23) | frac


def ieee32_words(kinds=IEEE32_KINDS):
    """binary32 words (ints 0 .. 2^32 - 1), each of the chosen classes drawn on purpose.

    ``zero``: +0 and -0; ``subnormal``: exponent field 0, fraction not 0; ``normal``:
    exponent field 1 .. 254; ``infinity``: ±inf; ``nan``: exponent field 255, fraction not
    0, either sign (lb1sf68's own ``DEFAULT_NAN`` among them); ``extreme``: the largest
    finite, the smallest normal, the largest and smallest subnormal, each signed.

    Parameters
    ----------
    kinds : sequence of str
        A selection of :data:`IEEE32_KINDS`; e.g. ``("zero", "subnormal", "normal",
        "extreme")`` for finite words only.

    Returns
    -------
    SearchStrategy of int

    Examples
    --------
    >>> from hypothesis import given
    >>> from smc68k.emulator.formats import ieee32
    >>> @given(ieee32_words(kinds=("nan",)))
    ... def test_nan_in_nan_out(w):
    ...     assert ieee32.add(w, 0) == ieee32.DEFAULT_NAN
    >>> test_nan_in_nan_out()
    """
    kinds = _kinds("kinds", kinds, IEEE32_KINDS)
    frac = st.integers(0, (1 << 23) - 1)
    nonzero_frac = st.integers(1, (1 << 23) - 1)
    table = {
        "zero": st.sampled_from([0, 1 << 31]),
        "subnormal": st.builds(_b32, _SIGN, st.just(0), nonzero_frac),
        "normal": st.builds(_b32, _SIGN, st.integers(1, 254), frac),
        "infinity": st.sampled_from([_b32(0, 255, 0), _b32(1, 255, 0)]),
        "nan": st.one_of(st.sampled_from([DEFAULT_NAN, 0x7FC00000]),
                         st.builds(_b32, _SIGN, st.just(255), nonzero_frac)),
        "extreme": st.tuples(_SIGN, st.sampled_from(_B32_EXTREMES)).map(
            lambda t: _b32(t[0], *t[1])),
    }
    return st.one_of([table[k] for k in kinds])


def _choice(name, value, allowed):
    if value is None:
        return st.sampled_from(list(allowed))
    if isinstance(value, st.SearchStrategy):
        return value
    require(value in allowed, name, f"one of {', '.join(map(str, allowed))}", value)
    return st.just(value)


def fixed_specs(word_bits=None, frac_bits=None, signed=None, rounding=None, overflow=None):
    """Fixed-point formats (:class:`emulator.formats.fixed.FixedSpec`) over their whole range.

    Each argument left ``None`` is drawn (``frac_bits`` over ``-word_bits .. 2 *
    word_bits``, the fraction lengths the format admits, ends favoured); a value fixes
    it, a strategy draws it.

    Parameters
    ----------
    word_bits : int or strategy, optional
        8, 16 or 32.
    frac_bits : int or strategy, optional
    signed : bool or strategy, optional
    rounding : str or strategy, optional
        ``floor``, ``zero``, ``nearest``, ``even``.
    overflow : str or strategy, optional
        ``saturate``, ``wrap``.

    Returns
    -------
    SearchStrategy of FixedSpec

    Examples
    --------
    >>> from hypothesis import given
    >>> @given(fixed_specs(word_bits=16, rounding="floor"))
    ... def test_word_range(spec):
    ...     assert spec.max_word - spec.min_word == 2**16 - 1
    >>> test_word_range()
    """
    words = _choice("word_bits", word_bits, FIXED_WORD_BITS)
    signs = _choice("signed", signed, (True, False))
    roundings = _choice("rounding", rounding, tuple(ROUNDING))
    overflows = _choice("overflow", overflow, tuple(OVERFLOW))

    @st.composite
    def build(draw):
        w = draw(words)
        lo, hi = FRAC_MIN_WORDS * w, FRAC_MAX_WORDS * w
        if frac_bits is None:
            f = draw(st.one_of(st.sampled_from([lo, 0, w - 1, hi]), st.integers(lo, hi)))
        else:
            f = draw(frac_bits if isinstance(frac_bits, st.SearchStrategy) else st.just(frac_bits))
        return FixedSpec(w, f, draw(signs), draw(roundings), draw(overflows))

    return build()


def fixed_words(spec: FixedSpec):
    """Words of ``spec`` (ints ``min_word .. max_word``), its extremes and their neighbours
    and the words around zero drawn on purpose.

    Parameters
    ----------
    spec : FixedSpec

    Returns
    -------
    SearchStrategy of int

    Examples
    --------
    >>> from hypothesis import given
    >>> from smc68k.emulator.formats import fixed
    >>> spec = fixed.FixedSpec(16, 8)
    >>> @given(fixed_words(spec))
    ... def test_value_is_exact(w):
    ...     assert fixed.to_float(w, spec) == w / 256
    >>> test_value_is_exact()
    """
    require(isinstance(spec, FixedSpec), "spec", "a FixedSpec", type(spec).__name__)
    lo, hi = spec.min_word, spec.max_word
    special = sorted({w for w in (lo, lo + 1, -1, 0, 1, hi - 1, hi) if lo <= w <= hi})
    return st.one_of(st.sampled_from(special), st.integers(lo, hi))
