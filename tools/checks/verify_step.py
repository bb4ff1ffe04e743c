"""``smc68k verify-step``: the firmware step as real 68000 code on the ISS, against the executor.

The traced step is compiled into one 68000 routine (emulator/codegen.py: every
slot a 32-bit variable, every operation the statement its cost was measured with)
and linked with the format's runtime.  The closed loop (hostsim.simulate) gives
the port inputs of each sample; the instruction-level 68000 (machine68k plus
emulator.iss.timing) runs the step on them, sample after sample, its RAM carried
over; the executor runs the same program on the same inputs.  Compared after
every step: the D/A codes, every slot word (reals and integers), and the clocks
of every operation.

``--code PROFILE`` (emulator.costs.profiles): the step compiled and priced as that code
profile's (pascal: globals at d16(A5), one procedure per firmware block, the runtime's
Pascal entries); its procedures' entries and exits are charged to their first and last
operations, in the executor and here alike.

The executor charges an inline opcode the clocks of the branch path its operands
take (emulator/costs/statements.py ``inline_path``) and a runtime call the clocks of
the path its operands take through the routine (every 68000 format's cost model is
exact), so every operation and every step's total is held to the ISS's clocks.
Exit 0 when everything agrees (no mismatch of any kind) and the static worst case
bounds every step; 1 otherwise; 2 when the ISS cannot run or the options are wrong.
"""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from smc68k.emulator import codegen, formats, overheads
from smc68k.emulator import ops as O
from smc68k.emulator.codegen import FRAME
from smc68k.emulator.costs import profiles
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.executor import machine
from smc68k.emulator.firmware_api import INPUTS
from smc68k.emulator.iss import target
from smc68k.emulator.peripherals import BoardConfig
from smc68k.emulator.program import latched, C_C, C_DST, C_LINE, C_OP, Program
from smc68k.hostsim.simulate import program_for, ranged_program, simulate
from smc68k.tools.cli.options import SEEDS, add_config_args, config_from_args, integer_range
from smc68k.tools.cli.progress import progress_bar
from smc68k.tools.reports.report import FORMATS, Report, Table

__all__ = ["add_args", "needs", "run", "statements", "inputs_from_trace", "run_executor",
           "run_iss", "compare", "verify", "report", "MAX_SAMPLES"]

M32 = 0xFFFFFFFF
MAX_SAMPLES = 100_000          # ~ 25 minutes of ISS at about 70 samples a second
_EXAMPLES = 12


# --- what the 68000 runs ----------------------------------------------------------------
def statements(arith, profile=None) -> dict[int, str]:
    """``{opcode: statement}``: the texts the cost tables were measured with, in code
    ``profile`` (emulator.costs.profiles; default gcc).

    Inline opcodes: the profile's texts (emulator.costs.statements.INLINE for gcc; IDIFF:
    a function of the operation giving the text of its port width); RUNTIME opcodes: the
    format unit's call statements in that profile (refused for a format without a 68000
    runtime).
    """
    unit = formats.get(arith)
    if not unit.has_68000_form:
        raise ConfigError("arith", "a format with a 68000 form: one of " + ", ".join(
            n for n in formats.names() if formats.get(n).has_68000_form),
            f"{unit.name} (the host's format)")
    return (profile or profiles.get()).statements(unit)


def inputs_from_trace(program: Program, trace) -> np.ndarray:
    """Port inputs per sample, columns :data:`INPUTS` (encoder counts, tick number)."""
    if not set(program.inputs) <= set(INPUTS):
        raise ValueError(f"program inputs {sorted(program.inputs)}: expected some of {INPUTS}")
    return np.stack([trace.counts[:, 0], trace.counts[:, 1], trace.ticks], axis=1).astype(np.int64)


