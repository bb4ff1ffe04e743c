"""verify-ffp reaches every instruction of the FFP runtime (issue: no unverified path)."""
from __future__ import annotations

import pytest

from smc68k.emulator.iss import toolchain
from smc68k.tools.checks import ffp_paths, verify_ffp

REASON = toolchain.missing(libgcc=False)
needs_iss = pytest.mark.skipif(REASON is not None, reason=REASON or "")


@pytest.fixture(scope="module")
def board():
    return verify_ffp._board()


@needs_iss
def test_every_instruction_runs_with_few_samples(board):
    results = verify_ffp.verify(samples=1, board=board)
    assert verify_ffp.mismatches(results) == 0
    for routine, st in results.items():
        cov = st["coverage"]
        assert cov["missed"] == 0, (routine, cov["missed_at"])
        assert cov["reached"] == cov["instructions"] > 0
        assert cov["percent"] == 100.0


@needs_iss
def test_without_the_directed_operands_div_and_mul_paths_go_unverified(monkeypatch):
    monkeypatch.setattr(ffp_paths, "directed", lambda routine: [])
    results = verify_ffp.verify(samples=50, routines=("mul", "div"), board=verify_ffp._board())
    assert results["mul"]["coverage"]["missed"] > 0
    assert results["div"]["coverage"]["missed"] > 0
    assert verify_ffp.mismatches(results) > 0        # a missed instruction fails the check


@needs_iss
def test_code_map_keeps_entries_apart_and_leaves_out_the_filler(board):
    from smc68k.emulator.iss import coverage
    code = coverage.code_map(board.image, verify_ffp.sources())
    assert set(code) == set(verify_ffp.SYMBOLS.values())
    assert len(code["ffp_sub"]) == 1                       # eori.b #0x80,d1, then ffp_add
    read = board.image.data
    for name, pcs in code.items():                          # every block ends in RTS or BRA
        last = pcs[-1] - board.image.base
        word = int.from_bytes(read[last:last + 2], "big")
        assert word == 0x4E75 or word >> 8 in (0x60, 0x4E) or name == "ffp_sub", (name, hex(word))


def test_directed_operands_reach_their_conditions():
    low, high = (1 << 47) - (1 << 22), 1 << 47
    for a, b in ffp_paths.directed("mul"):
        assert low <= (a >> 8) * (b >> 8) < high
    outcomes = set()
    for a, b in ffp_paths.directed("div"):
        ma, mb = a >> 8, b >> 8
        v = mb << 8
        big_a = ma << 7 if ma < mb else ma << 6
        r1 = (big_a << 16) % v
        assert r1 >= (v >> 16) << 16
        outcomes.add(v >= (v - r1) << 16)
    assert outcomes == {True, False}                        # digit 0xFFFF and 0xFFFE


def test_sincos_reduction_never_leaves_the_top_long_zero():
    """Why .Lnorm has no 32-bit step: over every word that reaches it (e = 53..127) the
    least top long is well above the 1 the partial products' truncation can take off."""
    least, e, m = ffp_paths.least_reduced_top_long()
    assert least >= 2, (least, e, hex(m))
    assert e >= 64                                          # the reduction's, not .Lsmall's


def test_sincos_small_arguments_reach_norm_with_a_large_top_long():
    """.Lsmall (e < 64) branches to .Lnorm with Q itself: Q >= 2^31 * W0 / 2^32 - 3,
    the bound of the least mantissa, which the exhaustive run attains."""
    from smc68k.emulator.formats.ffp.trig import W0
    least, e, m = ffp_paths.least_reduced_top_long(exponents=range(53, 64))
    assert least == ((1 << 31) * W0 >> 64) > 1 << 30
    assert m == 1 << 23
