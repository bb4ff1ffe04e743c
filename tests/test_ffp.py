"""Motorola Fast Floating Point (emulator.formats.ffp) and its 68000 runtime.

Judges: the slow exact reference in ref_ffp (Fractions; sin/cos by series with
pi to 2^-155), hand-worked words, and the runtime itself run on the
instruction-level 68000 (tools.checks.verify_ffp: results, flags, registers and exact
clocks against the numba model; skipped where machine68k or the cross
binutils are missing).  The model's arithmetic is held to exact rounding
(round to nearest, halfway cases away from zero), sincos to an error bound.
"""
import math
import random
import re
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ref_ffp as ref
from smc68k.emulator import ops
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.formats import ffp
from smc68k.emulator.formats.ffp import kernels as K
from smc68k.emulator.formats.ffp import trig

ONE, HALF, MINUS_ONE, TWO = 0x80000041, 0x80000040, 0x800000C1, 0x80000042
TINY, TINY_NEG = 0x80000000, 0x80000080          # 2^-65, the smallest magnitude
LARGEST, LARGEST_NEG = 0xFFFFFF7F, 0xFFFFFFFF    # (1 - 2^-24) * 2^63
RUNTIME = Path(__file__).resolve().parents[1] / "firmware" / "runtime" / "ffp"

BOUNDARY_EXPS = (0, 1, 2, 24, 25, 26, 52, 53, 63, 64, 65, 72, 73, 88, 96, 97, 125, 126, 127)
BOUNDARY_MANTS = (0x800000, 0x800001, 0xFFFFFF, 0xFFFFFE, 0xC00000, 0xAAAAAA, 0x800080)


def make(m, s, e):
    return (m << 8) | (s << 7) | e


mant = st.one_of(st.integers(1 << 23, (1 << 24) - 1), st.sampled_from(BOUNDARY_MANTS))
expo = st.one_of(st.integers(0, 127), st.sampled_from(BOUNDARY_EXPS))
nonzero = st.builds(make, mant, st.integers(0, 1), expo)
words = st.one_of(nonzero, st.just(0))


@st.composite
def pairs(draw):
    """Two valid words; often close in exponent, or nearly opposite (cancellation)."""
    a = draw(words)
    kind = draw(st.integers(0, 3))
    if kind == 0 or a == 0:
        return a, draw(words)
    e = min(max((a & 0x7F) + draw(st.integers(-26, 26)), 0), 127)
    if kind == 1:
        return a, make(draw(mant), draw(st.integers(0, 1)), e)
    m = min(max((a >> 8) + draw(st.integers(-4, 4)), 1 << 23), (1 << 24) - 1)
    return a, make(m, ((a >> 7) & 1) ^ 1, a & 0x7F if kind == 2 else e)


FAST = settings(max_examples=1500, deadline=None)
SLOW = settings(max_examples=400, deadline=None)


def valid(w):
    return w == 0 or (0 <= w < 1 << 32 and w & 0x80000000)


# ---------------------------------------------------------------- known words
def test_known_words():
    assert ffp.encode(1.0) == ONE and ffp.encode(0.5) == HALF and ffp.encode(-1.0) == MINUS_ONE
    assert ffp.encode(0.0) == 0 and ffp.encode(-0.0) == 0
    assert ffp.decode(TINY) == 2.0 ** -65 and ffp.decode(LARGEST) == (1 - 2.0 ** -24) * 2.0 ** 63
    assert ffp.encode(1e30) == LARGEST and ffp.encode(-math.inf) == LARGEST_NEG
    assert ffp.encode(2.0 ** -66) == 0                  # below half the smallest binade
    assert ffp.encode(1 + 2.0 ** -24) == make(0x800001, 0, 65)   # halfway: away from zero
    assert ffp.add(ONE, ONE) == make(0x800000, 0, 66)
    assert ffp.sub(ONE, ONE) == 0
    assert ffp.mul(ONE, MINUS_ONE) == MINUS_ONE
    assert ffp.div(ONE, make(0xC00000, 0, 66)) == make(0xAAAAAB, 0, 63)     # 1/3 rounds up
    assert ffp.to_int(ffp.encode(-7.9)) == -7 and ffp.from_int(-2 ** 31) == make(0x800000, 1, 96)
    assert ffp.sincos(0) == (0, ONE)


def test_encode_rejects_nan():
    with pytest.raises(ConfigError):
        ffp.encode(float("nan"))
    with pytest.raises(ConfigError):
        ffp.add(-1, 0)


