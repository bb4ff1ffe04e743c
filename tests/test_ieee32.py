"""IEEE 754 binary32 in integers (emulator.formats.ieee32).

Three independent judges: numpy's float32 (the host's IEEE hardware), the slow
Fraction reference in ref_ieee32, and hand-worked known answers.  Cases come
from all 2^32 bit patterns (hypothesis), from testfloat-style tables of
exponent and significand boundary patterns, and from pairs of nearby
exponents (where cancellation and alignment go wrong).  NaN results are
compared as NaN-ness, except that every NaN the operations produce must be the
documented DEFAULT_NAN (or, in an addition that overflows, lb1sf68's pattern).

ieee32 is libgcc's lb1sf68, bit for bit (tests/test_costs.py holds it to the
routines run on the 68000).  Where lb1sf68 departs from IEEE 754 (the CORNERS
below, one predicate each) the IEEE judges stand aside, and each corner is
pinned to lb1sf68's answers: words found by running it, and its rule checked
on seeded cases generated inside the corner.
"""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ref_ieee32 as ref
from smc68k.emulator import ops   # before numba: emulator.jitcache must set numba's cache folder first
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.formats import ieee32 as f32
from smc68k.emulator.formats.ieee32 import kernels
from numba import njit   # after emulator, see above

# ---------------------------------------------------------------- words
PZERO, NZERO = 0x00000000, 0x80000000
ONE, TWO, HALF, THREE = 0x3F800000, 0x40000000, 0x3F000000, 0x40400000
MIN_SUB, MAX_SUB, MIN_NORM = 0x00000001, 0x007FFFFF, 0x00800000
MAX_FIN, INF, NINF = 0x7F7FFFFF, 0x7F800000, 0xFF800000
QNAN, SNAN = 0x7FC00000, 0x7F800001
NEG = 0x80000000
BINARY = ("add", "sub", "mul", "div")

# testfloat-style boundary patterns: exponents at the ends of the range, around
# the bias and around the subnormal edge; fractions with one bit, all bits,
# the top bit and its neighbours.
BOUNDARY_EXPS = (0, 1, 2, 23, 24, 25, 103, 104, 126, 127, 128, 149, 150, 151, 253, 254, 255)
BOUNDARY_FRACS = (0, 1, 2, 3, 0x3FFFFF, 0x400000, 0x400001, 0x7FFFFE, 0x7FFFFF, 0x555555)
BOUNDARY_WORDS = tuple(s << 31 | e << 23 | m for s in (0, 1) for e in BOUNDARY_EXPS for m in BOUNDARY_FRACS)

word = st.integers(0, 2**32 - 1)
structured = st.builds(
    lambda s, e, m: s << 31 | e << 23 | m,
    st.integers(0, 1),
    st.one_of(st.sampled_from(BOUNDARY_EXPS), st.integers(0, 255)),
    st.one_of(st.sampled_from(BOUNDARY_FRACS), st.integers(0, 2**23 - 1),
              st.integers(0, 22).map(lambda k: (1 << 23) - (1 << k))),  # runs of top ones
)
words = st.one_of(word, structured, st.sampled_from(BOUNDARY_WORDS))


@st.composite
def pairs(draw):
    """Two words, the second often within a few binades of the first."""
    a = draw(words)
    if draw(st.booleans()):
        return a, draw(words)
    e = min(max(((a >> 23) & 0xFF) + draw(st.integers(-3, 3)), 0), 254)
    m = draw(st.one_of(st.integers(0, 2**23 - 1), st.sampled_from(BOUNDARY_FRACS)))
    return a, draw(st.integers(0, 1)) << 31 | e << 23 | m


SLOW = settings(max_examples=400, deadline=None)
FAST = settings(max_examples=800, deadline=None)


# ---------------------------------------------------------------- judges
def is_nan(w):
    return (np.asarray(w, dtype=np.int64) & 0x7FFFFFFF) > INF


def as_f32(w):
    return np.asarray(w, dtype=np.int64).astype(np.uint32).view(np.float32)


def numpy_op(op, a, b):
    """The host's float32 answer (SSE: round to nearest even, subnormals kept)."""
    with np.errstate(all="ignore"):
        r = {"add": np.add, "sub": np.subtract, "mul": np.multiply, "div": np.divide}[op](as_f32(a), as_f32(b))
    return np.asarray(r, dtype=np.float32).view(np.uint32).astype(np.int64)


def same_bits(got, want):
    """Equal bit for bit, or both NaN."""
    got = np.asarray(got, dtype=np.int64)
    want = np.asarray(want, dtype=np.int64)
    return (got == want) | (is_nan(got) & is_nan(want))


def assert_same(got, want, what):
    ok = same_bits(got, want)
    if not np.all(ok):
        bad = np.argwhere(~np.atleast_1d(ok))[:5].ravel()
        g, w = np.atleast_1d(got), np.atleast_1d(want)
        pytest.fail(f"{what}: {int((~np.atleast_1d(ok)).sum())} mismatches, e.g. "
                    + ", ".join(f"got {int(g[i]):#010x} want {int(w[i]):#010x}" for i in bad))


# ---------------------------------------------------------------- lb1sf68's corners
# ieee32 computes what libgcc's lb1sf68 computes (emulator.formats.ieee32.specialize).
# Outside these corners that is IEEE 754, so numpy's float32 and the Fraction
# reference judge it; inside each corner lb1sf68's rule does, stated here once
# more, independently of the format's code.  A predicate marks a corner's whole
# domain (also where its rule and IEEE happen to agree), as a boolean array over
# the operand words; each rule gives lb1sf68's answer there.
def _mag(w):
    with np.errstate(invalid="ignore"):               # signalling NaNs
        return np.abs(as_f32(w).astype(np.float64))   # exact: every binary32 is a float64


