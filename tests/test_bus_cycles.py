"""Bus cycles in the 68000 timing model: the manual's ``n(r/w)`` and wait states.

Judges that do not share the model's construction rules:

- Tables 8-2 and 8-3 (MOVE) transcribed here in full, row by row as the manual
  prints them, against the model's "4(1/0) + source EA + destination" rule;
- the manual's entries for a set of instructions covering every addressing mode the
  code profiles use, hand-encoded (the decoded name checks the encoding);
- the manual's structure over every first word the decoder accepts: a bus cycle is
  4 clocks (4(r + w) <= n), every instruction word is read (r >= words), the slowest
  execution is ``cycles``, and wait states add per bus cycle;
- on the ISS: a hand-written Pascal-shaped sequence whose every instruction has a
  manual entry (per-instruction clocks at 0 and 2 wait states, total reads and
  writes), wait-state linearity on the FFP and lb1sf68 routines, and Musashi's own
  memory accesses (it performs each architectural write once: the writes must agree
  exactly; it has no prefetch queue or read-modify-write reads, so it reads at most
  as often as the model says).
"""
import random

import pytest

from smc68k.emulator.errors import ConfigError
from smc68k.emulator.iss import timing, toolchain
from smc68k.emulator.iss.timing import EXCEPTIONS, INTERRUPT, Cost, UnknownInstruction, decode
from timing_state import C, N, State, V, Z

REASON = toolchain.missing(libgcc=False)
needs_iss = pytest.mark.skipif(REASON is not None, reason=REASON or "")
LIB_REASON = toolchain.missing()
needs_lib = pytest.mark.skipif(LIB_REASON is not None, reason=LIB_REASON or "")


def timed(words):
    mem = {0x1000 + 2 * i: w for i, w in enumerate(words)}
    return decode(lambda addr: mem.get(addr, 0), 0x1000)


def nrw(t, state=None):
    """The execution's n(r/w) as the manual writes it."""
    r, w = t.bus(state)
    return f"{t.clocks(state)}({r}/{w})"


# ------------------------------------------------------------ Tables 8-2 and 8-3 (MOVE)
# mode, register and extension words of each EA (index registers D1.W, brief format)
EAS = {"Dn": (0, 2, []), "An": (1, 3, []), "(An)": (2, 3, []), "(An)+": (3, 3, []),
       "-(An)": (4, 3, []), "d16(An)": (5, 3, [0x0008]), "d8(An,Xn)": (6, 3, [0x1004]),
       "abs.W": (7, 0, [0x2000]), "abs.L": (7, 1, [0x0001, 0x2000]),
       "d16(PC)": (7, 2, [0x0010]), "d8(PC,Xn)": (7, 3, [0x1004])}
DESTS = ("Dn", "An", "(An)", "(An)+", "-(An)", "d16(An)", "d8(An,Xn)", "abs.W", "abs.L")
SOURCES = DESTS + ("d16(PC)", "d8(PC,Xn)", "#imm")