# ---------------------------------------------------------------- exact rounding
@FAST
@given(pairs())
def test_add_sub_correctly_rounded(ab):
    a, b = ab
    for kernel, kv, judge in ((K.add, K.add_v, ref.add), (K.sub, K.sub_v, ref.sub)):
        assert (kernel(a, b), kv(a, b)) == judge(a, b)


@FAST
@given(pairs())
def test_mul_div_correctly_rounded(ab):
    a, b = ab
    assert (K.mul(a, b), K.mul_v(a, b)) == ref.mul(a, b)
    assert (K.div(a, b), K.div_v(a, b)) == ref.div(a, b)


@FAST
@given(pairs())
def test_results_are_valid_words_and_zero_is_positive(ab):
    a, b = ab
    for w in (K.add(a, b), K.sub(a, b), K.mul(a, b), K.div(a, b), K.neg(a), K.abs_(a),
              *K.sincos(a)):
        assert valid(w), hex(w)


def test_underflow_gives_plus_zero_without_v():
    assert (K.mul(TINY, HALF), K.mul_v(TINY, HALF)) == (0, 0)
    assert (K.mul(TINY_NEG, HALF), K.mul_v(TINY_NEG, HALF)) == (0, 0)        # not -0
    assert (K.div(TINY, TWO), K.div_v(TINY, TWO)) == (0, 0)
    a, b = make(0x800001, 0, 0), make(0x800000, 0, 0)                      # 2^-88 apart
    assert (K.sub(a, b), K.sub_v(a, b)) == (0, 0)
    assert K.sub(b, a) == 0 and K.add(a, b ^ 0x80) == 0
    assert K.sub(make(0x800001, 0, 24), make(0x800000, 0, 24)) == make(0x800000, 0, 1)


def test_overflow_gives_largest_with_v():
    assert (K.add(LARGEST, LARGEST), K.add_v(LARGEST, LARGEST)) == (LARGEST, 1)
    assert (K.sub(LARGEST_NEG, LARGEST), K.sub_v(LARGEST_NEG, LARGEST)) == (LARGEST_NEG, 1)
    assert (K.mul(LARGEST, TWO), K.mul_v(LARGEST, TWO)) == (LARGEST, 1)
    assert (K.mul(LARGEST_NEG, TWO), K.mul_v(LARGEST_NEG, TWO)) == (LARGEST_NEG, 1)
    assert (K.mul(LARGEST, ONE), K.mul_v(LARGEST, ONE)) == (LARGEST, 0)
    assert (K.div(LARGEST, HALF), K.div_v(LARGEST, HALF)) == (LARGEST, 1)
    assert (K.div(MINUS_ONE, 0), K.div_v(MINUS_ONE, 0)) == (LARGEST_NEG, 1)
    assert (K.div(0, 0), K.div_v(0, 0)) == (LARGEST, 1)
    assert (K.add(LARGEST, ONE), K.add_v(LARGEST, ONE)) == (LARGEST, 0)    # no overflow


# ---------------------------------------------------------------- compare, sign, convert
@FAST
@given(pairs())
def test_cmp_orders_by_value(ab):
    a, b = ab
    assert K.cmp(a, b) == ref.cmp(a, b) == -K.cmp(b, a)
    assert K.cmp(a, a) == 0


def test_cmp_is_a_total_order():
    rng = random.Random(5)
    ws = [0] + [make(rng.choice(BOUNDARY_MANTS + (rng.randint(1 << 23, (1 << 24) - 1),)),
                     rng.randint(0, 1), rng.choice(BOUNDARY_EXPS)) for _ in range(300)]
    import functools
    by_cmp = sorted(set(ws), key=functools.cmp_to_key(lambda x, y: int(K.cmp(x, y))))
    assert by_cmp == sorted(set(ws), key=ref.decode)


@FAST
@given(words)
def test_neg_abs(a):
    assert K.neg(a) == ref.neg(a) and K.abs_(a) == ref.abs_(a)
    assert ref.decode(K.neg(a)) == -ref.decode(a)


@FAST
@given(st.one_of(st.integers(-2 ** 31, 2 ** 31 - 1),
                 st.integers(0, 31).flatmap(lambda k: st.integers(-(1 << k), 1 << k))))
def test_from_int(i):
    assert K.from_int(i) == ref.from_int(i)
    if abs(i) <= 1 << 24:
        assert ref.decode(K.from_int(i)) == i


