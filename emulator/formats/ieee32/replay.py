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

from .lb1sf68_rows import (COND_TABLE, D_BIT, D_COUNTER, D_FLAGS, F_COND, F_CYC, F_DM, F_DMEM,
                           F_DR, F_DV, F_DYN, F_KIND, F_NEXT, F_NEXTI, F_RD, F_SIZE, F_SM,
                           F_SMEM, F_SR, F_SV, F_TGTI, F_WR, K_ADD, K_ADDA, K_ADDX, K_AND,
                           K_ASR, K_BCC, K_BCHG, K_BCLR, K_BSET, K_BTST, K_CLR, K_CMP, K_CMPA,
                           K_DBCC, K_EOR, K_EXG, K_EXT, K_JMP, K_JSR, K_LEA, K_LINK, K_LSL,
                           K_LSR, K_MOVE, K_MOVEA, K_MOVEM, K_MOVEQ, K_NEG, K_NEGX, K_NOT,
                           K_OR, K_PEA, K_ROL, K_ROR, K_ROXL, K_ROXR, K_RTS, K_SUBA, K_SUBX,
                           K_SWAP, K_TST, K_UNLK, M_A, M_ABS, M_D, M_DISP, M_IMM, M_IND,
                           M_LIST, M_POST, M_PRE)

__all__ = ["run", "STACK_BYTES", "STACK_LO", "RETURN",
           # the operations on values, shared with the compiled routines (.compiled)
           "mask", "sext", "read_span", "write_span", "read_mem", "write_mem", "ccr", "holds",
           "flags_nz", "shift",
           "through_an", "effective_address", "load", "store", "register_key", "decrement",
           "register_form", "with_low", "register_op", "value_op", "unary_op", "address_op",
           "swap_ext", "push_call"]

STACK_BYTES = 256           # the deepest call here (__cmpsf2 -> __cmpsf2_internal) uses ~100
STACK_LO = 0x00FF0000       # the scratch stack's lowest address (A7 starts at its top)
RETURN = 0x00FFFFF0        # the caller's return address: the RTS that pops it ends the run
_CONDS = COND_TABLE
# What a tabulated timing depends on (a dynamic-table row's first entry, lb1sf68_rows.D_*),
# and the column it selects:
#   D_FLAGS     Bcc, taken or not: the condition codes XNZVC (0 .. 31)
#   D_COUNTER   DBcc, looping or expiring: 0 when its counter's low word is 0, else 1
#   D_BIT       BTST/BSET/BCLR/BCHG Dn,Dn: the bit number (Dn mod 32)
#   D_COUNT     a shift or rotate by Dn: the count (Dn mod 64)


@njit(cache=True, inline="always")
def mask(size):
    """The mask of an operand of ``size`` bytes."""
    return (1 << (8 * size)) - 1


@njit(cache=True, inline="always")
def _msb(size):
    return 1 << (8 * size - 1)


@njit(cache=True)
def sext(v, size):
    """``v``'s low ``size`` bytes as a signed number."""
    v &= mask(size)
    return v - (1 << (8 * size)) if v & _msb(size) else v


@njit(cache=True)
def read_span(mem, at, length, lo, addr, size):
    """Big-endian read of ``size`` bytes at ``addr`` from the ``length`` bytes of ``mem``
    from index ``at``, which hold the addresses from ``lo`` (-1 outside them)."""
    o = addr - lo
    if o < 0 or o + size > length:
        return -1
    v = 0
    for i in range(size):
        v = (v << 8) | mem[at + o + i]
    return v


@njit(cache=True)
def write_span(mem, at, length, lo, addr, size, v):
    """Big-endian write of ``v``'s ``size`` bytes at ``addr`` into the ``length`` bytes of
    ``mem`` from index ``at`` (addresses from ``lo``); False outside them."""
    o = addr - lo
    if o < 0 or o + size > length:
        return False
    for i in range(size):
        mem[at + o + size - 1 - i] = (v >> (8 * i)) & 0xFF
    return True


@njit(cache=True)
def read_mem(mem, lo, addr, size):
    """Big-endian read of ``size`` bytes at ``addr`` from the scratch memory ``mem``."""
    return read_span(mem, 0, mem.shape[0], lo, addr, size)


@njit(cache=True)
def write_mem(mem, lo, addr, size, v):
    return write_span(mem, 0, mem.shape[0], lo, addr, size, v)