# --- the executor, one operation at a time -----------------------------------------------
def run_executor(program: Program, fmt, inputs: np.ndarray, wait_states: int = 0) -> dict:
    """Run ``program`` in format ``fmt`` sample by sample, one operation at a time.

    Through the same kernel as the closed loop (one operation at a time), so each
    operation's clocks are known; priced for a board with ``wait_states``.  Returns per
    sample: ``real``/``int`` slot words (32-bit), ``op_cycles`` (the executor's clocks of
    each operation), ``total``.
    """

    m = machine(program, fmt)       # in the program's code profile (its frame clocks too)
    overheads.apply_wait_states(m, wait_states)
    slots = [program.inputs.get(name) for name in INPUTS]
    n, n_ops = len(inputs), program.n_ops
    out = {"real": np.zeros((n, len(m.rw)), np.int64), "int": np.zeros((n, len(m.iv)), np.int64),
           "op_cycles": np.zeros((n, n_ops), np.int64)}
    for s in range(n):
        for slot, v in zip(slots, inputs[s]):
            if slot is not None:
                m.iv[slot] = v
        if s == 0:
            program.power_up(m.iv)
        for k in range(n_ops):
            out["op_cycles"][s, k] = m.kernel.execute_ops(m.table, m.code, k, k + 1, m.rw, m.iv,
                                                          m.inline_cost, m.acc)
        out["real"][s] = m.rw.astype(np.int64) & M32
        out["int"][s] = m.iv & M32
    out["total"] = out["op_cycles"].sum(axis=1)
    return out


# --- the instruction-level 68000 -----------------------------------------------------------
def _longs(data: bytes) -> np.ndarray:
    return np.frombuffer(data, ">u4").astype(np.int64)


def run_iss(compiled, inputs: np.ndarray, board=None, advance=None) -> dict:
    """Run the compiled step on the ISS sample by sample, RAM carried from step to step.

    Every call reloads the image (target.Board), so the whole writable region
    (the slot variables and the runtime's own data) is written back from the
    previous step before the inputs.  Returns per sample the slot words
    ``real``/``int``, ``op_cycles`` (exact clocks of each operation: its
    statement plus the runtime routine it calls), ``body`` (their sum), ``step``
    (the routine, final RTS included) and ``musashi`` (Musashi's count of the same).
    """

    img = compiled.image
    prog = compiled.program
    board = board if board is not None else target.Board(img)
    lo, hi = img.writable, img.end
    ram = _longs(img.data[lo - img.base:hi - img.base])
    addrs = np.arange(lo, hi, 4)
    s0 = (compiled.slots - lo) // 4
    s1 = (compiled.slots_end - lo) // 4
    in_addr = [compiled.int_address(prog.inputs[n]) if n in prog.inputs else None
               for n in INPUTS]
    latches = [(compiled.int_address(d), compiled.int_address(s), bits)
               for d, (s, bits) in prog.latches.items()]
    n, n_ops = len(inputs), prog.n_ops
    out = {"real": np.zeros((n, compiled.n_real), np.int64),
           "int": np.zeros((n, compiled.n_int), np.int64),
           "op_cycles": np.zeros((n, n_ops), np.int64), "body": np.zeros(n, np.int64),
           "step": np.zeros(n, np.int64), "musashi": np.zeros(n, np.int64),
           "instructions": np.zeros(n, np.int64)}
    for s in range(n):
        memory = dict(zip(addrs.tolist(), ram.tolist()))
        for a, v in zip(in_addr, inputs[s]):
            if a is not None:
                memory[a] = int(v) & M32
        if s == 0:
            for d, src, bits in latches:
                memory[d] = latched(memory[src], bits) & M32
        r = board.call("step", a=compiled.registers_a, memory=memory, trace=True,
                       max_cycles=50_000_000)
        ram = _longs(board.read(lo, hi - lo))
        out["real"][s], out["int"][s] = compiled.split_words(ram[s0:s1])
        pcs = np.fromiter((p for p, _ in r.trace), np.int64, len(r.trace))
        clk = np.fromiter((c for _, c in r.trace), np.int64, len(r.trace))
        op = compiled.region_of(pcs)
        inside = op != -1
        if not inside[0] or pcs[0] != compiled.code_start:
            raise RuntimeError("verify-step: the step did not start at its first instruction")
        # instructions of a runtime routine belong to the operation that called it
        last = np.maximum.accumulate(np.where(inside, np.arange(len(op)), 0))
        op = op[last]
        frame = op == FRAME
        out["op_cycles"][s] = np.bincount(op[~frame], weights=clk[~frame], minlength=n_ops)
        out["body"][s] = int(clk[~frame].sum())
        out["step"][s] = r.cycles
        out["musashi"][s] = r.musashi_cycles
        out["instructions"][s] = r.instructions
        if advance is not None:
            advance(1)
    return out


