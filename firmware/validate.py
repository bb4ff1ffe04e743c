"""Checks of firmware parameters at the door: a bad value is a ConfigError naming it."""
from __future__ import annotations

from smc68k.emulator.errors import ConfigError, require

__all__ = ["pair", "finite"]


def pair(name, value, check):
    """``(check(name[0], a), check(name[1], b))`` of a pair ``value``."""
    try:
        a, b = value
    except (TypeError, ValueError):
        raise ConfigError(name, "a pair of numbers", value) from None
    return (check(f"{name}[0]", a), check(f"{name}[1]", b))


def finite(name, value):
    """``value`` as a finite float."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ConfigError(name, "a finite number", value) from None
    require(abs(x) < float("inf"), name, "a finite number", value)
    return x
