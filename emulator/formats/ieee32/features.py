"""Path class and cost features of one lb1sf68 call, computed from the operand bits.

The cycles of a routine are a fixed cost per path through it plus a cost per
iteration of each of its loops; both follow from the operands.  The features
below are read off the routine's disassembly (emulator/iss/lb1sf68.py rewrites
it for the 68000) and counted here with integer arithmetic, without running it:

``__addsf3`` / ``__subsf3``
    the alignment shift of the smaller operand (a 1-bit ``lsr/roxr/dbf`` loop
    over ``d mod 16`` places, a word swap when ``d >= 16``; ``d >= 26`` returns
    the larger operand at once), the carry of a same-sign add, the
    normalisation shift after a cancelling subtract (a 1-bit ``add/addx/dbf``
    loop), the rounding path (round bit, sticky, tie, carry out of rounding).
``__mulsf3``
    24 shift-and-add steps; every one bit of the multiplier's significand adds
    an ``add.l/addx.l`` pair; plus normalising loops for subnormal operands, the
    denormalising loop of a subnormal result and the rounding path.
``__divsf3``
    26 restoring steps; a one bit of the quotient costs a ``bset/sub.l`` pair
    (``bset`` 2 clocks less for bit numbers below 16); an exact quotient exits
    early; otherwise a second loop looks for the sticky bit.
``__cmpsf2``
    straight-line branches by zero, sign and order.
``__floatsisf`` / ``__fixsfsi`` (ours, emulator/iss/sfconv.s)
    the normalising shifts and the rounding path / the shift count.

Every function returns ``(class, f0 .. f9)``; the cost model (:mod:`.costs`) is
``coef[class, 0] + sum(coef[class, 1 + i] * f_i)``, fitted per class on the ISS.
"""
from numba import njit

from emulator import ops as O

__all__ = ["N_FEATURES", "N_CLASSES", "add_features", "sub_features", "mul_features",
           "div_features", "cmp_features", "i2f_features", "f2i_features", "features"]

N_FEATURES = 10
N_CLASSES = 8

_MAG = 0x7FFFFFFF
_INF = 0x7F800000
_HIDDEN = 1 << 23


@njit(cache=True)
def _bitlen(x):
    n = 0
    while x:
        x >>= 1
        n += 1
    return n


@njit(cache=True)
def _popcount(x):
    n = 0
    while x:
        x &= x - 1
        n += 1
    return n


@njit(cache=True)
def _sig(w):
    """(biased exponent as the routine sees it, significand, normalising shifts of a subnormal).

    A subnormal's significand is shifted up until bit 23 is set; the routine counts
    its exponent down from 1.
    """
    e = (w >> 23) & 0xFF
    f = w & 0x7FFFFF
    if e:
        return e, f | _HIDDEN, 0
    sh = 24 - _bitlen(f)
    return 1 - sh, f << sh, sh


@njit(cache=True)
def _round_info(x, s):
    """Round bit, sticky and carry-out when keeping ``x >> s`` (s >= 1) to 24 bits."""
    if s < 1:
        return 0, 0, 0
    r = (x >> (s - 1)) & 1
    st = 1 if x & ((1 << (s - 1)) - 1) else 0
    q = x >> s
    up = r and (st or (q & 1))
    rc = 1 if up and q + 1 == 1 << 24 else 0
    return r, st, rc