TABLE_8_2 = """
Dn         4(1/0)  4(1/0)  8(1/1)  8(1/1)  8(1/1) 12(2/1) 14(2/1) 12(2/1) 16(3/1)
An         4(1/0)  4(1/0)  8(1/1)  8(1/1)  8(1/1) 12(2/1) 14(2/1) 12(2/1) 16(3/1)
(An)       8(2/0)  8(2/0) 12(2/1) 12(2/1) 12(2/1) 16(3/1) 18(3/1) 16(3/1) 20(4/1)
(An)+      8(2/0)  8(2/0) 12(2/1) 12(2/1) 12(2/1) 16(3/1) 18(3/1) 16(3/1) 20(4/1)
-(An)     10(2/0) 10(2/0) 14(2/1) 14(2/1) 14(2/1) 18(3/1) 20(3/1) 18(3/1) 22(4/1)
d16(An)   12(3/0) 12(3/0) 16(3/1) 16(3/1) 16(3/1) 20(4/1) 22(4/1) 20(4/1) 24(5/1)
d8(An,Xn) 14(3/0) 14(3/0) 18(3/1) 18(3/1) 18(3/1) 22(4/1) 24(4/1) 22(4/1) 26(5/1)
abs.W     12(3/0) 12(3/0) 16(3/1) 16(3/1) 16(3/1) 20(4/1) 22(4/1) 20(4/1) 24(5/1)
abs.L     16(4/0) 16(4/0) 20(4/1) 20(4/1) 20(4/1) 24(5/1) 26(5/1) 24(5/1) 28(6/1)
d16(PC)   12(3/0) 12(3/0) 16(3/1) 16(3/1) 16(3/1) 20(4/1) 22(4/1) 20(4/1) 24(5/1)
d8(PC,Xn) 14(3/0) 14(3/0) 18(3/1) 18(3/1) 18(3/1) 22(4/1) 24(4/1) 22(4/1) 26(5/1)
#imm       8(2/0)  8(2/0) 12(2/1) 12(2/1) 12(2/1) 16(3/1) 18(3/1) 16(3/1) 20(4/1)
"""
# d16(PC) -> abs.L is printed 32(5/2); every other d16(PC) entry equals d16(An)'s (6/2)
TABLE_8_3 = """
Dn         4(1/0)  4(1/0) 12(1/2) 12(1/2) 12(1/2) 16(2/2) 18(2/2) 16(2/2) 20(3/2)
An         4(1/0)  4(1/0) 12(1/2) 12(1/2) 12(1/2) 16(2/2) 18(2/2) 16(2/2) 20(3/2)
(An)      12(3/0) 12(3/0) 20(3/2) 20(3/2) 20(3/2) 24(4/2) 26(4/2) 24(4/2) 28(5/2)
(An)+     12(3/0) 12(3/0) 20(3/2) 20(3/2) 20(3/2) 24(4/2) 26(4/2) 24(4/2) 28(5/2)
-(An)     14(3/0) 14(3/0) 22(3/2) 22(3/2) 22(3/2) 26(4/2) 28(4/2) 26(4/2) 30(5/2)
d16(An)   16(4/0) 16(4/0) 24(4/2) 24(4/2) 24(4/2) 28(5/2) 30(5/2) 28(5/2) 32(6/2)
d8(An,Xn) 18(4/0) 18(4/0) 26(4/2) 26(4/2) 26(4/2) 30(5/2) 32(5/2) 30(5/2) 34(6/2)
abs.W     16(4/0) 16(4/0) 24(4/2) 24(4/2) 24(4/2) 28(5/2) 30(5/2) 28(5/2) 32(6/2)
abs.L     20(5/0) 20(5/0) 28(5/2) 28(5/2) 28(5/2) 32(6/2) 34(6/2) 32(6/2) 36(7/2)
d16(PC)   16(4/0) 16(4/0) 24(4/2) 24(4/2) 24(4/2) 28(5/2) 30(5/2) 28(5/2) 32(6/2)
d8(PC,Xn) 18(4/0) 18(4/0) 26(4/2) 26(4/2) 26(4/2) 30(5/2) 32(5/2) 30(5/2) 34(6/2)
#imm      12(3/0) 12(3/0) 20(3/2) 20(3/2) 20(3/2) 24(4/2) 26(4/2) 24(4/2) 28(5/2)
"""


def _move_cases(table, size_bits, imm_words):
    for line in table.strip().splitlines():
        src, *entries = line.split()
        assert len(entries) == len(DESTS)
        for dst, entry in zip(DESTS, entries):
            sm, sr, sext = (7, 4, imm_words) if src == "#imm" else EAS[src]
            dm, dr, dext = EAS[dst]
            op = (size_bits << 12) | (dr << 9) | (dm << 6) | (sm << 3) | sr
            yield src, dst, [op, *sext, *dext], entry


MOVE_CASES = ([("W", *c) for c in _move_cases(TABLE_8_2, 3, [0x1234])]
              + [("L", *c) for c in _move_cases(TABLE_8_3, 2, [0x0001, 0x2345])])


@pytest.mark.parametrize("size, src, dst, words, entry", MOVE_CASES,
                         ids=[f"MOVE.{c[0]} {c[1]},{c[2]}" for c in MOVE_CASES])
