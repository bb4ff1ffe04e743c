"""Flow facts: what the analysis cannot find in the code, said by the code's author.

Three facts, each about one instruction:

``bound N``
    on a loop's branch back to its head: the loop's head runs at most ``N`` times each
    time the loop is entered (a DBcc loop's iterations, a do-while loop's passes).
``count N``
    on a shift or rotate by a register: the count register holds at most ``N`` (mod 64).
``calls SYM[,SYM...]``
    on an indirect JSR/JMP: the routines it may reach.

In an assembly source they are a comment on the instruction's line, anywhere after the
``|``: ``dbmi %d2,1b  | 12/10/14  @bound 24``.  :func:`from_sources` finds them by
assembling each source alone (the cross ``as`` listing gives every line's offset) and
names each by the nearest global symbol before it, ``ffp_add+0x9e``; in an image the fact
applies where that symbol is, if the instruction's bytes there are the listed ones (so a
fact never lands on other code).  A facts file (``--facts FILE``) says the same, one fact a
line, at ``SYMBOL[+OFFSET]`` or an address: ``ffp_add+0x9e bound 24``, optionally with the
instruction's words to check, ``code=51ca,ffea``, and for a ``bound`` the functions it is
said for, ``in=__mulsf3,__divsf3`` (code shared by several routines may loop less in
some: the bound holds where the graph is that function's; without ``in=`` everywhere);
``#`` comments.  The package's facts
for code it does not write itself (libgcc's lb1sf68) are such a file,
emulator/iss/lb1sf68.facts.
"""
from __future__ import annotations

import dataclasses
import re
import subprocess
import tempfile
from pathlib import Path

from smc68k.emulator.iss import toolchain

__all__ = ["Fact", "FactError", "from_sources", "parse", "resolve", "KINDS"]

KINDS = ("bound", "count", "calls")
_ANNOTATION = re.compile(r"@(bound|count|calls)\s+([\w.,+]+)")
_LISTED = re.compile(r"^\s*(\d+) ([0-9a-f]{4}) ((?:[0-9A-F]{4} ?)+)\s*\t(.*)$")


class FactError(ValueError):
    """A flow fact that cannot be read or placed (the message names it)."""


@dataclasses.dataclass(frozen=True)
class Fact:
    """``kind`` (:data:`KINDS`) with ``value`` (an int, or target names for ``calls``) at
    ``where`` (``SYMBOL+OFFSET`` or an address); ``code`` the instruction's words as the
    source assembled (checked in the image), ``origin`` where it was said (file:line);
    ``scope`` the functions (names) a ``bound`` is said for (empty: every one)."""

    where: str
    kind: str
    value: object
    origin: str
    code: tuple = ()
    scope: tuple = ()


def _value(kind: str, text: str, origin: str):
    if kind == "calls":
        return tuple(t for t in text.split(",") if t)
    try:
        n = int(text, 0)
    except ValueError:
        raise FactError(f"{origin}: {kind} needs a number, got {text!r}") from None
    if n < (1 if kind == "bound" else 0):
        raise FactError(f"{origin}: {kind} {n} is out of range")
    return n


def parse(text: str, name: str = "facts") -> list:
    """The facts of a facts file's ``text`` (``name`` for messages)."""
    out = []
    for k, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split()
        origin = f"{name}:{k}"
        options = dict(p.split("=", 1) for p in parts[3:] if "=" in p)
        if len(parts) < 3 or parts[1] not in KINDS or len(options) != len(parts) - 3 \
                or not set(options) <= {"code", "in"}:
            raise FactError(f"{origin}: expected 'WHERE {{{'|'.join(KINDS)}}} VALUE "
                            f"[code=WORD,...] [in=FUNCTION,...]', got {line!r}")
        try:
            code = tuple(int(w, 16) for w in options.get("code", "").split(",") if w)
        except ValueError:
            raise FactError(f"{origin}: code= needs hexadecimal words") from None
        scope = tuple(f for f in options.get("in", "").split(",") if f)
        if scope and parts[1] != "bound":
            raise FactError(f"{origin}: in= is for a bound")
        out.append(Fact(parts[0], parts[1], _value(parts[1], parts[2], origin), origin, code,
                        scope))
    return out


