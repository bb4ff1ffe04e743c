"""The firmware interface: what a control law must be to run on the emulated board.

A firmware is an object with

``name``
    a short label (reports, trace metadata);
``home``
    ``(θ1, θ2)`` in rad: the joint angles at which the encoders read 0 (the arm
    starts there, plus the scenario's initial offset);
``trace(fw, board)``
    writes one sample period of the controller against the tracer ``fw``
    (:class:`emulator.program.Tracer`) for the board ``board``
    (:class:`emulator.peripherals.BoardConfig`).

Inside ``trace`` the firmware reads the board's inputs with ``fw.input(name)``
(:data:`INPUTS`: ``encoder1``, ``encoder2`` — the 16-bit port readings — and
``tick``, the timer's tick count), computes in REAL and integer values (Python
arithmetic on them, ``fw.select``/``fw.lt``/``fw.clamp``/``fw.sincos`` and the
other tracer operations; no Python ``if`` on a computed value), keeps state in
``fw.state_real``/``fw.state_int`` with ``fw.store``, and writes the D/A codes with
``fw.output("dac1", code)`` and ``fw.output("dac2", code)`` (:data:`OUTPUTS`).
Optional: ``with fw.block(name):`` attributes operations to a block of the
budget; ``fw.probe(name, value)`` records a value in the trace each sample (the
probes ``qd1``, ``qd2`` — the desired joint angles — give the run's tracking
error; without them the summary has none).

A plain function ``f(fw, board)`` becomes a firmware with :class:`FunctionFirmware`.
:func:`build` traces a firmware into a :class:`emulator.program.Program`.
"""
from __future__ import annotations

import importlib
import inspect
from dataclasses import dataclass
from typing import Callable, Protocol, runtime_checkable

from smc68k.emulator.errors import ConfigError
from smc68k.emulator.program import Program, TraceError, Tracer

__all__ = ["Firmware", "FunctionFirmware", "INPUTS", "OUTPUTS", "TRACKING_PROBES", "build",
           "is_firmware", "load"]

INPUTS = ("encoder1", "encoder2", "tick")
OUTPUTS = ("dac1", "dac2")
TRACKING_PROBES = ("qd1", "qd2")


@runtime_checkable
class Firmware(Protocol):
    """The interface a control law implements (see the module docstring)."""
    name: str
    home: tuple

    def trace(self, fw: Tracer, board) -> None: ...


@dataclass(frozen=True)
class FunctionFirmware:
    """A firmware from a function ``fn(fw, board)``; ``home`` defaults to ``fn.home`` or (0, 0)."""
    fn: Callable
    home: tuple = None
    name: str = None

    def __post_init__(self):
        if self.home is None:
            object.__setattr__(self, "home", tuple(getattr(self.fn, "home", (0.0, 0.0))))
        if self.name is None:
            object.__setattr__(self, "name", f"{self.fn.__module__}:{self.fn.__qualname__}")

    def trace(self, fw, board) -> None:
        self.fn(fw, board)


def is_firmware(obj) -> bool:
    """True for an object of the firmware interface (not a class of one)."""
    return (not isinstance(obj, type) and isinstance(obj, Firmware)
            and callable(getattr(obj, "trace", None)))


def _import(module_name: str):
    """Import ``module_name``; a module of the current directory is found too (a console
    script's path does not hold it)."""
    import os
    import sys
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError:
        here = os.getcwd()
        if here in sys.path:
            raise
        sys.path.append(here)
        return importlib.import_module(module_name)


def load(spec: str):
    """The firmware named by ``"MODULE:ATTRIBUTE"``: a firmware object, or a function
    ``f(fw, board)``, or a class / factory called with no arguments that gives one."""
    if not isinstance(spec, str) or ":" not in spec:
        raise ConfigError("firmware", "MODULE:FUNCTION (e.g. mypkg.laws:my_law)", spec)
    module_name, attr = spec.split(":", 1)
    try:
        module = _import(module_name)
    except ImportError as exc:
        raise ConfigError("firmware", f"an importable module ({exc})", spec) from None
    obj = module
    for part in attr.split("."):
        obj = getattr(obj, part, None)
        if obj is None:
            raise ConfigError("firmware", f"a name defined in {module_name}", spec)
    if is_firmware(obj):
        return obj
    if isinstance(obj, type):
        made = obj()
        if is_firmware(made):
            return made
    if callable(obj):
        try:
            inspect.signature(obj).bind(None, None)
        except TypeError:
            raise ConfigError("firmware", "a firmware object or a function f(fw, board) of "
                                          "two arguments", spec) from None
        except ValueError:          # a builtin without a signature: the trace will tell
            pass
        return FunctionFirmware(obj)
    raise ConfigError("firmware", "a firmware object or a function f(fw, board)", spec)


def build(firmware, board, capabilities=frozenset()) -> Program:
    """Trace ``firmware`` once into a program, checked against the board's ports."""
    fw = Tracer(capabilities=capabilities)
    try:
        firmware.trace(fw, board)
    except (TraceError, ConfigError):
        raise
    except (TypeError, AttributeError, ValueError, ArithmeticError) as exc:
        # a callable that is not written against the tracer (os:getcwd, operator:add)
        raise ConfigError("firmware", "a firmware written against the tracer's API "
                                      "(emulator.firmware_api)",
                          f"{firmware.name}: {type(exc).__name__}: {exc}") from None
    prog = fw.program()
    extra = sorted(set(prog.inputs) - set(INPUTS))
    if extra:
        raise ConfigError("firmware", f"reading only the board's inputs {INPUTS}",
                          f"{firmware.name} reads {extra}")
    missing = sorted(set(OUTPUTS) - set(prog.outputs))
    if missing or set(prog.outputs) - set(OUTPUTS):
        raise ConfigError("firmware", f"writing exactly the outputs {OUTPUTS}",
                          f"{firmware.name} writes {sorted(prog.outputs)}")
    return prog
