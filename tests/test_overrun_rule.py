"""The logging's clocks count towards an overrun with the timer interrupt off too.

A fixed computation delay just short of the period, and the data logging after the D/A
write that takes the sample past it: every sample overruns; without the logging, none.
(The interrupt's own tests turn it on; this holds the rule of the plain loop.)
"""
from dataclasses import replace

import pytest

from smc68k.emulator import overheads
from smc68k.hostsim.config import Config, Scenario
from smc68k.hostsim.simulate import simulate

LOGGED = 6


@pytest.mark.parametrize("logged, overrun", [(LOGGED, True), (0, False)])
def test_the_logging_after_the_write_can_make_a_sample_overrun(logged, overrun):
    c = Config(scenario=Scenario(arith="float64", duration_s=0.3))
    board = replace(c.board, interrupt=False, logging=logged)
    margin = overheads.logging_cycles(LOGGED, 0, wrap=True) // 2 + 1   # below one logging
    delay_s = (board.budget_cycles - margin) / board.clock_hz
    tr = simulate(replace(c, board=board), delay_s=delay_s)
    assert (tr.overruns > 0) == overrun, tr.overruns
    if overrun:
        assert tr.overruns == len(tr.t)