@njit(cache=True, inline="always")
def ccr(x, n, z, v, cy):
    """The condition codes as one number, XNZVC in bits 4..0."""
    return (x << 4) | (n << 3) | (z << 2) | (v << 1) | cy


@njit(cache=True, inline="always")
def holds(c, x, n, z, v, cy):
    """Whether condition ``c`` (:data:`.lb1sf68_rows.CONDS` order) holds."""
    return _CONDS[c, ccr(x, n, z, v, cy)]


@njit(cache=True, inline="always")
def flags_nz(res, size):
    """N and Z of the masked result ``res``."""
    return (1 if res & _msb(size) else 0), (1 if res == 0 else 0)


@njit(cache=True, inline="always")
def _arith(kind, dst, src, x, z, size):
    """ADD/SUB/CMP/ADDX/SUBX of ``src`` to ``dst`` (both masked): (result, x, n, z, v, c)."""
    msk = mask(size)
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
def shift(kind, r_, count, x, size):
    """A shift or rotate of ``r_`` by ``count``: (result, x, c)."""
    msk = mask(size)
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
def through_an(mode):
    """Whether an operand mode addresses memory through An: (An), (An)+, -(An), d16(An)."""
    return mode == M_IND or mode == M_POST or mode == M_PRE or mode == M_DISP


@njit(cache=True, inline="always")
def effective_address(mode, an, reg, disp, size, movem):
    """(address, An after) of a memory operand through An ``reg`` holding ``an``: (An)+
    and -(An) step An by the size (by 2 for a byte on A7); MOVEM steps it itself."""
    step = 2 if (size == 1 and reg == 7) else size
    if mode == M_PRE and not movem:
        an = (an - step) & 0xFFFFFFFF
    addr = an + (disp if mode == M_DISP else 0)
    if mode == M_POST and not movem:
        an = (an + step) & 0xFFFFFFFF
    return addr, an


@njit(cache=True, inline="always")
def load(stack, stack_lo, ram, data_lo, addr, size):
    """Read ``size`` bytes at ``addr`` from the stack or the data (-1 outside both)."""
    return (read_mem(stack, stack_lo, addr, size) if addr >= stack_lo
            else read_mem(ram, data_lo, addr, size))


@njit(cache=True, inline="always")
def store(stack, stack_lo, ram, data_lo, addr, size, v):
    """Write ``size`` bytes at ``addr`` to the stack or the data (False outside both)."""
    return (write_mem(stack, stack_lo, addr, size, v) if addr >= stack_lo
            else write_mem(ram, data_lo, addr, size, v))


@njit(cache=True, inline="always")
def register_key(what, value):
    """The column of a timing tabulated by the value of the row's data register (``what``:
    :data:`.lb1sf68_rows.D_COUNTER`, ``D_BIT`` or ``D_COUNT``)."""
    if what == D_COUNTER:
        return 0 if (value & 0xFFFF) == 0 else 1
    if what == D_BIT:
        return value & 31
    return value & 63                   # D_COUNT


@njit(cache=True, inline="always")
def decrement(ends, counter):
    """DBcc on the counter Dn: (whether it branches back, Dn after it).  The condition
    holding (``ends``) ends the loop; else the low word counts down and the loop ends at -1."""
    if ends:
        return False, counter
    cnt = (counter - 1) & 0xFFFF
    return cnt != 0xFFFF, (counter & ~0xFFFF) | cnt


@njit(cache=True, inline="always")
def register_form(kind, sm, dm):
    """Whether an operation is one of the Dn/#imm-to-Dn forms most of the routines are
    made of (MOVE, ADD, SUB, AND, OR, EOR, CMP, ADDX, SUBX)."""
    return (dm == M_D and (sm == M_D or sm == M_IMM) and kind <= K_SUBX and kind != K_MOVEA
            and kind != K_MOVEM and kind != K_MOVEQ)


@njit(cache=True, inline="always")
def with_low(r, msk, res):
    """Register value ``r`` with its low ``msk`` bits replaced by ``res``."""
    return (r & ~msk & 0xFFFFFFFF) | res


