"""Fixed-point arithmetic (emulator.formats.fixed) against a slow Fraction reference.

Judges: tests/ref_fixed.py (exact rationals, rounded per mode, saturated or
reduced modulo 2^w; no shared code), the 68000 manual's definitions written
out here (DIVS.W/DIVU.W overflow, bit-by-bit shifts), and math.sin for the
table sine against its stated bound.  Formats come from all word lengths,
signedness and fraction lengths (the edges -w, 0, w, 2w included); words from
the extremes of each format and random ones.
"""
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ref_fixed as ref
from smc68k.emulator import ops   # noqa: F401  (before numba: the project sets numba's cache folder)
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.formats import fixed as fx
from smc68k.emulator.formats.fixed import kernels, m68k
from numba import njit

ROUNDINGS = ("floor", "zero", "nearest", "even")
OVERFLOWS = ("saturate", "wrap")
BINARY = {"add": fx.add, "sub": fx.sub, "mul": fx.mul, "div": fx.div}
FEW = settings(max_examples=60, deadline=None)
SOME = settings(max_examples=100, deadline=None)


@st.composite
def specs(draw, rounding=None, overflow=None, signed=None):
    w = draw(st.sampled_from((8, 16, 32)))
    f = draw(st.one_of(st.sampled_from((-w, 0, 1, w - 1, w, 2 * w)), st.integers(0, w),
                       st.integers(-w, 2 * w)))
    return fx.FixedSpec(w, f, draw(st.booleans()) if signed is None else signed,
                        rounding or draw(st.sampled_from(ROUNDINGS)),
                        overflow or draw(st.sampled_from(OVERFLOWS)))


def words_of(spec):
    lo, hi = spec.min_word, spec.max_word
    edges = sorted({lo, hi, lo + 1, hi - 1, max(lo, 0), min(hi, 1), max(lo, -1), min(hi, 2)})
    return st.one_of(st.sampled_from(edges), st.integers(lo, hi),
                     st.integers(0, spec.word_bits - 1).map(lambda k: max(lo, min(hi, 1 << k))))


@st.composite
def operands(draw, rounding=None, overflow=None):
    sa, sb = draw(specs()), draw(specs())
    so = draw(specs(rounding, overflow))
    return draw(words_of(sa)), sa, draw(words_of(sb)), sb, so


# ---------------------------------------------------------------- the exact operations

@pytest.mark.parametrize("rounding", ROUNDINGS)
@pytest.mark.parametrize("overflow", OVERFLOWS)
@pytest.mark.parametrize("op", list(BINARY))
def test_binary_is_exact_result_rounded(op, rounding, overflow):
    @SOME
    @given(operands(rounding, overflow))
    def check(case):
        a, sa, b, sb, so = case
        assert BINARY[op](a, sa, b, sb, so) == ref.binary(op, a, sa, b, sb, so)
    check()


@FEW
@given(st.sampled_from(list(BINARY)), operands(overflow="saturate"))
def test_saturate_never_wraps(op, case):
    a, sa, b, sb, so = case
    w, over = BINARY[op](a, sa, b, sb, so)
    x, y = ref.value(a, sa.frac_bits), ref.value(b, sb.frac_bits)
    if over and not (op == "div" and y == 0):
        exact = {"add": x + y, "sub": x - y, "mul": x * y, "div": x / y if y else 0}[op]
        assert w == (so.max_word if exact > 0 else so.min_word)
    if not over:
        assert so.min_word <= w <= so.max_word


@FEW
@given(st.sampled_from(("add", "sub", "mul")), operands(overflow="wrap"))
def test_wrap_is_exact_modulo(op, case):
    a, sa, b, sb, so = case
    w, over = BINARY[op](a, sa, b, sb, so)
    x, y = ref.value(a, sa.frac_bits), ref.value(b, sb.frac_bits)
    exact = {"add": x + y, "sub": x - y, "mul": x * y}[op]
    n = ref.round_to_int(exact * Fraction(2) ** so.frac_bits, so.rounding)
    assert (w - n) % (1 << so.word_bits) == 0
    assert so.min_word <= w <= so.max_word
    assert over == (not so.min_word <= n <= so.max_word)