def _finite_nonzero(w):
    m = np.asarray(w, dtype=np.int64) & 0x7FFFFFFF
    return (m != 0) & (m < INF)


def _sign(w):
    return np.asarray(w, dtype=np.int64) >> 31


def _effective_add(op, a, b):
    """add of like signs or sub of unlike signs, as a boolean array (False for mul, div)."""
    if op not in ("add", "sub"):
        return np.zeros(np.broadcast(a, b).shape, bool)
    return (_sign(a) == _sign(b)) == (op == "add")


def _normalised_sig(w):
    """The 24-bit significand of a finite non-zero word with its leading 1 at bit 23."""
    m, _ = np.frexp(_mag(w))
    return np.ldexp(m, 24).astype(np.int64)


def in_cancellation(op, a, b):
    """Corner 1: x + (-x) or x - x, x finite and non-zero.  lb1sf68: the zero signed like x."""
    if op not in ("add", "sub"):
        return np.zeros(np.broadcast(a, b).shape, bool)
    a, b = np.asarray(a, np.int64), np.asarray(b, np.int64)
    return _finite_nonzero(a) & ((a ^ b) == (NEG if op == "add" else 0))


def in_add_carry_out(op, a, b):
    """Corner 2: |a| + |b| >= 2^128 in an effective addition of finite words.

    lb1sf68 rounds the sum in the binade [2^128, 2^129) and packs it with biased
    exponent 255: a NaN pattern, or infinity when the rounded fraction is 0.
    (The float64 sum of two binary32 magnitudes is >= 2^128 exactly when the
    exact sum is.)
    """
    finite = ((np.asarray(a, np.int64) & 0x7FFFFFFF) < INF) & ((np.asarray(b, np.int64) & 0x7FFFFFFF) < INF)
    return _effective_add(op, a, b) & finite & (_mag(a) + _mag(b) >= 2.0**128)


def in_flush(op, a, b):
    """Corner 3: a · b or a / b below 2^-152 in magnitude, or x / inf (a, b, x finite, non-zero).  lb1sf68: +0.

    Both tests are exact in float64 (a product of two binary32 is; 2^-152 · |b| is).
    """
    with np.errstate(invalid="ignore"):   # 0 · inf where the operands are not finite
        if op == "mul":
            return _finite_nonzero(a) & _finite_nonzero(b) & (_mag(a) * _mag(b) < 2.0**-152)
        if op == "div":
            return _finite_nonzero(a) & ~is_nan(b) & (_mag(a) < _mag(b) * 2.0**-152)
    return np.zeros(np.broadcast(a, b).shape, bool)


def in_div_tie(op, a, b):
    """Corner 4: a / b exactly halfway between two subnormals (or the largest one and 2^-126).

    That is, |a / b| · 2^150 is an odd integer below 2^24.  lb1sf68's quotient
    sticky bit is always set, so the tie rounds away from zero.
    """
    if op != "div":
        return np.zeros(np.broadcast(a, b).shape, bool)
    ok = _finite_nonzero(a) & _finite_nonzero(b)
    with np.errstate(all="ignore"):
        n = np.round(np.ldexp(_mag(a) / _mag(b), 150))
        exact = ok & (n < 2**24) & (n * _mag(b) == np.ldexp(_mag(a), 150))   # exact products
        return exact & (np.fmod(n, 2) == 1)


def in_mul_tie(op, a, b):
    """Corner 5: a · b exactly halfway between two neighbours, with bit 30 of the significand product set.

    The product of the normalised 24-bit significands is p; lb1sf68 also counts
    p's bit 30 as sticky, so such a tie rounds away from zero.  (The float64
    product is exact, and a tie is a product at an odd multiple of half its ulp.)
    """
    if op != "mul":
        return np.zeros(np.broadcast(a, b).shape, bool)
    ok = _finite_nonzero(a) & _finite_nonzero(b)
    with np.errstate(all="ignore"):
        v = _mag(a) * _mag(b)
        _, ex = np.frexp(v)                                   # v = m · 2^ex, 1/2 <= m < 1
        ulp_exp = np.maximum(ex - 1, -126) - 23
        x = np.ldexp(v, -ulp_exp)                              # v in ulps, exact
        tie = ok & (ex - 1 <= 127) & (x - np.floor(x) == 0.5)
        p = np.where(ok, _normalised_sig(a), 0) * np.where(ok, _normalised_sig(b), 0)
    return tie & ((p >> 30) & 1 == 1)


def rule_cancellation(op, a, b):
    return (a >> 31) << 31


def rule_add_carry_out(op, a, b):
    # the same rounding one binade down, where it is finite (the sum is at most 2 MAX_FIN)
    half = ref.round_to_word((abs(ref.value(a)) + abs(ref.value(b))) / 2)
    return (a & NEG) | (half + (1 << 23))


def rule_flush(op, a, b):
    return PZERO


def rule_ties_away(op, a, b):
    q = ref.value(a) * ref.value(b) if op == "mul" else ref.value(a) / ref.value(b)
    return ref.round_to_word(q, ties="away")


CORNERS = {   # name: (predicate, lb1sf68's rule), see the predicates' docstrings
    "cancellation": (in_cancellation, rule_cancellation),
    "add_carry_out": (in_add_carry_out, rule_add_carry_out),
    "flush": (in_flush, rule_flush),
    "div_tie": (in_div_tie, rule_ties_away),
    "mul_tie": (in_mul_tie, rule_ties_away),
}


