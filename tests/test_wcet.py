"""The static WCET of an image (emulator.wcet, smc68k wcet) against what is known by hand
and what the ISS measures.

Hand figures are the 68000 manual's tables (M68000UM section 8), written out per
instruction as ``n(r/w)``; with k wait states every bus cycle adds k clocks.
"""
from __future__ import annotations

import json

import pytest

from smc68k.emulator import wcet
from smc68k.emulator.iss import toolchain

REASON = toolchain.missing(machine=False, libgcc=False)
needs_toolchain = pytest.mark.skipif(REASON is not None,
                                     reason=f"needs the cross toolchain: {REASON}")
REASON_ISS = toolchain.missing(libgcc=False)
needs_iss = pytest.mark.skipif(REASON_ISS is not None, reason=f"needs the ISS: {REASON_ISS}")
INTERRUPT_ENTRY = 44          # Table 8-14: interrupt 44(5/3), before the handler's first instruction


def _image(tmp_path, text, name="prog"):
    """Assemble ``text`` at 0x1000 into an ELF; return (Binary, its path)."""
    elf = tmp_path / f"{name}.elf"
    src = tmp_path / f"{name}.s"
    src.write_text(text)
    toolchain.assemble([str(src)], elf_out=elf)
    return wcet.read_elf(elf), elf


def _bound(binary, symbol="f", wait_states=0, facts=None):
    return wcet.analyse(binary, binary.symbols[symbol], facts or {}, wait_states).clocks


STRAIGHT = """\
\t.text
\t.globl f
f:\tmoveq #5,d1
\tmove.l d0,d2
\tadd.l d1,d0
\tlsl.l d1,d0
\tclr.b d3
\tmulu d3,d2
\trts
"""
# moveq #5,d1    4(1/0)  Table 8-12 (MOVEQ)
# move.l d0,d2   4(1/0)  Table 8-3, Dn -> Dn
# add.l d1,d0    8(1/0)  Table 8-4: 6(1/0)+ with the footnote's +2 for a register source
# lsl.l d1,d0   18(1/0)  Table 8-7: 8+2n(1/0), n = 5 (D1 = 5 from the MOVEQ)
# clr.b d3       4(1/0)  Table 8-6
# mulu d3,d2    54(1/0)  Table 8-4: 38+2n(1/0), n <= 8 ones (the low byte of D3 is clear)
# rts           16(4/0)  Table 8-12
STRAIGHT_CLOCKS = 4 + 4 + 8 + 18 + 4 + 54 + 16          # 108
STRAIGHT_BUS = 1 + 1 + 1 + 1 + 1 + 1 + 4                # 10 reads

DIAMOND = """\
\t.text
\t.globl f
f:\ttst.l d0
\tbeq.s 1f
\tmoveq #1,d1
\tmove.l d1,d2
\tbra.s 2f
1:\tmoveq #2,d1
2:\trts
"""
# tst.l d0 4(1/0); beq.s taken 10(2/0) / not taken 8(1/0) (Table 8-9); moveq 4(1/0);
# move.l 4(1/0); bra.s 10(2/0); rts 16(4/0).
# fall through: 4 + 8 + 4 + 4 + 10 + 16 = 46; taken: 4 + 10 + 4 + 16 = 34
DIAMOND_CLOCKS = 46

DBRA = """\
\t.text
\t.globl f
f:\tmoveq #4,d0
1:\tnop
\tdbra d0,1b
\trts
"""
# moveq 4(1/0); five passes of nop 4(1/0); DBRA (Table 8-9) 10(2/0) four times while the
# count runs 4 -> 0, then 14(3/0) when it expires; rts 16(4/0)
DBRA_CLOCKS = 4 + 5 * 4 + 4 * 10 + 14 + 16              # 94

CALL = """\
\t.text
\t.globl f
f:\tbsr.s g
\tbsr.w g
\tjsr (g).l
\trts
g:\tmoveq #7,d0
\trts
"""
# g: moveq 4(1/0) + rts 16(4/0) = 20.  f: bsr.s and bsr.w 18(2/2) each (Table 8-12),
# jsr abs.L 20(3/2) (Table 8-10), each followed by g's 20, then rts 16(4/0)
CALL_CLOCKS = (18 + 20) + (18 + 20) + (20 + 20) + 16     # 132

