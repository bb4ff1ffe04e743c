"""The 68000 instruction forms the fixed-point statements are made of, and how each is measured.

A *form* is one instruction as the statements use it (its operand kinds and,
for a branch, which way it goes).  ``smc68k calibrate`` runs each form on the
instruction-level 68000 (emulator.iss, exact timing model) after a few setup
instructions that put the registers and flags in the state named, and reads
that one instruction's clocks from the trace; the result is the table
``fixed_costs.json`` that :mod:`.costs` reads.  Nothing here is a clock count.

The data-dependent forms are measured at two points and stored as a base and a
rate (:data:`RATES`): ``MULU.W`` per one bit of the source, ``MULS.W`` per bit
change of the source (with a 0 below bit 0), a shift by a register count per bit
of the count.  The calibration checks each rate is the same at every point
between (:data:`RATE_POINTS`), so base + rate · n is the instruction's clocks.

``{L}`` in a form's text or setup is a label just after the measured
instruction and one ``NOP`` (a branch's target; the return address of ``RTS``).
"""
from __future__ import annotations

__all__ = ["FORMS", "DATA_FORMS", "RATES", "RATE_POINTS", "source", "measure", "measure_bus"]

# name -> (setup instructions, the measured instruction)
FORMS = {
    "move.l abs,dn": ("", "move.l in_a,d0"),
    "move.l dn,abs": ("", "move.l d0,in_r"),
    "move.w abs,dn": ("", "move.w in_a,d0"),
    "move.w dn,abs": ("", "move.w d0,in_r"),
    "move.l dn,dn": ("", "move.l d0,d1"),
    "move.w dn,dn": ("", "move.w d0,d1"),
    "move.l #,dn": ("", "move.l #0x12345678,d1"),
    "moveq": ("", "moveq #5,d2"),
    "shift.l dn": ("moveq #0,d2", "lsr.l d2,d0"),          # + rate per bit of the count
    "shift.w dn": ("moveq #0,d2", "lsr.w d2,d0"),
    "shift.l #1": ("", "asl.l #1,d0"),
    "add.l dn,dn": ("", "add.l d1,d0"),
    "sub.l dn,dn": ("", "sub.l d1,d0"),
    "addx.l dn,dn": ("", "addx.l d1,d0"),
    "subx.l dn,dn": ("", "subx.l d1,d0"),
    "negx.l dn": ("", "negx.l d0"),
    "cmp.l dn,dn": ("", "cmp.l d1,d0"),
    "cmp.l abs,dn": ("", "cmp.l in_a,d0"),
    "cmp.l #,dn": ("", "cmp.l #0x10000,d1"),
    "or.l dn,dn": ("", "or.l d1,d0"),
    "and.l dn,dn": ("", "and.l d1,d0"),
    "eor.l dn,dn": ("", "eor.l d1,d0"),
    "eor.b dn,dn": ("", "eor.b d1,d0"),
    "addi.l #,dn": ("", "addi.l #0x1234567,d0"),
    "addq.l": ("", "addq.l #1,d0"),
    "subq.l": ("", "subq.l #1,d0"),
    "tst.l dn": ("", "tst.l d0"),
    "tst.b dn": ("", "tst.b d0"),
    "neg.l dn": ("", "neg.l d0"),
    "not.l dn": ("", "not.l d0"),
    "swap": ("", "swap d0"),
    "ext.l": ("", "ext.l d0"),
    "ext.w": ("", "ext.w d0"),
    "clr.l dn": ("", "clr.l d0"),
    "clr.w dn": ("", "clr.w d0"),
    "scc false": ("moveq #0,d0; tst.l d0", "smi d1"),
    "scc true": ("moveq #-1,d0; tst.l d0", "smi d1"),
    "bcc taken": ("moveq #0,d0; tst.l d0", "bpl.s {L}"),
    "bcc not taken": ("moveq #-1,d0; tst.l d0", "bpl.s {L}"),
    "bra": ("", "bra.s {L}"),
    "bcc.w taken": ("moveq #0,d0; tst.l d0", "bpl.w {L}"),
    "bcc.w not taken": ("moveq #-1,d0; tst.l d0", "bpl.w {L}"),
    "bra.w": ("", "bra.w {L}"),
    "dbra loop": ("moveq #1,d3", "dbra d3,{L}"),
    "dbra exit": ("moveq #0,d3", "dbra d3,{L}"),
    "mulu.w dn,dn": ("moveq #0,d1; moveq #-1,d0", "mulu.w d1,d0"),
    "muls.w dn,dn": ("moveq #0,d1; moveq #-1,d0", "muls.w d1,d0"),
    "move.w (an,dn),dn": ("lea in_tab,a0; moveq #2,d1", "move.w 2(a0,d1.l),d0"),
    "lea abs,an": ("", "lea in_tab,a0"),
    "jsr abs": ("", "jsr fm_far"),           # in another file: absolute long, as compiled code
    "rts": ("pea {L}", "rts"),
    # the native statements (emulator/formats/fixed/native.py)
    "add.w abs,dn": ("", "add.w in_a,d0"),
    "sub.w abs,dn": ("", "sub.w in_a,d0"),
    "add.l abs,dn": ("", "add.l in_a,d0"),
    "sub.l abs,dn": ("", "sub.l in_a,d0"),
    "add.w dn,dn": ("", "add.w d1,d0"),
    "sub.w dn,dn": ("", "sub.w d1,d0"),
    "sub.b dn,dn": ("", "sub.b d1,d0"),
    "neg.w dn": ("", "neg.w d0"),
    "tst.w dn": ("", "tst.w d0"),
    "move.w #,dn": ("", "move.w #0x7fff,d0"),
    "cmp.w #,dn": ("", "cmp.w #0x7fff,d0"),
    "eori.w #,dn": ("", "eori.w #0x8000,d0"),
    "andi.w #,dn": ("", "andi.w #0x3fff,d0"),
    "addi.w #,dn": ("", "addi.w #0x4000,d0"),
    "bchg #,dn": ("", "bchg #31,d0"),
    "btst #,dn": ("", "btst #14,d0"),
    "muls.w abs,dn": ("", "muls.w in_b,d0"),             # + rate per bit change of the word
    "muls.w #,dn": ("", "muls.w #0,d0"),                 # + rate per bit change of the constant
    "mulu.w #,dn": ("", "mulu.w #0,d0"),                 # + rate per one of the constant
    "subi.l #,dn": ("", "subi.l #0x1234567,d0"),
    "subi.w #,dn": ("", "subi.w #0x123,d0"),
    "cmpi.w #,dn": ("", "cmpi.w #0x123,d0"),
    # data-dependent throughout (emulator.formats.clocks68k.divu): measured for its bus cycles
    "divu.w dn,dn": ("moveq #1,d1; moveq #0,d0", "divu.w d1,d0"),
}
# immediate shifts, one form per count (8 + 2n clocks for a long, 6 + 2n for a word)
FORMS.update({f"shift.l #{n}": ("", f"lsr.l #{n},d0") for n in range(2, 9)})
FORMS.update({f"shift.w #{n}": ("", f"lsr.w #{n},d0") for n in range(1, 9)})
#: Forms whose clocks are a rule of the operands, not a constant (their bus cycles are).
DATA_FORMS = frozenset({"divu.w dn,dn"})

