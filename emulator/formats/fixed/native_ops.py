"""What the native fixed-point statements compute, bit for bit: the jitted kernels.

Each function follows the code :mod:`.native` emits for one kind of statement,
register by register (32-bit registers held in int64, wrapped as the 68000 wraps
them), from the parameters :func:`.native.shape` chose.  Besides the result word it
returns the statement's condition bits (which path its branches took: the index
of its clocks in the cost row), the data the multiply and divide clocks depend on
(ones of the ``MULU.W`` sources, bit changes of the ``MULS.W`` sources, the
``DIVU.W`` clocks themselves) and whether the result overflowed (saturated, or
wrapped where the code has no check: counted per value by the executor).

The entry point is :func:`native_op`; the statement's parameters are the row ``k``
of the prepared table from column ``base`` (:data:`.native.PARAMS`).
"""
from numba import njit

from smc68k.emulator import ops as O
from smc68k.emulator.formats.clocks68k import changes16, divu, ones16

from . import native as N
from .m68k import lsl_long, sext, shift_long
from .specialize import EVEN, NEAREST, ZERO

__all__ = ["native_op", "mul16_op", "sum_op", "tail", "sin_read", "IS_SUM"]

M16 = 0xFFFF
M32 = 0xFFFFFFFF
INT32_MAX = (1 << 31) - 1

K_SUMW, K_SUML, K_SUM, K_CMP, K_NEGABS = N.K_SUMW, N.K_SUML, N.K_SUM, N.K_CMP, N.K_NEGABS
K_I2F, K_F2I, K_MUL16, K_MULM, K_DIV, K_SINCOS = (N.K_I2F, N.K_F2I, N.K_MUL16, N.K_MULM,
                                                  N.K_DIV, N.K_SINCOS)
CHECK_AFTER, CHECK_BEFORE = N.CHECK_AFTER, N.CHECK_BEFORE
B_V, B_NEG, B_SAT, B_HI, B_ABSNEG = (1 << N.C_V, 1 << N.C_NEG, 1 << N.C_SAT, 1 << N.C_HI,
                                     1 << N.C_ABSNEG)
SIN_K = N.SIN_K
#: The kinds :func:`sum_op` computes, as a bit mask (``IS_SUM >> kind & 1``).
IS_SUM = (1 << K_SUMW) | (1 << K_SUML) | (1 << K_SUM)


@njit(cache=True, inline="always")
def fits(x, k):
    """``x`` is a signed ``k``-bit value (``k`` >= 1)."""
    return -(1 << (k - 1)) <= x <= (1 << (k - 1)) - 1


@njit(cache=True, inline="always")
def extreme(w, positive):
    return (1 << (w - 1)) - 1 if positive else -(1 << (w - 1))


@njit(cache=True, inline="always")
def round_signed(x, s, rnd):
    """``(x', negative?, wrapped?)``: the rounding code before ``ASR`` by ``s`` >= 1."""
    if rnd == NEAREST:
        y = x + (1 << (s - 1))
    elif rnd == ZERO:
        if x >= 0:
            return x, False, False
        y = x + (1 << s) - 1
        return sext(y, 32), True, False
    elif rnd == EVEN:
        y = x + (((x & M32) >> s) & 1) + (1 << (s - 1)) - 1
    else:
        return x, False, False
    return sext(y, 32), False, y > INT32_MAX


@njit(cache=True, inline="always")
def tail(x, s, wo, rnd, check):
    """``(word, condition bits, overflowed)``: the long ``x`` rescaled by ``s`` (right > 0,
    left < 0) and fitted into ``wo`` bits as :func:`.native._tail`'s code does."""
    cond = 0
    over = False
    if s > 0:
        x, neg, wrapped = round_signed(x, s, rnd)
        over = wrapped
        if neg:
            cond |= B_NEG
        x >>= s
        if not fits(x, wo):
            over = True
            if check == CHECK_AFTER:
                cond |= B_SAT | (B_HI if x >= 0 else 0)
                x = extreme(wo, x >= 0)
    else:
        n = -s
        if check:                      # before the left shift (or with no shift at all)
            k = wo - n if wo - n >= 1 else 1
            if not fits(x, k):
                cond |= B_SAT | (B_HI if x >= 0 else 0)
                return extreme(wo, x >= 0), cond, True
        if n > 0 and not fits(x, 32 - n if n < 32 else 1):
            over = True
        x = lsl_long(x, n)
        if not fits(x, wo):
            over = True
    return sext(x, wo), cond, over