@njit(cache=True)
def add_features(a, b):
    """__addsf3(a, b).  Classes: 0 zero operand, 1 inf/NaN, 2 |d| >= 26, 3 add d < 16,
    4 add d >= 16, 5 subtract d < 16, 6 subtract d >= 16, 7 exact cancellation."""
    am, bm = a & _MAG, b & _MAG
    if am == 0 or bm == 0:
        return (0, 1 if am == 0 else 0, 1 if bm == 0 else 0, 1 if (am | bm) == 0 else 0,
                1 if b == 0x80000000 else 0, 1 if ((a ^ b) >> 31) else 0, 0, 0, 0, 0, 0)
    ea0, eb0 = am >> 23, bm >> 23
    if ea0 == 0xFF or eb0 == 0xFF:
        return (1, 1 if am > _INF else 0, 1 if bm > _INF else 0, 1 if am == _INF else 0,
                1 if bm == _INF else 0, 1 if ((a ^ b) >> 31) else 0, 0, 0, 0, 0, 0)
    ea = ea0 if ea0 else 1
    eb = eb0 if eb0 else 1
    ma = (am & 0x7FFFFF) | (_HIDDEN if ea0 else 0)
    mb = (bm & 0x7FFFFF) | (_HIDDEN if eb0 else 0)
    den = 1 if (ea0 == 0 or eb0 == 0) else 0
    d = ea - eb if ea >= eb else eb - ea
    if d >= 26:
        return (2, 1 if ea >= eb else 0, 1 if ea0 == 0 else 0, 1 if eb0 == 0 else 0,
                0, 0, 0, 0, 0, 0, 0)
    if eb > ea:
        big, small, emax = mb, ma, eb
    else:
        big, small, emax = ma, mb, ea
    same = ((a ^ b) >> 31) == 0
    x = (big << d) + small if same else (big << d) - small
    if x == 0:
        return (7, den, 0, 0, 0, 0, 0, 0, 0, 0, 0)
    neg = 0
    if x < 0:
        x = -x
        neg = 1
    length = _bitlen(x)
    top = 24 + d
    carry = 1 if length > top else 0
    k = top - length if top > length else 0
    e = emax + carry - k
    s = length - 24
    resden = 0
    if e < 1:                      # normalisation stops at exponent 1: a subnormal result
        s += 1 - e
        k -= 1 - e
        resden = 1
    r, st, rc = _round_info(x, s)
    ovf = 1 if e + rc >= 0xFF else 0
    dlo = d - 16 if d >= 16 else d
    cls = (3 if d < 16 else 4) if same else (5 if d < 16 else 6)
    return (cls, dlo, k, carry, r, r * st, rc, den, resden + ovf, neg, 1 if d == 0 else 0)


@njit(cache=True)
def sub_features(a, b):
    """__subsf3(a, b) = __addsf3(a, -b) after one ``bchg`` on the stacked operand."""
    return add_features(a, b ^ 0x80000000)


@njit(cache=True)
def _specials(a, b):
    """Zero / inf / NaN operand indicators shared by mul and div."""
    am, bm = a & _MAG, b & _MAG
    return (1 if am == 0 else 0, 1 if bm == 0 else 0, 1 if am == _INF else 0,
            1 if bm == _INF else 0, 1 if am > _INF else 0, 1 if bm > _INF else 0)


@njit(cache=True)
def _tail(x, e, wide):
    """Exponent handling and rounding of mul/div: ``x`` holds ``wide`` significant bits
    (24 kept, the round bit, the rest sticky), ``e`` the exponent before rounding.
    Returns (class, denormalising shifts, round bit, sticky, rounding carry); class 2
    normal, 3 underflow (+0 through the exception handler), 4 overflow, 5 subnormal."""
    if e < -25:
        return 3, 0, 0, 0, 0
    sh = 1 - e if e < 1 else 0
    s = wide - 24 + sh
    r, st, rc = _round_info(x, s)
    kept = x >> s
    if r and (st or (kept & 1)):
        kept += 1
    if e + rc >= 0xFF:
        return 4, sh, r, st, rc
    if sh and kept < _HIDDEN:
        return 5, sh, r, st, rc
    return 2, sh, r, st, rc


@njit(cache=True)
def mul_features(a, b):
    """__mulsf3(a, b).  Classes: 0 zero operand, 1 inf/NaN, 2 normal result,
    3 underflow, 4 overflow, 5 subnormal result."""
    az, bz, ai, bi, an, bn = _specials(a, b)
    if an or bn or ai or bi:
        return (1, an, bn, ai, bi, az, bz, 0, 0, 0, 0)
    if az or bz:
        return (0, az, bz, 0, 0, 0, 0, 0, 0, 0, 0)
    ea, ma, sa = _sig(a & _MAG)
    eb, mb, sb = _sig(b & _MAG)
    p = ma * mb                       # 47 or 48 bits
    carry = 1 if p >> 47 else 0
    wide = 47 + carry
    e = ea + eb - 127 + carry
    cls, sh, r, st, rc = _tail(p, e, wide)
    return (cls, _popcount(mb), carry, sa, sb, sh, r, r * st, rc, 1 if sa else 0,
            1 if sb else 0)