def test_known_answers():
    q15, q8 = fx.FixedSpec(16, 15), fx.FixedSpec(16, 8)
    assert fx.mul(-32768, q15, -32768, q15, q15) == (32767, True)        # (-1)·(-1) saturates
    assert fx.mul(-32768, q15, -32768, q15, fx.FixedSpec(16, 15, overflow="wrap")) == (-32768, True)
    assert fx.add(0x7FFF, q15, 1, q15, fx.FixedSpec(16, 15, overflow="wrap")) == (-32768, True)
    half_down = fx.FixedSpec(16, 0, rounding="floor")
    assert fx.div(-3, half_down, 2, half_down, half_down) == (-2, False)   # ASR-like: toward -inf
    for rnd, expect in (("floor", -3), ("zero", -2), ("nearest", -3), ("even", -2)):
        s = fx.FixedSpec(16, 1, rounding=rnd)
        assert fx.quantize(-2.5, fx.FixedSpec(16, 0, rounding=rnd))[0] == expect
        assert fx.to_float(fx.quantize(-1.25, s)[0], s) == {"floor": -1.5, "zero": -1.0,
                                                           "nearest": -1.5, "even": -1.0}[rnd]
    assert fx.div(5, q8, 0, q8, q8) == (32767, True)
    assert fx.div(-5, q8, 0, q8, q8) == (-32768, True)
    assert fx.div(0, q8, 0, q8, q8) == (0, True)


# ---------------------------------------------------------------- conversions and sign operations

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)


@SOME
@given(specs(), st.one_of(finite, st.floats(-1e6, 1e6), st.integers(-2**40, 2**40).map(float)))
def test_quantize_is_exact_value_rounded(spec, x):
    assert fx.quantize(x, spec) == ref.put(Fraction(x), spec)


@SOME
@given(specs(), st.data())
def test_quantize_to_float_round_trip(spec, data):
    w = data.draw(words_of(spec))
    x = fx.to_float(w, spec)
    assert Fraction(x) == ref.value(w, spec.frac_bits)
    assert fx.quantize(x, spec) == (w, False)


@SOME
@given(st.data())
def test_unary_and_cmp(data):
    sa, so = data.draw(specs()), data.draw(specs())
    a = data.draw(words_of(sa))
    x = ref.value(a, sa.frac_bits)
    assert fx.neg(a, sa, so) == ref.put(-x, so)
    assert fx.abs_(a, sa, so) == ref.put(abs(x), so)
    n = int(x)   # Python truncates toward zero
    assert fx.to_int(a, sa) == ref.fit(n, 32, True, "saturate")
    i = data.draw(st.integers(-2**31, 2**31 - 1))
    assert fx.from_int(i, so) == ref.put(Fraction(i), so)
    sb = data.draw(specs())
    b = data.draw(words_of(sb))
    y = ref.value(b, sb.frac_bits)
    assert fx.cmp(a, sa, b, sb) == (x > y) - (x < y)


def test_most_negative_word_overflows_in_its_own_format():
    s = fx.FixedSpec(16, 4)
    assert fx.neg(-32768, s) == (32767, True)
    assert fx.abs_(-32768, s) == (32767, True)
    assert fx.abs_(-32768, s, fx.FixedSpec(32, 4)) == (32768, False)


# ---------------------------------------------------------------- the 68000 primitives

def divs_reference(n, d):
    """DIVS.W by the manual: quotient toward zero, remainder sign of dividend, V if not 16-bit."""
    q = int(Fraction(n, d))
    if not -32768 <= q <= 32767:
        return None
    return q, n - q * d


DIVS_CASES = [(32767 * d + r, d) for d in (1, 2, 3, 7, 255, 32767, -1, -2, -32768, 32767)
              for r in (0, abs(d) - 1, abs(d))] + \
             [(-32768 * d - s * r, d) for d in (1, 2, 3, 7, 32767, -1, -2, -32768)
              for s in (1, -1) for r in (0, abs(d) - 1, abs(d))] + \
             [(-2**31, -1), (-2**31, 1), (2**31 - 1, 1), (2**31 - 1, -1), (-2**31, -32768),
              (-2**31, 32767), (2**31 - 1, 32767), (0, 1), (1, -32768), (-1, 32767)]


@pytest.mark.parametrize("n, d", [c for c in DIVS_CASES if -2**31 <= c[0] < 2**31])
def test_divs_w_boundaries(n, d):
    _check_divs(n, d)


@SOME
@given(st.integers(-2**31, 2**31 - 1), st.integers(-32768, 32767).filter(bool))
def test_divs_w(n, d):
    _check_divs(n, d)


def _check_divs(n, d):
    q, r, v, dest = m68k.divs_w(n, d)
    expect = divs_reference(n, d)
    if expect is None:
        assert v == 1 and dest == n                     # destination unchanged, V set
        assert (q & 0xFFFF, r & 0xFFFF) == (n & 0xFFFF, (n >> 16) & 0xFFFF)
    else:
        assert v == 0 and (q, r) == expect
        assert abs(r) < abs(d) and (r == 0 or (r < 0) == (n < 0))
        assert dest & 0xFFFFFFFF == ((r & 0xFFFF) << 16) | (q & 0xFFFF)


