"""The 68000 timing model (emulator.iss.timing) and the ISS harness (emulator.iss.target).

Clock counts are the MC68000 user manual's (tables 8-1 .. 8-12); DIVU/DIVS follow
Cwik's analysis.  Pure-model tests decode hand-encoded instruction words; ISS tests
assemble real code, run it on machine68k and check the model and Musashi side by
side: equal where Musashi is known to agree, and the documented disagreements
(Musashi: ADD/SUB/AND/OR.L and ADDA/SUBA.L with a register source 6 instead of 8,
ADDQ.W to An 4 instead of 8, BCHG/BSET/BCLR on bits 0-15 of Dn at the maximum,
MULS without the appended zero, DIVU/DIVS flat 140/158) exactly.
"""
import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smc68k.emulator.iss import timing, toolchain
from smc68k.emulator.iss.timing import (UnknownInstruction, decode, divs_cycles, divu_cycles,
                                        muls_cycles, mulu_cycles)
from timing_state import C, N, State, V, Z

REASON = toolchain.missing(libgcc=False)
needs_iss = pytest.mark.skipif(REASON is not None, reason=REASON or "")


def clocks(words, state=None, pc=0x1000):
    mem = {pc + 2 * i: w for i, w in enumerate(words)}
    t = decode(lambda addr: mem.get(addr, 0), pc)
    assert t.length == 2 * len(words), t
    return t.clocks(state or State())


# ------------------------------------------------------------------ the manual's values
@pytest.mark.parametrize("words, expected", [
    ([0x2200], 4),                      # MOVE.L D0,D1
    ([0x3200], 4),                      # MOVE.W D0,D1
    ([0x2018], 12),                     # MOVE.L (A0)+,D0
    ([0x2020], 14),                     # MOVE.L -(A0),D0
    ([0x2028, 8], 16),                  # MOVE.L 8(A0),D0
    ([0x2039, 0, 0x2000], 20),          # MOVE.L abs.L,D0
    ([0x23C0, 0, 0x2000], 20),          # MOVE.L D0,abs.L
    ([0x2F39, 0, 0x2000], 28),          # MOVE.L abs.L,-(SP)
    ([0x23F9, 0, 0x2000, 0, 0x2004], 36),  # MOVE.L abs.L,abs.L
    ([0x203C, 0x1234, 0x5678], 12),     # MOVE.L #imm,D0
    ([0xD280], 8),                      # ADD.L D0,D1
    ([0xD240], 4),                      # ADD.W D0,D1
    ([0xD0BC, 0x1234, 0x5678], 16),     # ADD.L #imm,D0 (ADD form)
    ([0x0680, 0x1234, 0x5678], 16),     # ADDI.L #imm,D0
    ([0x0280, 0x00FF, 0xFFFF], 16),     # ANDI.L #imm,D0 (16: the manual's 14 is an erratum)
    ([0x0080, 0x00FF, 0xFFFF], 16),     # ORI.L #imm,D0
    ([0x0A80, 0x00FF, 0xFFFF], 16),     # EORI.L #imm,D0
    ([0x0C80, 0, 1], 14),               # CMPI.L #imm,D0
    ([0xB280], 6),                      # CMP.L D0,D1
    ([0xD3C0], 8),                      # ADDA.L D0,A1
    ([0x5088], 8),                      # ADDQ.L #8,A0
    ([0x5048], 8),                      # ADDQ.W #8,A0
    ([0x5280], 8),                      # ADDQ.L #1,D0
    ([0xB380], 8),                      # EOR.L D1,D0
    ([0x4280], 6),                      # CLR.L D0
    ([0x4480], 6),                      # NEG.L D0
    ([0x4A80], 4),                      # TST.L D0
    ([0x48C0], 4),                      # EXT.L D0
    ([0x4840], 4),                      # SWAP D0
    ([0xC141], 6),                      # EXG D0,D1
    ([0xD380], 8),                      # ADDX.L D0,D1
    ([0x4EB9, 0, 0x2000], 20),          # JSR abs.L
    ([0x4E90], 16),                     # JSR (A0)
    ([0x4ED0], 8),                      # JMP (A0)
    ([0x4E75], 16),                     # RTS
    ([0x4E56, 0xFFF8], 16),             # LINK A6,#-8
    ([0x4E5E], 12),                     # UNLK A6
    ([0x41F9, 0, 0x2000], 12),          # LEA abs.L,A0
    ([0x41FA, 0x10], 8),                # LEA d16(PC),A0
    ([0x4879, 0, 0x2000], 20),          # PEA abs.L
    ([0x48E7, 0x3F00], 8 + 8 * 6),      # MOVEM.L D2-D7,-(SP)
    ([0x4CDF, 0x00FC], 12 + 8 * 6),     # MOVEM.L (SP)+,D2-D7
    ([0x4C90, 0x0003], 12 + 4 * 2),     # MOVEM.W (A0),D0-D1
    ([0x6000, 0x10], 10),               # BRA.W
    ([0x6110], 18),                     # BSR.B
    ([0x0800, 3], 10),                  # BTST #3,D0
    ([0x0880, 31], 14),                 # BCLR #31,D0
    ([0x0880, 3], 12),                  # BCLR #3,D0 (bit < 16: 2 less)
    ([0x08C0, 31], 12),                 # BSET #31,D0
    ([0x086F, 31, 8], 20),              # BCHG #31,8(SP)
    ([0xC0FC, 0xFFFF], 74),             # MULU #$FFFF,D0: 38 + 32 + 4
    ([0xE288], 10),                     # LSR.L #1,D0
])
def test_manual_clocks(words, expected):
    assert clocks(words) == expected