# --- the comparison ------------------------------------------------------------------------
def _writers(program: Program) -> tuple[dict, dict]:
    """First operation writing each real / integer slot (for naming a mismatch)."""
    real, integer = {}, {}
    for k, row in enumerate(program.code):
        spec = O.spec(int(row[C_OP]))
        (integer if spec.writes == O.INT else real).setdefault(int(row[C_DST]), k)
        if spec.second == "c":
            real.setdefault(int(row[C_C]), k)
    return real, integer


def _where(program: Program, k) -> str:
    if k is None:
        return "(not written: constant, input or initial state)"
    path, line = program.lines[int(program.code[k, C_LINE])]
    return f"op {k} {O.NAMES[int(program.code[k, C_OP])]} {path}:{line}"


def _rel(a, b):
    return float(a) / float(b) - 1.0 if b else float("nan")


def compare(program: Program, fmt, exe: dict, iss: dict, trace=None,
            wait_states: int = 0) -> dict:
    """Mismatches and cycle agreement of an executor run and an ISS run (plain data):
    every operation is held to the ISS's clocks."""
    unit = formats.get(fmt)
    n = len(exe["total"])
    w_real, w_int = _writers(program)
    examples = []

    def example(kind, s, k, want, got, slot=None):
        if len(examples) < _EXAMPLES:
            word = slot is not None
            e = {"what": kind, "sample": int(s), "where": _where(program, k),
                 "expected": f"{int(want) & M32:#010x}" if word else int(want),
                 "got": f"{int(got) & M32:#010x}" if word else int(got)}
            if slot is not None:
                e["slot"] = slot
            examples.append(e)

    # a value held in a word variable is compared in the bits its word has
    bits = unit.slot_word_bits(unit.prepare(program), exe["real"].shape[1])
    keep = (np.int64(1) << np.asarray(bits, np.int64)) - 1
    bad_r = (exe["real"] & keep) != (iss["real"] & keep)
    bad_i = exe["int"] != iss["int"]
    for s in range(n):
        cand = [(w_real.get(j), "real", j) for j in np.flatnonzero(bad_r[s])]
        cand += [(w_int.get(j), "int", j) for j in np.flatnonzero(bad_i[s])]
        if cand:       # the earliest operation that went wrong in this step
            k, kind, j = min(cand, key=lambda c: (-1 if c[0] is None else c[0]))
            table = exe["real"] if kind == "real" else exe["int"]
            got = iss["real"] if kind == "real" else iss["int"]
            example(f"{kind} slot word", s, k, table[s, j], got[s, j], slot=f"{kind} {j}")
    dac = [program.outputs["dac1"], program.outputs["dac2"]]
    iss_codes = iss["int"][:, dac]
    iss_codes = np.where(iss_codes >= 1 << 31, iss_codes - (1 << 32), iss_codes)
    exe_codes = exe["int"][:, dac]
    exe_codes = np.where(exe_codes >= 1 << 31, exe_codes - (1 << 32), exe_codes)
    code_bad = int((iss_codes != exe_codes).sum())
    rerun_bad = 0
    if trace is not None:       # the executor re-run here must be the closed loop's
        loop_cycles = trace.cycles[:n] - _overheads_of(trace, n, program)
        rerun_bad = int((exe_codes != trace.codes[:n]).sum() + (exe["total"] != loop_cycles).sum())

    op_bad = exe["op_cycles"] != iss["op_cycles"]
    runtime_ops = O.IS_RUNTIME[program.code[:, C_OP]]
    for s, k in zip(*np.nonzero(op_bad)):
        example("operation clocks", s, k, exe["op_cycles"][s, k], iss["op_cycles"][s, k])
        if len(examples) >= _EXAMPLES:
            break
    wcet = int(overheads.op_wcet(unit, program, wait_states).sum())
    body, total = iss["body"], exe["total"]
    rel = (total - body) / body
    per_op = []
    for op in sorted(set(int(o) for o in program.code[:, C_OP])):
        cols = program.code[:, C_OP] == op
        e, i = exe["op_cycles"][:, cols], iss["op_cycles"][:, cols]
        err = np.abs(e - i)
        per_op.append({"op": O.NAMES[op], "count": int(cols.sum()),
                       "iss_mean": float(i.mean()), "executor_mean": float(e.mean()),
                       "mean_abs_error": float(err.mean()), "max_abs_error": int(err.max()),
                       "mismatches": int((e != i).sum())})
    result = {
        "arith": unit.name, "samples": int(n), "ops": int(program.n_ops),
        "real_slots": int(exe["real"].shape[1]), "int_slots": int(exe["int"].shape[1]),
        "code_mismatches": code_bad,
        "real_word_mismatches": int(bad_r.sum()), "int_word_mismatches": int(bad_i.sum()),
        "samples_with_word_mismatches": int((bad_r.any(axis=1) | bad_i.any(axis=1)).sum()),
        "executor_rerun_mismatches": rerun_bad,
        "op_cycle_mismatches": int(op_bad.sum()),
        "runtime_op_cycle_mismatches": int(op_bad[:, runtime_ops].sum()),
        "inline_op_cycle_mismatches": int(op_bad[:, ~runtime_ops].sum()),
        "cycles": {
            "iss_total": int(body.sum()), "executor_total": int(total.sum()),
            "iss_step_min": int(body.min()) if n else 0, "iss_step_max": int(body.max()) if n else 0,
            "steps_executor_equals_iss": int((total == body).sum()),
            "executor_rel_error_mean": float(np.abs(rel).mean()) if n else 0.0,
            "executor_rel_error_max": float(np.abs(rel).max()) if n else 0.0,
            "executor_rel_error_signed_mean": float(rel.mean()) if n else 0.0,
            "static_wcet": wcet, "wcet_bounds_every_step": bool((body <= wcet).all()),
            "frame_rts": int((iss["step"] - body).max()) if n else 0,
            "iss_step_with_rts_total": int(iss["step"].sum()),
            "musashi_total": int(iss["musashi"].sum()),
            "musashi_over_exact": (float(iss["musashi"].sum() / iss["step"].sum())
                                   if n else float("nan")),
            "instructions_per_step": float(iss["instructions"].mean()) if n else 0.0,
        },
        "per_op": per_op,
        "examples": examples,
    }
    result["ok"] = _ok(result)
    return result