def in_corner(op, a, b):
    """True where some lb1sf68 corner applies (there IEEE judges do not)."""
    return np.logical_or.reduce([pred(op, a, b) for pred, _ in CORNERS.values()])


def ieee_judged(op, a, b):
    """The operand pairs, as arrays, that IEEE judges see: those outside every corner."""
    a, b = np.broadcast_arrays(np.asarray(a, np.int64), np.asarray(b, np.int64))
    keep = ~in_corner(op, a, b)
    return a[keep], b[keep]


def corner_rule(op, a, b):
    """lb1sf68's answer for the scalar words a, b, which lie in a corner."""
    for pred, rule in CORNERS.values():
        if pred(op, a, b):
            return rule(op, a, b)
    raise AssertionError(f"{op}({a:#010x}, {b:#010x}) is in no corner")


def assert_corner_rules(op, a, b):
    """Every pair of the arrays a, b inside a corner gets exactly that corner's answer (the corners do not overlap)."""
    a, b = np.broadcast_arrays(np.asarray(a, np.int64), np.asarray(b, np.int64))
    masks = {name: pred(op, a, b) for name, (pred, _) in CORNERS.items()}
    assert np.all(sum(m.astype(int) for m in masks.values()) <= 1), "corners overlap"
    for name, m in masks.items():
        x, y = a[m], b[m]
        got = np.atleast_1d(getattr(f32, op)(x, y))
        want = np.array([CORNERS[name][1](op, int(u), int(v)) for u, v in zip(x, y)], dtype=np.int64)
        bad = np.flatnonzero(got != want)
        assert not len(bad), f"{op} in corner {name}: " + ", ".join(
            f"({x[i]:#010x}, {y[i]:#010x}) gave {got[i]:#010x}, rule {want[i]:#010x}" for i in bad[:5])


# ---------------------------------------------------------------- hypothesis: all patterns
@pytest.mark.parametrize("op", BINARY)
@FAST
@given(ab=pairs())
def test_binary_matches_numpy_float32(op, ab):
    a, b = ab
    got = getattr(f32, op)(a, b)
    assert isinstance(got, int)
    if in_corner(op, a, b):
        assert got == corner_rule(op, a, b)
    else:
        assert_same(got, numpy_op(op, a, b), f"{op}({a:#010x}, {b:#010x})")


@pytest.mark.parametrize("op", BINARY)
@SLOW
@given(ab=pairs())
def test_binary_matches_fraction_reference(op, ab):
    a, b = ab
    got = getattr(f32, op)(a, b)
    if in_corner(op, a, b):
        assert got == corner_rule(op, a, b)
    else:
        assert_same(got, getattr(ref, op)(a, b), f"{op}({a:#010x}, {b:#010x})")


@FAST
@given(ab=pairs())
def test_cmp_matches_numpy_comparisons(ab):
    a, b = ab
    fa, fb = as_f32(a), as_f32(b)
    with np.errstate(all="ignore"):
        want = 2 if (np.isnan(fa) or np.isnan(fb)) else (-1 if fa < fb else (1 if fa > fb else 0))
    assert f32.cmp(a, b) == want == ref.cmp(a, b)


@FAST
@given(i=st.one_of(st.integers(-2**31, 2**31 - 1),
                   st.integers(0, 30).flatmap(lambda k: st.integers(-3, 3).map(lambda d: (1 << k) + d)),
                   st.integers(0, 31).flatmap(lambda k: st.integers(-3, 3).map(lambda d: -(1 << k) + d))))
def test_from_int_matches_integer_reference(i):
    i = min(max(i, -2**31), 2**31 - 1)
    got = f32.from_int(i)
    assert got == ref.from_int(i)
    assert got == int(np.array(i, dtype=np.int32).astype(np.float32).view(np.uint32))


@FAST
@given(w=words)
def test_to_int_matches_integer_reference(w):
    assert f32.to_int(w) == ref.to_int(w)


@FAST
@given(w=words)
def test_neg_abs_are_sign_bit_operations(w):
    assert f32.neg(w) == w ^ NEG
    assert f32.abs_(w) == w & 0x7FFFFFFF
    with np.errstate(all="ignore"):
        assert_same(f32.neg(w), np.negative(as_f32(w)).view(np.uint32), "neg")
        assert_same(f32.abs_(w), np.abs(as_f32(w)).view(np.uint32), "abs")


@FAST
@given(ab=pairs())
def test_sub_is_add_of_negation_and_ops_commute(ab):
    a, b = ab
    assert_same(f32.sub(a, b), f32.add(a, f32.neg(b)), "sub vs add-neg")
    if not in_cancellation("add", a, b):   # there the zero takes the first operand's sign
        assert_same(f32.add(a, b), f32.add(b, a), "add commutes")
    assert_same(f32.mul(a, b), f32.mul(b, a), "mul commutes")


@FAST
@given(i=st.integers(-(1 << 24), 1 << 24))
def test_small_integers_round_trip(i):
    assert f32.to_int(f32.from_int(i)) == i


# ---------------------------------------------------------------- boundary tables
def boundary_grid():
    a, b = np.meshgrid(np.array(BOUNDARY_WORDS, dtype=np.int64), np.array(BOUNDARY_WORDS, dtype=np.int64))
    return a.ravel(), b.ravel()


@pytest.mark.parametrize("op", BINARY)
def test_boundary_cross_product_matches_numpy(op):
    a, b = ieee_judged(op, *boundary_grid())
    assert_same(getattr(f32, op)(a, b), numpy_op(op, a, b), op)


@pytest.mark.parametrize("op", BINARY)
def test_boundary_cross_product_corners_follow_their_rules(op):
    assert_corner_rules(op, *boundary_grid())