@pytest.mark.parametrize("k", range(1, 9))
def test_shift_immediate(k):
    assert clocks([0xE188 | ((k & 7) << 9)]) == 8 + 2 * k      # LSL.L #k,D0
    assert clocks([0xE048 | ((k & 7) << 9)]) == 6 + 2 * k      # LSR.W #k,D0


@pytest.mark.parametrize("count, expected", [(0, 8), (5, 18), (40, 88), (64 + 3, 14)])
def test_shift_register_count_mod_64(count, expected):
    assert clocks([0xE3A8], State(d=[0, count])) == expected   # LSL.L D1,D0


def test_mulu_muls_operand_dependence():
    assert clocks([0xC0C1], State(d=[0, 0])) == 38             # MULU D1,D0
    assert clocks([0xC0C1], State(d=[0, 0xFFFF])) == 70
    assert clocks([0xC1C1], State(d=[0, 0])) == 38             # MULS D1,D0
    assert clocks([0xC1C1], State(d=[0, 0x5555])) == 70        # 16 pairs with the appended 0
    assert clocks([0xC1C1], State(d=[0, 0xFFFF])) == 40        # one pair: bit 0 against the 0
    # memory source: the operand is read through the EA (A0) -> 0x2000
    st_ = State(a=[0x2000], mem={0x2000: 0x000F})
    assert clocks([0xC0D0], st_) == 38 + 8 + 4                 # MULU (A0),D0


def test_branches_from_condition_codes():
    assert clocks([0x6702], State(sr=Z)) == 10                 # BEQ.B taken
    assert clocks([0x6702], State(sr=0)) == 8                  # not taken
    assert clocks([0x6700, 0x10], State(sr=Z)) == 10           # BEQ.W taken
    assert clocks([0x6700, 0x10], State(sr=0)) == 12           # not taken
    assert clocks([0x6D02], State(sr=N)) == 10                 # BLT: N != V
    assert clocks([0x6D02], State(sr=N | V)) == 8
    assert clocks([0x6202], State(sr=0)) == 10                 # BHI: !C & !Z
    assert clocks([0x6202], State(sr=C)) == 8
    assert clocks([0x57C0], State(sr=Z)) == 6                  # SEQ D0 true
    assert clocks([0x57C0], State(sr=0)) == 4                  # false


def test_dbcc():
    dbf = [0x51C8, 0xFFFE]                                     # DBF D0,*
    assert clocks(dbf, State(d=[5])) == 10                     # loops
    assert clocks(dbf, State(d=[0])) == 14                     # counter expires
    assert clocks([0x57C8, 0xFFFE], State(d=[5], sr=Z)) == 12  # DBEQ, condition true


def test_divu_divs_cases():
    assert divu_cycles(0x10000, 1) == 10        # overflow at once
    assert divu_cycles(0, 1) == 136             # the slowest: every trial subtraction fails
    assert divu_cycles(0xFFFEFFFF, 0xFFFF) == 76  # the fastest: a carry at every step
    assert divu_cycles(0x12345, 3) == 124
    assert divu_cycles(5, 0) == 38              # divide-by-zero exception
    assert divs_cycles(0, 1) == 150
    assert divs_cycles(0x7FFF, 1) == 122
    assert divs_cycles(0x10000, 1) == 16        # |quotient| too big, dividend >= 0
    assert divs_cycles(-0x10000 & 0xFFFFFFFF, 1) == 18
    assert clocks([0x80C1], State(d=[0x12345, 3])) == 124       # DIVU D1,D0
    assert clocks([0x80FC, 3], State(d=[0x12345])) == 124 + 4   # DIVU #3,D0