@njit(cache=True, inline="always")
def _sum(kind, op, a, b, wo, ka, kb, s, rnd, sat, vcheck, check):
    t = a + b if op == O.ADD else a - b
    if kind == K_SUMW or kind == K_SUML:
        if fits(t, wo):
            return t, 0, False
        if sat:
            return extreme(wo, t > 0), B_V | (B_HI if t > 0 else 0), True
        return sext(t, wo), 0, True
    xa, xb = shift_long(a, ka), shift_long(b, kb)
    over = (ka > 0 and xa != a << ka) or (kb > 0 and xb != b << kb)
    t = xa + xb if op == O.ADD else xa - xb
    if not fits(t, 32):
        if vcheck:
            return extreme(wo, t > 0), B_V | (B_HI if t > 0 else 0), True
        t = sext(t, 32)
        over = True
    w, cond, o = tail(t, s, wo, rnd, check)
    return w, cond, over or o


@njit(cache=True, inline="always")
def _negabs(op, a, wo, s, rnd, vcheck, check):
    cond = 0
    if op == O.NEG:
        t = -a
    elif a < 0:
        cond |= B_ABSNEG
        t = -a
    else:
        t = a
    over = False
    if t > INT32_MAX:                  # -(-2^31): V; NOT of it is the largest long
        over = True
        if vcheck:
            cond |= B_V
            t = INT32_MAX
        else:
            t = sext(t, 32)
    w, c, o = tail(t, s, wo, rnd, check)
    return w, cond | c, over or o


@njit(cache=True, inline="always")
def _mag_tail(m, s, wo, rnd, check):
    """The magnitude ``m`` rescaled and fitted as :func:`.native._mag_tail`'s code does:
    ``(magnitude, saturated?, overflowed?)``."""
    top = (1 << (wo - 1)) - 1
    if s > 0:
        if rnd == NEAREST:
            m += 1 << (s - 1)
        elif rnd == EVEN:
            m += ((m >> s) & 1) + (1 << (s - 1)) - 1
        m = (m & M32) >> s
        if m > top:
            if check == CHECK_AFTER:
                return top, True, True
            return m, False, True
        return m, False, False
    n = -s
    if check == CHECK_BEFORE and m > top >> n:
        return top, True, True
    over = (m << n) > top
    return (0 if n >= 32 else (m << n) & M32), False, over


@njit(cache=True, inline="always")
def _signed(m, mask, wo):
    """The magnitude ``m`` with the sign mask applied (EOR, SUB), as the word stores it."""
    return sext((m ^ mask) - mask, wo)


@njit(cache=True, inline="always")
def _mulmag(a, b, wo, s, rnd, swap, k, check):
    x, y = (b, a) if swap else (a, b)
    mask = (M32 if x < 0 else 0) ^ (M32 if y < 0 else 0)
    mx, my = abs(x), abs(y)
    if k == 16:
        t = (mx >> 16) * my + (((mx & M16) * my) >> 16)
        ones = 2 * ones16(my)
    else:
        xh, xl, yh, yl = mx >> 16, mx & M16, my >> 16, my & M16
        t = xh * yh + ((xh * yl + xl * yh) >> 16)
        ones = 2 * ones16(yh) + ones16(yl)
    m, saturated, over = _mag_tail(t, s, wo, rnd, check)
    return _signed(m, mask, wo), (1 << N.C_MSAT) if saturated else 0, over, ones


