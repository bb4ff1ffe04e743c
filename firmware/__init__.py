"""The target program: control laws written against the firmware interface.

``smc``: the paper's sliding-mode controller (:class:`firmware.config.FirmwareConfig`,
:mod:`firmware.step`), the default; ``pd``: a PD controller with gravity
compensation (:mod:`firmware.pd`), the classical baseline.  :func:`get` resolves a
name, a ``MODULE:FUNCTION`` string or a firmware object (the interface:
:mod:`emulator.firmware_api`).
"""
import emulator  # noqa: F401  (keys numba's cache to the source first)

__all__ = ["LAWS", "get"]

# short name -> "module:attribute" of a firmware class (made with its defaults)
LAWS = {"smc": "firmware.config:FirmwareConfig", "pd": "firmware.pd:PDConfig"}


def get(spec):
    """The firmware for ``spec``: a short name of :data:`LAWS`, ``MODULE:FUNCTION``, or an object."""
    from emulator import firmware_api
    if firmware_api.is_firmware(spec):
        return spec
    if isinstance(spec, str) and spec in LAWS:
        return firmware_api.load(LAWS[spec])
    if isinstance(spec, str) and ":" not in spec:
        from emulator.errors import ConfigError
        raise ConfigError("firmware", f"one of {', '.join(LAWS)} or MODULE:FUNCTION", spec)
    return firmware_api.load(spec)
