"""Number formats of the target, and their registry.

Each format is one unit (:class:`emulator.formats.unit.NumberFormat`): its
words, its jitted kernels, its cost model, its capabilities and exception flags.
The rest of the emulator reaches a format only through :func:`get`.

Four are built in: ``float64`` (the host, the ideal reference: :data:`REFERENCE`),
``ffp`` (Motorola Fast Floating Point, the project's own 68000 runtime), ``ieee32``
(binary32 as libgcc's lb1sf68 computes it) and ``fixed`` (fixed point as a 68000
programmer writes it).  A user's format registers itself with :func:`register`.  A
format may name variants of itself (``fixed16``: 16-bit words throughout), which
:func:`get` also gives (:meth:`~emulator.formats.unit.NumberFormat.variants`).  The
tools reach a format's options, calibrations, wait states and scaling through the
unit's hooks (:mod:`emulator.formats.unit`), never by its name.

>>> from smc68k.emulator import formats
>>> formats.get("ffp").capabilities
frozenset({'sincos'})
"""
from __future__ import annotations

import importlib

from smc68k.emulator.errors import ConfigError

from .unit import Calibration, NumberFormat

__all__ = ["NumberFormat", "Calibration", "get", "register", "unregister", "names",
           "variant_names", "is_registered", "available", "BUILTIN", "REFERENCE"]

# name -> module whose ``UNIT`` is the format (imported on first use)
BUILTIN = {"float64": "smc68k.emulator.formats.float64.unit", "ffp": "smc68k.emulator.formats.ffp.unit",
           "ieee32": "smc68k.emulator.formats.ieee32.unit", "fixed": "smc68k.emulator.formats.fixed.unit"}
_REGISTRY: dict = {}
#: The format every other is compared with: the host's float64, no rounding of its own.
REFERENCE = "float64"


def register(unit: NumberFormat, replace: bool = False) -> NumberFormat:
    """Make ``unit`` available by its name (``replace`` to re-register the same name)."""
    if not isinstance(unit, NumberFormat):
        raise ConfigError("unit", "a NumberFormat", type(unit).__name__)
    if not unit.name or not unit.name.replace("_", "").isalnum():
        raise ConfigError("unit.name", "a non-empty identifier", unit.name)
    if unit.real_op is None or unit.value is None:
        raise ConfigError(f"{unit.name}.real_op", "a jitted kernel (and .value)", None)
    if not replace and (unit.name in _REGISTRY or unit.name in BUILTIN):
        raise ConfigError("unit.name", "a name not yet registered", unit.name)
    _REGISTRY[unit.name] = unit
    return unit


def unregister(name: str) -> None:
    """Forget a format registered with :func:`register` (built-in formats stay)."""
    if name in BUILTIN:
        raise ConfigError("name", "a format registered by the user, not a built-in one", name)
    _REGISTRY.pop(name, None)


def names() -> tuple:
    """The names of the formats available now (built-in first)."""
    return tuple(BUILTIN) + tuple(n for n in _REGISTRY if n not in BUILTIN)


def _load(name) -> NumberFormat:
    if name not in _REGISTRY:
        _REGISTRY[name] = importlib.import_module(BUILTIN[name]).UNIT
    return _REGISTRY[name]


def variant_names() -> dict:
    """``{variant name: the format it is a variant of}`` over the formats available."""
    return {v: name for name in names() for v in _load(name).variants()}


def get(name) -> NumberFormat:
    """The format called ``name``, or a format's variant of that name (a NumberFormat
    passes through)."""
    if isinstance(name, NumberFormat):
        return name
    if name in _REGISTRY or name in BUILTIN:
        return _load(name)
    of = variant_names().get(name)
    if of is None:
        raise ConfigError("arith", f"one of {', '.join(names() + tuple(variant_names()))}", name)
    return _load(of).variants()[name]


def is_registered(unit: NumberFormat) -> bool:
    """True when ``unit`` is the one :func:`get` gives for its name (False for a unit built
    with other settings, e.g. a 16-bit ``FixedFormat``: its name alone does not rebuild it)."""
    return unit.name in names() and get(unit.name) is unit


def available() -> tuple:
    """The formats whose cost tables load here (a missing table, or the cross toolchain
    ieee32's costs are run on, leaves a format out)."""
    out = []
    for name in names():
        try:
            unit = get(name)
            unit.prepare(None)
            out.append(name)
        except (ImportError, FileNotFoundError, ConfigError):
            pass
    return tuple(out)
