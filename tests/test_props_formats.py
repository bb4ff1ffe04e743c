"""Each number format's per-operation error bound, against exact rationals, on words of every class.

The judge is the exact result of the operands' values (``fractions.Fraction``) and the
bound each format states for itself: binary32 as lb1sf68 computes it (½ ulp, with its
departures from IEEE 754), FFP (correctly rounded), fixed point (per rounding mode).
"""
import operator
from fractions import Fraction

from hypothesis import assume, given, strategies as st

from smc68k.emulator.formats import ffp, fixed, ieee32
from smc68k.emulator.formats.ieee32.specialize import DEFAULT_NAN
from smc68k.emulator.testing import IEEE32_KINDS, ffp_words, fixed_specs, fixed_words, ieee32_words

EXACT = {"add": operator.add, "sub": operator.sub, "mul": operator.mul, "div": operator.truediv}
OPS = st.sampled_from(sorted(EXACT))
HALF = Fraction(1, 2)


def floor_log2(q: Fraction) -> int:
    """k with 2^k <= |q| < 2^(k+1) (q != 0)."""
    q = abs(q)
    k = q.numerator.bit_length() - q.denominator.bit_length()
    return k - 1 if Fraction(2) ** k > q else k


def exact(op, x, y):
    return EXACT[op](Fraction(x), Fraction(y))


# --- binary32 as lb1sf68 -----------------------------------------------------------------
FINITE32 = tuple(k for k in IEEE32_KINDS if k not in ("infinity", "nan"))
# Halfway between the largest finite binary32, (2 - 2^-23) 2^127, and 2^128: from here on
# round to nearest gives infinity.
B32_OVERFLOW = Fraction(2) ** 128 - Fraction(2) ** 103


@given(OPS, ieee32_words(FINITE32), ieee32_words(FINITE32))
def test_binary32_is_within_half_an_ulp(op, a, b):
    """Finite operands: |result − exact| ≤ ½ ulp(exact) (ulp 2^(e−23), at least 2^-149);
    the sign is the exact result's whenever the result is not zero.

    lb1sf68's departures (emulator.formats.ieee32.specialize) keep the bound: the flush
    of products and quotients below 2^-152 to +0 errs by less than ½ · 2^-149, and its
    ties that round away from zero are still ties.  Beyond ``2^128 − 2^103`` a product or
    quotient is ±inf; a sum of magnitudes there (add of like signs, sub of unlike ones)
    has exponent field 255, a NaN pattern unless its fraction is 0 (item 2, a departure).
    """
    assume(not (op == "div" and ieee32.decode(b) == 0.0))
    q = exact(op, ieee32.decode(a), ieee32.decode(b))
    r = getattr(ieee32, op)(a, b)
    if abs(q) >= B32_OVERFLOW:
        assert (r >> 23) & 0xFF == 255, hex(r)
        if op in ("mul", "div"):
            assert r == (0xFF800000 if q < 0 else 0x7F800000), hex(r)
        return
    got = Fraction(ieee32.decode(r))
    if q == 0:
        assert got == 0
        return
    ulp = Fraction(2) ** (max(floor_log2(q), -126) - 23)
    assert abs(got - q) <= HALF * ulp, (hex(a), hex(b), hex(r))
    if got != 0:
        assert (got < 0) == (q < 0)


@given(OPS, ieee32_words(("nan",)), ieee32_words(), st.booleans())
def test_binary32_nan_in_default_nan_out(op, nan, other, nan_first):
    """Any NaN operand, quiet or signalling, either place: lb1sf68's one NaN, 0xFFFFFFFF."""
    a, b = (nan, other) if nan_first else (other, nan)
    assert getattr(ieee32, op)(a, b) == DEFAULT_NAN


@given(ieee32_words(FINITE32 + ("infinity",)), ieee32_words(("zero",)))
def test_binary32_division_by_zero(a, zero):
    """x / ±0: ±inf signed as the exact limit for x != 0 (NaN for 0 / 0)."""
    r = ieee32.div(a, zero)
    if ieee32.decode(a) == 0.0:
        assert r == DEFAULT_NAN
    else:
        assert r == 0x7F800000 | (((a ^ zero) >> 31) << 31)