@settings(max_examples=500, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 0xFFFF))
def test_divu_range(dividend, divisor):
    c = divu_cycles(dividend, divisor)
    if dividend >> 16 >= divisor:
        assert c == 10
    else:
        assert 76 <= c <= 136 and c % 2 == 0


@settings(max_examples=500, deadline=None)
@given(st.integers(-2**31, 2**31 - 1), st.integers(-0x8000, 0x7FFF).filter(bool))
def test_divs_range(dividend, divisor):
    c = divs_cycles(dividend & 0xFFFFFFFF, divisor & 0xFFFF)
    if abs(dividend) >> 16 >= abs(divisor):
        assert c == (18 if dividend < 0 else 16)
    else:
        assert 120 <= c <= 156 and c % 2 == 0


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 0xFFFF))
def test_mul_rules_against_bit_counting(src):
    bits = [(src >> i) & 1 for i in range(16)]
    assert mulu_cycles(src) == 38 + 2 * sum(bits)
    pairs = sum(bits[i] != (bits[i - 1] if i else 0) for i in range(16))
    assert muls_cycles(src) == 38 + 2 * pairs


@pytest.mark.parametrize("words, why", [
    ([0x61FF, 0, 0x10], "32-bit branch"),        # BSR.L (68020)
    ([0x2070, 0x0170, 0, 0], "full-format"),     # the lb1sf68 GOT load
    ([0x4AFC], "ILLEGAL"),
    ([0x4AC0], "TAS"),
    ([0x4E7A, 0x0801], "not a 68000"),                      # MOVEC
    ([0xF200, 0x4400], "line"),                  # FPU
    ([0xA000], "line"),
    ([0x4C00, 0x0800], "not a 68000"),                      # MULU.L (68020)
])
def test_unknown_instructions_raise(words, why):
    mem = {0x1000 + 2 * i: w for i, w in enumerate(words)}
    with pytest.raises(UnknownInstruction, match=why):
        decode(lambda addr: mem.get(addr, 0), 0x1000)


# ------------------------------------------------------------------ on the ISS
# (instruction, model clocks, Musashi clocks when it disagrees)
ISS_CASES = [
    ("move.l d0,d1", 4, None), ("move.l (a0)+,d1", 12, None), ("move.l d1,-(a1)", 12, None),
    ("move.l 4(a0,d2.w),d1", 18, None), ("move.l sbuf,d1", 20, None),
    ("move.w d1,(a0)", 8, None), ("add.l #1000,d1", 16, None), ("add.w d0,d1", 4, None),
    ("add.l (a0),d1", 14, None), ("add.l d1,(a0)", 20, None), ("adda.l #100,a1", 16, None),
    ("addq.l #1,d0", 8, None), ("cmp.l d0,d1", 6, None), ("cmpi.w #5,d1", 8, None),
    ("ori.l #0xff,d1", 16, None), ("eor.l d0,d1", 8, None),
    ("clr.l d0", 6, None), ("neg.l d0", 6, None), ("negx.l d0", 6, None), ("tst.l (a0)", 12, None),
    ("ext.l d0", 4, None), ("swap d0", 4, None), ("exg d0,a1", 6, None),
    ("lea 4(a0,d0.w),a1", 12, None), ("pea 0x20000", 20, None), ("pea 0x2000", 16, None),
    ("link a6,#-8", 16, None),
    ("lsl.l #8,d0", 24, None), ("lsr.w #3,d0", 12, None), ("roxr.l #1,d0", 10, None),
    ("lsl.l d1,d0", 14, None), ("btst #23,d0", 10, None), ("bclr #31,d0", 14, None),
    ("bchg #31,8(a0)", 20, None), ("addx.l d0,d1", 8, None), ("subx.l -(a0),-(a1)", 30, None),
    ("movem.l d2-d7,-(sp)", 56, None), ("movem.w (a0)+,d2-d4", 24, None),
    ("mulu d0,d1", 38 + 2 * 6, None), ("mulu #0xffff,d1", 74, None), ("st d0", 6, None),
    ("sf d0", 4, None), ("move.w sr,d0", 6, None), ("move.w d0,ccr", 12, None),
    ("nop", 4, None),
    # the known disagreements
    ("add.l d0,d1", 8, 6), ("add.l a0,d1", 8, 6), ("sub.l d0,d1", 8, 6), ("and.l d0,d1", 8, 6),
    ("or.l d0,d1", 8, 6), ("adda.l d0,a1", 8, 6), ("suba.l d0,a1", 8, 6),
    ("addq.w #1,a0", 8, 4), ("bclr #3,d0", 12, 14), ("bset #3,d0", 10, 12),
    ("bchg #3,d0", 10, 12), ("muls d0,d1", 38 + 2 * 10, 38 + 2 * 9),
    ("divu d3,d0", 124, 140), ("divs d3,d0", 138, 158),
    ("andi.l #0xff,d1", 16, 14),    # Musashi follows the manual's erratum (Table 8-5: 14)
]


