"""The rest of the results pages' figures, rerun by the commands the pages name.

docs/results.md: the fixed-point rows of "A faster loop where the step fits", its table of
the firmware as written against float64 with the same delay, and the figures of its
sentences; docs/explanation/budget.md's sentences (``smc68k budget``); docs/howto/sweeps.md's
quantization study (its grid points one run each); docs/howto/eprom.md's ``rom --compare``
table, memory map and the C PD image's clocks and size; docs/explanation/formats.md's
``verify-step`` and ``verify-ffp`` figures (the latter about 25 s); docs/tour.md's 8-bit
encoder warning.  Each sentence's figures are read out of the page by the words around
them and compared at the digits the page shows.  Runs are deterministic: a difference is
stale text; rerun the command and copy its figures in.  Every run is in this process (the
kernels compiled once), most a fraction of a second.
"""
import json
import re
from dataclasses import replace

import pytest

import pages
from smc68k.emulator.iss import toolchain
from smc68k.hostsim.config import Config
from smc68k.hostsim.drive import ArmParams, DriveParams, derived, table_agreement
from smc68k.hostsim.simulate import simulate
from smc68k.hostsim.ultimate_bound import s_bound, s_max
from smc68k.emulator.peripherals import BoardConfig
from smc68k.tools.cli.entry import main

FLAT = " ".join(pages.text().split())        # the pages' words, one space apart
CLOCK_HZ = BoardConfig().clock_hz
_RUNS = {}


def _run(argv, capsys) -> dict:
    """``smc68k run ARGV --json``'s summary (each command once per session)."""
    key = tuple(argv)
    if key not in _RUNS:
        capsys.readouterr()
        assert main(["run"] + list(argv) + ["--json"]) in (0, None), argv
        _RUNS[key] = json.loads(capsys.readouterr().out)
    return _RUNS[key]


def _period_s(cell: str) -> str:
    return f"{float(cell.removesuffix(' ms')) / 1e3:g}"


# --- "A faster loop where the step fits": the fixed and fixed16 rows ----------------------
FASTER = [r for r in pages.table_rows(pages.section("### A faster loop where the step fits"))
          if len(r) == 7]
FAST_FIXED = [r for r in FASTER if r[0] in ("fixed", "fixed16")]
AS_WRITTEN = [r for r in pages.table_rows(pages.section("### A faster loop where the step fits"))
              if len(r) == 7 and r[0].endswith(" ms")]


def test_the_faster_loop_tables_are_found():
    assert len(FAST_FIXED) == 9 and len(AS_WRITTEN) == 6


@pytest.mark.parametrize("row", FAST_FIXED, ids=lambda r: f"{r[0]} {r[1]}")
def test_the_faster_loops_fixed_rows(row, capsys):
    arith, period, max_e, rms, chat, cycles_max, overruns = row
    words = ["--word-bits", "16"] if arith == "fixed16" else []
    s = _run(["--factored", "--trajectory-table", "--period", _period_s(period),
              "--arith", "fixed"] + words, capsys)
    assert pages.pairs(max_e, s["max_error_rad"]), (max_e, s["max_error_rad"])
    assert pages.pairs(rms, s["rms_error_rad"]), (rms, s["rms_error_rad"])
    assert pages.pairs(chat, s["chattering_codes"]), (chat, s["chattering_codes"])
    assert pages.same(cycles_max, s["cycles"]["max"]), (cycles_max, s["cycles"]["max"])
    assert pages.same(overruns, s["overruns"]), (overruns, s["overruns"])


@pytest.mark.parametrize("row", AS_WRITTEN, ids=lambda r: r[0])
def test_the_firmware_as_written_against_float64_with_its_delay(row, capsys):
    """``smc68k run --arith fixed --word-bits 16 --period P`` and float64 at that period
    with ``--delay-s`` the fixed run's mean step."""
    period, fixed_e, float_e, cycles_max, overruns, overflows, verdict = row
    f = _run(["--arith", "fixed", "--word-bits", "16", "--period", _period_s(period)], capsys)
    delay = f"{f['cycles']['mean'] / CLOCK_HZ!r}"
    g = _run(["--arith", "float64", "--period", _period_s(period), "--delay-s", delay], capsys)
    assert pages.pairs(fixed_e, f["max_error_rad"]), (fixed_e, f["max_error_rad"])
    assert pages.pairs(float_e, g["max_error_rad"]), (float_e, g["max_error_rad"])
    assert pages.same(cycles_max, f["cycles"]["max"]), (cycles_max, f["cycles"]["max"])
    assert pages.same(overruns, f["overruns"]) and pages.same(overflows, f["overflows"]), (
        overruns, f["overruns"], overflows, f["overflows"])
    assert verdict == (", ".join(f["verdict"]["failed"]) or "ok"), (verdict, f["verdict"])


# --- figures in results sentences ----------------------------------------------------------
def _e(s):
    return s["max_error_rad"]


def _j(key, joint):
    return lambda s: [s[key][joint]]


def _codes(s):
    return s["chattering_codes"]


