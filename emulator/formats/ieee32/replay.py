"""lb1sf68's own code run for its clocks: a jitted interpreter of the rows :mod:`.lb1sf68_rows` made.

The clocks of a soft-float routine follow from the path its code takes through
the operands, and every branch of that path is a test on values the code itself
computes.  So instead of a model *of* the routine, the emulator runs the
routine: :func:`run` interprets the decoded rows on the operands, from the
routine's first instruction to the ``RTS`` that returns to the caller, adding each
instruction's clocks and bus cycles (the tabulated ones by the state before it).

It is not a second 68000: it knows the ~45 operations (and their condition codes)
that this image contains, and it is held to machine68k result for result, clock for
clock and bus cycle for bus cycle (tests/test_costs.py, ``smc68k calibrate``,
``smc68k verify-step --arith ieee32``).  Everything :func:`run` needs is packed into
the format's int64 cost ``table`` (:mod:`.costs`), so the executor passes it as an
argument like every other format's table.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from .lb1sf68_rows import (COND_TABLE, F_COND, F_CYC, F_DM, F_DMEM, F_DR, F_DV, F_DYN, F_KIND,
                     F_NEXT, F_NEXTI, F_RD, F_SIZE, F_SM, F_SMEM, F_SR, F_SV, F_TGTI, F_WR,
                     K_ADD, K_ADDA, K_ADDX, K_AND, K_ASR, K_BCC, K_BCHG, K_BCLR, K_BSET,
                     K_BTST, K_CLR, K_CMP, K_CMPA, K_DBCC, K_EOR, K_EXG, K_EXT, K_JMP, K_JSR,
                     K_LEA, K_LINK, K_LSL, K_LSR, K_MOVE, K_MOVEA, K_MOVEM, K_MOVEQ, K_NEG,
                     K_NEGX, K_NOT, K_OR, K_PEA, K_ROL, K_ROR, K_ROXL, K_ROXR, K_RTS, K_SUB,
                     K_SUBA, K_SUBX, K_SWAP, K_TST, K_UNLK, M_A, M_ABS, M_D, M_DISP, M_IMM,
                     M_IND, M_LIST, M_POST, M_PRE)

__all__ = ["run", "STACK_BYTES", "RETURN"]

STACK_BYTES = 256           # the deepest call here (__cmpsf2 -> __cmpsf2_internal) uses ~100
RETURN = 0x00FFFFF0        # the caller's return address: the RTS that pops it ends the run
_CONDS = COND_TABLE


@njit(cache=True, inline="always")
def _mask(size):
    return (1 << (8 * size)) - 1


@njit(cache=True, inline="always")
def _msb(size):
    return 1 << (8 * size - 1)


@njit(cache=True)
def _sext(v, size):
    v &= _mask(size)
    return v - (1 << (8 * size)) if v & _msb(size) else v


@njit(cache=True)
def _rd(mem, lo, addr, size):
    """Big-endian read of ``size`` bytes at ``addr`` from the scratch memory ``mem``."""
    o = addr - lo
    if o < 0 or o + size > mem.shape[0]:
        return -1
    v = 0
    for i in range(size):
        v = (v << 8) | mem[o + i]
    return v


@njit(cache=True)
def _wr(mem, lo, addr, size, v):
    o = addr - lo
    if o < 0 or o + size > mem.shape[0]:
        return False
    for i in range(size):
        mem[o + size - 1 - i] = (v >> (8 * i)) & 0xFF
    return True


@njit(cache=True, inline="always")
def _cond(c, x, n, z, v, cy):
    return _CONDS[c, (x << 4) | (n << 3) | (z << 2) | (v << 1) | cy]


@njit(cache=True, inline="always")
def _flags_nz(res, size):
    return (1 if res & _msb(size) else 0), (1 if res == 0 else 0)


@njit(cache=True, inline="always")
def _arith(kind, dst, src, x, z, size):
    """ADD/SUB/CMP/ADDX/SUBX of ``src`` to ``dst`` (both masked): (result, x, n, z, v, c)."""
    msk = _mask(size)
    extra = x if (kind == K_ADDX or kind == K_SUBX) else 0
    if kind == K_ADD or kind == K_ADDX:
        full = dst + src + extra
        res = full & msk
        cy = 1 if full > msk else 0
        v = 1 if ((~(dst ^ src)) & (dst ^ res)) & _msb(size) else 0
    else:
        full = dst - src - extra
        res = full & msk
        cy = 1 if full < 0 else 0
        v = 1 if ((dst ^ src) & (dst ^ res)) & _msb(size) else 0
    n = 1 if res & _msb(size) else 0
    if kind == K_ADDX or kind == K_SUBX:
        if res != 0:
            z = 0
    else:
        z = 1 if res == 0 else 0
    if kind != K_CMP:
        x = cy
    return res, x, n, z, v, cy


@njit(cache=True, inline="always")
def _shift(kind, r_, count, x, size):
    """A shift or rotate of ``r_`` by ``count``: (result, x, c)."""
    msk = _mask(size)
    top = _msb(size)
    bits = 8 * size
    cy = 0
    for _i in range(count):
        if kind == K_LSR:
            cy = r_ & 1
            r_ >>= 1
            x = cy
        elif kind == K_ROXR:
            cy = r_ & 1
            r_ = (r_ >> 1) | (x << (bits - 1))
            x = cy
        elif kind == K_LSL:
            cy = 1 if r_ & top else 0
            r_ = (r_ << 1) & msk
            x = cy
        elif kind == K_ASR:
            cy = r_ & 1
            r_ = (r_ >> 1) | (r_ & top)
            x = cy
        elif kind == K_ROL:
            cy = 1 if r_ & top else 0
            r_ = ((r_ << 1) & msk) | cy
        elif kind == K_ROR:
            cy = r_ & 1
            r_ = (r_ >> 1) | (cy << (bits - 1))
        else:                                   # ROXL
            cy = 1 if r_ & top else 0
            r_ = ((r_ << 1) & msk) | x
            x = cy
    if count == 0 and (kind == K_ROXL or kind == K_ROXR):
        cy = x
    return r_, x, cy


@njit(cache=True, inline="always")
def _address(a, mode, reg, disp, size, movem):
    """The address of a memory operand, (An)+ and -(An) stepping An (by 2 for a byte on A7;
    MOVEM steps it itself)."""
    step = 2 if (size == 1 and reg == 7) else size
    if mode == M_PRE and not movem:
        a[reg] = (a[reg] - step) & 0xFFFFFFFF
    addr = a[reg] + (disp if mode == M_DISP else 0)
    if mode == M_POST and not movem:
        a[reg] = (a[reg] + step) & 0xFFFFFFFF
    return addr


@njit(cache=True, inline="always")
def _load(stack, stack_lo, ram, data_lo, addr, size):
    return _rd(stack, stack_lo, addr, size) if addr >= stack_lo else _rd(ram, data_lo, addr, size)


@njit(cache=True, inline="always")
def _store(stack, stack_lo, ram, data_lo, addr, size, v):
    return (_wr(stack, stack_lo, addr, size, v) if addr >= stack_lo
            else _wr(ram, data_lo, addr, size, v))


@njit(cache=True)
def run(rows, pcidx, dyn, base, data, data_lo, entry, arg0, arg1, nargs, wait_states, max_steps):
    """Run the routine at ``entry`` on the C-convention arguments ``arg0`` (and ``arg1`` if
    ``nargs`` is 2), pushed as a C caller pushes them.

    ``rows``/``pcidx``/``dyn``: :func:`build`'s rows, a map (address - base) // 2 -> row
    (-1 elsewhere) and the tabulated timings; ``data`` the image's writable bytes from
    ``data_lo`` (copied: each call starts from the image as loaded).  Returns
    ``(D0, clocks, bus reads, bus writes)``, clocks counted from the first instruction
    through the final ``RTS`` with ``wait_states`` added per bus cycle; clocks -1 if the
    routine leaves the decoded code, touches memory outside its data and stack, takes a
    ``TRAP`` or runs past ``max_steps`` instructions.
    """
    d = np.zeros(8, np.int64)
    a = np.zeros(8, np.int64)
    stack_lo = 0x00FF0000
    stack = np.zeros(STACK_BYTES, np.uint8)
    ram = np.empty(data.shape[0], np.uint8)
    for k in range(data.shape[0]):
        ram[k] = data[k]
    sp = stack_lo + STACK_BYTES
    if nargs == 2:
        sp -= 4
        _wr(stack, stack_lo, sp, 4, arg1 & 0xFFFFFFFF)
    sp -= 4
    _wr(stack, stack_lo, sp, 4, arg0 & 0xFFFFFFFF)
    sp -= 4
    _wr(stack, stack_lo, sp, 4, RETURN)
    a[7] = sp
    x = n = z = v = cy = 0
    clocks = reads = writes = 0
    fail = (np.int64(0), np.int64(-1), np.int64(0), np.int64(0))
    o = (entry - base) >> 1
    i = pcidx[o] if 0 <= o < pcidx.shape[0] else -1
    for _ in range(max_steps):
        if i < 0:
            return fail
        kind = rows[i, F_KIND]
        # the timing: static, or tabulated by what it depends on (state before the instruction)
        dy = rows[i, F_DYN]
        if dy >= 0:
            what = dyn[dy, 0]
            if what == 0:
                key = (x << 4) | (n << 3) | (z << 2) | (v << 1) | cy
            elif what == 1:
                key = 0 if (d[rows[i, F_SR]] & 0xFFFF) == 0 else 1
            elif what == 2:
                key = d[rows[i, F_SR]] & 31
            else:
                key = d[rows[i, F_SR]] & 63
            c, r, w = dyn[dy, 1 + 3 * key], dyn[dy, 2 + 3 * key], dyn[dy, 3 + 3 * key]
        else:
            c, r, w = rows[i, F_CYC], rows[i, F_RD], rows[i, F_WR]
        clocks += c + wait_states * (r + w)
        reads += r
        writes += w

        # ---- control flow first: no operands to evaluate -----------------------------
        if kind == K_BCC:
            i = rows[i, F_TGTI] if _cond(rows[i, F_COND], x, n, z, v, cy) else rows[i, F_NEXTI]
            continue
        if kind == K_DBCC:
            if not _cond(rows[i, F_COND], x, n, z, v, cy):
                sr_ = rows[i, F_SR]
                cnt = (d[sr_] - 1) & 0xFFFF
                d[sr_] = (d[sr_] & ~0xFFFF) | cnt
                if cnt != 0xFFFF:
                    i = rows[i, F_TGTI]
                    continue
            i = rows[i, F_NEXTI]
            continue

        size = rows[i, F_SIZE]
        sm, sr_, sv = rows[i, F_SM], rows[i, F_SR], rows[i, F_SV]
        dm, dr, dv = rows[i, F_DM], rows[i, F_DR], rows[i, F_DV]
        msk = _mask(size)

        # ---- the register-to-register forms most of the routines are made of ---------
        if dm == M_D and (sm == M_D or sm == M_IMM) and kind <= K_SUBX and kind != K_MOVEA \
                and kind != K_MOVEM and kind != K_MOVEQ:
            src = (d[sr_] if sm == M_D else sv) & msk
            dst = d[dr] & msk
            if kind == K_MOVE:
                res = src
                n, z = _flags_nz(res, size)
                v = cy = 0
            elif kind == K_AND or kind == K_OR or kind == K_EOR:
                res = (dst & src) if kind == K_AND else (dst | src) if kind == K_OR else dst ^ src
                n, z = _flags_nz(res, size)
                v = cy = 0
            else:
                res, x, n, z, v, cy = _arith(kind, dst, src, x, z, size)
                if kind == K_CMP:
                    i = rows[i, F_NEXTI]
                    continue
            d[dr] = (d[dr] & ~msk & 0xFFFFFFFF) | res
            i = rows[i, F_NEXTI]
            continue
        if kind >= K_LSL and kind <= K_ROXR and dm == M_D:
            count = (d[sr_] & 63) if sm == M_D else sv
            res, x, cy = _shift(kind, d[dr] & msk, count, x, size)
            n, z = _flags_nz(res, size)
            v = 0                     # LSx, ROx, ROXx, ASR (the build refuses ASL)
            d[dr] = (d[dr] & ~msk & 0xFFFFFFFF) | res
            i = rows[i, F_NEXTI]
            continue

        # ---- the general case: source value or address ------------------------------
        nxt = rows[i, F_NEXTI]
        src = 0
        src_addr = 0
        if sm == M_D:
            src = d[sr_] & msk
        elif sm == M_A:
            src = a[sr_] & msk
        elif sm == M_IMM:
            src = sv & msk
        elif sm == M_ABS:
            src_addr = sv
        elif sm == M_IND or sm == M_POST or sm == M_PRE or sm == M_DISP:
            src_addr = _address(a, sm, sr_, sv, size, kind == K_MOVEM)
        if rows[i, F_SMEM]:
            src = _load(stack, stack_lo, ram, data_lo, src_addr, size)
            if src < 0:
                return fail

        # destination address (memory destinations)
        dst_addr = 0
        if dm == M_IND or dm == M_POST or dm == M_PRE or dm == M_DISP:
            dst_addr = _address(a, dm, dr, dv, size, kind == K_MOVEM)
        elif dm == M_ABS:
            dst_addr = dv

        # read-modify-write destinations: their old value
        dst = 0
        if dm == M_D:
            dst = d[dr] & msk
        elif dm == M_A:
            dst = a[dr]
        elif rows[i, F_DMEM]:
            dst = _load(stack, stack_lo, ram, data_lo, dst_addr, size)
            if dst < 0:
                return fail

        res = 0
        write = False            # write ``res`` (size bytes) to the destination
        if kind == K_MOVE or kind == K_MOVEQ:
            res = src if kind == K_MOVE else sv & 0xFFFFFFFF
            if kind == K_MOVEQ:
                size = 4
                msk = 0xFFFFFFFF
            n, z = _flags_nz(res & msk, size)
            v = cy = 0
            write = True
        elif kind == K_MOVEA:
            a[dr] = _sext(src, size) & 0xFFFFFFFF
        elif kind == K_ADDA or kind == K_SUBA or kind == K_CMPA:
            s_ = _sext(src, size) & 0xFFFFFFFF
            if kind == K_ADDA:
                a[dr] = (a[dr] + s_) & 0xFFFFFFFF
            elif kind == K_SUBA:
                a[dr] = (a[dr] - s_) & 0xFFFFFFFF
            else:
                _r, x_, n, z, v, cy = _arith(K_CMP, a[dr], s_, x, z, 4)
        elif kind == K_ADD or kind == K_SUB or kind == K_CMP or kind == K_ADDX or kind == K_SUBX:
            res, x, n, z, v, cy = _arith(kind, dst, src, x, z, size)
            write = kind != K_CMP
        elif kind == K_AND or kind == K_OR or kind == K_EOR:
            res = (dst & src) if kind == K_AND else (dst | src) if kind == K_OR else (dst ^ src)
            n, z = _flags_nz(res, size)
            v = cy = 0
            write = True
        elif kind == K_NEG or kind == K_NEGX or kind == K_NOT or kind == K_CLR or kind == K_TST:
            # one operand: it is the source field; make it the destination
            dm, dr, dst_addr = sm, sr_, src_addr
            if kind == K_NOT:
                res = (~src) & msk
                v = cy = 0
                z = 1 if res == 0 else 0
            elif kind == K_CLR:
                res = 0
                v = cy = 0
                z = 1
            elif kind == K_TST:
                res = src
                v = cy = 0
                z = 1 if res == 0 else 0
            else:
                extra = x if kind == K_NEGX else 0
                full = 0 - src - extra
                res = full & msk
                cy = 1 if full < 0 else 0
                v = 1 if (src & res) & _msb(size) else 0
                x = cy
                if kind == K_NEGX:
                    if res != 0:
                        z = 0
                else:
                    z = 1 if res == 0 else 0
            n = 1 if res & _msb(size) else 0
            write = kind != K_TST
        elif kind == K_SWAP:
            r_ = d[sr_] & 0xFFFFFFFF
            r_ = ((r_ << 16) | (r_ >> 16)) & 0xFFFFFFFF
            d[sr_] = r_
            n, z = _flags_nz(r_, 4)
            v = cy = 0
        elif kind == K_EXT:
            if size == 2:
                r_ = _sext(d[sr_], 1) & 0xFFFF
                d[sr_] = (d[sr_] & ~0xFFFF) | r_
            else:
                r_ = _sext(d[sr_], 2) & 0xFFFFFFFF
                d[sr_] = r_
            n, z = _flags_nz(r_, size)
            v = cy = 0
        elif kind == K_EXG:
            p = d[sr_] if sm == M_D else a[sr_]
            q = d[dr] if dm == M_D else a[dr]
            if sm == M_D:
                d[sr_] = q
            else:
                a[sr_] = q
            if dm == M_D:
                d[dr] = p
            else:
                a[dr] = p
        elif kind >= K_BTST and kind <= K_BCHG:
            bit = src & (31 if dm == M_D else 7)
            z = 1 - ((dst >> bit) & 1)
            if kind == K_BSET:
                res = dst | (1 << bit)
            elif kind == K_BCLR:
                res = dst & ~(1 << bit)
            elif kind == K_BCHG:
                res = dst ^ (1 << bit)
            write = kind != K_BTST
        elif kind == K_JMP or kind == K_JSR:
            target = src_addr if sm != M_ABS else sv
            if kind == K_JSR:
                a[7] -= 4
                if not _wr(stack, stack_lo, a[7], 4, rows[i, F_NEXT]):
                    return fail
            o = (target - base) >> 1
            nxt = pcidx[o] if 0 <= o < pcidx.shape[0] else -1
        elif kind == K_RTS:
            ret = _rd(stack, stack_lo, a[7], 4)
            a[7] += 4
            if ret == RETURN:
                return np.int64(d[0]), np.int64(clocks), np.int64(reads), np.int64(writes)
            o = (ret - base) >> 1
            nxt = pcidx[o] if 0 <= o < pcidx.shape[0] else -1
        elif kind == K_LEA:
            a[dr] = src_addr & 0xFFFFFFFF
        elif kind == K_PEA:
            a[7] -= 4
            if not _wr(stack, stack_lo, a[7], 4, src_addr):
                return fail
        elif kind == K_LINK:
            a[7] -= 4
            if not _wr(stack, stack_lo, a[7], 4, a[sr_]):
                return fail
            a[sr_] = a[7]
            a[7] = (a[7] + dv) & 0xFFFFFFFF
        elif kind == K_UNLK:
            a[7] = a[sr_]
            a[sr_] = _rd(stack, stack_lo, a[7], 4)
            a[7] += 4
        elif kind == K_MOVEM:
            if sm == M_LIST:            # registers to memory, -(An): D0 lowest address
                mask = sv
                cnt = 0
                for k in range(16):
                    if mask >> k & 1:
                        cnt += 1
                a[dr] -= cnt * size
                p = a[dr]
                for k in range(16):
                    if mask >> k & 1:
                        val = d[k] if k < 8 else a[k - 8]
                        if not _wr(stack, stack_lo, p, size, val & _mask(size)):
                            return fail
                        p += size
            else:                       # memory to registers, (An)+
                mask = dv
                p = a[sr_]
                for k in range(16):
                    if mask >> k & 1:
                        val = _rd(stack, stack_lo, p, size)
                        if val < 0:
                            return fail
                        if size == 2:
                            val = _sext(val, 2) & 0xFFFFFFFF
                        if k < 8:
                            d[k] = val
                        else:
                            a[k - 8] = val
                        p += size
                a[sr_] = p
        else:                           # TRAP (an enabled FP trap) or anything unexpected
            return fail

        if write:
            res &= msk
            if dm == M_D:
                d[dr] = (d[dr] & ~msk & 0xFFFFFFFF) | res
            elif dm == M_A:
                a[dr] = res
            elif not _store(stack, stack_lo, ram, data_lo, dst_addr, size, res):
                return fail
        i = nxt
    return fail