@pytest.fixture(scope="module")
def timing_board():
    from smc68k.emulator.iss import target
    src = ["\t.text"]
    for i, (ins, _, _) in enumerate(ISS_CASES):
        src += [f"\t.globl t{i}", f"t{i}:\tmove.l sp,a5", f"\t{ins}", "\tmove.l a5,sp", "\trts"]
    src += ["\t.data", "\t.balign 4", "sbuf:\t.space 64"]
    img = toolchain.assemble([("timing.s", "\n".join(src) + "\n")])
    return target.Board(img)


@needs_iss
@pytest.mark.parametrize("i", range(len(ISS_CASES)), ids=[c[0] for c in ISS_CASES])
def test_model_and_musashi_on_the_iss(timing_board, i):
    ins, model, musashi = ISS_CASES[i]
    buf = timing_board.image.address("sbuf")
    # d0 = 0x12345 (MULU source word 0x2345: 6 ones), d3 = 3, a0/a1 inside the buffer
    r = timing_board.call(f"t{i}", d=[0x12345, 3, 2, 3], a=[buf + 16, buf + 32], trace=True)
    assert r.instructions == 4
    assert [c for _, c in r.trace] == [4, model, 4, 16]
    assert r.cycles == model + 24
    assert r.musashi_cycles - 24 == (model if musashi is None else musashi)


BRANCHES = """
    .text
    .globl beq_t, dbf_loop, bsr_jsr
beq_t:  tst.l d0
        beq.s 1f
        nop
1:      beq.w 2f
        nop
2:      rts
dbf_loop:
        moveq #3,d1
1:      dbf d1,1b
        rts
bsr_jsr:
        bsr.s 1f
        jsr (1f).l
        jsr 1f(pc)
        rts
1:      rts
"""


@needs_iss
def test_branch_paths_on_the_iss():
    from smc68k.emulator.iss import target
    board = target.Board(toolchain.assemble([("br.s", BRANCHES)]))
    zero = board.call("beq_t", d=[0], trace=True)          # both taken
    assert [c for _, c in zero.trace] == [4, 10, 10, 16]
    nonzero = board.call("beq_t", d=[1], trace=True)       # neither taken
    assert [c for _, c in nonzero.trace] == [4, 8, 4, 12, 4, 16]
    for r in (zero, nonzero):
        assert r.musashi_cycles == r.cycles
    loop = board.call("dbf_loop", trace=True)
    assert [c for _, c in loop.trace] == [4, 10, 10, 10, 14, 16]
    calls = board.call("bsr_jsr", trace=True)
    assert [c for _, c in calls.trace] == [18, 16, 20, 16, 18, 16, 16]
    assert calls.musashi_cycles == calls.cycles


@needs_iss
@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(0, 0xFFFF))
def test_mulu_agrees_with_musashi_divu_does_not(timing_board, x, y):
    # MULU is data dependent in both; DIVU is flat 140 in Musashi
    i = next(k for k, c in enumerate(ISS_CASES) if c[0] == "mulu d0,d1")
    r = timing_board.call(f"t{i}", d=[y, x], a=[0, 0], trace=True)
    assert r.trace[1][1] == mulu_cycles(y) == r.musashi_cycles - 24
    j = next(k for k, c in enumerate(ISS_CASES) if c[0] == "divu d3,d0")
    if y:
        r = timing_board.call(f"t{j}", d=[x, 0, 0, y], trace=True)
        assert r.trace[1][1] == divu_cycles(x, y)
        if x >> 16 < y:
            assert r.musashi_cycles - 24 == 140


HARNESS = """
    .text
    .globl addargs, fault, unknown, regs
addargs: move.l 4(sp),d0
         add.l 8(sp),d0
         move.l d0,result
         rts
fault:   divu #0,d0
         rts
unknown: tas d0
         rts
regs:    exg d0,d7
         move.l a6,a0
         rts
    .data
    .globl result
result: .long 0
"""