def test_move_tables_8_2_and_8_3(size, src, dst, words, entry):
    t = timed(words)
    assert t.name == f"{'MOVEA' if dst == 'An' else 'MOVE'}.{size} {src},{dst}"
    assert t.length == 2 * len(words)
    assert str(t.cost) == entry


# ------------------------------------------------- the manual's entries, other tables
# (words, decoded name, state or None, the manual's n(r/w) with the EA time added)
ENTRIES = [
    # Table 8-4 standard (+ Table 8-1)
    ([0xD050], "ADD.W (An),Dn", None, "8(2/0)"),
    ([0xD0A8, 8], "ADD.L d16(An),Dn", None, "18(4/0)"),
    ([0xD081], "ADD.L Dn,Dn", None, "8(1/0)"),
    ([0xD0BC, 1, 2], "ADD.L #imm,Dn", None, "16(3/0)"),
    ([0xD1B9, 1, 0x2000], "ADD.L Dn,abs.L", None, "28(5/2)"),
    ([0xD1E1], "ADDA.L -(An),An", None, "16(3/0)"),
    ([0xD0F8, 0x2000], "ADDA.W abs.W,An", None, "16(3/0)"),
    ([0xB098], "CMP.L (An)+,Dn", None, "14(3/0)"),
    ([0xB070, 0x1004], "CMP.W d8(An,Xn),Dn", None, "14(3/0)"),
    ([0xB1FA, 0x10], "CMPA.L d16(PC),An", None, "18(4/0)"),
    ([0xC0EE, 8], "MULU d16(An),Dn", State(word=0x00FF), "62(3/0)"),      # 38 + 2*8 + 8
    ([0xC2FC, 0xFFFF], "MULU #imm,Dn", None, "74(2/0)"),
    ([0x80C1], "DIVU Dn,Dn", State(d=[0x12345, 3]), "124(1/0)"),
    ([0x80F9, 1, 0x2000], "DIVU abs.L,Dn", State(d=[0x12345], word=3), "136(4/0)"),
    ([0x80C1], "DIVU Dn,Dn", State(d=[5, 0]), "38(4/3)"),                 # Table 8-14 trap
    # Table 8-5 immediate
    ([0x06A8, 1, 2, 8], "ADDI.L #,d16(An)", None, "32(6/2)"),
    ([0x0C40, 5], "CMPI.W #,Dn", None, "8(2/0)"),
    ([0x0C90, 1, 2], "CMPI.L #,(An)", None, "20(5/0)"),
    ([0x0280, 0, 0xFF], "ANDI.L #,Dn", None, "16(3/0)"),                  # erratum of 14(3/0)
    ([0x5280], "ADDQ.L #,Dn", None, "8(1/0)"),
    ([0x598F], "SUBQ.L #,An", None, "8(1/0)"),
    ([0x5250], "ADDQ.W #,(An)", None, "12(2/1)"),
    ([0x7001], "MOVEQ #,Dn", None, "4(1/0)"),
    # Table 8-6 single operand
    ([0x42A7], "CLR.L -(An)", None, "22(3/2)"),
    ([0x4AB8, 0x2000], "TST.L abs.W", None, "16(4/0)"),
    ([0x4480], "NEG.L Dn", None, "6(1/0)"),
    ([0x56C0], "SNE Dn", State(sr=0), "6(1/0)"),
    ([0x56C0], "SNE Dn", State(sr=Z), "4(1/0)"),
    # Table 8-7 shift/rotate
    ([0xE188], "LSL.L #,Dn", None, "24(1/0)"),
    ([0xE260], "ASR.W Dn,Dn", State(d=[0, 5]), "16(1/0)"),
    ([0xE2D0], "LSR.W (An)", None, "12(2/1)"),
    # Table 8-8 bit manipulation
    ([0x0800, 3], "BTST #,Dn", None, "10(2/0)"),
    ([0x03D0], "BSET Dn,(An)", None, "12(2/1)"),
    ([0x0880, 31], "BCLR #,Dn", None, "14(2/0)"),
    # Table 8-9 conditional
    ([0x6702], "BEQ.B", State(sr=Z), "10(2/0)"),
    ([0x6702], "BEQ.B", State(sr=0), "8(1/0)"),
    ([0x6700, 0x10], "BEQ.W", State(sr=0), "12(2/0)"),
    ([0x6700, 0x10], "BEQ.W", State(sr=Z), "10(2/0)"),
    ([0x6002], "BRA.B", None, "10(2/0)"),
    ([0x6100, 0x10], "BSR.W", None, "18(2/2)"),
    ([0x51C8, 0xFFFE], "DBF", State(d=[5]), "10(2/0)"),
    ([0x51C8, 0xFFFE], "DBF", State(d=[0]), "14(3/0)"),
    ([0x57C8, 0xFFFE], "DBEQ", State(d=[5], sr=Z), "12(2/0)"),
    # Table 8-10 JMP/JSR/LEA/PEA/MOVEM
    ([0x4ED0], "JMP (An)", None, "8(2/0)"),
    ([0x4EFB, 0x1004], "JMP d8(PC,Xn)", None, "14(3/0)"),
    ([0x4EB9, 1, 0x2000], "JSR abs.L", None, "20(3/2)"),
    ([0x4EBA, 0x10], "JSR d16(PC)", None, "18(2/2)"),
    ([0x41EE, 0xFFF8], "LEA d16(An),An", None, "8(2/0)"),
    ([0x43F0, 0x1004], "LEA d8(An,Xn),An", None, "12(2/0)"),
    ([0x41F9, 1, 0x2000], "LEA abs.L,An", None, "12(3/0)"),
    ([0x4850], "PEA (An)", None, "12(1/2)"),
    ([0x4878, 0x2000], "PEA abs.W", None, "16(2/2)"),
    ([0x48E7, 0x3F00], "MOVEM.L regs,-(An)", None, "56(2/12)"),          # 8+8n(2/2n), n=6
    ([0x4CDF, 0x00FC], "MOVEM.L (An)+,regs", None, "60(15/0)"),          # 12+8n(3+2n/0)
    ([0x4CAE, 0x0003, 8], "MOVEM.W d16(An),regs", None, "24(6/0)"),      # 16+4n(4+n/0)
    ([0x48F9, 0x0003, 1, 0x2000], "MOVEM.L regs,abs.L", None, "32(4/4)"),  # 16+8n(4/2n)
    # Table 8-11 multiprecision
    ([0xD388], "ADDX.L -(An),-(An)", None, "30(5/2)"),
    ([0x9380], "SUBX.L Dn,Dn", None, "8(1/0)"),
    ([0xB388], "CMPM.L", None, "20(5/0)"),
    # Tables 8-12, 8-13, 8-14
    ([0x4181], "CHK Dn,Dn", None, "10(1/0)"),
    ([0x41AE, 8], "CHK d16(An),Dn", None, "18(3/0)"),
    ([0x41BC, 9], "CHK #imm,Dn", None, "14(2/0)"),
    ([0x4E56, 0xFFF8], "LINK An,#", None, "16(2/2)"),
    ([0x4E5E], "UNLK An", None, "12(3/0)"),
    ([0x4E75], "RTS", None, "16(4/0)"),
    ([0x4E73], "RTE", None, "20(5/0)"),
    ([0x4E77], "RTR", None, "20(5/0)"),            # printed 20(2/0): it pops what RTE pops
    ([0x4E71], "NOP", None, "4(1/0)"),
    ([0x4840], "SWAP Dn", None, "4(1/0)"),
    ([0x48C0], "EXT.L Dn", None, "4(1/0)"),
    ([0xC141], "EXG", None, "6(1/0)"),
    ([0x40C0], "MOVE SR,Dn", None, "6(1/0)"),
    ([0x003C, 1], "ORI to CCR", None, "20(3/0)"),
    ([0x4E72, 0x2700], "STOP #", None, "4(0/0)"),
    ([0x0188, 0], "MOVEP.W", None, "16(2/2)"),
    ([0x0148, 0], "MOVEP.L", None, "24(6/0)"),
    ([0x4E40], "TRAP #", None, "34(4/3)"),
]