@pytest.mark.parametrize("op", BINARY)
def test_boundary_sample_matches_fraction_reference(op):
    words_ = np.array(BOUNDARY_WORDS[::3], dtype=np.int64)
    a, b = ieee_judged(op, *np.meshgrid(words_, words_))
    for x, y in zip(a.tolist(), b.tolist()):
        assert_same(getattr(f32, op)(x, y), getattr(ref, op)(x, y), f"{op}({x:#010x}, {y:#010x})")


@pytest.mark.parametrize("op", BINARY)
def test_seeded_random_words_match_numpy(op):
    """200,000 uniform pairs plus 200,000 pairs within a few binades of each other."""
    rng = np.random.default_rng(20240611)
    n = 200_000
    a = rng.integers(0, 2**32, 2 * n)
    exp = np.clip(((a[n:] >> 23) & 0xFF) + rng.integers(-3, 4, n), 0, 254)
    near = rng.integers(0, 2, n) << 31 | exp << 23 | rng.integers(0, 2**23, n)
    b = np.concatenate([rng.integers(0, 2**32, n), near])
    a, b = ieee_judged(op, a, b)
    assert len(a) > 0.8 * 2 * n    # the corners are small (mul: 14 % of uniform pairs flush)
    assert_same(getattr(f32, op)(a, b), numpy_op(op, a, b), op)


def test_boundary_cross_product_cmp_matches_numpy():
    a, b = boundary_grid()
    fa, fb = as_f32(a), as_f32(b)
    with np.errstate(all="ignore"):
        want = np.where(np.isnan(fa) | np.isnan(fb), 2, np.where(fa < fb, -1, np.where(fa > fb, 1, 0)))
    assert np.array_equal(f32.cmp(a, b), want)


def test_every_nan_result_is_the_documented_default_nan():
    assert f32.DEFAULT_NAN == 0xFFFFFFFF  # what libgcc's lb1sf68 returns
    for op in BINARY:
        a, b = boundary_grid()
        carry = in_add_carry_out(op, a, b)   # lb1sf68's overflow patterns (corner 2)
        assert op not in ("add", "sub") or np.any(is_nan(getattr(f32, op)(a[carry], b[carry])))
        r = getattr(f32, op)(a[~carry], b[~carry])
        assert np.all(r[is_nan(r)] == f32.DEFAULT_NAN), op
        assert np.any(is_nan(r)), op  # the table does reach NaN results