# (page's words around the figures, a regex on FLAT whose groups are the figures;
#  the run's options; for each group, the values it shows)
SENTENCES = [
    # docs/results.md, ## Results
    (r"\(`smc68k run --arith float64 --delay-of fixed`\) has max errors ([\d.]+, [\d.]+) rad",
     ["--arith", "float64", "--delay-of", "fixed"], [_e]),
    (r"With FFP's delay \(`--delay-of ffp`\) float64 has FFP's errors, ([\d.]+, [\d.]+) rad RMS",
     ["--arith", "float64", "--delay-of", "ffp"], [lambda s: s["rms_error_rad"]]),
    # docs/results.md, ### A faster loop where the step fits
    (r"FFP at 7.5 ms also runs without an overrun \(([\d,]+) cycles at most against 60,000; "
     r"([\d.]+, [\d.]+) rad\)",
     ["--factored", "--trajectory-table", "--period", "0.0075", "--arith", "ffp"],
     [lambda s: [s["cycles"]["max"]], _e]),
    # docs/results.md, ## What reproduces
    (r"`smc68k run --firmware pd --json`: ([\d.]+) and ([\d.]+) V, ([\d.]+) and ([\d.]+) codes",
     ["--firmware", "pd"], [_j("chattering_volts", 0), _j("chattering_volts", 1),
                            _j("chattering_codes", 0), _j("chattering_codes", 1)]),
    (r"`smc68k run`: max \|e\| after the transient ([\d.]+) and ([\d.]+) rad", [],
     [_j("max_error_rad", 0), _j("max_error_rad", 1)]),
    (r"\(joint 1, joint 2\); `--no-load` ([\d.]+, [\d.]+);", ["--no-load"], [_e]),
    (r"in float64 \(`--arith float64`\) ([\d.]+, [\d.]+) and [\d.]+, [\d.]+\.", ["--arith", "float64"],
     [_e]),
    (r"in float64 \(`--arith float64`\) [\d.]+, [\d.]+ and ([\d.]+, [\d.]+)\.",
     ["--arith", "float64", "--no-load"], [_e]),
    (r"no better than the PD baseline's ([\d.]+, [\d.]+) \(`--firmware pd`\)", ["--firmware", "pd"],
     [_e]),
    (r"`--model-h2-scale 1.05`: joint 2 ([\d.]+) rad", ["--model-h2-scale", "1.05"],
     [_j("max_error_rad", 1)]),
    (r"joint 2 [\d.]+ rad; `1.1`: ([\d.]+) rad", ["--model-h2-scale", "1.1"],
     [_j("max_error_rad", 1)]),
    (r"`1.1`: [\d.]+ rad; `0.95`: ([\d.]+)\.", ["--model-h2-scale", "0.95"],
     [_j("max_error_rad", 1)]),
    (r"FFP moves joint 1's D/A by ([\d.]+) codes \(([\d.]+) V\) a sample at 15 ms", [],
     [_j("chattering_codes", 0), _j("chattering_volts", 0)]),
    (r"a sample at 15 ms; float64 ([\d.]+) codes", ["--arith", "float64"],
     [_j("chattering_codes", 0)]),
    (r"do not filter it \(`--electrics`: ([\d.]+) codes", ["--electrics"],
     [_j("chattering_codes", 0)]),
    (r"\(FFP `--delta 1`: ([\d.]+) and ([\d.]+) codes, ([\d.]+) V; with `--electrics` ([\d.]+) "
     r"codes\)", ["--delta", "1"], [_j("chattering_codes", 0), _j("chattering_codes", 1),
                                    _j("chattering_volts", 0), None]),
    (r"with `--electrics` ([\d.]+) codes\) and from δ = 1.5", ["--delta", "1", "--electrics"],
     [_j("chattering_codes", 0)]),
    (r"\(`--delta 1.5 --no-load`: ([\d.]+) codes;", ["--delta", "1.5", "--no-load"],
     [_j("chattering_codes", 0)]),
    (r"`--delta 1 --no-load` still ([\d.]+)\)", ["--delta", "1", "--no-load"],
     [_j("chattering_codes", 0)]),
    (r"The price is joint 2's error: `--delta 1` ([\d.]+, [\d.]+) rad", ["--delta", "1"], [_e]),
    (r"rad, `--delta 2` ([\d.]+, [\d.]+); and with Table IV", ["--delta", "2"], [_e]),
    # docs/howto/sweeps.md, ## Quantization study (its runs are `smc68k run` at the point)
    (r"\(([\d.]+, [\d.]+) at 2,000\)", [], [_e]),
    (r"float64 goes from ([\d.]+, [\d.]+) rad at 5 ms", ["--arith", "float64", "--period", "0.005"],
     [_e]),
    (r"rad at 5 ms to ([\d.]+, [\d.]+) at 15 ms", ["--arith", "float64"], [_e]),
    (r"at 15 ms and ([\d.]+, [\d.]+) at 30 ms", ["--arith", "float64", "--period", "0.03"], [_e]),
    (r"overruns every sample at 5 ms \(([\d,]+) of ([\d,]+); errors of ([\d.]+) and ([\d.]+) rad\)",
     ["--period", "0.005"], [lambda s: [s["overruns"]], lambda s: [s["steps"]],
                             _j("max_error_rad", 0), _j("max_error_rad", 1)]),
    (r"tracks at 10 ms \(([\d.]+, [\d.]+) rad\)", ["--period", "0.01"], [_e]),
    (r"as float64 does \(([\d.]+, [\d.]+) and [\d.]+, [\d.]+ rad at the paper's point",
     ["--arith", "fixed"], [_e, lambda s: [s["overflows"]]]),
    (r"as float64 does \([\d.]+, [\d.]+ and ([\d.]+, [\d.]+) rad at the paper's point, (\d+) "
     r"overflows", ["--arith", "fixed", "--word-bits", "16"], [_e, lambda s: [s["overflows"]]]),
    (r"at 5 ms ([\d.]+, [\d.]+) and [\d.]+, [\d.]+, where FFP overruns",
     ["--arith", "fixed", "--period", "0.005"], [_e]),
    (r"at 5 ms [\d.]+, [\d.]+ and ([\d.]+, [\d.]+), where FFP overruns",
     ["--arith", "fixed", "--word-bits", "16", "--period", "0.005"], [_e]),
    (r"it overruns every sample \(([\d,]+) of ([\d,]+)\)\. ieee32",
     ["--arith", "fixed", "--period", "0.0025"], [lambda s: [s["overruns"]], lambda s: [s["steps"]]]),
    (r"it overruns every sample \(([\d,]+) of ([\d,]+)\)\. ieee32",
     ["--arith", "fixed", "--word-bits", "16", "--period", "0.0025"],
     [lambda s: [s["overruns"]], lambda s: [s["steps"]]]),
    (r"is not controlled \(([\d.]+, [\d.]+) rad at 15 ms;", ["--arith", "ieee32"], [_e]),
    (r"rad at 15 ms; ([\d.]+, [\d.]+) at 30 ms\)", ["--arith", "ieee32", "--period", "0.03"], [_e]),
]


