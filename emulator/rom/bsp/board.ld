/* board.ld: the smc68k board's EPROM and RAM (board.h, emulator/rom/memory_map.py).
 *
 * EPROM at 0: the vectors (crt0.S's .vectors, first), code, constants, then the load
 * image of .data; RAM: .data (copied there by crt0.S at reset), .bss (cleared by it),
 * the stack from the top of RAM down.  crt0.S reads __data_load, __data_start,
 * __data_end, __bss_start and __bss_end.
 */
ENTRY(bsp_reset)
MEMORY
{
  eprom (rx) : ORIGIN = 0x000000, LENGTH = 0x10000
  ram (rwx)  : ORIGIN = 0x010000, LENGTH = 0x10000
}
SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > eprom
  .text : { *(.text .text.*) } > eprom
  .rodata : { *(.rodata .rodata.*) . = ALIGN(4); } > eprom
  .data : { __data_start = .; *(.data .data.*) . = ALIGN(4); __data_end = .; } > ram AT > eprom
  __data_load = LOADADDR(.data);
  .bss (NOLOAD) : { __bss_start = .; *(.bss .bss.* COMMON) . = ALIGN(4); __bss_end = .; } > ram
  __image_end = LOADADDR(.data) + SIZEOF(.data);
  /* a kilobyte of stack at least above .bss */
  ASSERT(__bss_end + 1024 <= ORIGIN(ram) + LENGTH(ram), "board.ld: RAM leaves less than 1 KiB of stack")
  /DISCARD/ : { *(.note.*) *(.comment) *(.eh_frame) }
}