def _globals(obj: Path) -> list:
    """(offset, name) of the object's global text symbols, sorted."""
    nm = toolchain.tools().get("nm")
    if nm is None:
        raise toolchain.ToolchainMissing(f"{toolchain.PREFIX}nm not found "
                                         f"({toolchain.INSTALL_TOOLCHAIN})")
    text = subprocess.run([nm, "--defined-only", str(obj)], capture_output=True, text=True,
                          check=True).stdout
    out = []
    for line in text.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] == "T":
            out.append((int(parts[0], 16), parts[2]))
    return sorted(out)


def _listing(source: Path, tmp: Path) -> tuple:
    """(listing text, object path) of ``source`` assembled alone."""
    asm = toolchain.tools().get("as")
    if asm is None:
        raise toolchain.ToolchainMissing(f"{toolchain.PREFIX}as not found "
                                         f"({toolchain.INSTALL_TOOLCHAIN})")
    obj, lst = tmp / (source.stem + ".o"), tmp / (source.stem + ".lst")
    proc = subprocess.run([asm, "-m68000", "--register-prefix-optional", "-I",
                           str(source.parent), f"-al={lst}", "-o", str(obj), str(source)],
                          capture_output=True, text=True)
    if proc.returncode:
        raise FactError(f"{source}: the assembler refused it: {proc.stderr.strip()}")
    return lst.read_text(), obj


def from_sources(sources) -> list:
    """The annotations of assembly ``sources`` (paths), each at ``SYMBOL+OFFSET``."""
    out = []
    with tempfile.TemporaryDirectory(prefix="smc68k-facts-") as td:
        for source in map(Path, sources):
            lines = source.read_text().splitlines()
            if "@" not in "".join(line.split("|", 1)[-1] for line in lines if "|" in line):
                continue
            listing, obj = _listing(source, Path(td))
            symbols = _globals(obj)
            for row in listing.splitlines():
                m = _LISTED.match(row)
                if m is None or "|" not in m.group(4):
                    continue
                comment = m.group(4).split("|", 1)[1]
                line_no, offset = int(m.group(1)), int(m.group(2), 16)
                origin = f"{source.name}:{line_no}"
                for kind, text in _ANNOTATION.findall(comment):
                    below = [(o, n) for o, n in symbols if o <= offset]
                    if not below:
                        raise FactError(f"{origin}: no global symbol before the annotated line")
                    base, name = below[-1]
                    words = tuple(int(w, 16) for w in m.group(3).split())
                    out.append(Fact(f"{name}+{offset - base:#x}", kind,
                                    _value(kind, text, origin), origin, words))
    return out


def _address(where: str, binary) -> int | None:
    """The address ``where`` names in ``binary``, or None if its symbol is not there."""
    name, _, off = where.partition("+")
    try:
        offset = int(off, 0) if off else 0
        return int(name, 0) + offset
    except ValueError:
        pass
    if name not in binary.symbols:
        return None
    return binary.symbols[name] + offset


def resolve(facts, binary) -> tuple:
    """``(by_address, notes)``: ``{address: {kind: value}}`` of the facts that apply to
    ``binary`` (calls' targets as addresses; a bound said for some functions only under
    ``("bound", entry address)`` per function), and a note for each one skipped."""
    placed, notes = {}, []
    for fact in facts:
        addr = _address(fact.where, binary)
        if addr is None:
            continue                               # that routine is not linked in
        if fact.code and any(binary.read16(addr + 2 * k) != w for k, w in enumerate(fact.code)):
            notes.append(f"{fact.origin}: {fact.kind} at {fact.where} skipped (the image holds "
                         f"other code there)")
            continue
        value = fact.value
        if fact.kind == "calls":
            missing = [t for t in value if _address(t, binary) is None]
            if missing:
                raise FactError(f"{fact.origin}: calls names {', '.join(missing)}, not in the image")
            value = tuple(_address(t, binary) for t in value)
        here = placed.setdefault(addr, {})
        if not fact.scope:
            here[fact.kind] = value
        for name in fact.scope:
            if name in binary.symbols:
                here[fact.kind, binary.symbols[name]] = value
    return placed, notes
