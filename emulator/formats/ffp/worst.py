"""The FFP routines' static worst case on a board with wait states: clocks + N x bus cycles.

Each model module writes its longest path once, as ``worst_path_<routine>(pick)``: a sum
of its block constants with ``pick`` choosing at every alternative.  With ``pick = max``
on the plain clocks (at import, before :func:`emulator.formats.ffp.bus.pack`) that is
the routine's ``WCET_*``.  Here the same function runs on the packed constants (clocks
and measured bus cycles, ffp/bus.py) with ``pick`` choosing the alternative of most
clocks + N x bus cycles, so the worst path is chosen again for each N (it can change
with N) and priced with its own bus cycles; at N = 0 it is the ``WCET_*`` path.

The paths are the ones the models' worst cases describe: a sum of the longest
alternative at each choice, so where two choices exclude each other for every operand
the bound is not attained.  :data:`ATTAINED` names the routines whose worst path some
operand takes at every N (the tests run one on the 68000 at N = 0, 1, 3).  For the
others the value is a sound bound, above every operand's clocks + N x bus (it is a
max over alternatives at every N), and an operand runs the bound's path but for the
blocks named here (tests/test_ffp_wcet_bus.py: its bus cycles plus theirs are the
bound's, exactly):

- add, sub: the normalisation's 24 turns end in DBMI's expiry (14) and then the pack,
  which exclude each other (an expired count goes to the underflow); an operand takes
  the cc-true exit (12): the bound is 2 clocks above it at every N, no bus cycle;
- mul: the MULU sources at their most ones (mla', mlb' 8, mhb 16) make the product at
  least 1/2, with no normalisation shift, which the bound adds; an operand takes the
  bound's blocks (its bus cycles) with fewer MULU clocks;
- div: both quotient digits with two correction turns (Knuth's bound for each); the
  longest operand found (verify-ffp's cases, a search of divisors 0x8000xx..0x80ffxx)
  has three turns in all: the bound is a FIX_TURN and the DIVU/MULU maxima above it;
- i2f: a 1-bit magnitude (the 16-, 8- and seven 1-bit shifts) with the rounding carry,
  which needs 25 significant bits: FI_CARRY for FI_NO_CARRY above the taken path;
- sincos: the largest window, every MULU at its bound, the normalisation's 16-bit step
  with 15 bit turns and both packs' shift and carry; no case of verify-ffp reaches it
  (the test checks only that it bounds them).
"""
from __future__ import annotations

from functools import lru_cache

from smc68k.emulator import ops as O

from . import addsub, compare, convert, divide, multiply, trig
from .bus import split

__all__ = ["ATTAINED", "path", "wcet", "price"]

ATTAINED = frozenset({O.CMP, O.NEG, O.ABS, O.F2I})
"""Opcodes whose worst path some operand takes at every N (0..15)."""

_PATHS = {O.ADD: addsub.worst_path_add,
          O.SUB: lambda pick: addsub.SUB_ENTRY + addsub.worst_path_add(pick),
          O.MUL: multiply.worst_path_mul, O.DIV: divide.worst_path_div,
          O.CMP: compare.worst_path_cmp, O.NEG: compare.worst_path_neg,
          O.ABS: compare.worst_path_abs, O.I2F: convert.worst_path_from_int,
          O.F2I: convert.worst_path_to_int, O.SINCOS: trig.worst_path_sincos}


def price(total: int, wait_states: int) -> int:
    """A packed path total -> its clocks with ``wait_states`` per bus cycle."""
    clocks, bus = split(total)
    return clocks + wait_states * bus


@lru_cache(maxsize=None)
def path(op: int, wait_states: int) -> tuple[int, int]:
    """(clocks, bus cycles) of REAL opcode ``op``'s worst path at ``wait_states``."""
    def pick(*alternatives):
        return max(alternatives, key=lambda c: price(c, wait_states))
    return split(_PATHS[op](pick))


def wcet(op: int, wait_states: int) -> int:
    """The routine's worst case over all operands of clocks + ``wait_states`` x bus cycles
    (attained for :data:`ATTAINED`, else a sound bound; see the module doc)."""
    clocks, bus = path(op, wait_states)
    return clocks + wait_states * bus