# --- FFP -----------------------------------------------------------------------------------
FFP_LARGEST = Fraction(ffp.decode(ffp.LARGEST))            # (1 - 2^-24) 2^63
FFP_SMALLEST = Fraction(2) ** -65                          # mantissa 1/2, exponent 0


@given(OPS, ffp_words(), ffp_words())
def test_ffp_is_correctly_rounded(op, a, b):
    """|result − exact| ≤ ½ ulp of the exact result's binade (``2^(k−24)`` in
    ``[2^(k−1), 2^k)``), sign kept; beyond the largest magnitude the largest magnitude of
    the sign (V set); below the smallest, 2^-65, the exact result rounded there: ±2^-65
    from ``2^-65 − 2^-90`` up (half an ulp of the binade below), +0 under it."""
    assume(not (op == "div" and b == 0))
    q = exact(op, ffp.decode(a), ffp.decode(b))
    r = getattr(ffp, op)(a, b)
    got = Fraction(ffp.decode(r))
    if q == 0:
        assert r == 0
    elif abs(q) >= FFP_LARGEST:
        assert got == (FFP_LARGEST if q > 0 else -FFP_LARGEST), hex(r)
    elif abs(q) < FFP_SMALLEST:
        rounds_up = abs(q) >= FFP_SMALLEST - Fraction(2) ** -90
        assert got == ((FFP_SMALLEST if q > 0 else -FFP_SMALLEST) if rounds_up else 0), hex(r)
    else:
        ulp = Fraction(2) ** (floor_log2(q) + 1 - 24)
        assert abs(got - q) <= HALF * ulp, (hex(a), hex(b), hex(r))
        assert (got < 0) == (q < 0)


@given(ffp_words())
def test_ffp_division_by_zero_is_the_largest_of_the_dividend_sign(a):
    """a / 0 = the largest magnitude with a's sign (0x7F exponent, V set); 0 / 0 likewise +."""
    assert ffp.div(a, 0) == ffp.LARGEST | (a & 0x80)


# --- fixed point ---------------------------------------------------------------------------
def fixed_bound_holds(rounding, r, x):
    """Does word ``r`` round the exact ``x`` (in lsb units of the result) per ``rounding``?"""
    d = r - x
    if rounding == "floor":            # toward −inf: below by less than one lsb
        return -1 < d <= 0
    if rounding == "zero":             # toward 0: less than one lsb, never away
        return abs(d) < 1 and abs(r) <= abs(x)
    if abs(d) > HALF:
        return False
    if abs(d) < HALF:
        return True
    return abs(r) > abs(x) if rounding == "nearest" else r % 2 == 0   # the tie rule


@given(st.data(), OPS, fixed_specs(), fixed_specs())
def test_fixed_point_rounds_per_its_mode(data, op, sa, sb):
    """The exact result put into an output format that holds it: floor below it by less
    than 1 lsb, zero toward zero by less than 1 lsb, nearest and even within ½ lsb (ties
    away from zero, to even), never flagged as an overflow."""
    a, b = data.draw(fixed_words(sa), "a"), data.draw(fixed_words(sb), "b")
    assume(not (op == "div" and b == 0))
    q = exact(op, Fraction(a, 1) / Fraction(2) ** sa.frac_bits,
              Fraction(b, 1) / Fraction(2) ** sb.frac_bits)
    shape = data.draw(fixed_specs(), "output word, sign, rounding, overflow")
    signed = shape.signed or q < 0                       # an unsigned word cannot hold q < 0
    word = fixed.FixedSpec(shape.word_bits, 0, signed)       # the word range, any f
    fits = [f for f in range(-shape.word_bits, 2 * shape.word_bits + 1)
            if word.min_word <= q * Fraction(2) ** f <= word.max_word]
    assume(fits)
    so = fixed.FixedSpec(shape.word_bits, data.draw(st.sampled_from(fits), "frac_bits"),
                         signed, shape.rounding, shape.overflow)
    r, overflowed = getattr(fixed, op)(a, sa, b, sb, so)
    x = q * Fraction(2) ** so.frac_bits
    assert not overflowed
    assert fixed_bound_holds(so.rounding, r, x), (r, float(x), str(so))
