"""A linked 68000 program read from its ELF file: the bytes at their run addresses, the symbols.

Only what the analysis needs of ELF32 big-endian (the cross linker's output): the
allocated sections with contents (``SHT_PROGBITS``), placed at their run addresses
(a ROM's ``.data`` runs in RAM, so its copy in EPROM is not code), and the symbol table.
S-records carry no symbols, so the analysis takes the ELF the linker wrote.
(emulator.rom.image_file reads an ELF's load image for the board: load addresses, no
symbol binding; the analysis needs the run addresses and which names are global.)
"""
from __future__ import annotations

import dataclasses
import struct
from pathlib import Path

__all__ = ["Binary", "ElfError", "read_elf", "from_sections"]

_PROGBITS, _SYMTAB, _ALLOC = 1, 2, 0x2
_EM_68K = 4


class ElfError(ValueError):
    """The file is not a 68000 ELF executable the analysis can read (the message says why)."""


@dataclasses.dataclass(frozen=True)
class Binary:
    """The program's memory and symbols.

    ``chunks`` are ``(address, bytes)`` of the loaded sections; ``symbols`` maps each
    defined name to its address, ``global_names`` the names bound globally (they name
    the functions in reports).
    """

    chunks: tuple
    symbols: dict
    global_names: frozenset

    def read16(self, addr: int) -> int:
        """The big-endian word at ``addr``; ElfError if no section holds it."""
        for base, data in self.chunks:
            if base <= addr and addr + 2 <= base + len(data):
                k = addr - base
                return (data[k] << 8) | data[k + 1]
        raise ElfError(f"address {addr:#x} is outside every section of the image")

    def read32(self, addr: int) -> int:
        """The big-endian long at ``addr``."""
        return (self.read16(addr) << 16) | self.read16(addr + 2)

    def name_at(self, addr: int) -> str:
        """``symbol+offset`` of the nearest symbol at or below ``addr`` (globals first)."""
        best, best_addr = None, -1
        for name, a in self.symbols.items():
            better = a > best_addr or (a == best_addr and name in self.global_names
                                       and best not in self.global_names)
            if a <= addr and better and not name.startswith("."):
                best, best_addr = name, a
        if best is None:
            return f"{addr:#x}"
        return best if addr == best_addr else f"{best}+{addr - best_addr:#x}"

    def function_name(self, addr: int) -> str:
        """A name for the function entered at ``addr``: a global there, any symbol, or hex."""
        here = [n for n, a in self.symbols.items() if a == addr and not n.startswith(".")]
        named = sorted(n for n in here if n in self.global_names) or sorted(here)
        return named[0] if named else f"{addr:#x}"


def from_sections(chunks, symbols, global_names=()) -> Binary:
    """A :class:`Binary` from ``(address, bytes)`` pairs and a name -> address mapping."""
    return Binary(tuple((int(a), bytes(d)) for a, d in chunks), dict(symbols),
                  frozenset(global_names))


def read_elf(path) -> Binary:
    """Read a 68000 ELF executable (ElfError on anything else, naming the file)."""
    raw = Path(path).read_bytes()
    if raw[:4] != b"\x7fELF":
        raise ElfError(f"{path}: not an ELF file (S-records carry no symbols: give the ELF "
                       f"the linker wrote)")
    if raw[4] != 1 or raw[5] != 2:
        raise ElfError(f"{path}: not a 32-bit big-endian ELF file")
    (_, machine, _, _, _, shoff, _, _, _, _, shentsize, shnum, _) = struct.unpack_from(
        ">HHIIIIIHHHHHH", raw, 16)
    if machine != _EM_68K:
        raise ElfError(f"{path}: ELF machine {machine}, not the 68000 (4)")
    sections = [struct.unpack_from(">IIIIIIIIII", raw, shoff + k * shentsize)
                for k in range(shnum)]
    chunks = [(addr, raw[off:off + size]) for (_, kind, flags, addr, off, size, *_) in sections
              if kind == _PROGBITS and flags & _ALLOC and size]
    symbols, globals_ = {}, set()
    for (_, kind, _, _, off, size, link, _, _, entsize) in sections:
        if kind != _SYMTAB:
            continue
        strtab = sections[link]
        names = raw[strtab[4]:strtab[4] + strtab[5]]
        for k in range(1, size // entsize):
            name_off, value, _, info, _, shndx = struct.unpack_from(">IIIBBH", raw,
                                                                    off + k * entsize)
            if shndx == 0 or shndx >= 0xFF00 or info & 0xF in (3, 4):   # undefined, abs, file
                continue
            name = names[name_off:names.index(b"\0", name_off)].decode()
            if name:
                symbols.setdefault(name, value)
                if info >> 4 == 1:
                    globals_.add(name)
    return from_sections(chunks, symbols, globals_)
