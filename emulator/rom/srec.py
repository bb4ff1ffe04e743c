"""Motorola S-records: the EPROM programmer's file format.

``S0`` a header, ``S2`` data records with 24-bit addresses (the 68000's address bus),
``S8`` the end with the start address (the reset vector's PC).  Every record is
``S<type><count><address><data><checksum>`` in hexadecimal: ``count`` the bytes of
address, data and checksum; ``checksum`` the ones' complement of the low byte of the sum
of the count, address and data bytes.
"""
from __future__ import annotations

__all__ = ["checksum", "record", "to_srec", "parse_srec", "SRecordError"]

DATA_BYTES = 32               # data bytes per S2 record
_ADDRESS_BYTES = {"0": 2, "1": 2, "2": 3, "3": 4, "5": 2, "7": 4, "8": 3, "9": 2}


class SRecordError(ValueError):
    """A line that is not a well-formed S-record (its line number and why)."""


def checksum(payload: bytes) -> int:
    """The record's checksum over ``payload`` (count, address and data bytes)."""
    return 0xFF - (sum(payload) & 0xFF)


def record(kind: str, address: int, data: bytes = b"") -> str:
    """One S-record line of type ``kind`` ("0", "2", "8", ...)."""
    n = _ADDRESS_BYTES[kind]
    if not 0 <= address < 1 << (8 * n):
        raise ValueError(f"address {address:#x} does not fit an S{kind} record")
    body = bytes([n + len(data) + 1]) + address.to_bytes(n, "big") + bytes(data)
    return f"S{kind}{body.hex().upper()}{checksum(body):02X}"


def to_srec(data: bytes, base: int = 0, start: int = 0, header: str = "smc68k") -> str:
    """``data`` loaded at ``base`` as S0/S2/S8 records (``start``: the S8 entry address)."""
    lines = [record("0", 0, header.encode("ascii"))]
    for off in range(0, len(data), DATA_BYTES):
        lines.append(record("2", base + off, data[off:off + DATA_BYTES]))
    lines.append(record("8", start))
    return "\n".join(lines) + "\n"


def parse_srec(text: str) -> tuple[dict, int | None, bytes]:
    """``({address: data bytes}, start address, header)`` of S-record text; every
    checksum and count is checked (:class:`SRecordError` naming the line)."""
    chunks, start, header = {}, None, b""
    for i, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line:
            continue
        if len(line) < 4 or line[0] != "S" or line[1] not in _ADDRESS_BYTES:
            raise SRecordError(f"line {i}: not an S-record: {line[:12]!r}")
        try:
            body = bytes.fromhex(line[2:])
        except ValueError:
            raise SRecordError(f"line {i}: not hexadecimal") from None
        if body[0] != len(body) - 1:
            raise SRecordError(f"line {i}: count {body[0]} but {len(body) - 1} bytes follow")
        if checksum(body[:-1]) != body[-1]:
            raise SRecordError(f"line {i}: checksum {body[-1]:02X}, expected "
                               f"{checksum(body[:-1]):02X}")
        n = _ADDRESS_BYTES[line[1]]
        address, data = int.from_bytes(body[1:1 + n], "big"), body[1 + n:-1]
        if line[1] == "0":
            header = data
        elif line[1] in "123":
            chunks[address] = data
        elif line[1] in "789":
            start = address
    return chunks, start, header