@pytest.mark.parametrize("words, name, state, entry", ENTRIES,
                         ids=[f"{e[1]} {e[3]}" for e in ENTRIES])
def test_manual_entries(words, name, state, entry):
    t = timed(words)
    assert t.name == name
    assert nrw(t, state) == entry


def test_cost_notation_and_exception_table():
    assert Cost.parse("18(3/1)") == Cost(18, 3, 1)
    assert str(Cost(44, 5, 3)) == "44(5/3)"
    assert Cost.parse("4(1/0)") + Cost.parse("12(3/0)") == Cost(16, 4, 0)
    with pytest.raises(ValueError, match="n\\(r/w\\)"):
        Cost.parse("18(3)")
    assert INTERRUPT == Cost(44, 5, 3)
    assert str(EXCEPTIONS["TRAPV instruction"]) == "34(5/3)"
    assert str(EXCEPTIONS["address error"]) == "50(4/7)"
    for cost in EXCEPTIONS.values():
        assert 4 * (cost.reads + cost.writes) <= cost.clocks


def test_wait_states_add_per_bus_cycle():
    t = timed([0x2D40, 0xFFFC])                            # MOVE.L D0,-4(A6): 16(2/2)
    assert (t.clocks(), t.clocks(wait_states=1), t.clocks(wait_states=3)) == (16, 20, 28)
    b = timed([0x6702])                                    # BEQ.S
    assert b.clocks(State(sr=0), wait_states=2) == 8 + 2
    assert b.clocks(State(sr=Z), wait_states=2) == 10 + 4
    with pytest.raises(ValueError, match="machine state"):
        b.bus()


