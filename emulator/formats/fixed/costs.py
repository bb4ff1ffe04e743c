"""The clocks of each fixed-point statement, from instruction forms measured on the 68000.

The statements themselves (their text, the form of each instruction and the
path it is on) are in :mod:`.code`; the clocks of each form and the per-bit
rates are measured on the instruction-level 68000 by ``smc68k calibrate``
(:mod:`.forms`, ``fixed_costs.json``).  :func:`cost_row` sums a statement's
clocks per condition (:data:`.code.WHEN`) into the row the prepared table holds;
the executor charges a row with :func:`cycles` on the path the operands take.
"""
from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
from numba import njit

from smc68k.emulator.costs import tables
from smc68k.emulator.costs.tables import locate

from . import code, forms
from .code import (ALWAYS, B_NZ, B_Z, FITS, N_WHEN, OVF_HI, OVF_LO, PER_ONE_B, PER_ONE_Q,
                   PER_ONE_U, Q_BIG, Q_FITS, WHEN)
from .specialize import NEAREST, SATURATE

__all__ = ["TABLE_PATH", "load_json", "clocks", "clocks_of", "statement", "text", "cost_row",
           "ones", "cycles", "wcet", "bus_row", "WHEN", "N_WHEN", "ALWAYS", "FITS", "OVF_HI", "OVF_LO",
           "B_NZ", "B_Z", "Q_FITS", "Q_BIG", "PER_ONE_B", "PER_ONE_Q", "PER_ONE_U"]

TABLE_PATH = Path(__file__).resolve().parent / "fixed_costs.json"


def load_json(path: str | None = None) -> dict:
    """The instruction-form table as stored (text, clocks, provenance), written by
    ``smc68k calibrate`` from :mod:`.forms` measured on the instruction-level 68000."""
    return tables.load(Path(path) if path else TABLE_PATH, "fixed-point instruction form")


def clocks(path: str | None = None) -> dict:
    """``{form or rate: clocks}`` (:data:`.forms.FORMS`, :data:`.forms.RATES`), measured."""
    p = locate(Path(path) if path else TABLE_PATH)
    return _clocks(str(p), p.stat().st_mtime if p.exists() else 0.0)


@functools.lru_cache(maxsize=8)
def _clocks(path: str, mtime: float) -> dict:
    doc = load_json(path)
    out = {name: int(e["cycles"]) for name, e in doc["forms"].items()}
    out.update({name: int(e["cycles"]) for name, e in doc["rates"].items()})
    missing = sorted((set(forms.FORMS) | set(forms.RATES)) - set(out))
    if missing:
        raise FileNotFoundError(f"{locate(TABLE_PATH)}: no clocks for {missing}; run "
                                f"`smc68k calibrate`")
    return out


def clocks_of(instr, c=None) -> int:
    """Clocks of one entry of a statement (:mod:`.code`, :mod:`.native`): its form, per bit
    of a register-count shift, times (a rate's entry: its units; a form whose clocks are a
    rule of the operands, :data:`.forms.DATA_FORMS`: none, the kernel adds them)."""
    _, form, count, _, times = instr
    if form is None or form in forms.DATA_FORMS:
        return 0
    c = clocks() if c is None else c
    per = c[form.replace(" dn", " per bit")] if form.startswith("shift.") and form.endswith(
        " dn") else 0
    return times * (c[form] + per * count)


def statement(op, fa=0, fb=0, fo=0, fc=0, wo=32, rnd=NEAREST, ovf=SATURATE, index_bits=8):
    """The instructions of one operation (:func:`.code.statement`)."""
    return code.statement(op, fa, fb, fo, fc, wo, rnd, ovf, index_bits)


text = code.text


def cost_row(instrs) -> np.ndarray:
    """Clocks per condition (:data:`.code.WHEN`), int64."""
    c = clocks()
    return _row(tuple(instrs), tuple(sorted(c.items())))


@functools.lru_cache(maxsize=4096)
def _row(instrs: tuple, c: tuple) -> np.ndarray:
    """:func:`cost_row` of a statement (its instructions and the clocks as tuples: a key)."""
    c = dict(c)
    row = np.zeros(N_WHEN, np.int64)
    for instr in instrs:
        row[instr[3]] += clocks_of(instr, c)
    return row


def bus_row(instrs) -> np.ndarray:
    """Bus cycles (the manual's ``r + w``) per condition of a statement, int64: each form's
    as measured (``smc68k bus-counts``: its clocks at one wait state less at
    none, emulator/costs/bus_counts.json); a rate (per bit, per one) is internal clocks."""
    from smc68k.emulator.costs import bus_counts
    bus = bus_counts.load()["fixed_forms"]
    row = np.zeros(N_WHEN, np.int64)
    for _, form, _count, when, times in instrs:
        if form is not None and form in forms.FORMS:
            row[when] += times * bus[form]
    return row


@njit(cache=True, inline="always")
def ones(x):
    """How many bits of the non-negative ``x`` (< 2^63) are one (a SWAR count, no loop)."""
    x = x - ((x >> 1) & 0x5555555555555555)
    x = (x & 0x3333333333333333) + ((x >> 2) & 0x3333333333333333)
    x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0F
    return ((x * 0x0101010101010101) & 0x7FFFFFFFFFFFFFFF) >> 56


@njit(cache=True, inline="always")
def cycles(table, k, base, path, b_zero, q_big, n_b, n_q, n_u):
    """Clocks of operation ``k``: its cost row (row ``k`` of ``table`` from column ``base``)
    on this path.

    ``path``: FITS, OVF_HI or OVF_LO (the fit's branches); ``b_zero``: a zero
    divisor; ``q_big``: a quotient of 34 bits or more; ``n_b``, ``n_q``, ``n_u``: the ones of ``|b|`` (MUL), of the division
    loop's quotient and of the interpolation bits (SINCOS, both reads).
    """
    c = table[k, base + ALWAYS] + table[k, base + path]
    if b_zero:
        c += table[k, base + B_Z]
    else:
        c += table[k, base + B_NZ] + (table[k, base + Q_BIG] if q_big else table[k, base + Q_FITS])
    return (c + table[k, base + PER_ONE_B] * n_b + table[k, base + PER_ONE_Q] * n_q
            + table[k, base + PER_ONE_U] * n_u)


#: Most ones a count can have: |b| (32 bits), the quotient (34), the two reads' u (2 x 16).
MAX_ONES = {PER_ONE_B: 32, PER_ONE_Q: 34, PER_ONE_U: 32}


def wcet(row: np.ndarray) -> int:
    """The row's worst case: the slowest path of each branch, every data bit set."""
    r = [int(x) for x in row]
    divisor = max(r[B_Z], r[B_NZ] + max(r[Q_FITS], r[Q_BIG]))
    return (r[ALWAYS] + max(r[FITS], r[OVF_HI], r[OVF_LO]) + divisor
            + sum(n * r[k] for k, n in MAX_ONES.items()))
