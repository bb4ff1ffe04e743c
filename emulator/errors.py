"""Errors that the command line turns into one clear line and exit status 2."""

__all__ = ["ConfigError", "ToolMissing", "require", "positive", "nonnegative", "within",
           "integer_within"]


class ConfigError(ValueError):
    """A parameter outside its allowed range.

    The message always names the parameter and the range, e.g.
    ``period_s: must be > 0 (got -0.01)``.
    """

    def __init__(self, name: str, allowed: str, got=None):
        self.name = name
        self.allowed = allowed
        self.got = got
        text = f"{name}: must be {allowed}"
        if got is not None:
            text += f" (got {got!r})"
        super().__init__(text)


class ToolMissing(ConfigError):
    """A choice that needs a part of the m68k cross toolchain this machine lacks (the
    message says which and how to install it); tests meeting it skip with that reason."""


def require(cond: bool, name: str, allowed: str, got=None) -> None:
    """Raise :class:`ConfigError` unless ``cond`` holds."""
    if not cond:
        raise ConfigError(name, allowed, got)


def positive(name: str, value) -> float:
    """Check that ``value`` is a finite number > 0 and return it as float."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ConfigError(name, "a number > 0", value) from None
    require(x > 0 and x == x and x != float("inf"), name, "a finite number > 0", value)
    return x


def nonnegative(name: str, value) -> float:
    """Check that ``value`` is a finite number >= 0 and return it as float."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ConfigError(name, "a number >= 0", value) from None
    require(x >= 0 and x != float("inf"), name, "a finite number >= 0", value)
    return x


def within(name: str, value, lo: float, hi: float, unit: str = "") -> float:
    """Check that ``value`` is a finite number in ``[lo, hi]`` and return it as float."""
    allowed = f"a number from {lo:g} to {hi:g}{' ' + unit if unit else ''}"
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ConfigError(name, allowed, value) from None
    require(lo <= x <= hi, name, allowed, value)      # False for NaN too
    return x


def integer_within(name: str, value, lo: int, hi: int) -> int:
    """Check that ``value`` is an integer (not a bool) in ``[lo, hi]`` and return it as int."""
    import numbers
    ok = isinstance(value, numbers.Integral) and not isinstance(value, bool)
    require(ok and lo <= value <= hi, name, f"an integer from {lo:,} to {hi:,}", value)
    return int(value)