@SOME
@given(st.one_of(st.integers(0, 2**32 - 1), st.sampled_from([65535 * 65535, 65536 * 65535 - 1,
                                                             65535 << 16, 0xFFFFFFFF, 65536])),
       st.integers(1, 65535))
def test_divu_w(n, d):
    q, r, v, dest = m68k.divu_w(n, d)
    if n // d > 65535:
        assert v == 1 and dest == n and (q, r) == (n & 0xFFFF, n >> 16)
    else:
        assert (q, r, v, dest) == (n // d, n % d, 0, (n % d) << 16 | n // d)
    assert m68k.divu_l_w(n, d) == (n // d, n % d)


def test_divide_by_zero_traps():
    with pytest.raises(ZeroDivisionError):
        m68k.divs_w(5, 0)
    with pytest.raises(ZeroDivisionError):
        m68k.divu_w(5, 0)


@SOME
@given(st.integers(-2**31, 2**31 - 1), st.integers(-32768, 32767).filter(bool))
def test_div_saturates_where_divs_sets_v(n, d):
    """div of a 32-bit dividend by a 16-bit divisor into 16 bits, toward zero, is DIVS.W + BVC."""
    f = 5
    q, _, v, _ = m68k.divs_w(n, d)
    out = fx.div(n, fx.FixedSpec(32, f), d, fx.FixedSpec(16, 0), fx.FixedSpec(16, f, rounding="zero"))
    if v:
        assert out == ((32767 if (n < 0) == (d < 0) else -32768), True)
    else:
        assert out == (q, False)


@SOME
@given(st.integers(-2**40, 2**40), st.integers(-2**40, 2**40))
def test_multiplies(a, b):
    assert m68k.muls_w(a, b) == ref_sext(a, 16) * ref_sext(b, 16)
    assert m68k.mulu_w(a, b) == (a & 0xFFFF) * (b & 0xFFFF)
    ua, ub = a & 0xFFFFFFFF, b & 0xFFFFFFFF
    hi, lo = m68k.mulu_l64(ua, ub)
    assert (hi << 32) | lo == ua * ub and 0 <= lo < 2**32


def ref_sext(x, bits):
    x &= (1 << bits) - 1
    return x - (1 << bits) if x >> (bits - 1) else x


def shift_reference(kind, value, count, size):
    """Shift one bit at a time, as the manual's pictures do: (result, C, V)."""
    u, c, v = value & ((1 << size) - 1), 0, 0
    for _ in range(count):
        msb = u >> (size - 1)
        if kind == "asl":
            c, u = msb, (u << 1) & ((1 << size) - 1)
            v |= (u >> (size - 1)) != msb
        else:
            c = u & 1
            u = (u >> 1) | (msb << (size - 1) if kind == "asr" else 0)
    return u, c, int(v)


@SOME
@given(st.sampled_from(("asl", "asr", "lsr")), st.integers(0, 2**32 - 1),
       st.one_of(st.integers(0, 63), st.sampled_from((0, 1, 8, 15, 16, 17, 31, 32, 33))),
       st.sampled_from((8, 16, 32)))
def test_shifts(kind, value, count, size):
    assert getattr(m68k, kind)(value, count, size) == shift_reference(kind, value, count, size)


def test_shift_count_decoding():
    assert [m68k.shift_count(f, True) for f in range(8)] == [8, 1, 2, 3, 4, 5, 6, 7]
    assert m68k.shift_count(70, False) == 6


# ---------------------------------------------------------------- kernels and arrays

@njit
def _from_numba(op, a, fa, b, fb, wo, fo, so, rnd, ovf):
    return kernels.binary_k(op, a, fa, b, fb, wo, fo, so, rnd, ovf)


@FEW
@given(st.sampled_from(list(BINARY)), operands())
def test_kernels_from_numba_equal_api(op, case):
    a, sa, b, sb, so = case
    code = getattr(ops, op.upper())
    w, over = _from_numba(code, a, sa.frac_bits, b, sb.frac_bits, *so.out_args)
    assert (int(w), bool(over)) == BINARY[op](a, sa, b, sb, so)


@FEW
@given(st.sampled_from(list(BINARY)), specs(), specs(), specs(), st.data())
def test_arrays_equal_scalars(op, sa, sb, so, data):
    a = np.array(data.draw(st.lists(words_of(sa), min_size=1, max_size=6)), dtype=np.int64)
    b = np.array(data.draw(words_of(sb)), dtype=np.int64)              # broadcast
    words, flags = BINARY[op](a, sa, b, sb, so)
    assert words.dtype == np.int64 and words.shape == a.shape
    assert [(int(w), bool(f)) for w, f in zip(words, flags)] == \
        [BINARY[op](int(x), sa, int(b), sb, so) for x in a]
    xs = fx.to_float(a, sa)
    assert list(xs) == [fx.to_float(int(x), sa) for x in a]
    qw, qf = fx.quantize(xs, so)
    assert [(int(w), bool(f)) for w, f in zip(qw, qf)] == [fx.quantize(x, so) for x in xs]
    assert list(fx.cmp(a, sa, b, sb)) == [fx.cmp(int(x), sa, int(b), sb) for x in a]
    nw, nf = fx.neg(a, sa, so)
    assert [(int(w), bool(f)) for w, f in zip(nw, nf)] == [fx.neg(int(x), sa, so) for x in a]


# ---------------------------------------------------------------- sin/cos from the ROM table

TABLES = [(fx.SineTable(8, True, 16), fx.FixedSpec(16, 14)),
          (fx.SineTable(4, True, 16), fx.FixedSpec(16, 14, rounding="floor")),
          (fx.SineTable(6, False, 16), fx.FixedSpec(16, 14, rounding="zero")),
          (fx.SineTable(10, True, 32), fx.FixedSpec(32, 30, rounding="even"))]


@pytest.mark.parametrize("table, spec_out", TABLES)
def test_sincos_within_stated_bound(table, spec_out):
    spec_x = fx.FixedSpec(32, 24)
    reach = 4 * math.pi
    xs = np.arange(-round(reach * 2**24), round(reach * 2**24), 2**24 // 20011 * 3 + 1)
    s, c = fx.sincos(xs, spec_x, spec_out, table)
    theta = xs / 2.0**24
    err = max(np.max(np.abs(s * spec_out.lsb - np.sin(theta))),
              np.max(np.abs(c * spec_out.lsb - np.cos(theta))))
    bound = table.error_bound(spec_out, reach)
    assert err <= bound
    assert err > bound / 4           # the bound is not vacuous: the sweep comes near it


def test_sincos_rom_and_scalars():
    t = fx.SineTable(8, True, 16)
    assert fx.rom_bytes(t) == 257 * 2 == t.rom_bytes
    assert fx.rom_bytes(fx.SineTable(6, False, 32)) == 65 * 4
    assert t.entries[0] == 0 and t.entries[-1] == 1 << 14
    q = fx.FixedSpec(16, 13)
    s, c = fx.sincos(fx.quantize(math.pi / 2, q)[0], q, fx.FixedSpec(16, 14))
    assert abs(s - 2**14) <= 1 and abs(c) <= 2
    xs = np.array([0, 1000, -1000, 25735], dtype=np.int64)
    sa, ca = fx.sincos(xs, q, fx.FixedSpec(16, 14))
    assert [(int(a), int(b)) for a, b in zip(sa, ca)] == [fx.sincos(int(x), q, fx.FixedSpec(16, 14))
                                                          for x in xs]


# ---------------------------------------------------------------- checked input

@pytest.mark.parametrize("kwargs, field", [
    (dict(word_bits=24, frac_bits=0), "word_bits"), (dict(word_bits=16.0, frac_bits=0), "word_bits"),
    (dict(word_bits=16, frac_bits=33), "frac_bits"), (dict(word_bits=16, frac_bits=-17), "frac_bits"),
    (dict(word_bits=16, frac_bits=2, signed=1), "signed"),
    (dict(word_bits=16, frac_bits=2, rounding="up"), "rounding"),
    (dict(word_bits=16, frac_bits=2, overflow="clip"), "overflow")])
def test_spec_rejects(kwargs, field):
    with pytest.raises(ConfigError, match=f"^{field}: "):
        fx.FixedSpec(**kwargs)


def test_spec_properties_and_checked_calls():
    s = fx.FixedSpec(16, 4, signed=False)
    assert (s.min_word, s.max_word, s.lsb, s.min_value, s.max_value) == (0, 65535, 1 / 16, 0.0,
                                                                        65535 / 16)
    q = fx.FixedSpec(8, -2)
    assert (q.min_value, q.max_value, q.lsb) == (-512.0, 508.0, 4.0)
    with pytest.raises(ConfigError, match="^a: "):
        fx.add(-1, s, 0, s, s)
    with pytest.raises(ConfigError, match="^b: "):
        fx.mul(0, s, np.array([1, 70000]), s, s)
    with pytest.raises(ConfigError, match="^x: "):
        fx.quantize(float("nan"), s)
    with pytest.raises(ConfigError, match="^spec_out: "):
        fx.sincos(0, s, fx.FixedSpec(16, 15))
    with pytest.raises(ConfigError, match="^index_bits: "):
        fx.SineTable(index_bits=20)
    with pytest.raises(ConfigError, match="^spec_b: "):
        fx.sub(0, s, 0, "Q4", s)