# ----------------------------------------- the manual's structure, every first word
_EXTENSIONS = (0x3005, 0x0000)     # brief index words (D3.W + 5, D0.W + 0); MOVEM masks
_STATES = [State(d=[v] * 8, a=[0x4000] * 7, sr=sr, word=w)
           for v, sr, w in ((0, 0, 0), (0x12345, Z, 3), (0xFFFF0000, N | V, 0xFFFF),
                            (0x80000001, C | Z | N, 0x5555), (1, 0x1F, 1))]


def _every_decodable():
    for ext in _EXTENSIONS:
        for op in range(0x10000):
            read16 = (lambda addr, op=op, ext=ext: op if addr == 0x1000 else ext)
            try:
                yield op, timing.decode(read16, 0x1000)
            except UnknownInstruction:
                continue


def test_structure_over_every_opcode():
    seen = 0
    for op, t in _every_decodable():
        seen += 1
        assert 4 * (t.reads + t.writes) <= t.cycles, (hex(op), t.name, t.cost)
        if t.name != "STOP #":          # STOP reads its operand and stops fetching: 4(0/0)
            assert t.reads >= t.length // 2, (hex(op), t.name, t.cost)
        states = _STATES if t.dynamic or t.bus_dynamic else [None]
        for s in states:
            c = t.clocks(s)
            r, w = t.bus(s)
            assert 4 * (r + w) <= c <= t.cycles, (hex(op), t.name, c, r, w)
            assert t.clocks(s, wait_states=3) == c + 3 * (r + w)
    assert seen > 80_000


