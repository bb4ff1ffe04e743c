"""An EPROM image from a file: a linked ELF (with its symbols) or Motorola S-records.

The board's EPROM is :data:`~emulator.rom.memory_map.EPROM_BYTES` from address 0, so every
byte an image loads must fall there: an ELF's loaded segments at their load (physical)
addresses, as the linker placed ``.data``'s initial values in EPROM (``AT > eprom``); an
S-record file's data records.  The ELF reader is the format's own (ELF32, big-endian,
EM_68K: the program headers and ``.symtab``), so a run needs no binutils.
"""
from __future__ import annotations

import dataclasses
import struct
from pathlib import Path
from types import MappingProxyType

from . import memory_map as M
from .srec import SRecordError, parse_srec

__all__ = ["BoardImage", "ImageFileError", "load_image", "load_elf", "from_srec",
           "SYMBOL_KINDS"]

_ELF_MAGIC = b"\x7fELF"
_EM_68K, _PT_LOAD, _SHT_SYMTAB = 4, 1, 2
_SHN_UNDEF, _SHN_ABS = 0, 0xFFF1
SYMBOL_KINDS = {0: "notype", 1: "object", 2: "function"}   # STT_* the reader keeps


class ImageFileError(ValueError):
    """A file that is not a 68000 EPROM image of this board (and why, in one line)."""


@dataclasses.dataclass(frozen=True)
class BoardImage:
    """The EPROM's bytes from address 0 (``data``), and, from an ELF, its symbols.

    ``symbols``: name -> address; ``sizes``: name -> ``st_size``; ``kinds``: name -> one
    of :data:`SYMBOL_KINDS`' values; ``source``: ``"elf"`` or ``"srec"``.
    """
    data: bytes
    symbols: MappingProxyType
    sizes: MappingProxyType
    kinds: MappingProxyType
    source: str

    @property
    def reset_pc(self) -> int:
        """The initial PC: vector 1, the long at address 4."""
        return int.from_bytes(self.data[4:8], "big")


def _place(chunks, what) -> bytes:
    """``[(address, bytes)]`` laid into the EPROM from 0; refuses bytes outside it."""
    end = 0
    for addr, blob in chunks:
        if addr < M.EPROM or addr + len(blob) > M.EPROM + M.EPROM_BYTES:
            raise ImageFileError(f"{what} loads {len(blob)} bytes at {addr:#x}, outside the "
                                 f"EPROM ({M.EPROM:#x}-{M.EPROM + M.EPROM_BYTES - 1:#x})")
        end = max(end, addr + len(blob))
    if end < 8:
        raise ImageFileError(f"{what} holds no reset vectors (nothing loaded at 0-7)")
    data = bytearray(end)
    for addr, blob in chunks:
        data[addr:addr + len(blob)] = blob
    return bytes(data)


def _frozen(d) -> MappingProxyType:
    return MappingProxyType(dict(d))


def load_elf(path) -> BoardImage:
    """The EPROM image of the ELF file at ``path`` (:class:`ImageFileError` if it is not one)."""
    return _elf(Path(path).read_bytes(), str(path))


def _elf(raw: bytes, name: str) -> BoardImage:
    if raw[:4] != _ELF_MAGIC:
        raise ImageFileError(f"{name}: not an ELF file")
    if raw[4] != 1 or raw[5] != 2:
        raise ImageFileError(f"{name}: not a 32-bit big-endian ELF (a 68000's)")
    try:
        (_, _, machine, _, _, phoff, shoff, _, _, phentsize, phnum, shentsize, shnum,
         _) = struct.unpack_from(">16sHHIIIIIHHHHHH", raw, 0)
        if machine != _EM_68K:
            raise ImageFileError(f"{name}: an ELF for machine {machine}, not the 68000 (4)")
        chunks = []
        for i in range(phnum):
            p_type, off, _, paddr, filesz, _, _, _ = struct.unpack_from(
                ">IIIIIIII", raw, phoff + i * phentsize)
            if p_type == _PT_LOAD and filesz:
                chunks.append((paddr, raw[off:off + filesz]))
        sections = [struct.unpack_from(">IIIIIIIIII", raw, shoff + i * shentsize)
                    for i in range(shnum)]
        symbols, sizes, kinds = {}, {}, {}
        for sec in sections:
            if sec[1] != _SHT_SYMTAB:
                continue
            strtab = sections[sec[6]]
            strings = raw[strtab[4]:strtab[4] + strtab[5]]
            for off in range(sec[4], sec[4] + sec[5], 16):
                st_name, value, size, info, _, shndx = struct.unpack_from(">IIIBBH", raw, off)
                kind = SYMBOL_KINDS.get(info & 0xF)
                if shndx in (_SHN_UNDEF, _SHN_ABS) or kind is None or not st_name:
                    continue
                sym = strings[st_name:strings.index(b"\0", st_name)].decode("ascii", "replace")
                if sym not in symbols:          # the first of duplicate local names wins
                    symbols[sym], sizes[sym], kinds[sym] = value, size, kind
    except (struct.error, IndexError, ValueError) as exc:
        if isinstance(exc, ImageFileError):
            raise
        raise ImageFileError(f"{name}: a truncated or damaged ELF file ({exc})") from None
    return BoardImage(_place(chunks, name), _frozen(symbols), _frozen(sizes), _frozen(kinds),
                      "elf")


def from_srec(text: str, name: str = "S-records") -> BoardImage:
    """The EPROM image of S-record ``text`` (no symbols)."""
    try:
        chunks, _, _ = parse_srec(text)
    except SRecordError as exc:
        raise ImageFileError(f"{name}: {exc}") from None
    if not chunks:
        raise ImageFileError(f"{name}: no S1/S2/S3 data records")
    return BoardImage(_place(sorted(chunks.items()), name), _frozen({}), _frozen({}),
                      _frozen({}), "srec")


def load_image(path) -> BoardImage:
    """The image in the file at ``path``: an ELF by its magic number, else S-records.

    Raises
    ------
    ImageFileError
        A missing or unreadable file, or one that is neither (the reason in one line).
    """
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise ImageFileError(f"{path}: {exc.strerror or exc}") from None
    if raw[:4] == _ELF_MAGIC:
        return _elf(raw, str(path))
    if not raw.lstrip()[:1] == b"S":
        raise ImageFileError(f"{path}: neither an ELF file nor Motorola S-records")
    try:
        text = raw.decode("ascii")
    except UnicodeDecodeError:
        raise ImageFileError(f"{path}: neither an ELF file nor Motorola S-records") from None
    return from_srec(text, str(path))