@pytest.mark.parametrize("pattern, argv, getters", SENTENCES,
                         ids=[f"{i}: run {' '.join(a)}" for i, (_, a, _) in enumerate(SENTENCES)])
def test_a_sentences_figures_are_what_the_run_gives(pattern, argv, getters, capsys):
    said = re.search(pattern, FLAT)
    assert said, f"the sentence is no longer on the page: {pattern}"
    if "ieee32" in argv and toolchain.missing(machine=False):
        pytest.skip(f"ieee32 runs libgcc's code: {toolchain.missing(machine=False)}")
    s = _run(argv, capsys)
    for shown, get in zip(said.groups(), getters):
        if get is not None:
            assert pages.pairs(shown, get(s)), (shown, get(s))


def test_the_plants_own_h2_lowered():
    """``simulate(replace(Config(), arm=replace(ArmParams(), h2=(3.15, 2.736))))``: joint 2's
    max |e| the results page gives."""
    said = re.search(r"h2=\(3.15, 2.736\)\)\)\)`, ([\d.]+) rad", FLAT)
    assert said
    s = simulate(replace(Config(), arm=replace(ArmParams(), h2=(3.15, 2.736)))).summary()
    assert pages.same(said.group(1), s["max_error_rad"][1]), (said.group(1), s["max_error_rad"])


def test_the_drives_constants():
    """The amplifier gain and resistance of ``derived`` and the ratios of
    ``table_agreement``, as the results page's world section gives them."""
    d = derived(ArmParams(), DriveParams(), 60)
    said = re.search(r"Kb N / h2 \(([\d.]+) and ([\d.]+) V per D/A volt\), the armature "
                     r"resistance Kt Kb N² h3 / h2 \(([\d.]+) and ([\d.]+) Ω", FLAT)
    assert said
    assert pages.pairs(", ".join(said.groups()), list(d["gain"]) + list(d["R"])), d
    t = table_agreement()
    said = re.search(r"h1/h2 is ([\d.]+) and ([\d.]+) of Table II's 15 ms, the reflected armature "
                     r"inertia h1/h3 ([\d.]+) and ([\d.]+) times Jm N², the back-EMF damping "
                     r"h2/h3 ([\d.]+) and ([\d.]+) times", FLAT)
    assert said
    assert pages.pairs(", ".join(said.groups()), t["mechanical_time_constant"]
                       + t["reflected_inertia"] + t["damping"]), t


def test_theorem_4_3s_bound_and_the_measured_s():
    """The bound at the paper's point with and without the load, and max ‖s‖ after the
    transient in FFP and float64 (and FFP at δ = 1 against its bound)."""
    said = re.search(r"gives ([\d.]+) rad/s at the paper's point \(([\d.]+) without the load\)\. "
                     r"The measured max ‖s‖ after the transient \(the law's s probes\) is "
                     r"([\d.]+) in FFP and ([\d.]+) in float64 at 15 ms with the load, ([\d.]+) "
                     r"and ([\d.]+) times the bound", FLAT)
    assert said
    cfg = Config()
    bound = s_bound(cfg.arm.with_payload(2.0), cfg.firmware)
    unloaded = s_bound(cfg.arm.with_payload(0.0), cfg.firmware)
    ffp, f64 = s_max(simulate(arith="ffp")), s_max(simulate(arith="float64"))
    assert pages.pairs(", ".join(said.groups()),
                       [bound, unloaded, ffp, f64, ffp / bound, f64 / bound])
    said = re.search(r"\(FFP δ = 1: ([\d.]+) against ([\d.]+)\)", FLAT)
    assert said
    wide = replace(cfg.firmware, delta=(1.0, 1.0, 1.0))
    got = [s_max(simulate(replace(cfg, firmware=wide))),
           s_bound(cfg.arm.with_payload(2.0), wide)]
    assert pages.pairs(", ".join(said.groups()), got), got