@njit(cache=True)
def div_features(a, b):
    """__divsf3(a, b).  Classes as mul_features, plus 6: exact quotient."""
    az, bz, ai, bi, an, bn = _specials(a, b)
    if an or bn or ai or bi:
        return (1, an, bn, ai, bi, az, bz, 0, 0, 0, 0)
    if az or bz:
        return (0, az, bz, 0, 0, 0, 0, 0, 0, 0, 0)
    ea, ma, sa = _sig(a & _MAG)
    eb, mb, sb = _sig(b & _MAG)
    # 26 restoring steps, quotient bit 25 first; the remainder doubles after each.
    rem = ma
    hi = 0
    lo = 0
    steps = 0
    exact = 0
    q = 0
    for bit in range(25, -1, -1):
        steps += 1
        if rem >= mb:
            q |= 1 << bit
            rem -= mb
            if bit >= 16:
                hi += 1
            else:
                lo += 1
            if rem == 0:
                exact = 1
                break
        rem <<= 1
    k = 0
    if not exact:
        # second loop: doublings until the remainder reaches the divisor (sticky)
        while rem < mb and k < 25:
            rem <<= 1
            k += 1
    carry = 1 if q >> 25 else 0
    x = q >> 1 if carry else q        # 25 bits: 24 kept + round bit; sticky always set
    x = (x << 1) | 1
    e = ea - eb + 126 + carry
    cls, sh, r, st, rc = _tail(x, e, 26)
    if cls == 2 and exact:
        cls = 6
    return (cls, hi, lo, steps, k, carry, sa, sb, sh, r, (1 if sa else 0) + (1 if sb else 0))


@njit(cache=True)
def cmp_features(a, b):
    """__cmpsf2(a, b).  Classes: 0 a NaN, 1 b NaN, 2 ordered."""
    am, bm = a & _MAG, b & _MAG
    if am > _INF:
        return (0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)
    if bm > _INF:
        return (1, 1 if am == 0 else 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)
    sa = 0 if am == 0 else a >> 31
    sb = 0 if bm == 0 else b >> 31
    lt = 0
    gt = 0
    if sa != sb:
        gt = 1 if sb else 0
        lt = 1 - gt
    else:
        x, y = am, bm
        if sa:
            x, y = bm, am
        lt = 1 if y > x else 0
        gt = 1 if x > y else 0
    return (2, 1 if am == 0 else 0, 1 if bm == 0 else 0, 1 if sa != sb else 0, sa,
            lt, gt, 0, 0, 0, 0)


@njit(cache=True)
def i2f_features(i):
    """__floatsisf(i) (sfconv.s).  Classes: 0 zero, 1 non-zero."""
    x = ((i & 0xFFFFFFFF) ^ 0x80000000) - 0x80000000
    if x == 0:
        return (0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)
    neg = 1 if x < 0 else 0
    m = -x if neg else x
    length = _bitlen(m)
    s16 = 1 if length <= 16 else 0
    if s16:
        length += 16
    s24 = 1 if length <= 24 else 0
    if s24:
        length += 8
    loop = 32 - length
    mn = m << (32 - _bitlen(m))
    low = mn & 0xFF
    above = 1 if low > 0x80 else 0
    tie = 1 if low == 0x80 else 0
    odd = (mn >> 8) & 1
    return (1, neg, s16, s24, loop, above, tie, tie * odd, 0, 0, 0)


@njit(cache=True)
def f2i_features(a):
    """__fixsfsi(a) (sfconv.s).  Classes: 0 |a| < 1, 1 saturated, 2 left shift, 3 right shift."""
    e = ((a >> 23) & 0xFF) - 127
    neg = a >> 31
    if e < 0:
        return (0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)
    if e >= 31:
        return (1, neg, 0, 0, 0, 0, 0, 0, 0, 0, 0)
    if e >= 23:
        return (2, neg, e - 23, 0, 0, 0, 0, 0, 0, 0, 0)
    return (3, neg, 23 - e, 0, 0, 0, 0, 0, 0, 0, 0)


@njit(cache=True)
def features(opcode, a, b):
    """(class, f0 .. f9) of REAL opcode ``opcode`` (emulator.ops numbering) on words a, b.

    Opcodes without a data-dependent routine (NEG, ABS: inline code) give class 0
    and no features; unknown opcodes give class -1.
    """
    if opcode == O.ADD:
        return add_features(a, b)
    if opcode == O.SUB:
        return sub_features(a, b)
    if opcode == O.MUL:
        return mul_features(a, b)
    if opcode == O.DIV:
        return div_features(a, b)
    if opcode == O.NEG or opcode == O.ABS:
        return (0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)
    if opcode == O.CMP:
        return cmp_features(a, b)
    if opcode == O.I2F:
        return i2f_features(a)
    if opcode == O.F2I:
        return f2i_features(a)
    return (-1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)