# -------------------------------------------------------------------- on the ISS
SEQUENCE = """
    .text
    .globl seq, sub
seq:    link a6,#-8
        movem.l d2-d3/a2,-(sp)
        move.l 8(a6),-(sp)
        move.l d0,-4(a6)
        lea (buf).l,a0
        move.w (a0)+,d1
        move.w d1,-(a0)
        move.l (a0),d2
        move.l 4(a0,d1.w),d3
        move.w (buf).w,d1
        add.w d1,(a0)
        move.l tab(pc),d2
        move.w tab(pc,d1.w),d2
        add.l #1000,d2
        cmp.l -4(a6),d2
        chk 8(a6),d1
        move.l d2,(res).l
        mulu d1,d2
        moveq #2,d3
1:      dbf d3,1b
        tst.l d2
        beq.s 2f
        nop
2:      bne.s 3f
        bne.w 3f
3:      lsl.l #2,d2
        jsr sub(pc)
        jsr (sub).l
        pea (a0)
        addq.l #4,sp
        lea 4(sp),sp
        movem.l (sp)+,d2-d3/a2
        unlk a6
        rts
sub:    rts
tab:    .long 0x12345678
    .data
    .balign 2
buf:    .word 0, 0, 0, 0, 0, 0
res:    .long 0
"""
# per executed instruction: the decoded name and the manual's n(r/w) (EA time added)
SEQUENCE_ENTRIES = [
    ("LINK An,#", "16(2/2)"), ("MOVEM.L regs,-(An)", "32(2/6)"),
    ("MOVE.L d16(An),-(An)", "24(4/2)"), ("MOVE.L Dn,d16(An)", "16(2/2)"),
    ("LEA abs.L,An", "12(3/0)"), ("MOVE.W (An)+,Dn", "8(2/0)"), ("MOVE.W Dn,-(An)", "8(1/1)"),
    ("MOVE.L (An),Dn", "12(3/0)"), ("MOVE.L d8(An,Xn),Dn", "18(4/0)"),
    ("MOVE.W abs.W,Dn", "12(3/0)"), ("ADD.W Dn,(An)", "12(2/1)"),
    ("MOVE.L d16(PC),Dn", "16(4/0)"), ("MOVE.W d8(PC,Xn),Dn", "14(3/0)"),
    ("ADDI.L #,Dn", "16(3/0)"), ("CMP.L d16(An),Dn", "18(4/0)"),    # gas: add.l # -> ADDI
    ("CHK d16(An),Dn", "18(3/0)"), ("MOVE.L Dn,abs.L", "20(3/2)"),
    ("MULU Dn,Dn", "38(1/0)"),                       # d1 = 0: 38 + 2*0
    ("MOVEQ #,Dn", "4(1/0)"),
    ("DBF", "10(2/0)"), ("DBF", "10(2/0)"), ("DBF", "14(3/0)"),
    ("TST.L Dn", "4(1/0)"), ("BEQ.B", "10(2/0)"),   # d2 = 0: taken
    ("BNE.B", "8(1/0)"), ("BNE.W", "12(2/0)"),       # not taken
    ("LSL.L #,Dn", "12(1/0)"),
    ("JSR d16(PC)", "18(2/2)"), ("RTS", "16(4/0)"), ("JSR abs.L", "20(3/2)"), ("RTS", "16(4/0)"),
    ("PEA (An)", "12(1/2)"), ("ADDQ.L #,An", "8(1/0)"), ("LEA d16(An),An", "8(2/0)"),
    ("MOVEM.L (An)+,regs", "36(9/0)"), ("UNLK An", "12(3/0)"), ("RTS", "16(4/0)"),
]


@pytest.fixture(scope="module")
def sequence_image():
    return toolchain.assemble([("seq.s", SEQUENCE)])


@needs_iss
def test_sequence_costs_what_the_manual_states(sequence_image):
    from smc68k.emulator.iss import target
    entries = [Cost.parse(e) for _, e in SEQUENCE_ENTRIES]
    runs = {}
    for ws in (0, 1, 2):
        board = target.Board(sequence_image, wait_states=ws)
        runs[ws] = board.call("seq", d=[7], stack=[0x00050000], trace=True)
    r0 = runs[0]
    read16 = target.Board(sequence_image).r16
    names = [timing.decode(read16, pc).name for pc, _ in r0.trace]
    assert names == [n for n, _ in SEQUENCE_ENTRIES]
    assert [c for _, c in r0.trace] == [e.clocks for e in entries]
    assert [c for _, c in runs[2].trace] == [e.clocks + 2 * (e.reads + e.writes) for e in entries]
    total = sum(entries, Cost(0, 0, 0))
    assert (r0.cycles, r0.reads, r0.writes) == (total.clocks, total.reads, total.writes)
    assert runs[1].cycles == total.clocks + total.reads + total.writes
    assert r0.musashi_cycles == runs[2].musashi_cycles     # Musashi knows no wait states


@needs_iss
def test_board_wait_states_parameter(sequence_image):
    from smc68k.emulator.iss import target
    for bad in (-1, 16, 1.5, True):
        with pytest.raises(ConfigError, match="wait_states"):
            target.Board(sequence_image, wait_states=bad)