# Hand-worked answers: (op, a, b, expected).
KNOWN = [
    # ties to even and just off a tie, at 1.0 (ulp 2^-23)
    ("add", ONE, 0x33800000, ONE),                    # 1 + 2^-24: tie, even is 1
    ("add", 0x3F800001, 0x33800000, 0x3F800002),      # (1 + 2^-23) + 2^-24: tie, even is up
    ("add", ONE, 0x33800001, 0x3F800001),             # just above the tie: up
    ("add", ONE, 0x337FFFFF, ONE),                    # just below the tie: down
    ("sub", ONE, 0x33000000, ONE),                    # 1 - 2^-25: below 1 the ulp halves, tie -> even (1)
    ("sub", ONE, 0x33800000, 0x3F7FFFFF),             # 1 - 2^-24 exact
    ("sub", 0x3F800001, ONE, 0x34000000),             # cancellation: exactly 2^-23
    ("add", 0x4B800000, ONE, 0x4B800000),             # 2^24 + 1: tie, even is 2^24
    ("add", 0x4B800001, ONE, 0x4B800002),             # (2^24 + 2) + 1: tie, even is up
    ("mul", 0x3F800001, 0x3F800001, 0x3F800002),      # (1 + u)^2 = 1 + 2u + u^2, u^2 far below half an ulp
    ("mul", 0x3FFFFFFF, 0x3FFFFFFF, 0x407FFFFE),      # (2 - u)^2 = 4 - 4u + u^2 -> rounds to 4 - 4u
    ("div", ONE, THREE, 0x3EAAAAAB),
    ("div", TWO, THREE, 0x3F2AAAAB),
    ("div", ONE, 0x41200000, 0x3DCCCCCD),             # 1 / 10
    # subnormal boundaries
    ("add", MAX_SUB, MIN_SUB, MIN_NORM),              # largest subnormal + smallest = smallest normal
    ("sub", MIN_NORM, MIN_SUB, MAX_SUB),
    ("add", MIN_SUB, MIN_SUB, 0x00000002),
    ("mul", MAX_SUB, 0x3F800001, MIN_NORM),           # (2^23 - 1)(1 + 2^-23) ulps rounds up into normal
    ("mul", MIN_SUB, HALF, PZERO),                    # 2^-150: tie between 0 and 2^-149, even is 0
    ("mul", MIN_SUB | NEG, HALF, NZERO),              # ... keeping the sign
    ("mul", MIN_SUB, 0x3F400000, MIN_SUB),            # 0.75 ulp rounds up to 1 ulp
    ("mul", 0x00000003, HALF, 0x00000002),            # 1.5 ulps: tie, even is 2
    ("mul", 0x00000005, HALF, 0x00000002),            # 2.5 ulps: tie, even is 2
    ("mul", MIN_NORM, HALF, 0x00400000),              # exact halving into the subnormals
    ("div", MIN_NORM, 0x4B000000, MIN_SUB),           # 2^-126 / 2^23 = 2^-149
    ("div", MIN_SUB, 0x40400000, PZERO),              # 2^-149 / 3: below the tie, to 0
    ("mul", 0x20000000, 0x20000000, MIN_NORM),        # 2^-63 · 2^-63 = 2^-126, the smallest normal
    ("mul", 0x1F800000, 0x1F800000, 0x00200000),      # 2^-64 · 2^-64 = 2^-128, subnormal
    ("mul", 0x3F7FFFFF, 0x00800001, 0x00800000),      # (1 - u/2)(2^-126 + 2^-149): just below a tie, down
    # overflow boundaries
    ("add", MAX_FIN, 0x73000000, INF),                # max + half ulp (2^103): tie, even is 2^128 -> inf
    ("sub", MAX_FIN | NEG, 0x73000000, NINF),
    ("add", MAX_FIN, 0x72FFFFFF, MAX_FIN),            # just below the tie
    ("mul", MAX_FIN, TWO, INF),
    ("mul", MAX_FIN, TWO | NEG, NINF),
    ("div", MAX_FIN, HALF, INF),
    ("mul", 0x5F800000, 0x5F800000, INF),             # 2^64 · 2^64 = 2^128
    ("mul", 0x5F7FFFFF, 0x5F800000, 0x7F7FFFFF),      # just below
    # signed zeros
    ("add", NZERO, NZERO, NZERO),                     # -0 + -0 = -0
    ("add", PZERO, NZERO, PZERO),                     # zeros of unlike signs: +0
    ("add", NZERO, PZERO, PZERO),
    ("sub", NZERO, NZERO, PZERO),
    ("sub", NZERO, PZERO, NZERO),                     # -0 - +0 = -0
    ("sub", PZERO, PZERO, PZERO),
    ("mul", PZERO, ONE | NEG, NZERO),
    ("div", NZERO, ONE, NZERO),
    ("div", NZERO, INF, NZERO),                       # 0 / inf keeps its sign
    ("mul", MIN_SUB | NEG, 0x3E000000, NZERO),        # -2^-152 rounds to -0 (not flushed: corner 3 starts below)
    ("div", MIN_SUB | NEG, 0x40400000, NZERO),
    # infinities
    ("sub", INF, INF, f32.DEFAULT_NAN),               # inf - inf = NaN
    ("add", INF, NINF, f32.DEFAULT_NAN),
    ("add", INF, INF, INF),
    ("add", NINF, NINF, NINF),
    ("sub", INF, MAX_FIN, INF),
    ("mul", PZERO, INF, f32.DEFAULT_NAN),             # 0 · inf = NaN
    ("mul", INF, NZERO, f32.DEFAULT_NAN),
    ("mul", INF, ONE | NEG, NINF),
    ("div", ONE, PZERO, INF),                         # x / 0 = inf
    ("div", ONE | NEG, PZERO, NINF),
    ("div", ONE, NZERO, NINF),
    ("div", MIN_SUB, PZERO, INF),
    ("div", PZERO, PZERO, f32.DEFAULT_NAN),           # 0 / 0 = NaN
    ("div", INF, INF, f32.DEFAULT_NAN),
    ("div", INF, PZERO, INF),
    ("div", PZERO, INF, PZERO),
    ("div", NZERO, NINF, PZERO),
    # NaN operands: always the one default NaN, whatever the payload or sign
    ("add", QNAN, ONE, f32.DEFAULT_NAN),
    ("add", ONE, SNAN, f32.DEFAULT_NAN),
    ("sub", INF, QNAN | NEG, f32.DEFAULT_NAN),
    ("mul", SNAN, PZERO, f32.DEFAULT_NAN),
    ("div", QNAN, QNAN, f32.DEFAULT_NAN),
]


@pytest.mark.parametrize("op,a,b,want", KNOWN, ids=[f"{o}-{a:08x}-{b:08x}" for o, a, b, _ in KNOWN])
def test_known_answers(op, a, b, want):
    got = getattr(f32, op)(a, b)
    assert got == want, f"{op}({a:#010x}, {b:#010x}) = {got:#010x}, want {want:#010x}"
    assert not in_corner(op, a, b)              # IEEE's ground: the judges agree with the table
    assert same_bits(got, numpy_op(op, a, b))
    assert same_bits(got, getattr(ref, op)(a, b))


