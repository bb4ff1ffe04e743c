"""The shape of the tree: one installed package, tools/ in rooms, private names kept private,
formats reached only through their units."""
from __future__ import annotations

import ast
from pathlib import Path

from smc68k.emulator import formats

ROOT = Path(__file__).resolve().parents[1]
PARTS = ("firmware", "emulator", "hostsim", "tools")


def _sources(*parts):
    for part in parts:
        yield from sorted((ROOT / part).rglob("*.py"))


def _private_imports(path: Path) -> list:
    """``from m import _x`` of a module other than the file's own package's ``__future__``."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.ImportFrom) and node.module != "__future__":
            found += [f"{path.relative_to(ROOT)}:{node.lineno}: {a.name}"
                      for a in node.names if a.name.startswith("_")]
    return found


def test_no_module_imports_a_private_name_of_another():
    bad = [hit for p in _sources(*PARTS, "tests", "smc68k") for hit in _private_imports(p)]
    assert not bad, bad


def test_tools_is_rooms():
    loose = sorted(p.name for p in (ROOT / "tools").glob("*.py") if p.name != "__init__.py")
    rooms = sorted(p.name for p in (ROOT / "tools").iterdir() if (p / "__init__.py").exists())
    assert not loose, loose
    assert len(rooms) >= 5, rooms


def _format_names():
    names = set(formats.names()) | set(formats.variant_names())
    return names


def _names_tested(path: Path, names) -> list:
    """A format's name compared with (``==``, ``!=``, ``in``) or asked for by name
    (``get("ffp")``) in code, docstrings and data aside."""
    hits = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        consts = []
        if isinstance(node, ast.Compare):
            consts = [node.left, *node.comparators]
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", "")) in (
                "get", "_unit", "unit"):
            consts = node.args[:1]
        for c in consts:
            elts = c.elts if isinstance(c, (ast.Tuple, ast.List, ast.Set)) else [c]
            hits += [f"{path.relative_to(ROOT)}:{node.lineno}: {e.value!r}" for e in elts
                     if isinstance(e, ast.Constant) and e.value in names]
    return hits


def test_tools_name_no_format():
    names = _format_names()
    bad = [hit for p in _sources("tools") for hit in _names_tested(p, names)]
    assert not bad, bad


def test_one_installed_package():
    import smc68k
    from smc68k import emulator, firmware, hostsim, tools
    for part in (emulator, firmware, hostsim, tools):
        assert part.__name__.startswith("smc68k."), part.__name__
    assert smc68k.__version__ != "unknown"


# the parts in their layers, lowest first: a part imports only from its own layer or below
LAYERS = ("emulator", "firmware", "hostsim", "tools")
ABOVE_ITS_FOLDER = {"emulator.testing": "hostsim"}     # test support drawing arm states


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def _imports(path: Path) -> set:
    """The project modules ``path`` imports at module level (``smc68k.`` stripped), relative
    imports resolved, and with each the packages above it that the import runs first (an
    ``__init__`` that imports more is part of the import)."""
    me = _module_name(path)
    package = me if path.name == "__init__.py" else me.rpartition(".")[0]
    named = set()
    for node in ast.parse(path.read_text(), str(path)).body:
        if isinstance(node, ast.Import):
            named |= {a.name.removeprefix("smc68k.") for a in node.names
                      if a.name.startswith("smc68k.")}
        elif isinstance(node, ast.ImportFrom) and node.level:
            base = ".".join(package.split(".")[:len(package.split(".")) - node.level + 1])
            module = f"{base}.{node.module}" if node.module else base
            named |= {module} | {f"{module}.{a.name}" for a in node.names}
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("smc68k."):
            module = node.module.removeprefix("smc68k.")
            named |= {module} | {f"{module}.{a.name}" for a in node.names}
    mine = {".".join(me.split(".")[:k]) for k in range(1, me.count(".") + 2)}
    above = {".".join(m.split(".")[:k]) for m in named for k in range(1, m.count(".") + 1)}
    return (named | above) - mine


def _layer(module: str) -> int:
    for prefix, part in ABOVE_ITS_FOLDER.items():
        if module == prefix or module.startswith(prefix + "."):
            return LAYERS.index(part)
    return LAYERS.index(module.split(".")[0])


def test_every_import_points_down():
    bad = []
    for p in _sources(*PARTS):
        me = _module_name(p)
        bad += [f"{me} -> {m}" for m in _imports(p) if m.split(".")[0] in LAYERS
                and _layer(m) > _layer(me)]
    assert not bad, bad


def test_no_circle_of_module_level_imports():
    graph = {_module_name(p): set() for p in _sources(*PARTS)}
    for p in _sources(*PARTS):
        graph[_module_name(p)] = {m for m in _imports(p) if m in graph} - {_module_name(p)}
    state, circle = {}, []

    def visit(m, path):
        state[m] = "open"
        for n in sorted(graph[m]):
            if state.get(n) == "open":
                circle.append(path[path.index(n):] + [n] if n in path else [m, n])
            elif n not in state:
                visit(n, path + [n])
        state[m] = "done"

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    assert not circle, circle