COUNTED = """\
\t.text
\t.globl f
f:\ttst.l d0
1:\tsubq.l #1,d0
\tbne.s 1b{comment}
\trts
"""
# tst.l 4(1/0); ten passes of subq.l #1,Dn 8(1/0) (Table 8-5); bne.s taken 10(2/0) nine
# times, not taken 8(1/0) once; rts 16(4/0)
COUNTED_CLOCKS = 4 + 10 * 8 + 9 * 10 + 8 + 16            # 198


@needs_toolchain
@pytest.mark.parametrize("wait_states", [0, 2, 3])
def test_straight_line_is_its_hand_figure(tmp_path, wait_states):
    binary, _ = _image(tmp_path, STRAIGHT)
    assert _bound(binary, wait_states=wait_states) == (STRAIGHT_CLOCKS
                                                       + wait_states * STRAIGHT_BUS)


@needs_toolchain
def test_diamond_is_its_longer_arm(tmp_path):
    binary, _ = _image(tmp_path, DIAMOND)
    result = wcet.analyse(binary, binary.symbols["f"])
    assert result.clocks == DIAMOND_CLOCKS
    counts = {b["start"]: b["count"] for b in result.functions[result.entry].blocks}
    assert counts[binary.symbols["f"] + 10] == 0            # the taken arm is off the path


@needs_toolchain
def test_counted_dbra_loop_bound_from_its_moveq(tmp_path):
    binary, _ = _image(tmp_path, DBRA)
    result = wcet.analyse(binary, binary.symbols["f"])
    assert result.clocks == DBRA_CLOCKS
    (loop,) = result.functions[result.entry].loops
    assert loop["bound"] == 5 and loop["by"].startswith("DBF D0")   # DBRA is DBF


@needs_toolchain
def test_call_is_the_callers_clocks_plus_the_callees_bound(tmp_path):
    binary, _ = _image(tmp_path, CALL)
    result = wcet.analyse(binary, binary.symbols["f"])
    assert result.clocks == CALL_CLOCKS
    assert result.functions[binary.symbols["g"]].clocks == 20
    heavy = {name: (times, own) for name, times, _, own in result.heaviest}
    assert heavy["g"] == (3, 60) and heavy["f"] == (1, CALL_CLOCKS - 60)


