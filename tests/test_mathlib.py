"""The runtime library's sin/cos, as the firmware computes them in each format."""
import math

import numpy as np
from smc68k.emulator.evaluate import evaluate
from smc68k.firmware.runtime import mathlib

def _ulp32(x):
    x = abs(np.float32(x))
    return float(np.spacing(x)) if x > 0 else float(np.spacing(np.float32(0)))


def test_ieee32_sincos_is_within_a_few_ulps_over_the_loop_range():
    """|x| <= 8 rad covers θ1, θ2 and θ1 + θ2 of the experiment with room to spare."""
    worst = 0.0
    for x in np.linspace(-8.0, 8.0, 2001):
        x32 = float(np.float32(x))
        (s, c), _ = evaluate(mathlib.sincos, [x32], "ieee32")
        for got, want in ((s, math.sin(x32)), (c, math.cos(x32))):
            err = abs(got - want)
            worst = max(worst, err / _ulp32(want) if abs(want) > 1e-3 else err / 1.2e-7)
    assert worst <= 2.0, worst          # measured: 1.35 ulps


def test_float64_expansion_is_accurate():
    """The same source in float64 (not the runtime the float64 run uses) is good to ~1e-9."""
    from smc68k.emulator.program import Tracer
    for x in np.linspace(-8.0, 8.0, 401):
        fw = Tracer()                      # no runtime sine: the firmware's expansion
        a = fw.state_real(x)
        s, c = mathlib.sincos(fw, a)
        prog = fw.program()
        from smc68k.emulator.executor import machine
        m = machine(prog, "float64")
        m.step()
        assert abs(m.rw[s.slot] - math.sin(x)) < 2e-9 and abs(m.rw[c.slot] - math.cos(x)) < 2e-9
