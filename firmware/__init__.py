"""The target program: control laws written against the firmware interface.

``smc``: the paper's sliding-mode controller (:class:`firmware.config.FirmwareConfig`,
:mod:`firmware.step`), the default; ``pd``: a PD controller with gravity
compensation (:mod:`firmware.pd`), the classical baseline.  :func:`get` resolves a
name, a ``MODULE:FUNCTION`` string or a firmware object (the interface:
:mod:`emulator.firmware_api`).
"""
import smc68k.emulator  # noqa: F401  (keys numba's cache to the source first)

__all__ = ["LAWS", "get"]

# short name -> "module:attribute" of a firmware class (made with its defaults)
LAWS = {"smc": "smc68k.firmware.config:FirmwareConfig", "pd": "smc68k.firmware.pd:PDConfig"}


def get(spec):
    """The firmware for ``spec``: a short name of :data:`LAWS`, ``MODULE:FUNCTION``, or an object."""
    from smc68k.emulator import firmware_api
    if firmware_api.is_firmware(spec):
        return spec
    if isinstance(spec, str) and spec in LAWS:
        return firmware_api.load(LAWS[spec])
    if isinstance(spec, str) and ":" not in spec:
        from smc68k.emulator.errors import ConfigError
        raise ConfigError("firmware", f"one of {', '.join(LAWS)} or MODULE:FUNCTION", spec)
    return firmware_api.load(spec)