# ---------------------------------------------------------------- lb1sf68's corners pinned
# (corner, op, a, b, lb1sf68's answer, IEEE 754's answer).  Each lb1sf68 answer was
# read off the routine run on the instruction-level 68000 (emulator.iss.lb1sf68);
# rows whose two answers agree show where a corner's rule meets IEEE.
LB1SF68 = [
    # 1. cancellation: the zero takes the first operand's sign
    ("cancellation", "add", ONE | NEG, ONE, NZERO, PZERO),            # -1 + 1
    ("cancellation", "sub", ONE | NEG, ONE | NEG, NZERO, PZERO),      # -1 - -1
    ("cancellation", "add", MIN_SUB | NEG, MIN_SUB, NZERO, PZERO),
    ("cancellation", "sub", MAX_FIN | NEG, MAX_FIN | NEG, NZERO, PZERO),
    ("cancellation", "add", ONE, ONE | NEG, PZERO, PZERO),            # 1 + -1
    ("cancellation", "sub", ONE, ONE, PZERO, PZERO),
    ("cancellation", "sub", MIN_SUB, MIN_SUB, PZERO, PZERO),
    # 2. a sum carrying out of the top binade: exponent 255 and the fraction rounded there
    ("add_carry_out", "add", MAX_FIN, MAX_FIN, 0x7FFFFFFF, INF),
    ("add_carry_out", "add", MAX_FIN | NEG, MAX_FIN | NEG, 0xFFFFFFFF, NINF),
    ("add_carry_out", "sub", MAX_FIN, MAX_FIN | NEG, 0x7FFFFFFF, INF),
    ("add_carry_out", "add", MAX_FIN, 0x7F7FFFFE, 0x7FFFFFFE, INF),   # 2^128 (2 - 3u)/2: tie, to even
    ("add_carry_out", "add", 0x7F400000, 0x7F400000, 0x7FC00000, INF),   # 1.5 · 2^128
    ("add_carry_out", "sub", 0xFF400000, 0x7F000001, 0xFFA00000, NINF),  # (1.25 + u/2) · 2^128: tie, to even
    ("add_carry_out", "add", 0x7F000003, 0x7F000000, 0x7F800002, INF),   # (1 + 1.5u) · 2^128: tie, to even
    ("add_carry_out", "add", 0x7F000000, 0x7F000000, INF, INF),          # 2^128: fraction 0, infinity
    ("add_carry_out", "add", 0x7F000001, 0x7F000000, INF, INF),          # (1 + u/2) · 2^128: tie, to 2^128
    # 3. below 2^-152, and x / inf: +0
    ("flush", "mul", MIN_SUB | NEG, 0x3D800000, PZERO, NZERO),        # -2^-153
    ("flush", "mul", MIN_SUB | NEG, 0x3DFFFFFF, PZERO, NZERO),        # just above -2^-152
    ("flush", "mul", MIN_SUB, 0x3DFFFFFF, PZERO, PZERO),
    ("flush", "mul", MIN_NORM | NEG, 0x0C000000, PZERO, NZERO),       # -2^-229
    ("flush", "div", MIN_SUB | NEG, 0x4B800000, PZERO, NZERO),        # -2^-173
    ("flush", "div", MIN_SUB | NEG, MAX_FIN, PZERO, NZERO),
    ("flush", "div", ONE | NEG, INF, PZERO, NZERO),                   # x / inf
    ("flush", "div", ONE, NINF, PZERO, NZERO),
    # 4. subnormal quotients at a tie round away from zero
    ("div_tie", "div", 0x00400000, 0x4B000000, MIN_SUB, PZERO),       # 2^-127 / 2^23 = 2^-150
    ("div_tie", "div", MIN_SUB, TWO, MIN_SUB, PZERO),                 # 2^-150
    ("div_tie", "div", MIN_SUB | NEG, TWO, MIN_SUB | NEG, NZERO),
    ("div_tie", "div", 0x00000005, TWO, 0x00000003, 0x00000002),      # 2.5 ulps
    ("div_tie", "div", 0x00000003, 0x40C00000, MIN_SUB, PZERO),       # 3 ulps / 6
    ("div_tie", "div", 0x80000003, 0xC0C00000, MIN_SUB, PZERO),
    ("div_tie", "div", 0x00000003, TWO, 0x00000002, 0x00000002),      # 1.5 ulps: away is even
    ("div_tie", "div", 0x00FFFFFF, TWO, MIN_NORM, MIN_NORM),          # (2^24 - 1)/2 ulps: up to 2^-126
    # 5. product ties with bit 30 of the significand product set round away from zero
    ("mul_tie", "mul", 0x3F800080, 0x3F808000, 0x3F808081, 0x3F808080),
    ("mul_tie", "mul", 0xBF800080, 0x3F808000, 0xBF808081, 0xBF808080),
    ("mul_tie", "mul", 0x48B6F600, 0xAC9DE000, 0xB5E1A9EB, 0xB5E1A9EA),
    ("mul_tie", "mul", 0xBD800000, 0x007AE448, 0x8007AE45, 0x8007AE44),   # subnormal result
    ("mul_tie", "mul", MIN_SUB, 0xC7215E80, 0x8000A15F, 0x8000A15E),
    ("mul_tie", "mul", 0x100B8A40, 0x2E880000, 0x0012885D, 0x0012885C),
    ("mul_tie", "mul", 0x5C587B00, 0x801F9000, 0x9C558552, 0x9C558552),   # away is even
    ("mul_tie", "mul", 0x3F4E0000, 0x00407B40, 0x0033E32E, 0x0033E32E),
    ("mul_tie", "mul", 0x3F7FFFFF, MIN_NORM, MIN_NORM, MIN_NORM),     # (1 - u/2) · 2^-126: up to 2^-126
]


@pytest.mark.parametrize("corner,op,a,b,lb1sf68,ieee", LB1SF68,
                         ids=[f"{c}-{o}-{a:08x}-{b:08x}" for c, o, a, b, _, _ in LB1SF68])
def test_lb1sf68_corner_answers(corner, op, a, b, lb1sf68, ieee):
    got = getattr(f32, op)(a, b)
    assert got == lb1sf68, f"{op}({a:#010x}, {b:#010x}) = {got:#010x}, lb1sf68 {lb1sf68:#010x}"
    assert [name for name, (pred, _) in CORNERS.items() if pred(op, a, b)] == [corner]
    assert CORNERS[corner][1](op, a, b) == lb1sf68      # the corner's rule says so
    assert numpy_op(op, a, b) == ieee                   # and IEEE says this


def test_ties_without_bit_30_stay_ieee():
    """Product ties with bit 30 of the significand product clear round to even, as IEEE."""
    for a, b, want in ((MIN_SUB, HALF, PZERO), (0x00000003, HALF, 0x00000002),
                       (0x00000005, HALF, 0x00000002),
                       (0x3F800004, 0x3F900000, 0x3F900004)):   # p = 2^46 + 2^43 + 2^25 + 2^22: even is down
        assert not in_corner("mul", a, b)
        assert f32.mul(a, b) == want == numpy_op("mul", a, b)