@needs_iss
def test_harness_calls_and_errors():
    from smc68k.emulator.iss import target
    img = toolchain.assemble([("h.s", HARNESS)])
    board = target.Board(img)
    r = board.call("addargs", stack=[40, 2])
    assert r.d0 == 42 and board.r32(img.address("result")) == 42
    assert r.cycles == 16 + 18 + 20 + 16 and r.instructions == 4
    r = board.call("regs", d=[1, 2, 3, 4, 5, 6, 7, 8], a=[0, 0, 0, 0, 0, 0, 0x1234])
    assert r.d == (8, 2, 3, 4, 5, 6, 7, 1) and r.a[0] == 0x1234
    assert r.a[7] == board.stack_top        # RTS popped the return address
    r = board.call("addargs", stack=[1, 2], memory={"result": 99})
    assert board.r32(img.address("result")) == 3 and r.a[7] == board.stack_top - 8
    with pytest.raises(target.CPUFault, match="zero divide"):
        board.call("fault")
    with pytest.raises(UnknownInstruction, match="TAS"):
        board.call("unknown")
    assert board.call("addargs", stack=[1, 1]).d0 == 2    # still usable after errors
    with pytest.raises(KeyError, match="nosuch"):
        board.call("nosuch")


@needs_iss
def test_assembler_errors_are_clear():
    with pytest.raises(toolchain.ToolchainError, match="needs 68020|68020"):
        toolchain.assemble([("x.s", "\tmuls.l d0,d1\n")])
    with pytest.raises(toolchain.ToolchainError, match="undefined reference"):
        toolchain.assemble([("y.s", "\tjsr nowhere\n")])


def _reader(img):
    return lambda addr: int.from_bytes(img.data[addr - img.base: addr - img.base + 2], "big")


def _listing(img):
    out = []
    for line in img.disassembly.splitlines():
        m = re.match(r"^\s*([0-9a-f]+):\t([0-9a-f ]+?)\s*\t(\S+)", line)
        if m:
            out.append((int(m.group(1), 16), m.group(3)))
    return out


@needs_iss
def test_decoder_lengths_match_objdump(timing_board):
    """Walking the decoder's lengths lands on every instruction objdump lists."""
    img = timing_board.image
    listing = _listing(img)
    r16 = _reader(img)
    for (addr, mnem), (nxt, _) in zip(listing, listing[1:]):
        t = timing.decode(r16, addr)
        assert addr + t.length == nxt, (hex(addr), mnem, t)


@pytest.mark.skipif(toolchain.missing() is not None, reason=toolchain.missing() or "")
def test_model_knows_every_lb1sf68_instruction():
    """Every instruction of the rewritten runtime image decodes (none is guessed)."""
    from smc68k.emulator.iss import lb1sf68
    img = lb1sf68.image()
    r16 = _reader(img)
    listing = _listing(img)
    assert len(listing) > 600
    for addr, mnem in listing:
        t = timing.decode(r16, addr)
        assert t.length >= 2 and t.cycles >= 4, (hex(addr), mnem)


@needs_iss
def test_boards_take_turns_and_strict_mode():
    from smc68k.emulator.iss import target
    one = toolchain.assemble([("one.s", "\t.globl f\nf:\tmoveq #1,d0\n\trts\n")])
    odd = toolchain.assemble([("odd.s", "\t.globl f\nf:\tmove.l #0x2001,a0\n"
                                        "\tmove.w (a0),d0\n\tmoveq #2,d1\n\trts\n")])
    b1, b2 = target.Board(one), target.Board(odd)
    assert b1.call("f").d0 == 1
    assert b2.call("f").d[1] == 2          # Musashi itself lets the odd access through
    assert b1.call("f").d0 == 1            # b1 set the shared machine up again
    strict = target.Board(odd, strict=True)
    with pytest.raises(target.CPUFault, match="odd address 0x2001"):
        strict.call("f")
    assert b2.call("f").d[1] == 2


def test_andi_long_to_data_register_erratum():
    """M68000UM Table 8-5 gives ANDI.L #imm,Dn 14(3/0); the part takes 16(3/0).

    The erratum was found by cross-checking this model against a second cycle-exact
    68000 emulator: ANDI.L to a data register costs what ORI.L and EORI.L cost, and
    only CMPI.L (no write-back) keeps 14.
    """
    andi, ori, cmpi = (clocks([w, 0x00FF, 0xFFFF]) for w in (0x0280, 0x0080, 0x0C80))
    assert andi == ori == 16
    assert cmpi == 14