# rate name -> (the form it adds to, setup for n units, n): clocks = base + rate * n
RATES = {
    "shift.l per bit": ("shift.l dn", "moveq #{n},d2", 16),
    "shift.w per bit": ("shift.w dn", "moveq #{n},d2", 15),
    "mulu.w per one": ("mulu.w dn,dn", "move.l #{ones},d1; moveq #-1,d0", 16),
    "muls.w per bit change": ("muls.w dn,dn", "move.l #{changes},d1; moveq #-1,d0", 16),
}
#: The counts at which each rate is checked to be linear.
RATE_POINTS = (0, 1, 2, 5, 8, 11, 16)


def _setup_for(rate: str, n: int) -> str:
    _, setup, _ = RATES[rate]
    ones = (1 << n) - 1                      # n ones
    changes = 0                              # n bit changes, counting a 0 below bit 0
    bit = 0
    for i in range(16):
        if i < n:
            bit ^= 1
        changes |= bit << i
    return setup.format(n=n, ones=ones, changes=changes)


def _cases() -> list:
    """``(key, setup, instruction)`` for every form and every rate point."""
    out = [(name, setup, instr) for name, (setup, instr) in FORMS.items()]
    for rate, (form, _, top) in RATES.items():
        instr = FORMS[form][1]
        for n in sorted(set(p for p in RATE_POINTS if p <= top) | {top}):
            out.append((f"{rate}@{n}", _setup_for(rate, n), instr))
    return out