def _odd_significands(rng, k):
    """24-bit normal significands whose lowest set bit is bit 24 - k (k significant bits)."""
    top = (1 << (k - 1)) | (rng.integers(0, 1 << 23, len(k)) >> (24 - k)) | 1
    return top << (24 - k)


def _words(rng, e, m):
    return rng.integers(0, 2, len(e)) << 31 | np.clip(e, 0, 254) << 23 | (m & 0x7FFFFF)


def _corner_candidates(name, rng, n):
    """(op, a, b) arrays aimed at one corner (the predicate then picks the pairs inside)."""
    if name == "cancellation":
        x = rng.integers(0, 2**32, n)
        return [("add", x, x ^ NEG), ("sub", x, x)]
    if name == "add_carry_out":
        a = _words(rng, np.full(n, 254), rng.integers(0, 2**23, n))
        b = _words(rng, 254 - rng.integers(0, 3, n), rng.integers(0, 2**23, n))
        return [("add", a, b), ("sub", a, b)]
    if name == "flush":
        a = _words(rng, rng.integers(0, 40, n), rng.integers(0, 2**23, n))
        b = _words(rng, rng.integers(0, 60, n), rng.integers(0, 2**23, n))
        big = _words(rng, rng.integers(150, 256, n), rng.integers(0, 2, n) * rng.integers(0, 2**23, n))
        return [("mul", a, b), ("div", a, big)]
    if name == "div_tie":     # b = m · 2^k with m odd and short, a = q · b with q an odd number of half-ulps
        m = rng.integers(0, 128, n) * 2 + 1
        q = rng.integers(0, 1 << 14, n) * 2 + 1
        k = rng.integers(-10, 100, n)
        a = np.ldexp((q * m).astype(np.float64), k - 150).astype(np.float32).view(np.uint32)
        b = np.ldexp(m.astype(np.float64), k).astype(np.float32).view(np.uint32)
        sign = rng.integers(0, 2, (2, n)) << 31
        return [("div", a.astype(np.int64) | sign[0], b.astype(np.int64) | sign[1])]
    if name == "mul_tie":   # p's lowest set bit on the round bit: 48 - ka - kb = 22 + carry + shift
        shift = np.where(rng.random(n) < 0.5, 0, rng.integers(1, 24, n))   # 0: normal result
        carry = rng.integers(0, 2, n)                                        # a guess at p >= 2^47
        kab = 26 - carry - shift
        ka = np.minimum(rng.integers(1, 25, n) % kab + 1, 24)
        kb = np.maximum(kab - ka, 1)
        esum = np.where(shift == 0, rng.integers(130, 370, n), 128 - shift - carry)   # ea + eb
        ea = np.clip(rng.integers(1, 255, n), np.maximum(esum - 254, 1), np.maximum(esum - 1, 1))
        a = _words(rng, ea, _odd_significands(rng, ka))
        b = _words(rng, esum - ea, _odd_significands(rng, kb))
        return [("mul", a, b)]
    raise KeyError(name)


@pytest.mark.parametrize("name", list(CORNERS))
def test_corner_rules_on_seeded_cases(name):
    """Thousands of pairs inside each corner get the rule's answer, departures from IEEE among them."""
    rng = np.random.default_rng([20240612, list(CORNERS).index(name)])
    inside = departing = 0
    for op, a, b in _corner_candidates(name, rng, 6000):
        inside_op = CORNERS[name][0](op, a, b)
        x, y = a[inside_op], b[inside_op]
        assert_corner_rules(op, x, y)
        inside += len(x)
        departing += int((~same_bits(getattr(f32, op)(x, y), numpy_op(op, x, y))).sum())
    assert inside >= 1000
    assert departing >= 0.2 * inside


FROM_INT = [
    (0, PZERO), (1, ONE), (-1, ONE | NEG), (3, THREE),
    (1 << 24, 0x4B800000),
    ((1 << 24) + 1, 0x4B800000),          # tie, even is 2^24
    ((1 << 24) + 3, 0x4B800002),          # tie between +2 and +4, even is +4
    ((1 << 24) + 5, 0x4B800002),          # tie between +4 and +6, even is +4
    (2**31 - 1, 0x4F000000),              # rounds up to 2^31
    (-2**31, 0xCF000000),                 # exact
    (2**31 - 128, 0x4EFFFFFF),            # exact, the largest float below 2^31
    (2**31 - 64, 0x4F000000),             # tie between 2^31 - 128 and 2^31: even is 2^31
]


@pytest.mark.parametrize("i,want", FROM_INT)
def test_from_int_known_answers(i, want):
    assert f32.from_int(i) == want


TO_INT = [
    (0x3FC00000, 1), (0xBFC00000, -1), (0x3F7FFFFF, 0), (0xBF7FFFFF, 0),
    (PZERO, 0), (NZERO, 0), (MIN_SUB, 0), (MAX_SUB | NEG, 0),
    (0x4EFFFFFF, 2**31 - 128), (0xCEFFFFFF, -(2**31 - 128)),
    (0x4F000000, 2**31 - 1),                # 2^31 saturates
    (0xCF000000, -2**31),                   # -2^31 is exact
    (0xCF000001, -2**31),
    (MAX_FIN, 2**31 - 1), (MAX_FIN | NEG, -2**31), (INF, 2**31 - 1), (NINF, -2**31),
    (QNAN, 2**31 - 1), (QNAN | NEG, -2**31), (f32.DEFAULT_NAN, -2**31),   # libgcc: NaN by its sign
    (0x4B7FFFFF, 2**24 - 1), (0x3FFFFFFF, 1), (0xC0FFFFFF, -7),
]