class _MusashiAccesses:
    """Musashi's own bus accesses during calls, in 16-bit words (a long is two)."""

    def __init__(self, board):
        self.board = board
        self.reads = self.writes = 0

    def _on(self, mode, width, addr, value):
        words = 2 if width == 2 else 1
        if mode == "W":
            self.writes += words
        else:
            self.reads += words

    def __enter__(self):
        self.board._activate()
        self.board.mem.set_trace_mode(True)
        self.board.mem.set_trace_func(self._on)
        return self

    def __exit__(self, *exc):
        self.board.mem.set_trace_mode(False)
        self.board.mem.set_trace_func(None)


def _ffp_board(ws=0):
    from smc68k.emulator.iss import target
    from smc68k.tools.checks import verify_ffp
    return target.Board(toolchain.assemble([str(p) for p in verify_ffp.sources()]),
                        wait_states=ws)


def _ffp_cases(n, seed=3):
    from smc68k.tools.checks import verify_ffp
    rng = random.Random(seed)
    for routine in verify_ffp.ROUTINES:
        for _ in range(n):
            a, b = verify_ffp.typical_operands(routine, rng)
            yield verify_ffp.SYMBOLS[routine], [a & 0xFFFFFFFF, b & 0xFFFFFFFF]


@needs_iss
def test_wait_states_are_linear_on_the_ffp_routines():
    boards = {ws: _ffp_board(ws) for ws in (0, 1, 3)}
    for symbol, d in _ffp_cases(15):
        r = {ws: b.call(symbol, d=d) for ws, b in boards.items()}
        assert r[0].reads > 0
        for ws in (1, 3):
            assert r[ws].cycles == r[0].cycles + ws * r[0].bus_cycles, symbol
            assert (r[ws].reads, r[ws].writes, r[ws].d) == (r[0].reads, r[0].writes, r[0].d)


@needs_iss
def test_bus_cycles_against_musashi_accesses_ffp():
    board = _ffp_board()
    for symbol, d in _ffp_cases(15, seed=5):
        with _MusashiAccesses(board) as m:
            r = board.call(symbol, d=d)
        assert r.writes == m.writes, symbol
        assert m.reads <= r.reads, symbol


@needs_lib
def test_lb1sf68_wait_states_and_musashi_accesses():
    from smc68k.emulator import ops
    from smc68k.emulator.calibration import sampling
    from smc68k.emulator.iss import lb1sf68, target
    img = lb1sf68.image()
    b0, b1 = target.Board(img), target.Board(img, wait_states=1)
    for op in (ops.ADD, ops.MUL, ops.DIV, ops.CMP, ops.I2F, ops.F2I):
        a, b = sampling.operands(op, 8, seed=2)
        symbol = {ops.ADD: "__addsf3", ops.MUL: "__mulsf3", ops.DIV: "__divsf3",
                  ops.CMP: "__cmpsf2", ops.I2F: "__floatsisf", ops.F2I: "__fixsfsi"}[op]
        for x, y in zip(a.tolist(), b.tolist()):
            stack = [x & 0xFFFFFFFF, y & 0xFFFFFFFF]
            with _MusashiAccesses(b0) as m:
                r0 = b0.call(symbol, stack=stack)
            assert r0.writes == m.writes and m.reads <= r0.reads, symbol
            r1 = b1.call(symbol, stack=stack)
            assert r1.cycles == r0.cycles + r0.bus_cycles, symbol


@needs_iss
def test_wait_states_tool(capsys):
    from smc68k.tools.checks import wait_states
    from smc68k.tools.cli.entry import main
    assert main(["wait-states", "--samples", "2", "--wait-states", "2"]) == 0
    out = capsys.readouterr().out
    assert "ffp sincos" in out and "mismatches" in out
    rows = wait_states.measure(samples=2, seed=4, wait_states=2)
    for r in rows:
        assert r["mismatches"] == 0
        assert r["mean_ws"] == pytest.approx(r["mean_0"] + 2 * r["bus_mean"], abs=0.11)
    with pytest.raises(SystemExit) as exc:        # argparse's one line
        main(["wait-states", "--wait-states", "16"])
    assert exc.value.code == 2 and "wait-states" in capsys.readouterr().err