@njit(cache=True, inline="always")
def _div(a, b, wo, rnd, sat, vcheck, check, k, jb, long):
    """``(word, condition bits, overflowed, divided by zero, DIVU.W clocks)``, as
    :func:`.native._div`'s code computes them (one DIVU.W, or the long division)."""
    mask = (M32 if a < 0 else 0) ^ (M32 if b < 0 else 0)
    ma, d = abs(a), abs(b) >> jb
    nearest = rnd == NEAREST or rnd == EVEN
    top = (1 << (wo - 1)) - 1
    over = False
    if not long:                        # the dividend pre-shifted (16 bits, k <= 16: exact)
        if k > 0:
            n = (ma << k) & M32
            over = (ma << k) > M32
        else:
            n = ma >> -k
        if nearest:
            n = (n + (d >> 1)) & M32
    else:
        n = ma
    if d == 0:                          # the extreme of the dividend's sign, 0 for 0 / 0
        if n == 0:                      # (a long divisor below 2^16 counts as zero too)
            return 0, (1 << N.C_BZ) | (1 << N.C_AZ), over, True, 0
        return _signed(top, mask, wo), 1 << N.C_BZ, True, True, 0
    if not long:
        clocks = divu(n, d)
        if n >> 16 >= d:                # DIVU.W's V: the destination left as it was
            if vcheck:
                return _signed(top, mask, wo), 1 << N.C_DV, True, False, clocks
            return _signed(n, mask, wo), 0, True, False, clocks
        q = n // d
        reg = ((n % d) << 16) | q
        if q > top:
            if check == CHECK_AFTER:
                return _signed(top, mask, wo), 1 << N.C_DSAT, True, False, clocks
            return _signed(reg, mask, wo), 0, True, False, clocks
        return _signed(reg, mask, wo), 0, over, False, clocks
    nh = ma >> 16
    low = ((nh % d) << 16) | (ma & M16)
    clocks = divu(nh, d) + divu(low, d)
    q1, r = ma // d, ma % d
    if k >= 0:
        kk = min(k, 16)
        num = r << kk
        if nearest:
            num += d >> 1
        clocks += divu(num, d)
        if check == CHECK_AFTER and q1 > top >> k:
            return _signed(top, mask, wo), 1 << N.C_DSAT, True, False, clocks
        over = over or (q1 << k) > M32
        q = (((q1 << k) & M32) + ((num // d) << (k - kk))) & M32
        second = check == CHECK_AFTER and nearest
    else:
        q = ((q1 + (1 << (-k - 1))) if nearest else q1) >> -k
        second = check == CHECK_AFTER
    if q > top:
        if second:
            return _signed(top, mask, wo), 1 << N.C_DV, True, False, clocks
        over = True
    return _signed(q, mask, wo), 0, over, False, clocks


@njit(cache=True, inline="always")
def sin_read(p, table, sine_col, ub):
    """``(sin · 2^14, odd quadrant?, negative half?, bit changes of u)`` of the binary
    angle ``p`` (16 bits a turn) from the ROM table column, as the read's code does."""
    r = p & 0x3FFF
    odd = (p >> 14) & 1 == 1
    if odd:
        r = (0x4000 - r) & M16
    u = r & ((1 << ub) - 1)
    i = r >> ub
    v = table[i, sine_col]
    changes = 0
    if ub:
        diff = sext(table[i + 1, sine_col] - v, 16)
        v = sext(v + ((diff * u) >> ub), 16)
        changes = changes16(u)
    neg = p & 0x8000 != 0
    if neg:
        v = sext(-v, 16)
    return v, odd, neg, changes


@njit(cache=True, inline="always")
def _read_rounded(q, table, sine_col, ub, s, w, rnd, j):
    """One table read and its tail: ``(word, condition bits, overflowed, MULS.W changes)``;
    ``j`` 0 for the sine, 1 for the cosine (its condition bits)."""
    v, odd, neg, changes = sin_read(q, table, sine_col, ub)
    word, c, over = tail(v, s, w, rnd, N.CHECK_NONE)
    cond = (1 << (2 * j)) if odd else 0        # C_ODD_S, C_NEG_S or C_ODD_C, C_NEG_C
    if neg:
        cond |= 1 << (2 * j + 1)
    if c & B_NEG:
        cond |= 1 << (N.C_RND_S + j)
    return word, cond, over, changes


@njit(cache=True, inline="always")
def _sincos(table, a, wa, ka, s, s2, wo, wc, rnd, sine_col, ub):
    xw = sext(a >> 16, 16) if wa == 32 else a
    p = (shift_long(xw * SIN_K, ka) >> 16) & M16
    sin, c1, o1, ch1 = _read_rounded(p, table, sine_col, ub, s, wo, rnd, 0)
    cos, c2, o2, ch2 = _read_rounded((p + 0x4000) & M16, table, sine_col, ub, s2, wc, rnd, 1)
    return sin, cos, c1 | c2, o1 or o2, ch1 + ch2


@njit(cache=True, inline="always")
def mul16_op(table, k, base, x, y):
    """:func:`native_op` of a 16 x 16 product (kind ``mul16``): ``(word, condition bits,
    overflowed, MULS.W changes)``."""
    word, cond, over = tail(x * y, table[k, base + N.P_S], table[k, base + N.P_WO],
                            table[k, base + N.P_RND], table[k, base + N.P_CHECK])
    if table[k, base + N.P_CONST]:     # a constant source's bits are in the paths
        return word, cond, over, 0
    return word, cond, over, changes16(y)


@njit(cache=True, inline="always")
def sum_op(table, k, base, kind, x, y):
    """:func:`native_op` of a sum or difference (kinds ``sum-word``, ``sum-long``, ``sum``):
    ``(word, condition bits, overflowed)``."""
    if table[k, base + N.P_SWAP]:         # a + b as b + a: the constant as the source
        x, y = y, x
    return _sum(kind, table[k, base + N.P_OP], x, y, table[k, base + N.P_WO],
                table[k, base + N.P_KA], table[k, base + N.P_KB], table[k, base + N.P_S],
                table[k, base + N.P_RND], table[k, base + N.P_SAT], table[k, base + N.P_V],
                table[k, base + N.P_CHECK])


@njit(cache=True)
def native_op(table, k, base, x, y, n, sine_col, ub):
    """One operation's native statement on its operand words.

    Returns ``(word, integer, second, condition bits, ones, changes, divu clocks,
    overflowed, divided by zero)``: the real result (the sine for SINCOS), the integer
    result (CMP, F2I), the cosine, the path, the ``MULU.W`` sources' ones, the
    ``MULS.W`` sources' bit changes, the ``DIVU.W`` clocks, the events.
    Its two commonest kinds are :func:`mul16_op` and :func:`sum_op` too, for a caller
    to inline (the unit's executor does).
    """
    kind = table[k, base + N.P_KIND]
    op = table[k, base + N.P_OP]
    wo = table[k, base + N.P_WO]
    s = table[k, base + N.P_S]
    rnd = table[k, base + N.P_RND]
    check = table[k, base + N.P_CHECK]
    vcheck = table[k, base + N.P_V]
    word, integer, second, cond, ones, changes, clocks = 0, 0, 0, 0, 0, 0, 0
    over, zero = False, False
    if kind == K_SUMW or kind == K_SUML or kind == K_SUM:
        word, cond, over = sum_op(table, k, base, kind, x, y)
    elif kind == K_CMP:
        xa, xb = shift_long(x, table[k, base + N.P_KA]), shift_long(y, table[k, base + N.P_KB])
        if xa < xb:
            integer, cond = -1, 1 << N.C_LT
        elif xa > xb:
            integer, cond = 1, 1 << N.C_GT
    elif kind == K_NEGABS:
        word, cond, over = _negabs(op, x, wo, s, rnd, vcheck, check)
    elif kind == K_I2F:
        word, cond, over = tail(n, s, wo, rnd, check)
    elif kind == K_F2I:
        integer, cond, over = tail(x, s, 32, ZERO, check)
    elif kind == K_MUL16:
        word, cond, over, changes = mul16_op(table, k, base, x, y)
    elif kind == K_MULM:
        word, cond, over, ones = _mulmag(x, y, wo, s, rnd, table[k, base + N.P_SWAP],
                                         table[k, base + N.P_K], check)
        if table[k, base + N.P_CONST]:
            ones = 0
    elif kind == K_DIV:
        word, cond, over, zero, clocks = _div(x, y, wo, rnd, table[k, base + N.P_SAT], vcheck,
                                              check, table[k, base + N.P_K],
                                              table[k, base + N.P_JB], table[k, base + N.P_LONG])
    elif kind == K_SINCOS:
        word, second, cond, over, changes = _sincos(
            table, x, table[k, base + N.P_WA], table[k, base + N.P_KA], s,
            table[k, base + N.P_S2], wo, table[k, base + N.P_WB], rnd, sine_col, ub)
    return word, integer, second, cond, ones, changes, clocks, over, zero