@pytest.mark.parametrize("w,want", TO_INT)
def test_to_int_known_answers(w, want):
    assert f32.to_int(w) == want


def test_cmp_known_answers():
    assert f32.cmp(PZERO, NZERO) == 0
    assert f32.cmp(NZERO, MIN_SUB) == -1
    assert f32.cmp(MIN_SUB | NEG, NZERO) == -1
    assert f32.cmp(INF, MAX_FIN) == 1
    assert f32.cmp(NINF, MAX_FIN | NEG) == -1
    assert f32.cmp(ONE | NEG, TWO | NEG) == 1
    assert f32.cmp(QNAN, QNAN) == 2
    assert f32.cmp(ONE, SNAN | NEG) == 2
    assert f32.cmp(INF, INF) == 0


# ---------------------------------------------------------------- API
def test_array_api_equals_scalar_api():
    rng = np.random.default_rng(7)
    a = np.concatenate([np.array(BOUNDARY_WORDS[::4]), rng.integers(0, 2**32, 300)])
    b = rng.permutation(a)
    for op in BINARY + ("cmp",):
        arr = getattr(f32, op)(a, b)
        assert arr.dtype == np.int64 and arr.shape == a.shape
        assert arr.tolist() == [getattr(f32, op)(int(x), int(y)) for x, y in zip(a, b)], op
    for op in ("neg", "abs_", "to_int"):
        assert getattr(f32, op)(a).tolist() == [getattr(f32, op)(int(x)) for x in a], op
    i = rng.integers(-2**31, 2**31, 300)
    assert f32.from_int(i).tolist() == [f32.from_int(int(x)) for x in i]


def test_binary_ops_broadcast():
    a = np.array([[ONE], [TWO]], dtype=np.int64)            # (2, 1)
    b = np.array([ONE, TWO, THREE], dtype=np.uint32)         # (3,), any integer dtype
    r = f32.add(a, b)
    assert r.shape == (2, 3)
    assert f32.decode(r).tolist() == [[2.0, 3.0, 4.0], [3.0, 4.0, 5.0]]
    assert f32.mul(a, THREE).shape == (2, 1)


@pytest.mark.parametrize("bad", [-1, 2**32, 2**64, 1.0, np.array([0, 2**32]), np.array([0.5]), "1"])
def test_words_are_validated(bad):
    with pytest.raises(ConfigError, match="^a: "):
        f32.add(bad, ONE)
    with pytest.raises(ConfigError, match="^b: "):
        f32.div(ONE, bad)
    with pytest.raises(ConfigError, match="^a: "):
        f32.neg(bad)


@pytest.mark.parametrize("bad", [2**31, -2**31 - 1, 0.5])
def test_from_int_is_validated(bad):
    with pytest.raises(ConfigError, match="^i: "):
        f32.from_int(bad)


def test_module_constants_and_cost_hook():
    assert f32.NAME == "ieee32" and f32.WORD_BITS == 32
    assert callable(f32.cycles)


@settings(max_examples=1000, deadline=None)
@given(x=st.one_of(st.floats(allow_nan=False),
                   st.floats(min_value=-1e-37, max_value=1e-37),
                   st.floats(min_value=-4e38, max_value=4e38)))
def test_encode_rounds_like_numpy_and_decode_is_exact(x):
    with np.errstate(over="ignore"):
        rounded = np.array(x).astype(np.float32)
    w = f32.encode(x)
    assert w == int(rounded.view(np.uint32))
    assert f32.decode(w) == float(rounded)
    assert f32.encode(f32.decode(w)) == w


def test_encode_decode_arrays():
    x = np.array([[0.0, -0.0], [1.0 / 3.0, 1e-45]])
    w = f32.encode(x)
    assert w.dtype == np.int64 and w.shape == (2, 2)
    assert w.tolist() == [[PZERO, NZERO], [0x3EAAAAAB, MIN_SUB]]
    assert f32.decode(w).tolist() == x.astype(np.float32).astype(np.float64).tolist()
    assert np.isnan(f32.decode(f32.DEFAULT_NAN))


# ---------------------------------------------------------------- kernels from numba
@njit
def _through_numba(a, b, i):
    """What the executor does: call the scalar kernels inside jitted code."""
    out = np.empty(9, dtype=np.int64)
    out[0] = kernels.add(a, b)
    out[1] = kernels.sub(a, b)
    out[2] = kernels.mul(a, b)
    out[3] = kernels.div(a, b)
    out[4] = kernels.neg(a)
    out[5] = kernels.abs_(a)
    out[6] = kernels.cmp(a, b)
    out[7] = kernels.from_int(i)
    out[8] = kernels.to_int(a)
    return out


def test_kernels_are_callable_from_numba():
    a, b, i = 0xC0490FDB, 0x3FB504F3, -123456789   # -pi, sqrt 2
    want = [f32.add(a, b), f32.sub(a, b), f32.mul(a, b), f32.div(a, b), f32.neg(a), f32.abs_(a),
            f32.cmp(a, b), f32.from_int(i), f32.to_int(a)]
    assert _through_numba(a, b, i).tolist() == want
    assert want[8] == -3 and want[6] == -1
    # an int32 held as its unsigned 32-bit pattern converts the same
    assert _through_numba(a, b, i & 0xFFFFFFFF)[7] == want[7]


def test_kernel_names_cover_the_real_opcodes():
    # every REAL opcode but SINCOS (a runtime routine, not a format primitive) has its kernel
    names = {"abs": "abs_", "i2f": "from_int", "f2i": "to_int"}
    for op in ops.RUNTIME_OPS:
        name = ops.NAMES[op]
        if name != "sincos":
            assert callable(getattr(kernels, names.get(name, name)))
