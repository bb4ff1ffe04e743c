"""The firmware as it would be burnt into the board's EPROM, and the board that runs it.

- :mod:`.memory_map`: the single-board computer's address map (EPROM, RAM, the ports);
- :mod:`.srec`: Motorola S-records, written and parsed with their checksums;
- :mod:`.build`: the complete firmware (vectors, start-up, the timer interrupt running the
  step, the runtime, the tables) linked into an EPROM image, an ELF with symbols and
  S-records (``smc68k rom``);
- :mod:`.board`: that image on the instruction-level 68000 with memory-mapped encoder,
  D/A and timer models (``smc68k run --engine iss``, hostsim/iss_loop.py), or any image
  (``ImageBoard``: ``smc68k run --image``, hostsim/image_loop.py);
- :mod:`.image_file`: an image read from an ELF file (its symbols too) or S-records;
- :mod:`.bsp`: the board support package for firmware of your own (``board.h``,
  ``crt0.S``, ``board.ld``; ``smc68k bsp``).
"""
from .build import RomImage, build_rom, rom_source, write_rom
from .memory_map import MAP

__all__ = ["RomImage", "build_rom", "rom_source", "write_rom", "MAP"]