def test_the_8_bit_encoder_port_warning(capsys):
    """docs/tour.md: ``smc68k run --encoder-bits 8`` warns with the path's counts a sample
    and the port's wrap-safe motion."""
    said = re.search(r"`smc68k run --encoder-bits 8` warns that the desired path moves up to "
                     r"([\d,]+) counts a sample, past the 8-bit port's wrap-safe (\d[\d,]*\d)", FLAT)
    assert said
    capsys.readouterr()
    main(["run", "--encoder-bits", "8", "--duration", "0.1", "--json"])
    warned = re.search(r"moves up to ([\d,]+) counts a sample, near the 8-bit port's "
                       r"wrap-safe ([\d,]+)", capsys.readouterr().err)
    assert warned and warned.groups() == said.groups(), (warned, said.groups())


# --- docs/explanation/budget.md and the results pages: figures from ``smc68k budget`` -------
def _budget(argv, capsys) -> dict:
    key = ("budget",) + tuple(argv)
    if key not in _RUNS:
        capsys.readouterr()
        main(["budget"] + list(argv) + ["--format", "json"])
        _RUNS[key] = json.loads(capsys.readouterr().out)
    return _RUNS[key]


def _share(block):
    return lambda b: [100 * next(x["wcet_cycles"] for x in b["blocks"] if x["name"] == block)
                      / b["wcet_cycles"]]


BUDGET_SENTENCES = [
    (r"add 999 cycles a step at worst, 635 on average".replace("999", r"([\d,]+)")
     .replace("635", r"([\d,]+)") + r" \(`smc68k budget --interrupt on --logging 6`",
     ["--interrupt", "on", "--logging", "6"],
     [lambda b: [b["overheads"]["worst"]], lambda b: [b["overheads"]["mean"]]]),
    (r"the handler alone ([\d,]+) / ([\d,]+):", ["--interrupt", "on"],
     [lambda b: [b["overheads"]["worst"]], lambda b: [b["overheads"]["mean"]]]),
    (r"at worst (\d+) clocks' wait for the idle loop; `smc68k budget --interrupt on`\)",
     ["--interrupt", "on"], [lambda b: [b["overheads"]["idle_wait"]]]),
    (r"\(`smc68k budget --arith ffp`\): the trajectory (\d+) %, the runtime's sin/cos (\d+) %, "
     r"the regressor (\d+) %", ["--arith", "ffp"],
     [_share("trajectory"), _share("runtime"), _share("regressor")]),
    (r"\(budget: worst case ([\d,]+) cycles in FFP, (\d+) % of the period\)", ["--firmware", "pd"],
     [lambda b: [b["wcet_cycles"]], lambda b: [100 * b["utilization"]]]),
    (r"FFP, whose step takes ([\d.]+) ms \(`smc68k budget`\)", [],
     [lambda b: [1e3 * b["observed"]["mean"] / b["clock_hz"]]]),
    (r"\(its static worst case in `smc68k budget`, ([\d,]+) cycles, does not fit", [],
     [lambda b: [b["wcet_cycles"]]]),
]


def _wcet(b):
    return [b["wcet_cycles"]]


def _pct(b):
    return [100 * b["utilization"]]


def _obs_max(b):
    return [b["observed"]["max"]]


def _obs_pct(b):
    return [100 * b["observed"]["max"] / b["budget_cycles"]]


def _mhz(b):
    return [b["wcet_cycles"] / b["period_s"] / 1e6]


PASCAL, WAIT, BOARD = ["--code", "pascal"], ["--wait-states", "1"], \
    ["--wait-states", "1", "--interrupt", "on", "--logging", "6"]