@needs_toolchain
def test_unbounded_loop_is_an_error_naming_its_address(tmp_path, capsys):
    from smc68k.tools.cli.entry import main
    binary, elf = _image(tmp_path, COUNTED.format(comment=""))
    branch = binary.symbols["f"] + 4
    with pytest.raises(wcet.WcetError) as err:
        wcet.analyse(binary, binary.symbols["f"])
    assert f"{branch:#x}" in str(err.value) and " in f:" in str(err.value)
    assert main(["wcet", str(elf), "--entry", "f"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "unbounded loop at " + f"{branch:#x}" in lines[0]


@needs_toolchain
def test_annotated_loop_from_the_source_and_from_a_facts_file(tmp_path, capsys):
    from smc68k.tools.cli.entry import main
    src = COUNTED.format(comment="\t| 10/8  @bound 10")
    binary, elf = _image(tmp_path, src)
    placed, notes = wcet.resolve(wcet.from_sources([tmp_path / "prog.s"]), binary)
    assert not notes and _bound(binary, facts=placed) == COUNTED_CLOCKS
    facts = tmp_path / "loop.facts"
    facts.write_text("# the loop runs ten times\nf+0x4 bound 10\n")
    placed, _ = wcet.resolve(wcet.parse(facts.read_text()), binary)
    assert _bound(binary, facts=placed) == COUNTED_CLOCKS
    bare, bare_elf = _image(tmp_path, COUNTED.format(comment=""), "bare")
    assert main(["wcet", str(bare_elf), "--entry", "f", "--facts", str(facts),
                 "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["wcet_clocks"] == COUNTED_CLOCKS


IRREDUCIBLE = """\
\t.text
\t.globl f
f:\ttst.l d1
\tbeq.s 2f
1:\tsubq.l #1,d0
2:\ttst.l d0
\tbne.s 1b{comment}
\trts
"""
# a cycle entered at both of its blocks; '@bound 3': it goes round at most 3 times per
# entry.  The longest: tst.l 4(1/0), beq.s taken 10(2/0), three rounds of tst.l d0
# 4(1/0) + bne.s taken 10(2/0) + subq.l 8(1/0), then tst.l 4(1/0), bne.s not taken
# 8(1/0), rts 16(4/0)
IRREDUCIBLE_CLOCKS = 4 + 10 + 3 * (4 + 10 + 8) + 4 + 8 + 16      # 108


@needs_toolchain
def test_a_cycle_entered_at_two_blocks_takes_a_fact_on_its_branch(tmp_path):
    binary, _ = _image(tmp_path, IRREDUCIBLE.format(comment=""))
    with pytest.raises(wcet.WcetError, match="entered at more than one block"):
        wcet.analyse(binary, binary.symbols["f"])
    binary, _ = _image(tmp_path, IRREDUCIBLE.format(comment="\t| @bound 3"), "annotated")
    placed, _ = wcet.resolve(wcet.from_sources([tmp_path / "annotated.s"]), binary)
    assert _bound(binary, facts=placed) == IRREDUCIBLE_CLOCKS


@needs_toolchain
def test_a_fact_on_other_code_is_not_applied(tmp_path):
    """A source's annotation lands only where the image holds the listed instruction."""
    binary, _ = _image(tmp_path, DBRA)
    other = tmp_path / "other.s"
    other.write_text(COUNTED.format(comment="\t| @bound 3"))
    placed, notes = wcet.resolve(wcet.from_sources([other]), binary)
    assert not placed and len(notes) == 1 and "other code" in notes[0]


def test_facts_file_errors_name_the_line():
    with pytest.raises(wcet.FactError, match="x.facts:2"):
        wcet.parse("f+4 bound 3\nf+6 bound many\n", "x.facts")
    with pytest.raises(wcet.FactError, match="x.facts:1"):
        wcet.parse("f+4 loops 3\n", "x.facts")


@needs_toolchain
def test_indirect_call_through_a_loaded_address_and_one_that_needs_a_fact(tmp_path):
    # lea d16(PC) 8(2/0) (as makes the LEA PC-relative), jsr (a0) 16(2/2), g's rts 16(4/0),
    # rts 16(4/0): the value analysis knows A0 = g
    text = "\t.text\n\t.globl f\nf:\tlea g,a0\n\tjsr (a0)\n\trts\ng:\trts\n"
    binary, _ = _image(tmp_path, text)
    assert _bound(binary) == 8 + 16 + 16 + 16
    # move.l d0,a0 4(1/0), jsr (a0) 16(2/2), g 16(4/0), rts 16(4/0): A0 is an argument
    text = "\t.text\n\t.globl f, g\nf:\tmove.l d0,a0\n\tjsr (a0)\n\trts\ng:\trts\n"
    binary, _ = _image(tmp_path, text, "arg")
    jsr = binary.symbols["f"] + 2
    with pytest.raises(wcet.WcetError, match=f"indirect jump or call at {jsr:#x}"):
        wcet.analyse(binary, binary.symbols["f"])
    placed, _ = wcet.resolve(wcet.parse("f+2 calls g\n"), binary)
    assert _bound(binary, facts=placed) == 4 + 16 + 16 + 16


# --- the FFP runtime against the ISS and the model -------------------------------------
@pytest.fixture(scope="module")
def ffp_runtime(tmp_path_factory):
    from smc68k.emulator.iss import coverage
    from smc68k.tools.checks import verify_ffp
    elf = tmp_path_factory.mktemp("ffp") / "ffp.elf"
    image = toolchain.assemble([str(p) for p in verify_ffp.sources()],
                               asflags=coverage.KEEP_LABELS, elf_out=elf)
    binary = wcet.read_elf(elf)
    placed, notes = wcet.resolve(wcet.runtime_facts(), binary)
    assert not notes
    return image, binary, placed


@needs_iss
@pytest.mark.parametrize("wait_states", [0, 2])
def test_ffp_bounds_hold_over_verify_ffps_operands_on_the_iss(ffp_runtime, wait_states):
    """Every routine: the bound >= the largest clocks of verify-ffp's typical, uniform and
    directed operands on the ISS (at 2 wait states too)."""
    from smc68k.emulator.iss import target
    from smc68k.tools.checks import verify_ffp
    image, binary, placed = ffp_runtime
    board = target.Board(image, wait_states=wait_states)
    results = verify_ffp.verify(samples=50, seed=3, board=board)
    for routine, symbol in verify_ffp.SYMBOLS.items():
        bound = _bound(binary, symbol, wait_states, placed)
        assert bound >= results[routine]["max_all"], routine


@needs_toolchain
def test_ffp_bounds_are_the_models_worst_paths(ffp_runtime):
    """Derived from the timing tables and the annotations, each routine's bound is the FFP
    model's worst path (emulator/formats/ffp/worst.py), built from its own block constants."""
    from smc68k.emulator.formats import ffp
    from smc68k.tools.checks import verify_ffp
    _, binary, placed = ffp_runtime
    for routine, symbol in verify_ffp.SYMBOLS.items():
        assert _bound(binary, symbol, 0, placed) == ffp.wcet(routine), routine


@needs_iss
def test_ffp_bound_holds_over_searched_operands(ffp_runtime):
    """A seeded search of FFP words on the ISS, for the routines with loops and data-dependent
    clocks, never beats the bound."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    from smc68k.emulator.iss import target
    image, binary, placed = ffp_runtime
    board = target.Board(image)
    routines = ("ffp_add", "ffp_sub", "ffp_div", "ffp_from_int", "ffp_sincos")
    bound = {r: _bound(binary, r, 0, placed) for r in routines}
    # an FFP word: mantissa with its top bit set, sign, exponent; or zero
    ffp_words = st.one_of(st.just(0), st.builds(lambda m, s, e: m << 8 | s << 7 | e,
                                                st.integers(0x800000, 0xFFFFFF),
                                                st.integers(0, 1), st.integers(0, 127)))
    int32 = st.integers(0, 0xFFFFFFFF)

    @settings(max_examples=300, deadline=None, derandomize=True,
              suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(st.sampled_from(routines), ffp_words, ffp_words, int32)
    def check(routine, a, b, i):
        r = board.call(routine, d=[i if routine == "ffp_from_int" else a, b])
        assert r.cycles <= bound[routine]
    check()


# --- the whole EPROM image -------------------------------------------------------------
STEP_OBSERVED_MAX = 68_898        # README: the paper's FFP run, cycles/step max
STEP_MODEL_WCET = 104_516         # README / smc68k budget: the FFP gcc step's static worst case


def _rom_bounds(tmp_path, capsys, arith):
    """(handler's, step's) ``smc68k wcet --format json`` of ``smc68k rom --arith``'s image."""
    from smc68k.tools.cli.entry import main
    assert main(["rom", "--arith", arith, "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    elf = str(tmp_path / "firmware.elf")
    assert main(["wcet", elf, "--format", "json"]) == 0
    handler = json.loads(capsys.readouterr().out)
    assert main(["wcet", elf, "--entry", "step", "--format", "json"]) == 0
    return handler, json.loads(capsys.readouterr().out)


@needs_iss
@pytest.mark.parametrize("arith", ["ffp", "fixed", "ieee32"])
def test_rom_bound_holds_over_the_papers_run(tmp_path, capsys, arith):
    """The image ``smc68k rom`` builds is bounded with no flags: the step's bound is above
    every step of the paper's run on the ISS, the handler's (plus the interrupt's entry)
    above every interrupt's clocks back to the idle loop; for FFP also above the README's
    maximum and within 10 % of the model's static worst case."""
    from dataclasses import replace

    from smc68k.hostsim.config import Config
    from smc68k.hostsim.iss_loop import simulate_iss
    if arith == "ieee32" and REASON_LIBGCC is not None:
        pytest.skip(f"needs libgcc: {REASON_LIBGCC}")
    handler, step = _rom_bounds(tmp_path, capsys, arith)
    cfg = Config()
    cfg = replace(cfg, scenario=replace(cfg.scenario, arith=arith))
    m = simulate_iss(cfg, dac_timing="store").meta["iss"]
    rts = 16                                     # body: the step's entry to its final RTS
    assert step["wcet_clocks"] >= int(m["body"].max()) + rts
    assert handler["wcet_clocks"] + INTERRUPT_ENTRY >= int((m["end"] - m["taken"]).max())
    assert handler["entry"] == "rom_timer_isr"
    if arith == "ffp":
        assert STEP_OBSERVED_MAX <= step["wcet_clocks"] <= 1.10 * STEP_MODEL_WCET


# --- libgcc's lb1sf68 (the ieee32 runtime) ---------------------------------------------
REASON_LIBGCC = toolchain.missing()
needs_libgcc = pytest.mark.skipif(REASON_LIBGCC is not None,
                                  reason=f"needs the ISS and libgcc: {REASON_LIBGCC}")
# a vector table at 0 (every vector a stop), for lb1sf68's TRAP path
VECTORS = ("vectors.s", "\t.text\n\t.globl vectors\nvectors:\n\t.rept 256\n\t.long halt\n"
                        "\t.endr\nhalt:\tstop #0x2700\n\tbra.s halt\n")


@pytest.fixture(scope="module")
def lb1sf68_runtime(tmp_path_factory):
    """(bounds per routine, an ISS board of the same code, the table's routines)."""
    from smc68k.emulator.formats.ieee32 import costs
    from smc68k.emulator.iss import lb1sf68, target
    rewritten, _ = lb1sf68.sources()
    code = [*rewritten, *lb1sf68.our_sources()]
    elf = tmp_path_factory.mktemp("lb1sf68") / "lb1sf68.elf"
    toolchain.assemble([VECTORS, *code], base=0, elf_out=elf)
    binary = wcet.read_elf(elf)
    placed, notes = wcet.resolve(wcet.runtime_facts(), binary)
    assert not notes
    table = json.loads(costs.TABLE_PATH.read_text())["ops"]
    routines = {op: row for op, row in table.items() if row["routine"]}
    bounds = {row["routine"]: _bound(binary, row["routine"], 0, placed)
              for row in routines.values()}
    return bounds, target.Board(toolchain.assemble(code)), routines


@needs_libgcc
def test_lb1sf68_bounds_hold_over_the_searched_worst_pairs_and_subnormals(lb1sf68_runtime):
    """Each routine's bound >= its clocks on calibrate's searched worst pair, on seeded
    random words and on subnormal and cancelling operands (the loops' longest turns)."""
    import random
    bounds, board, routines = lb1sf68_runtime
    rng = random.Random(7)
    special = [0x00000001, 0x80000001, 0x007FFFFF, 0x00400000, 0x3F800000, 0xBF800000,
               0x3F7FFFFF, 0x3F800001, 0x00800000, 0x7F7FFFFF, 0x0C000000, 0x33800000]
    for op, row in routines.items():
        r = row["routine"]
        pairs = [(row["worst_case"]["a"], row["worst_case"]["b"])]
        pairs += [(a, b) for a in special for b in special]
        pairs += [(rng.getrandbits(32), rng.getrandbits(32)) for _ in range(200)]
        pairs += [(rng.getrandbits(23) | (rng.getrandbits(1) << 31), rng.getrandbits(32))
                  for _ in range(100)]
        most = max(board.call(r, stack=[a, b]).cycles for a, b in pairs)
        assert bounds[r] >= most, op
        assert most >= row["worst_case"]["cycles"] - row["wrapper"]["cycles"], op


@pytest.mark.skipif(bool(toolchain.missing(machine=False)),
                    reason=f"needs the m68k toolchain: {toolchain.missing(machine=False)}")
@pytest.mark.parametrize("more", [[], ["--interrupt", "on", "--wait-states", "1"]],
                         ids=["step", "handler at 1 wait state"])
def test_budget_sets_the_image_bound_beside_the_model(more, capsys):
    """``budget --wcet binary``: the bound proved from smc68k rom's image, at least the
    run's observed maximum and within 1 % of the model's static worst case."""
    from smc68k.tools.cli.entry import main as cli
    capsys.readouterr()
    rc = cli(["budget", "--wcet", "binary", "--format", "json"] + more)
    d = json.loads(capsys.readouterr().out)
    proved = d["wcet_binary"]
    assert proved["clocks"] >= d["observed"]["max"]
    assert abs(proved["clocks"] / d["wcet_cycles"] - 1) < 0.01
    assert rc == (0 if proved["fits"] else 1)
    assert proved["wait_states"] == (1 if more else 0)


def test_budget_refuses_the_image_bound_of_a_saved_run(tmp_path, capsys):
    from smc68k.tools.cli.entry import main as cli
    assert cli(["run", "--duration", "0.2", "--out", str(tmp_path)]) in (0, 1)
    capsys.readouterr()
    assert cli(["budget", "--wcet", "binary", "--trace", str(tmp_path / "trace.npz")]) == 2
    assert "--wcet" in capsys.readouterr().err
