"""A ROM-table lookup through the executor clamps its index to the table, in every format.

The 68000 sequence of RLOAD is held to the ISS elsewhere (the inline statements); here the
executor itself reads ``table[min(max(i, 0), n - 1)]`` for indices below, inside, at the
ends of and beyond the table, where an off-by-one clamp would read the word after it.
"""
import pytest

from smc68k.emulator.evaluate import evaluate

TABLE = [10.0, 20.0, 30.0, 40.0]
AFTER = 99.0           # the constant traced right after the table: what a wrong clamp reads


def _lookup(fw, x):
    table = fw.rom_table(TABLE)
    after = fw.rom_table([AFTER])
    return fw.lookup(table, fw.to_int(x)) + 0.0 * fw.lookup(after, 0)


@pytest.mark.parametrize("arith", ["float64", "ffp"])
@pytest.mark.parametrize("index, want", [(-5, 10.0), (-1, 10.0), (0, 10.0), (1, 20.0),
                                         (3, 40.0), (4, 40.0), (7, 40.0)])
def test_the_index_is_clamped_to_the_table(arith, index, want):
    got, _ = evaluate(_lookup, [float(index)], arith=arith)
    assert got == [want]
