"""The linked lb1sf68 image decoded once per process: what the replay and the compiled code run.

:func:`decoded` links the image (``emulator.iss.lb1sf68``, it needs the cross toolchain),
decodes it into rows (:mod:`.lb1sf68_rows`) and finds each REAL opcode's routine.
Its :attr:`Program.fingerprint` names that content: the cost table carries it, and the
compiled routines (:mod:`.compiled`) run only on a table whose image they were made from.
"""
from __future__ import annotations

import functools
import hashlib
from typing import NamedTuple

import numpy as np

from smc68k.emulator import ops
from smc68k.emulator.errors import ToolMissing

from . import lb1sf68_rows

__all__ = ["ROUTINES", "Program", "decoded", "fingerprint"]

ROUTINES = {ops.ADD: "__addsf3", ops.SUB: "__subsf3", ops.MUL: "__mulsf3", ops.DIV: "__divsf3",
            ops.CMP: "__cmpsf2", ops.I2F: "__floatsisf", ops.F2I: "__fixsfsi"}


class Program(NamedTuple):
    """The decoded image.

    Attributes
    ----------
    base, writable : int
        The image's first address and that of its writable data (the code ends there).
    rows, dyn, pcs : numpy.ndarray
        :func:`.lb1sf68_rows.build`'s rows, tabulated timings and instruction addresses.
    pcidx : numpy.ndarray
        (address - base) // 2 -> row, -1 between instructions.
    data : numpy.ndarray
        The writable bytes (int64), as loaded.
    entries : numpy.ndarray
        Each opcode's routine address (-1: none).
    fingerprint : int
        :func:`fingerprint` of the above.
    """
    base: int
    writable: int
    rows: np.ndarray
    pcidx: np.ndarray
    dyn: np.ndarray
    data: np.ndarray
    entries: np.ndarray
    pcs: np.ndarray
    fingerprint: int


def fingerprint(base, writable, rows, dyn, data, entries) -> int:
    """A 60-bit hash of everything the routines' runs depend on (fits an int64 table slot)."""
    h = hashlib.sha256(np.array([base, writable], np.int64).tobytes())
    for part in (rows, dyn, data, entries):
        h.update(np.ascontiguousarray(part, np.int64).tobytes())
    return int.from_bytes(h.digest()[:8], "little") >> 4


@functools.lru_cache(maxsize=1)
def decoded() -> Program:
    """The linked lb1sf68 image decoded (raises :class:`~emulator.errors.ToolMissing`, saying
    what to install, where the m68k cross binutils or libgcc are missing)."""
    from smc68k.emulator.iss import lb1sf68, toolchain
    reason = toolchain.missing(machine=False)
    if reason:
        raise ToolMissing("arith", "a format whose runtime is installed here (ieee32 runs "
                          f"libgcc's lb1sf68 for its clocks: {reason})", "ieee32")
    img = lb1sf68.image()
    rows, dyn, pcs = lb1sf68_rows.build(img)
    pcidx = -np.ones((img.writable - img.base) // 2 + 1, np.int64)
    pcidx[(pcs - img.base) >> 1] = np.arange(len(pcs))
    data = np.frombuffer(img.data[img.writable - img.base:], np.uint8).astype(np.int64)
    entries = np.full(ops.N_OPCODES, -1, np.int64)
    for op, name in ROUTINES.items():
        entries[op] = img.address(name)
    return Program(img.base, img.writable, rows, pcidx, dyn, data, entries, pcs,
                   fingerprint(img.base, img.writable, rows, dyn, data, entries))