FACTORED = ["--factored", "--trajectory-table"]
BUDGET_SENTENCES += [
    # docs/explanation/budget.md, "In plain words"
    (r"15 ms at 8 MHz in the worst case\*\*: ([\d,]+) cycles, ([\d.]+) % of the period \(it fits "
     r"from ([\d.]+) MHz up\); every observed step does fit \(([\d,]+) cycles at most, (\d+) %\)",
     PASCAL, [_wcet, _pct, _mhz, _obs_max, _obs_pct]),
    (r"With one wait state it needs ([\d.]+) MHz by its worst case, and its observed steps, "
     r"([\d,]+) at most \((\d+) %\)", PASCAL + WAIT, [_mhz, _obs_max, _obs_pct]),
    (r"it fits with zero-wait-state memory \(([\d,]+) cycles, ([\d.]+) %\)", [], [_wcet, _pct]),
    (r"with one wait state its worst case, ([\d,]+) cycles, misses by ([\d.]+) % \(observed at "
     r"most ([\d,]+), (\d+) %\)", WAIT,
     [_wcet, lambda b: [100 * b["utilization"] - 100], _obs_max, _obs_pct]),
    (r"at worst ([\d,]+) cycles \(([\d.]+) %\) with one wait state, the interrupt and the "
     r"logging;", PASCAL + FACTORED + BOARD, [_wcet, _pct]),
    (r"the logging; ([\d,]+) \(([\d.]+) %\) without them", PASCAL + FACTORED, [_wcet, _pct]),
    (r"the equations as written take ([\d,]+) cycles in 16-bit words \(([\d.]+) % of the period, "
     r"([\d.]+) ms\)", ["--arith", "fixed", "--word-bits", "16"],
     [_wcet, _pct, lambda b: [1e3 * b["wcet_cycles"] / b["clock_hz"]]]),
    (r"ms\), ([\d,]+) with the default mixed words", ["--arith", "fixed"], [_wcet]),
    (r"with the default mixed words, ([\d,]+) in 32-bit words", ["--arith", "fixed", "--word-bits",
                                                                   "32"], [_wcet]),
    (r"at most ([\d,]+) \(([\d.]+) %\) with the default words, one wait state",
     ["--arith", "fixed"] + PASCAL + BOARD, [_wcet, _pct]),
    (r"factored, ([\d,]+) to [\d,]+\. So it would", ["--arith", "fixed", "--word-bits", "16"]
     + FACTORED, [_wcet]),
    (r"factored, [\d,]+ to ([\d,]+)\. So it would", ["--arith", "fixed", "--word-bits", "32"]
     + FACTORED + PASCAL + BOARD, [_wcet]),
    (r"misses the period in the static worst case by ([\d.]+) %", PASCAL,
     [lambda b: [100 * b["utilization"] - 100]]),
    (r"only the factored gcc step fits by its worst case \(([\d,]+) cycles; ([\d,]+) with one wait "
     r"state, the interrupt and the logging\)", FACTORED,
     [_wcet, None]),
    (r"only the factored gcc step fits by its worst case \(([\d,]+) cycles; ([\d,]+) with one wait "
     r"state, the interrupt and the logging\)", FACTORED + BOARD, [None, _wcet]),
    # docs/results.md, "A faster loop where the step fits"
    (r"static worst case of this firmware is ([\d,]+) cycles in FFP", FACTORED, [_wcet]),
    (r"cycles in FFP, ([\d,]+) in fixed point", ["--arith", "fixed"] + FACTORED, [_wcet]),
    (r"in fixed point and ([\d,]+) in 16-bit fixed point",
     ["--arith", "fixed", "--word-bits", "16"] + FACTORED, [_wcet]),
    (r"static worst case ([\d,]+) cycles, ([\d.]+) ms\), against float64",
     ["--arith", "fixed", "--word-bits", "16"],
     [_wcet, lambda b: [1e3 * b["wcet_cycles"] / b["clock_hz"]]]),
    # docs/results.md, "What reproduces"
    (r"does not even fit 15 ms in its worst case \(([\d,]+) cycles, ([\d.]+) %\), though every "
     r"observed step does \(([\d,]+) at most\)", PASCAL, [_wcet, _pct, _obs_max]),
]


@pytest.mark.parametrize("pattern, argv, getters", BUDGET_SENTENCES,
                         ids=[f"{i}: budget {' '.join(a)}"
                              for i, (_, a, _) in enumerate(BUDGET_SENTENCES)])
def test_a_sentences_figures_are_what_the_budget_gives(pattern, argv, getters, capsys):
    said = re.search(pattern, FLAT)
    assert said, f"the sentence is no longer on the page: {pattern}"
    b = _budget(argv, capsys)
    for shown, get in zip(said.groups(), getters):
        if get is not None:
            assert pages.pairs(shown, get(b)), (shown, get(b))


def test_the_speed_from_ticks_firmware_on_ieee32(capsys):
    said = re.search(r"\(`--speed-from-ticks`\) stays stable at that 60 ms rate but tracks badly "
                     r"\(([\d.]+) and ([\d.]+) rad\)", FLAT)
    assert said
    if toolchain.missing(machine=False):
        pytest.skip(f"ieee32 runs libgcc's code: {toolchain.missing(machine=False)}")
    s = _run(["--arith", "ieee32", "--speed-from-ticks"], capsys)
    assert pages.pairs(", ".join(said.groups()), s["max_error_rad"]), s["max_error_rad"]


# --- docs/howto/eprom.md: ``smc68k rom --out DIR --compare`` --------------------------------
needs_iss = pytest.mark.skipif(toolchain.missing() is not None, reason=str(toolchain.missing()))


def _compare(argv, tmp_path_factory, capsys) -> dict:
    key = ("rom",) + tuple(argv)
    if key not in _RUNS:
        out = tmp_path_factory.mktemp("rom")
        capsys.readouterr()
        assert main(["rom", "--out", str(out), "--compare", "--format", "json"] + argv) == 0
        _RUNS[key] = json.loads(capsys.readouterr().out)["compare"]
    return _RUNS[key]


def _clocks(c):
    (a, b), (d, e) = c["store_minus_body_clocks"]
    return f"{a}..{b} / {d}..{e}"


COMPARE = pages.table_rows(pages.section("## The EPROM image, in the loop"))[-2:]


def test_the_compare_table_is_found():
    assert [r[0].split()[0] for r in COMPARE] == ["`--dac-timing", "`--dac-timing"]
    assert "0 of 534 codes, 0 of 267 cycles" in COMPARE[0][2]


