| glue.s: what Free Pascal's program start-up would define, for Pascal units linked with
| the board support package (emulator/rom/bsp) instead.
|
| INITFINAL: the table of unit initialisations and finalisations the compiler writes for
| a program; the image has no Pascal program (crt0.S starts it), so no unit is listed.
| _haltproc: where the RTL's Halt ends (a run-time error, e.g. 207 for an invalid
| floating-point operation): TRAP #15, whose vector's stub writes 47 on the LED and stops
| the board, so the run reports the fault and where it happened.

	.section .note.GNU-stack,"",@progbits

	.data
	.globl INITFINAL
INITFINAL:
	.long 0, 0		| TableCount, InitCount

	.text
	.globl _haltproc
_haltproc:
	trap #15