@FAST
@given(words)
def test_to_int(a):
    assert (K.to_int(a), K.to_int_v(a)) == ref.to_int(a)


def test_to_int_limits():
    assert (K.to_int(make(0x800000, 1, 96)), K.to_int_v(make(0x800000, 1, 96))) == (-2 ** 31, 0)
    assert (K.to_int(make(0x800000, 0, 96)), K.to_int_v(make(0x800000, 0, 96))) == (2 ** 31 - 1, 1)
    assert (K.to_int(make(0x800001, 1, 96)), K.to_int_v(make(0x800001, 1, 96))) == (-2 ** 31, 1)
    big = make(0xFFFFFF, 0, 95)
    assert (K.to_int(big), K.to_int_v(big)) == (2 ** 31 - 128, 0)
    assert K.to_int(LARGEST_NEG) == -2 ** 31 and K.to_int(make(0xFFFFFF, 1, 64)) == 0


# ---------------------------------------------------------------- encode / decode
@FAST
@given(words)
def test_decode_encode_round_trip(w):
    assert ffp.encode(ffp.decode(w)) == w
    assert Fraction(ffp.decode(w)) == ref.decode(w)


@FAST
@given(st.floats(allow_nan=False, allow_infinity=False, width=64))
def test_encode_is_nearest(x):
    assert ffp.encode(x) == ref.round_pack(Fraction(x))[0]


def test_arrays_match_scalars():
    rng = np.random.default_rng(3)
    a = ffp.encode(rng.uniform(-100, 100, 50))
    b = ffp.encode(rng.uniform(-100, 100, 50))
    for f in (ffp.add, ffp.sub, ffp.mul, ffp.div, ffp.cmp):
        assert list(f(a, b)) == [f(int(x), int(y)) for x, y in zip(a, b)]
    s, c = ffp.sincos(a)
    assert [(int(x), int(y)) for x, y in zip(s, c)] == [ffp.sincos(int(x)) for x in a]
    assert list(ffp.decode(a)) == [ffp.decode(int(x)) for x in a]
    assert list(ffp.routine_cycles("mul", a, b)) == [ffp.routine_cycles("mul", int(x), int(y))
                                              for x, y in zip(a, b)]


# ---------------------------------------------------------------- sin and cos
SIN_COS_ULPS = Fraction(6, 10)


def _sincos_error(x):
    """Errors of sin and cos: (ulps of the exact value, absolute)."""
    s, c = K.sincos(x)
    es, ec = ref.sin_cos_ref(ref.decode(x))
    return [(ref.ulps_off(w, e), abs(ref.decode(w) - e)) for w, e in ((s, es), (c, ec))]


@SLOW
@given(st.builds(make, mant, st.integers(0, 1), st.integers(0, 72)))
def test_sincos_within_0_6_ulp_below_256(x):
    for ulps, _ in _sincos_error(x):
        assert ulps <= SIN_COS_ULPS


@SLOW
@given(words)
def test_sincos_error_bound_everywhere(x):
    """|x| >= 256: 38 fraction bits of x * 2/pi, so near a zero the bound is absolute."""
    for ulps, err in _sincos_error(x):
        assert ulps <= SIN_COS_ULPS or err <= Fraction(1, 2 ** 35)


def test_sincos_near_multiples_of_half_pi():
    for k in range(1, 163):                    # k pi/2 < 256: the 64-bit reduction
        w = ffp.encode(k * math.pi / 2)
        for d in (-2, -1, 0, 1, 2):
            x = w + (d << 8)
            if valid(x):
                for ulps, _ in _sincos_error(x):
                    assert ulps <= SIN_COS_ULPS, (k, d)


def test_sincos_symmetry_and_tiny_arguments():
    for x in (ffp.encode(0.3), ffp.encode(2.0), ffp.encode(5.5), ffp.encode(1e5)):
        s, c = K.sincos(x)
        sn, cn = K.sincos(x ^ 0x80)
        assert sn == s ^ 0x80 and cn == c
    x = make(0xABCDEF, 1, 52)                  # |x| < 2^-12
    assert K.sincos(x) == (x, ONE)