@needs_iss
@pytest.mark.parametrize("payload", [[], ["--payload", "0"]], ids=["2 kg", "0 kg"])
def test_the_image_on_the_iss_against_the_emulator(payload, tmp_path_factory, capsys):
    """Both rows of the table: identical traces, 0 code and 0 cycle mismatches over the
    267 samples, and the D/A stores' clocks after the step's cycles."""
    c = _compare(payload, tmp_path_factory, capsys)
    codes, cycles = map(int, re.search(r"0 of (\d+) codes, 0 of (\d+) cycles",
                                       COMPARE[0][2]).groups())
    for law in ("step-end", "store"):
        r = c[law]
        assert r["identical"] and r["code_mismatches"] == 0 and r["cycle_mismatches"] == 0, r
        assert r["samples"] == [cycles, cycles] and codes == 2 * cycles, r
    assert COMPARE[1][3] == _clocks(c["store"]) + " clocks", (COMPARE[1][3], _clocks(c["store"]))
    said = re.search(r"store lands: (\d+)–(\d+) clocks after t_k \+ cycles / f_clk \(.*?\) for "
                     r"D/A1, (\d+) more for D/A2", FLAT)
    (a, b), (d, _) = c["store"]["store_minus_body_clocks"]
    assert said and said.groups() == (str(a), str(b), str(d - a)), said


@needs_iss
def test_the_pascal_profiles_handler_clocks(tmp_path_factory, capsys):
    said = re.search(r"With `--code pascal` the handler keeps and sets A5 as well: "
                     r"(\d+\.\.\d+ / \d+\.\.\d+) clocks, both runs identical", FLAT)
    assert said
    c = _compare(["--code", "pascal"], tmp_path_factory, capsys)
    assert c["store"]["identical"] and c["step-end"]["identical"], c
    assert said.group(1) == _clocks(c["store"]), (said.group(1), _clocks(c["store"]))


@pytest.mark.skipif(toolchain.missing(libgcc=True) is not None,
                    reason=str(toolchain.missing(libgcc=True)))
def test_ieee32_on_the_iss_against_the_emulator(tmp_path_factory, capsys):
    said = re.search(r"0 of (\d+) codes and 0 of (\d+) cycles differ under the emulator's law; "
                     r".*? (\d+) samples in 4 s on both engines against (\d+) without the "
                     r"interrupt", FLAT)
    assert said
    codes, cycles, isr, plain = map(int, said.groups())
    c = _compare(["--arith", "ieee32"], tmp_path_factory, capsys)
    assert c["step-end"]["identical"] and c["store"]["identical"], c
    assert c["step-end"]["samples"] == [cycles, cycles] == [plain, plain] and codes == 2 * cycles
    assert c["store"]["samples"] == [isr, isr], c["store"]


def test_the_interrupts_shift_grows_into_another_trajectory():
    """``smc68k run`` against ``smc68k run --interrupt on``: how many of the D/A codes
    differ, and from which sample on."""
    said = re.search(r"(\d+) of (\d+) codes differ from sample (\d+) on \(`smc68k run` against "
                     r"`smc68k run --interrupt on`\)", FLAT)
    assert said
    plain = simulate()
    isr = simulate(replace(Config(), board=replace(Config().board, interrupt=True)))
    differ = plain.codes != isr.codes
    first = int(differ.any(axis=1).argmax())
    assert said.groups() == (str(int(differ.sum())), str(differ.size), str(first)), (
        int(differ.sum()), differ.size, first)


# --- docs/explanation/formats.md: ``smc68k verify-step --samples 267`` ---------------------
def _verify(argv, capsys) -> dict:
    key = ("verify-step",) + tuple(argv)
    if key not in _RUNS:
        capsys.readouterr()
        main(["verify-step", "--samples", "267", "--format", "json"] + list(argv))
        _RUNS[key] = json.loads(capsys.readouterr().out)
    return _RUNS[key]


VERIFY = [
    (r"`smc68k verify-step --arith fixed --samples 267`: (\d+) mismatches in ([\d,]+) D/A codes, "
     r"([\d,]+) real and ([\d,]+) integer slot words, and the executor's cycles equal the "
     r"68000's in every operation of every step \(([\d,]+) per step on average\)",
     ["--arith", "fixed"]),
    (r"FFP gives (\d+) mismatches in ([\d,]+) D/A codes, ([\d,]+) real and ([\d,]+) integer slot "
     r"words, and the executor's cycles equal the 68000's in every operation of every step "
     r"\(([\d,]+) per step on average; Musashi's own count is ([\d.]+) % lower\)", []),
]


@needs_iss
@pytest.mark.parametrize("pattern, argv", VERIFY, ids=["fixed", "ffp"])
def test_the_step_on_the_68000_against_the_executor(pattern, argv, capsys):
    said = re.search(pattern, FLAT)
    assert said, f"the sentence is no longer on the page: {pattern}"
    v = _verify(argv, capsys)
    c, n = v["cycles"], v["samples"]
    assert v["op_cycle_mismatches"] == 0 and c["steps_executor_equals_iss"] == n, v
    got = [v["code_mismatches"] + v["real_word_mismatches"] + v["int_word_mismatches"], 2 * n,
           v["real_slots"] * n, v["int_slots"] * n, c["executor_total"] / n,
           100 * (1 - c["musashi_over_exact"])]
    for shown, value in zip(said.groups(), got):
        assert pages.same(shown, value), (shown, value, got)