def source() -> str:
    """One routine per case (``fm_<i>``), the measured instruction at ``fm_<i>_at``."""
    lines = ["\t.data", "\t.balign 4", "\t.globl in_a, in_b, in_r, in_tab",
             "in_a:\t.long 0x00012345", "in_b:\t.long 0", "in_r:\t.long 0",
             "in_tab:\t.word 1, 2, 3, 4", "\t.text"]
    for i, (_, setup, instr) in enumerate(_cases()):
        lines += [f"\t.globl fm_{i}, fm_{i}_at", f"fm_{i}:"]
        lines += ["\t" + s.strip().format(L=f"fm_{i}_to") for s in setup.split(";") if s.strip()]
        lines += [f"fm_{i}_at:", "\t" + instr.format(L=f"fm_{i}_to"), "\tnop",
                  f"fm_{i}_to:", "\trts"]
    return "\n".join(lines) + "\n"


def _measured(wait_states: int = 0) -> dict:
    """``{case key: clocks}`` of every case's measured instruction on a board with
    ``wait_states``."""
    from smc68k.emulator.iss import target, toolchain

    far = "\t.text\n\t.globl fm_far\nfm_far:\n\trts\n"
    img = toolchain.assemble([("fixed_forms.s", source()), ("far.s", far)])
    board = target.Board(img, wait_states=wait_states)
    got = {}
    for i, (key, _, _) in enumerate(_cases()):
        at = img.address(f"fm_{i}_at")
        r = board.call(f"fm_{i}", trace=True)
        got[key] = sum(c for pc, c in r.trace if pc == at)
    return got


def measure_bus() -> dict:
    """``{form: bus cycles}`` (the manual's ``r + w``): each form's clocks on a board with
    one wait state less its clocks at none (a wait state adds a clock per bus cycle); the
    rates' per-unit bus cycles must be 0 (internal clocks only)."""
    one, zero = _measured(1), _measured(0)
    out = {name: one[name] - zero[name] for name in FORMS}
    for rate, (form, _, top) in RATES.items():
        extra = (one[f"{rate}@{top}"] - zero[f"{rate}@{top}"]) - out[form]
        if extra:
            raise RuntimeError(f"{rate}: {extra} more bus cycles at {top} units")
    return out


def measure() -> dict:
    """``{form or rate: clocks}`` measured on the instruction-level 68000.

    Raises RuntimeError if a rate is not the same at every point of :data:`RATE_POINTS`.
    """
    got = _measured()
    out = {name: got[name] for name in FORMS}
    for rate, (form, _, top) in RATES.items():
        base = got[f"{rate}@0"]
        if base != out[form]:
            raise RuntimeError(f"{rate}: base {base} != {form} {out[form]}")
        step = (got[f"{rate}@{top}"] - base) / top
        for key, c in got.items():
            if key.startswith(rate + "@"):
                n = int(key.split("@")[1])
                if c != base + step * n:
                    raise RuntimeError(f"{rate}: {c} clocks at {n}, not {base} + {step} * {n}")
        out[rate] = int(step)
    return out