@njit(cache=True, inline="always")
def register_op(kind, size, src, dst, x, n, z, v, cy):
    """A :func:`register_form` operation on the masked values: (result, whether it is
    written, x, n, z, v, c)."""
    if kind == K_MOVE:
        n, z = flags_nz(src, size)
        return src, True, x, n, z, 0, 0
    if kind == K_AND or kind == K_OR or kind == K_EOR:
        res = (dst & src) if kind == K_AND else (dst | src) if kind == K_OR else dst ^ src
        n, z = flags_nz(res, size)
        return res, True, x, n, z, 0, 0
    res, x, n, z, v, cy = _arith(kind, dst, src, x, z, size)
    return res, kind != K_CMP, x, n, z, v, cy


@njit(cache=True, inline="always")
def value_op(kind, dm, sv, size, msk, src, dst, x, n, z, v, cy):
    """MOVE, MOVEQ, ADD/SUB/CMP/ADDX/SUBX, AND/OR/EOR and the bit operations in their
    general form: (result, whether it is written, size, mask, x, n, z, v, c) (MOVEQ
    writes the whole register)."""
    if kind == K_MOVEQ:
        res = sv & 0xFFFFFFFF
        n, z = flags_nz(res, 4)
        return res, True, 4, 0xFFFFFFFF, x, n, z, 0, 0
    if kind >= K_BTST and kind <= K_BCHG:
        bit = src & (31 if dm == M_D else 7)
        z = 1 - ((dst >> bit) & 1)
        res = 0
        if kind == K_BSET:
            res = dst | (1 << bit)
        elif kind == K_BCLR:
            res = dst & ~(1 << bit)
        elif kind == K_BCHG:
            res = dst ^ (1 << bit)
        return res, kind != K_BTST, size, msk, x, n, z, v, cy
    res, write, x, n, z, v, cy = register_op(kind, size, src, dst, x, n, z, v, cy)
    return res, write, size, msk, x, n, z, v, cy


@njit(cache=True, inline="always")
def unary_op(kind, size, msk, src, x, z):
    """NEG, NEGX, NOT, CLR, TST of the operand's value ``src``: (result, whether it is
    written, x, n, z, v, c)."""
    v = cy = 0
    if kind == K_NOT:
        res = (~src) & msk
        z = 1 if res == 0 else 0
    elif kind == K_CLR:
        res = 0
        z = 1
    elif kind == K_TST:
        res = src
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
    return res, kind != K_TST, x, n, z, v, cy


@njit(cache=True, inline="always")
def address_op(kind, size, an, src, src_addr, x, n, z, v, cy):
    """MOVEA, LEA, ADDA, SUBA, CMPA on address register value ``an``: (An after, n, z, v,
    c); the word sources sign-extended, only CMPA sets the condition codes."""
    if kind == K_LEA:
        return src_addr & 0xFFFFFFFF, n, z, v, cy
    s_ = sext(src, size) & 0xFFFFFFFF
    if kind == K_MOVEA:
        return s_, n, z, v, cy
    if kind == K_ADDA:
        return (an + s_) & 0xFFFFFFFF, n, z, v, cy
    if kind == K_SUBA:
        return (an - s_) & 0xFFFFFFFF, n, z, v, cy
    _r, _x, n, z, v, cy = _arith(K_CMP, an, s_, x, z, 4)
    return an, n, z, v, cy


@njit(cache=True, inline="always")
def swap_ext(kind, size, r):
    """SWAP, or EXT.W / EXT.L, of data register value ``r``: (Dn after, n, z)."""
    if kind == K_SWAP:
        r = r & 0xFFFFFFFF
        r = ((r << 16) | (r >> 16)) & 0xFFFFFFFF
        n, z = flags_nz(r, 4)
        return r, n, z
    if size == 2:
        w = sext(r, 1) & 0xFFFF
        n, z = flags_nz(w, 2)
        return (r & ~0xFFFF) | w, n, z
    r = sext(r, 2) & 0xFFFFFFFF
    n, z = flags_nz(r, 4)
    return r, n, z


@njit(cache=True, inline="always")
def _row_at(pcidx, base, addr):
    """The row of the instruction at ``addr`` (-1 outside the decoded code)."""
    o = (addr - base) >> 1
    return pcidx[o] if 0 <= o < pcidx.shape[0] else -1