# --- docs/results.md: figures the sentences derive from the runs --------------------------
def test_the_ratios_the_results_sentences_give(capsys):
    """"at 3 ms 1.13 and 0.96 times" (fixed16 as written over float64 with its delay), FFP's
    "22 % on joint 1" (factored, 15 against 8.5 ms), "92 % of it" (the 16-bit worst case of
    a 3-ms period) and the PD baseline's "40 % fewer cycles" than the law in FFP."""
    said = re.search(r"\(at 3 ms ([\d.]+) and ([\d.]+) times\)", FLAT)
    f = _run(["--arith", "fixed", "--word-bits", "16", "--period", "0.003"], capsys)
    g = _run(["--arith", "float64", "--period", "0.003", "--delay-s",
              f"{f['cycles']['mean'] / CLOCK_HZ!r}"], capsys)
    assert said and pages.pairs(", ".join(said.groups()),
                                [a / b for a, b in zip(f["max_error_rad"], g["max_error_rad"])])
    said = re.search(r"FFP's, from 15 to 8.5 ms, by (\d+) % on joint 1", FLAT)
    fast = [_run(["--factored", "--trajectory-table", "--period", p, "--arith", "ffp"], capsys)
            for p in ("0.015", "0.0085")]
    cut = 100 * (1 - fast[1]["max_error_rad"][0] / fast[0]["max_error_rad"][0])
    assert said and pages.same(said.group(1), cut), (said, cut)
    said = re.search(r"static worst case fits, (\d+) % of it\)", FLAT)
    b = _budget(["--arith", "fixed", "--word-bits", "16", "--period", "0.003"], capsys)
    assert said and pages.same(said.group(1), 100 * b["utilization"]), (said, b["utilization"])
    said = re.search(r"its step costs (\d+) % fewer cycles", FLAT)
    pd, smc = _run(["--firmware", "pd"], capsys), _run([], capsys)
    fewer = 100 * (1 - pd["cycles"]["mean"] / smc["cycles"]["mean"])
    assert said and pages.same(said.group(1), fewer), (said, fewer)


def test_without_the_computation_delay_ffp_writes_float64s_codes():
    """``smc68k compare --clock-hz 1e12``: with the load FFP's codes are float64's in every
    sample; without it the first that differs."""
    said = re.search(r"writes exactly float64's D/A codes in all (\d+) samples and has its "
                     r"tracking errors; without the load the codes are identical for (\d+) "
                     r"samples", FLAT)
    assert said
    cfg = replace(Config(), board=replace(Config().board, clock_hz=1e12))
    loaded = simulate(cfg, arith="ffp").codes != simulate(cfg, arith="float64").codes
    unloaded = (simulate(cfg, arith="ffp", payload_kg=0.0).codes
                != simulate(cfg, arith="float64", payload_kg=0.0).codes).any(axis=1)
    assert not loaded.any() and int(said.group(1)) == len(loaded)
    assert unloaded.any() and int(said.group(2)) == int(unloaded.argmax())


# --- docs/howto/eprom.md: the C PD image (tests/test_image.py holds the max |e| column) ------
IMAGE_ROWS = [r for r in pages.table_rows(pages.section(
    "## Your own image on the board: C firmware, `smc68k bsp` and `run --image`"))
    if r[0].startswith("`smc68k run --image")]
needs_cc = pytest.mark.skipif(toolchain.missing(libgcc=True, cc=True) is not None,
                              reason=str(toolchain.missing(libgcc=True, cc=True)))


@pytest.fixture(scope="module")
def pd_elf(tmp_path_factory):
    """``smc68k bsp --build firmware/c/pd.c --out DIR``'s ELF."""
    out = tmp_path_factory.mktemp("pd")
    assert main(["bsp", "--build", str(pages.ROOT / "firmware" / "c" / "pd.c"),
                 "--out", str(out)]) == 0
    return out / "pd.elf"


@needs_cc
def test_the_pd_images_handler_clocks_and_size(pd_elf, capsys):
    assert len(IMAGE_ROWS) == 2
    runs = []
    for row in IMAGE_ROWS:
        argv = row[0].strip("`").split()[2:]
        argv[argv.index("build/pd/pd.elf")] = str(pd_elf)
        capsys.readouterr()
        main(["run"] + argv + ["--json"])
        s = json.loads(capsys.readouterr().out)
        runs.append(s)
        assert row[2] == ("ok" if s["verdict"]["ok"] else ", ".join(s["verdict"]["failed"])), row
        lo, hi = row[3].split("..")
        assert pages.same(lo, s["cycles"]["min"]) and pages.same(hi, s["cycles"]["max"]), (
            row[3], s["cycles"])
    said = re.search(r"build/pd/pd.s28: ([\d,]+) bytes of EPROM", FLAT)
    assert said and pages.same(said.group(1), runs[0]["engine"]["image"]["bytes"]), said
    said = re.search(r"the whole handler takes ([\d,]+) clocks a sample on average, a seventh of "
                     r"the traced PD's step in FFP \(([\d,]+)\)", FLAT)
    pd = _run(["--firmware", "pd"], capsys)
    assert said and pages.pairs(", ".join(said.groups()),
                                [runs[0]["cycles"]["mean"], pd["cycles"]["mean"]]), said
    said = re.search(r"Within (\d+) % of the traced PD law in float64", FLAT)
    traced = [_run(["--firmware", "pd", "--arith", "float64"] + p, capsys)["max_error_rad"]
              for p in ([], ["--no-load"])]
    worst = max(abs(a / b - 1) for s, t in zip(runs, traced)
                for a, b in zip(s["max_error_rad"], t))
    assert said and worst <= int(said.group(1)) / 100, (said, worst)


