"""The Pascal firmware (firmware/pascal) compiled by Free Pascal and linked into an EPROM image.

:func:`build` writes the generated constants unit (:mod:`.params`) for the configuration
and the REAL chosen, compiles the units with ``ppc68k -O2`` (the assembly of each kept
beside its object, ``NAME.s``), and links them with the board support package
(emulator/rom/bsp: crt0.S, board.ld), the glue for the RTL (``glue.s``), the ``system``
unit's object and, for the FFP REAL, the project's FFP runtime with its Pascal entries
(those of the ``--code pascal`` profile), sections no code reaches left out
(``--gc-sections``).  The image runs with ``smc68k run --image``.

REALs:

``ffp``
    Motorola FFP on firmware/runtime/ffp: the REAL is a record whose operators call the
    runtime's Pascal entries (firmware/pascal/ffp/reals.pas).
``single``
    Free Pascal's own ``single`` on its RTL's soft float; sin/cos built as
    firmware/runtime/mathlib.py builds them (firmware/pascal/single/reals.pas).
"""
from __future__ import annotations

import dataclasses
import shutil
import subprocess
from pathlib import Path

from smc68k.emulator import codegen, formats
from smc68k.emulator.costs import profiles
from smc68k.emulator.errors import ConfigError
from smc68k.emulator.pascal import fpc
from smc68k.emulator.rom import bsp

from . import params

__all__ = ["REALS", "FORMAT_OF", "SOURCE_DIR", "BLOCKS", "TICK_READ", "PascalImage", "build"]

SOURCE_DIR = Path(__file__).resolve().parent
REALS = ("ffp", "single")
#: the traced law's number format each REAL computes as
FORMAT_OF = {"ffp": "ffp", "single": "ieee32"}
#: firmware block (firmware/step.py) -> its Pascal procedure's symbol
BLOCKS = {"sensors": "SENSORS_$$_READ_SENSORS", "trajectory": "TRAJECTORY_$$_DESIRED",
          "errors": "ERRORS_$$_TRACKING_ERRORS", "regressor": "REGRESSOR_$$_COMPUTE_REGRESSOR",
          "switching": "SWITCHING_$$_SWITCHING_FUNCTIONS", "law": "LAW_$$_CONTROL_LAW",
          "output": "OUTPUT_$$_WRITE_OUTPUTS"}
#: the global holding the timer's count as the step read it (trajectory.pas): the tick
#: input the traced law is given, which is the interrupt's unless the step overran
TICK_READ = "U_$TRAJECTORY_$$_SAMPLE"
_GLUE = fpc.GLUE
_MAIN = "smc.pas"


@dataclasses.dataclass(frozen=True)
class PascalImage:
    """A built Pascal image: ``image`` the BSP's :class:`~emulator.rom.bsp.BuiltImage`,
    ``real`` the REAL it computes in, ``units`` the folder of the generated units, the
    objects and the compiler's assembly (``NAME.s``)."""
    image: bsp.BuiltImage
    real: str
    units: Path


def _compile(compiler: fpc.Compiler, real: str, units: Path, main: Path) -> None:
    cmd = compiler.command("-O2", "-a", f"-FU{units}", f"-Fu{units}", f"-Fu{SOURCE_DIR}",
                           f"-Fu{SOURCE_DIR / real}", str(main))
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        lines = [ln for ln in (proc.stdout + proc.stderr).splitlines()
                 if "Error" in ln or "Fatal" in ln] or proc.stdout.splitlines()[-10:]
        raise fpc.FpcError("ppc68k failed (exit {}):\n{}".format(proc.returncode,
                                                                 "\n".join(lines)))


def build(out_dir, real: str = "ffp", firmware=None, board=None, compiler=None,
          name: str | None = None, main=None) -> PascalImage:
    """Compile firmware/pascal with REAL ``real`` and link it with the BSP into ``out_dir``.

    Parameters
    ----------
    out_dir : path
        Where ``NAME.elf`` and ``NAME.s28`` go; the units, objects and assembly go to
        ``out_dir/units``.
    real : str
        One of :data:`REALS`.
    firmware : firmware.config.FirmwareConfig, optional
        The controller's parameters (default: Table IV's); only the paper's
        configuration is implemented (:func:`.params.check_supported`).
    board : emulator.peripherals.BoardConfig, optional
        The board (default: the paper's); its D/A and encoder scales enter the constants.
    compiler : emulator.pascal.fpc.Compiler, optional
        Default: the one :func:`emulator.pascal.fpc.setup` built (it is built if missing).
    name : str, optional
        The files' stem (default ``smc-REAL``).
    main : tuple, optional
        ``(unit name, Pascal source)`` of another unit with the ``timer_handler`` to build
        instead of firmware/pascal/smc.pas (e.g. :func:`.shapes.shapes_unit`'s); it may use
        the firmware's units.

    Returns
    -------
    PascalImage

    Raises
    ------
    ConfigError
        ``real`` unknown, or a firmware field the Pascal units do not implement.
    emulator.pascal.fpc.FpcMissing, emulator.pascal.fpc.FpcError
        No compiler can be built here, or ppc68k refused the units.
    emulator.iss.toolchain.ToolchainError
        The link failed.
    """
    from smc68k.emulator.peripherals import BoardConfig
    from smc68k.firmware.config import FirmwareConfig

    if real not in REALS:
        raise ConfigError("real", f"one of {', '.join(REALS)}", real)
    fw = firmware if firmware is not None else FirmwareConfig()
    bd = board if board is not None else BoardConfig()
    params.check_supported(fw)
    compiler = compiler or fpc.setup()
    unit = formats.get(FORMAT_OF[real])
    out = Path(out_dir)
    units = out / "units"
    shutil.rmtree(units, ignore_errors=True)
    units.mkdir(parents=True)
    (units / "params.pas").write_text(params.params_unit(fw, bd, unit))
    if real == "single":
        (units / "trigconst.pas").write_text(params.trigconst_unit(unit))
    main_path = SOURCE_DIR / _MAIN
    if main is not None:
        main_path = units / f"{main[0]}.pas"
        main_path.write_text(main[1])
    _compile(compiler, real, units, main_path)
    objects = sorted(units.glob("*.o"))
    runtime = []
    if real == "ffp":
        runtime = codegen.runtime_sources("ffp", profiles.get("pascal"))
    sources = [*objects, _GLUE, *runtime, compiler.rtl_units / "system.o"]
    built = bsp.build_image(sources, out, name=name or f"smc-{real}",
                            cflags=["-Wl,--gc-sections", "-Wa,--register-prefix-optional"])
    return PascalImage(built, real, units)