@njit(cache=True)
def _movem(rows, i, d, a, stack):
    """MOVEM on the stack: registers to -(An), D0 lowest address, or (An)+ to registers
    (words sign-extended); False if it leaves the stack."""
    size, sr_, dr = rows[i, F_SIZE], rows[i, F_SR], rows[i, F_DR]
    if rows[i, F_SM] == M_LIST:
        regs = rows[i, F_SV]
        cnt = 0
        for k in range(16):
            if regs >> k & 1:
                cnt += 1
        a[dr] -= cnt * size
        p = a[dr]
        for k in range(16):
            if regs >> k & 1:
                val = d[k] if k < 8 else a[k - 8]
                if not write_mem(stack, STACK_LO, p, size, val & mask(size)):
                    return False
                p += size
        return True
    regs = rows[i, F_DV]
    p = a[sr_]
    for k in range(16):
        if regs >> k & 1:
            val = read_mem(stack, STACK_LO, p, size)
            if val < 0:
                return False
            if size == 2:
                val = sext(val, 2) & 0xFFFFFFFF
            if k < 8:
                d[k] = val
            else:
                a[k - 8] = val
            p += size
    a[sr_] = p
    return True


@njit(cache=True)
def push_call(mem, at, arg0, arg1, nargs):
    """The C caller's pushes onto the empty stack, the :data:`STACK_BYTES` of ``mem`` from
    index ``at``: the arguments right to left, then the return address :data:`RETURN`;
    returns A7."""
    sp = STACK_LO + STACK_BYTES
    if nargs == 2:
        sp -= 4
        write_span(mem, at, STACK_BYTES, STACK_LO, sp, 4, arg1 & 0xFFFFFFFF)
    sp -= 4
    write_span(mem, at, STACK_BYTES, STACK_LO, sp, 4, arg0 & 0xFFFFFFFF)
    sp -= 4
    write_span(mem, at, STACK_BYTES, STACK_LO, sp, 4, RETURN)
    return sp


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

    The loop reads and writes the registers, the rows and the memory itself; every
    operation's semantics is a helper on values (``register_op``, ``value_op``,
    ``unary_op``, ``address_op`` ...), compiled into the loop: a helper that took the
    arrays would pay NumPy reference counting on every instruction (three times slower).
    """
    d = np.zeros(8, np.int64)
    a = np.zeros(8, np.int64)
    stack = np.zeros(STACK_BYTES, np.uint8)
    ram = np.empty(data.shape[0], np.uint8)
    for k in range(data.shape[0]):
        ram[k] = data[k]
    a[7] = push_call(stack, 0, arg0, arg1, nargs)
    x = n = z = v = cy = 0
    clocks = reads = writes = 0
    fail = (np.int64(0), np.int64(-1), np.int64(0), np.int64(0))
    i = _row_at(pcidx, base, entry)
    for _ in range(max_steps):
        if i < 0:
            return fail
        kind = rows[i, F_KIND]
        # the timing: static, or tabulated by what it depends on (state before the instruction)
        dy = rows[i, F_DYN]
        if dy < 0:
            c, r, w = rows[i, F_CYC], rows[i, F_RD], rows[i, F_WR]
        else:
            what = dyn[dy, 0]
            key = (ccr(x, n, z, v, cy) if what == D_FLAGS      # Bcc: by the condition codes
                   else register_key(what, d[rows[i, F_SR]]))
            c, r, w = dyn[dy, 1 + 3 * key], dyn[dy, 2 + 3 * key], dyn[dy, 3 + 3 * key]
        clocks += c + wait_states * (r + w)
        reads += r
        writes += w

        sm, sr_, dm, dr = rows[i, F_SM], rows[i, F_SR], rows[i, F_DM], rows[i, F_DR]
        if kind == K_BCC:
            i = rows[i, F_TGTI] if holds(rows[i, F_COND], x, n, z, v, cy) else rows[i, F_NEXTI]
        elif kind == K_DBCC:
            back, d[sr_] = decrement(holds(rows[i, F_COND], x, n, z, v, cy), d[sr_])
            i = rows[i, F_TGTI] if back else rows[i, F_NEXTI]
        elif register_form(kind, sm, dm):
            size = rows[i, F_SIZE]
            msk = mask(size)
            src = (d[sr_] if sm == M_D else rows[i, F_SV]) & msk
            res, write, x, n, z, v, cy = register_op(kind, size, src, d[dr] & msk, x, n, z, v, cy)
            if write:
                d[dr] = with_low(d[dr], msk, res)
            i = rows[i, F_NEXTI]
        elif kind >= K_LSL and kind <= K_ROXR and dm == M_D:
            size = rows[i, F_SIZE]
            msk = mask(size)
            count = (d[sr_] & 63) if sm == M_D else rows[i, F_SV]
            res, x, cy = shift(kind, d[dr] & msk, count, x, size)
            n, z = flags_nz(res, size)
            v = 0                       # LSx, ROx, ROXx, ASR (the build refuses ASL)
            d[dr] = with_low(d[dr], msk, res)
            i = rows[i, F_NEXTI]
        else:                           # the general form: memory, An, the stack, transfers
            size, sv, dv = rows[i, F_SIZE], rows[i, F_SV], rows[i, F_DV]
            msk = mask(size)
            movem = kind == K_MOVEM
            # the source: a register's or immediate's value, or a memory operand's address
            src = src_addr = 0
            if sm == M_D:
                src = d[sr_] & msk
            elif sm == M_A:
                src = a[sr_] & msk
            elif sm == M_IMM:
                src = sv & msk
            elif sm == M_ABS:
                src_addr = sv
            elif through_an(sm):
                src_addr, a[sr_] = effective_address(sm, a[sr_], sr_, sv, size, movem)
            if rows[i, F_SMEM]:
                src = load(stack, STACK_LO, ram, data_lo, src_addr, size)
                if src < 0:
                    return fail
            # the destination: a memory destination's address, a read-modify-write's old value
            dst = dst_addr = 0
            if through_an(dm):
                dst_addr, a[dr] = effective_address(dm, a[dr], dr, dv, size, movem)
            elif dm == M_ABS:
                dst_addr = dv
            if dm == M_D:
                dst = d[dr] & msk
            elif dm == M_A:
                dst = a[dr]
            elif rows[i, F_DMEM]:
                dst = load(stack, STACK_LO, ram, data_lo, dst_addr, size)
                if dst < 0:
                    return fail

            nxt = rows[i, F_NEXTI]
            res = 0
            write = False               # write ``res`` (size bytes) to the destination
            if (kind == K_MOVE or kind == K_MOVEQ or (kind >= K_ADD and kind <= K_SUBX)
                    or (kind >= K_BTST and kind <= K_BCHG)):
                res, write, size, msk, x, n, z, v, cy = value_op(kind, dm, sv, size, msk, src,
                                                                  dst, x, n, z, v, cy)
            elif kind >= K_NEG and kind <= K_TST:
                # one operand: it is the source field; make it the destination
                dm, dr, dst_addr = sm, sr_, src_addr
                res, write, x, n, z, v, cy = unary_op(kind, size, msk, src, x, z)
            elif kind == K_MOVEA or kind == K_LEA or kind == K_ADDA or kind == K_SUBA \
                    or kind == K_CMPA:
                a[dr], n, z, v, cy = address_op(kind, size, a[dr], src, src_addr, x, n, z, v, cy)
            elif kind == K_SWAP or kind == K_EXT:
                d[sr_], n, z = swap_ext(kind, size, d[sr_])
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
            elif kind == K_JMP or kind == K_JSR:
                if kind == K_JSR:
                    a[7] -= 4
                    if not write_mem(stack, STACK_LO, a[7], 4, rows[i, F_NEXT]):
                        return fail
                nxt = _row_at(pcidx, base, src_addr if sm != M_ABS else sv)
            elif kind == K_RTS:
                ret = read_mem(stack, STACK_LO, a[7], 4)
                a[7] += 4
                if ret == RETURN:
                    return np.int64(d[0]), np.int64(clocks), np.int64(reads), np.int64(writes)
                nxt = _row_at(pcidx, base, ret)
            elif kind == K_PEA:
                a[7] -= 4
                if not write_mem(stack, STACK_LO, a[7], 4, src_addr):
                    return fail
            elif kind == K_LINK:
                a[7] -= 4
                if not write_mem(stack, STACK_LO, a[7], 4, a[sr_]):
                    return fail
                a[sr_] = a[7]
                a[7] = (a[7] + dv) & 0xFFFFFFFF
            elif kind == K_UNLK:
                a[7] = a[sr_]
                a[sr_] = read_mem(stack, STACK_LO, a[7], 4)
                a[7] += 4
            elif kind == K_MOVEM:
                if not _movem(rows, i, d, a, stack):
                    return fail
            else:                       # TRAP (an enabled FP trap) or anything unexpected
                return fail
            if write:
                res &= msk
                if dm == M_D:
                    d[dr] = with_low(d[dr], msk, res)
                elif dm == M_A:
                    a[dr] = res
                elif not store(stack, STACK_LO, ram, data_lo, dst_addr, size, res):
                    return fail
            i = nxt
    return fail