# --- docs/howto/sweeps.md: the quantization study's one-factor ranges, with the load ---------
def _span(shown: str, values) -> bool:
    lo, hi = shown.split("-")
    return pages.same(lo, min(values)) and pages.same(hi, max(values))


R = r"([\d.]+-[\d.]+)"
COUNTS = ["500", "1000", "2000", "4000", "8000", "16000"]
RANGES = [
    (rf"in FFP max \|e\| stays within {R} and {R} rad from 500 to 16,000 counts per turn",
     [["--counts-per-turn", n] for n in COUNTS], [_j("max_error_rad", 0), _j("max_error_rad", 1)]),
    (rf"at 2,000\), and chattering at {R} V;",
     [["--counts-per-turn", n] for n in COUNTS], [_j("chattering_volts", 0)]),
    (rf"float64 likewise \({R}, {R} rad\)",
     [["--arith", "float64", "--counts-per-turn", n] for n in COUNTS],
     [_j("max_error_rad", 0), _j("max_error_rad", 1)]),
    (rf"Nor does the D/A width, 8 to 16 bits: FFP {R}, {R} rad, {R} V per sample",
     [["--dac-bits", n] for n in ("8", "10", "12", "14", "16")],
     [_j("max_error_rad", 0), _j("max_error_rad", 1), _j("chattering_volts", 0)]),
]


@pytest.mark.parametrize("pattern, runs, getters", RANGES, ids=["ffp counts", "ffp chattering",
                                                                "float64 counts", "ffp dac"])
def test_the_quantization_studys_ranges(pattern, runs, getters, capsys):
    """The study's grid points (tools/studies/quantization.toml) one run each: the range of
    each figure over the factor's values."""
    said = re.search(pattern, FLAT)
    assert said, f"the sentence is no longer on the page: {pattern}"
    summaries = [_run(argv, capsys) for argv in runs]
    for shown, get in zip(said.groups(), getters):
        values = [get(s)[0] for s in summaries]
        assert _span(shown, values), (shown, values)


# --- docs/explanation/formats.md: ``smc68k verify-ffp --samples 30000`` (about 25 s) --------
@needs_iss
def test_the_ffp_routines_on_the_68000(capsys):
    """0 mismatches, every routine's instructions reached, and each routine's mean cycles
    against Motorola's documented average, as the formats page gives them."""
    said = re.search(r"\(`smc68k verify-ffp --samples (\d+)`: 0 result, flag, register or cycle "
                     r"mismatches on the instruction-level 68000, and (\d+) % instruction coverage "
                     r"of every routine", FLAT)
    means = re.search(r"Routine means against Motorola's documented averages: add ([\d,]+) vs "
                      r"([\d,]+) cycles, mul ([\d,]+) vs ([\d,]+), div ([\d,]+) vs ([\d,]+), sin\+cos "
                      r"([\d,]+) vs ([\d,]+), int→FFP ([\d,]+) vs ([\d,]+), FFP→int ([\d,]+) vs "
                      r"([\d,]+)\.", FLAT)
    assert said and means
    capsys.readouterr()
    main(["verify-ffp", "--samples", said.group(1), "--format", "json"])
    v = json.loads(capsys.readouterr().out)
    assert v["mismatches"] == 0, v["mismatches"]
    assert all(r["coverage"]["percent"] == float(said.group(2)) for r in v["routines"].values())
    got = [x for op in ("add", "mul", "div", "sincos", "i2f", "f2i")
           for x in (v["routines"][op]["mean"], v["routines"][op]["motorola"])]
    assert all(pages.same(s, x) for s, x in zip(means.groups(), got)), (means.groups(), got)


def test_the_memory_map_table_is_memory_map_py():
    """docs/howto/eprom.md's memory map: each address the table names, in the order of
    ``emulator/rom/memory_map.py``'s registers (EPROM and RAM as ranges)."""
    from smc68k.emulator.rom import memory_map as M
    rows = [r for r in pages.table_rows(pages.section("## The EPROM image, in the loop"))
            if r[0].startswith("`0x")]
    shown = [int(a, 16) for r in rows for a in re.findall(r"0x([0-9A-Fa-f]+)", r[0])]
    assert shown == [M.EPROM, M.EPROM + M.EPROM_BYTES - 1, M.RAM, M.RAM + M.RAM_BYTES - 1,
                     *M.ENC, *M.DAC, M.TCR, M.TSR, M.TPR, M.TCNT, M.LED], [hex(a) for a in shown]
    assert "64 KiB" in rows[0][1] and M.EPROM_BYTES == M.RAM_BYTES == 64 * 1024
    assert f"{M.DAC_BITS}-bit codes" in rows[3][1] and f"{M.ENC_BITS}-bit" in rows[2][1]
