"""The report commands: listing, compare, figures; and the numba conventions of the kernels."""
import ast
import json
import os
import re
from pathlib import Path

import pytest

from smc68k.emulator.iss import toolchain
from smc68k.tools.cli.entry import main

ROOT = Path(__file__).resolve().parents[1]


def test_listing_accounts_for_every_operation(capsys):
    assert main(["listing", "--duration", "0.5", "--format", "json"]) == 0
    lines = json.loads(capsys.readouterr().out)["lines"]
    assert all(re.match(r"firmware/[\w/]+\.py:\d+$", ln["line"]) for ln in lines)
    assert main(["budget", "--duration", "0.5", "--format", "json"]) == 0
    budget = json.loads(capsys.readouterr().out)
    assert sum(ln["wcet_cycles"] for ln in lines) == budget["wcet_cycles"]
    assert sum(sum(ln["ops"].values()) for ln in lines) == sum(b["ops"] for b in budget["blocks"])
    assert any("sincos" in ln["ops"] for ln in lines)          # ffp's runtime call


@pytest.mark.skipif(toolchain.missing(machine=False) is not None,
                    reason=f"ieee32 needs the cross toolchain: {toolchain.missing(machine=False)}")
def test_compare_has_every_format_and_float64_is_its_own_reference(capsys):
    assert main(["compare", "--duration", "1", "--format", "json"]) == 0
    rows = {r["arith"]: r for r in json.loads(capsys.readouterr().out)["formats"]}
    assert set(rows) == {"float64", "ffp", "ieee32", "fixed"}
    assert rows["fixed"]["fits"] and rows["fixed"]["wcet_cycles"] < rows["ffp"]["wcet_cycles"]
    assert rows["float64"]["max_abs_dcode_vs_float64"] == 0
    assert rows["ffp"]["fits"] and not rows["ieee32"]["fits"]
    assert rows["ieee32"]["max_abs_dcode_vs_float64"] is None      # it samples other ticks
    # on float64's own port readings the floating-point formats write its codes to within
    # one code; 16-bit fixed point (the default proposal) moves a few samples of the
    # switching law by up to a few hundred codes (tests/test_fixed_unit.py)
    assert rows["float64"]["max_abs_dcode_same_readings"] == 0
    assert all(rows[f]["max_abs_dcode_same_readings"] <= 1 for f in ("ffp", "ieee32"))
    assert 1 < rows["fixed"]["max_abs_dcode_same_readings"] < 1024
    assert all(r["overflows"] == 0 for r in rows.values())


def test_figures_writes_the_papers_six(tmp_path, capsys):
    assert main(["figures", "--duration", "1", "--arith", "float64", "--out", str(tmp_path)]) == 0
    names = sorted(os.listdir(tmp_path))
    assert names == sorted(["fig4_desired.png", "fig5_errors_load.png", "fig6_control_load.png",
                            "fig7_sliding_load.png", "fig8_errors_noload.png",
                            "fig9_control_noload.png", "figures.json"])
    assert all((tmp_path / n).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for n in names[:-1])


def _jit_calls(tree):
    """Every ``njit``/``vectorize`` decorator or call in ``tree`` (code, not text: the
    templates of generated source are compiled inside their cached caller)."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            numpy_s = isinstance(f, ast.Attribute) and getattr(f.value, "id", "") in ("np", "numpy")
            if not numpy_s and (getattr(f, "id", None) or getattr(f, "attr", None)) in (
                    "njit", "vectorize"):
                yield node
        elif isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            for d in node.decorator_list:
                if (getattr(d, "id", None) or getattr(d, "attr", None)) in ("njit", "vectorize"):
                    yield d                              # bare @njit: no options at all


def test_every_kernel_is_cached_and_none_uses_fastmath():
    """One convention for the JIT: on-disk cache, no fastmath (bit-exactness)."""
    bad = []
    for path in ROOT.glob("*/**/*.py"):
        if path.parts[len(ROOT.parts)] not in ("emulator", "hostsim", "firmware", "tools"):
            continue
        for node in _jit_calls(ast.parse(path.read_text())):
            keywords = {k.arg: k.value for k in getattr(node, "keywords", ())}
            cached = isinstance(keywords.get("cache"), ast.Constant) and keywords["cache"].value
            if not cached or "fastmath" in keywords:
                bad.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert not bad, "\n".join(bad)
