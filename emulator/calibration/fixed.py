"""The instruction forms of the fixed-point statements, measured on the ISS.

:func:`forms_table` is ``fixed_costs.json``: the clocks of every instruction form the
statements are made of and the per-bit rates of ``MULU.W``, ``MULS.W`` and
register-count shifts (emulator/formats/fixed/forms.py measures them).
"""
from __future__ import annotations

from smc68k.emulator.formats.fixed import forms

from . import harness

__all__ = ["forms_table"]


def forms_table(log=print) -> dict:
    """Clocks of the fixed-point statements' instruction forms and rates, as a table."""
    got = forms.measure()
    doc = {"cpu": "MC68000, no wait states",
           "source": "each form after setup instructions that give the registers and flags "
                     "named (emulator/formats/fixed/forms.py); the clocks of that one "
                     "instruction by emulator.iss.timing; a rate: (clocks at n - clocks at 0) "
                     "/ n, checked equal at every point of forms.RATE_POINTS",
           "provenance": {**harness.made_by("smc68k calibrate"),
                          "rate_points": list(forms.RATE_POINTS)},
           "forms": {name: {"text": instr, "setup": setup, "cycles": got[name]}
                     for name, (setup, instr) in forms.FORMS.items()},
           "rates": {name: {"of": form, "cycles": got[name]}
                     for name, (form, _, _) in forms.RATES.items()}}
    log(f"fixed: {len(forms.FORMS)} instruction forms, rates "
        + ", ".join(f"{n} {got[n]}" for n in forms.RATES))
    return doc