def test_runtime_constants_match_the_model():
    """sincos.s carries the model's coefficients and 2/pi windows."""
    text = (RUNTIME / "sincos.s").read_text()
    sets = dict(re.findall(r"\.set\s+(\w+),\s*(\w+)", text))
    assert {k: int(v, 0) for k, v in sets.items()} == trig.COEFFICIENTS
    rows = [[int(v, 0) for v in re.findall(r"0x[0-9a-f]+", line)]
            for line in re.findall(r"^(?:\.LW0:)?\s+\.word\s+([^|\n]+)", text, re.M)]
    assert np.array_equal(np.array(rows), trig.WORDS)
    g = Fraction(2) / ref.PI                   # an independent 2/pi
    assert trig.W0 == int(g * 2 ** 64)
    assert all(w == int(g * 2 ** (e - 26)) % 2 ** 64
               for e, w in zip(range(73, 128), trig.reduction_windows()))


# ---------------------------------------------------------------- cycle model
@SLOW
@given(pairs(), st.integers(-2 ** 31, 2 ** 31 - 1))
def test_cycles_within_the_derived_worst_case(ab, i):
    a, b = ab
    for op in ops.RUNTIME_OPS:
        x = i if op == ops.I2F else a
        c = ffp.routine_cycles(op, x, b)
        assert 0 < c <= ffp.wcet(op)


def test_cycles_api():
    a, b = ffp.encode(1.5), ffp.encode(-2.25)
    assert ffp.routine_cycles("add", a, b) == ffp.routine_cycles(ops.ADD, a, b) == K.cycles_add(a, b)
    assert ffp.routine_cycles("abs_", a) == ffp.routine_cycles("abs", a) == 24
    assert ffp.routine_cycles("i2f", -5) == K.cycles_from_int(-5)
    assert ffp.wcet("sincos") == K.wcet_sincos()
    with pytest.raises(ConfigError):
        ffp.routine_cycles("sqrt", a)
    with pytest.raises(ConfigError):
        ffp.routine_cycles(ops.IADD, a)


def test_speed_near_motorola_figures():
    """Typical-operand means of the model within +-25% of Motorola's documented averages."""
    rng = random.Random(11)

    def m():
        return rng.randint(1 << 23, 2 ** 24 - 1)

    def real():
        return ffp.encode(rng.uniform(-9, 9))

    draws = {"add": lambda: (make(m(), rng.randint(0, 1), 64),
                             make(m(), rng.randint(0, 1), 64 + rng.randint(-8, 8))),
             "mul": lambda: (real(), real()),
             "div": lambda: (real(), real()),
             "sincos": lambda: (ffp.encode(rng.uniform(-8, 8)), 0),
             "i2f": lambda: (rng.getrandbits(rng.randint(1, 31)), 0),
             "f2i": lambda: (make(m(), 0, rng.randint(65, 95)), 0)}
    for op, draw in draws.items():
        mean = np.mean([ffp.routine_cycles(op, *draw()) for _ in range(400)])
        assert 0.75 <= mean / ffp.motorola_cycles(op) <= 1.25, (op, mean)


# ---------------------------------------------------------------- the runtime on the 68000
def _iss_missing():
    from smc68k.emulator.iss import toolchain
    return toolchain.missing(libgcc=False)


@pytest.mark.iss
@pytest.mark.skipif(_iss_missing() is not None, reason=str(_iss_missing()))
def test_runtime_equals_model_on_the_68000():
    from smc68k.tools.checks import verify_ffp
    results = verify_ffp.verify(samples=60, seed=20240)
    bad = {r: [s[k] for k in ("result", "v", "cycles", "ccr", "clobbered", "over_wcet")]
           for r, s in results.items()}
    assert verify_ffp.mismatches(results) == 0, (bad, [s["examples"] for s in results.values()])


@pytest.mark.iss
@pytest.mark.skipif(_iss_missing() is not None, reason=str(_iss_missing()))
def test_verify_command_exit_status(capsys):
    from smc68k.tools.cli.entry import main
    assert main(["verify-ffp", "--samples", "5", "--routines", "neg,cmp", "--seed", "3"]) == 0
    assert "0 mismatches" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exc:        # a bad option: argparse's one line
        main(["verify-ffp", "--routines", "sqrt"])
    assert exc.value.code == 2


def test_cycles_is_the_executors_charge_statement_plus_routine():
    from smc68k.emulator.formats.ffp import costs as ffp_model
    a, b = ffp.encode(1.25), ffp.encode(-3.5)
    for op in ("add", "mul", "div", "cmp", "sincos", "neg"):
        want = ffp_model.py_cycles(op, a, b)
        assert ffp.cycles(op, a, b) == want > ffp.routine_cycles(op, a, b)