def _overheads_of(trace, n: int, program) -> np.ndarray:
    """The board overheads the closed loop added to each of ``trace``'s first ``n``
    samples' cycles (the interrupt's handler around ``program``'s step, the logging: not
    in the compiled step)."""
    b = trace.meta.get("board") or {}
    board = BoardConfig(interrupt=bool(b.get("interrupt", False)),
                        logging=int(b.get("logging", 0)),
                        wait_states=int(b.get("wait_states", 0)))
    return overheads.sample_overheads(board, n, program)


def _ok(r: dict) -> bool:
    c = r["cycles"]
    same = (r["code_mismatches"] == 0 and r["real_word_mismatches"] == 0
            and r["int_word_mismatches"] == 0 and r["executor_rerun_mismatches"] == 0
            and c["wcet_bounds_every_step"] and r["samples"] > 0)
    return bool(same and r["op_cycle_mismatches"] == 0
                and c["steps_executor_equals_iss"] == r["samples"])


def _long_enough(config, samples: int):
    """``config`` with a duration that gives ``samples`` steps even when steps overrun."""
    unit = formats.get(config.scenario.arith)
    prog = ranged_program(config, unit,
                          program_for(config.firmware, config.board, unit.capabilities))
    ticks = max(1, -(-int(unit.op_wcet(prog).sum()) // config.board.budget_cycles))
    duration = samples * ticks * config.board.period_s
    return replace(config, scenario=replace(config.scenario, duration_s=duration))


def verify(config, samples: int | None = None, log=None, show_progress: bool = False) -> dict:
    """Simulate ``config`` (hostsim.config.Config), run its steps on the ISS, compare.

    ``samples``: the first that many steps of the closed loop (the run is made long
    enough for them, a step that overruns taking several ticks); None: every step of
    ``config``'s duration.
    """
    arith = config.scenario.arith
    profile = config.scenario.code_profile
    stmts = statements(arith, profile)        # refuses float64 before anything runs
    t0 = time.perf_counter()
    trace = simulate(config if samples is None else _long_enough(config, samples))
    prog = trace.program
    inputs = inputs_from_trace(prog, trace)[:samples]
    t1 = time.perf_counter()
    compiled = codegen.compile_step(prog, arith, stmts, profile=profile)
    ws = config.board.wait_states
    exe = run_executor(prog, arith, inputs, ws)
    t2 = time.perf_counter()
    with progress_bar(len(inputs), "verify-step: ISS", enabled=show_progress) as advance:
        iss = run_iss(compiled, inputs, board=target.Board(compiled.image, wait_states=ws),
                      advance=advance)
    t3 = time.perf_counter()
    result = compare(prog, arith, exe, iss, trace=trace, wait_states=ws)
    n = len(inputs)
    result["profile"] = profile.key
    result["wait_states"] = ws
    result["status"] = trace.status
    result["ticks"] = int(trace.ticks[n - 1] + 1) if n else 0
    result["overruns"] = int(np.sum(np.diff(trace.ticks[:n]) > 1))
    result["seconds"] = {"simulate": round(t1 - t0, 2), "compile_and_executor": round(t2 - t1, 2),
                         "iss": round(t3 - t2, 2)}
    result["image"] = {"bytes": len(compiled.image.data),
                       "step_code_bytes": int(compiled.end + 2 - compiled.op_address[0])}
    if log:
        log(f"verify-step {arith}: {n} samples in {t3 - t0:.1f} s (ISS {t3 - t2:.1f} s)")
    return result


def report(r: dict) -> Report:
    c = r["cycles"]
    words = (r["code_mismatches"] + r["real_word_mismatches"] + r["int_word_mismatches"]
             + r["executor_rerun_mismatches"])
    clocks = f"{r['op_cycle_mismatches']} operation clock mismatches"
    title = (f"step on the 68000 vs the executor ({r['arith']}, code profile "
             f"{r.get('profile', 'gcc')}, {r.get('wait_states', 0)} wait state(s), "
             f"{r['samples']} samples, {r['ops']} operations): {'OK' if r['ok'] else 'FAILED'}, {words} result "
             f"mismatches, {clocks}")
    mism = Table("results (every slot word after every step)",
                 ["what", "compared", "mismatches"],
                 [["D/A codes", 2 * r["samples"], r["code_mismatches"]],
                  ["real slot words", r["samples"] * r["real_slots"], r["real_word_mismatches"]],
                  ["integer slot words", r["samples"] * r["int_slots"], r["int_word_mismatches"]],
                  ["executor re-run vs closed loop (codes, cycles)", 3 * r["samples"],
                   r["executor_rerun_mismatches"]],
                  ["operation clocks (runtime calls)", "", r["runtime_op_cycle_mismatches"]],
                  ["operation clocks (inline code)", "", r["inline_op_cycle_mismatches"]]])
    n = max(r["samples"], 1)
    cyc = Table("clocks per step (step body: the operations, final RTS excluded)",
                ["", "total", "per step", "vs ISS exact"],
                [["ISS exact (emulator.iss.timing)", c["iss_total"], c["iss_total"] / n, "-"],
                 ["executor", c["executor_total"], c["executor_total"] / n,
                  f"{100 * _rel(c['executor_total'], c['iss_total']):+.3f} %"],
                 ["Musashi (step with RTS)", c["musashi_total"], c["musashi_total"] / n,
                  f"{100 * _rel(c['musashi_total'], c['iss_step_with_rts_total']):+.3f} % "
                  f"of exact with RTS"],
                 ["static worst case (op_wcet summed)", c["static_wcet"], c["static_wcet"],
                  f"ISS max {c['iss_step_max']:,}"]])
    ops = Table("per opcode (clocks per operation, over all samples)",
                ["op", "count", "ISS mean", "executor mean", "mean |err|", "max |err|",
                 "mismatches"],
                [[p["op"], p["count"], p["iss_mean"], p["executor_mean"], p["mean_abs_error"],
                  p["max_abs_error"], p["mismatches"]] for p in r["per_op"]])
    notes = [f"steps where executor = ISS exactly: {c['steps_executor_equals_iss']} of "
             f"{r['samples']}",
             f"executor vs ISS per step: mean |error| {100 * c['executor_rel_error_mean']:.3f} %, "
             f"max {100 * c['executor_rel_error_max']:.3f} %",
             f"static worst case bounds every ISS step: {c['wcet_bounds_every_step']}",
             f"{c['instructions_per_step']:.0f} instructions per step"]
    if "seconds" in r:
        s = r["seconds"]
        notes.append(f"time: simulate {s['simulate']} s, compile + executor "
                     f"{s['compile_and_executor']} s, ISS {s['iss']} s")
    if r.get("overruns"):
        notes.append(f"{r['samples']} samples took {r['ticks']} timer ticks "
                     f"({r['overruns']} overruns)")
    if r.get("status", "ok") != "ok":
        notes.append(f"closed loop stopped: {r['status']}")
    for e in r["examples"]:
        notes.append(f"MISMATCH sample {e['sample']}: {e['what']}"
                     f"{' ' + e['slot'] if 'slot' in e else ''} at {e['where']}: "
                     f"executor {e['expected']}, 68000 {e['got']}")
    return Report(title, r, [mism, cyc, ops], notes)


def _config(args):
    cfg = config_from_args(args)
    sc = cfg.scenario
    if args.seed is not None:          # another start: other operands through the same program
        rng = np.random.default_rng(args.seed)
        sc = replace(sc, initial_offset=tuple(float(x) for x in rng.uniform(-0.05, 0.05, 2)))
    return replace(cfg, scenario=sc)


def add_args(p) -> None:
    """The options of ``smc68k verify-step``."""
    add_config_args(p, duration=False)
    p.add_argument("--samples", type=integer_range(1, MAX_SAMPLES), default=50,
                   help="steps of the closed loop to check (default %(default)s; "
                        "the paper's 4 s at 15 ms are 267)")
    p.add_argument("--seed", type=integer_range(*SEEDS), default=None,
                   help="start the arm at a seeded random offset of up to ±0.05 rad per joint "
                        "(default: the paper's start)")
    p.add_argument("--format", choices=FORMATS, default="text")


def needs(args):
    """The ISS and the cross toolchain, with libgcc for a format whose runtime is GCC's
    (None for a host format: :func:`run` refuses it)."""
    unit = formats.get(args.arith)
    return {"libgcc": "libgcc" in unit.runtime_needs} if unit.has_68000_form else None


def run(args) -> int:
    """``smc68k verify-step``: exit 0 when the ISS and the executor agree everywhere."""
    cfg = _config(args)
    statements(cfg.scenario.arith, cfg.scenario.code_profile)   # a 68000 form with its texts
    cfg = _long_enough(cfg, args.samples)
    result = verify(cfg, samples=args.samples, show_progress=args.format == "text")
    print(report(result).render(args.format))
    return 0 if result["ok"] else 1
