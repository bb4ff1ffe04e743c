| crt0.S: vectors and start-up of the smc68k board (board.h, board.ld).
|
| Vector 0 the initial SSP (the top of RAM), 1 the reset PC (bsp_reset), 64 the timer's
| bsp_timer_isr; every other vector a stub that puts its number in D0 and goes to
| bsp_fault: both D/A registers to mid-scale (0 V), the number on the LED port, STOP.
|
| Reset: .data copied from its load address in EPROM to RAM, .bss cleared, board_init()
| called if the image defines it, the sample timer programmed and started, interrupts
| enabled, then the background loop bsp_idle: one BRA.S to itself, between whose
| executions the board takes the timer's interrupt.
#include "board.h"

	.section .note.GNU-stack,"",@progbits	| no executable stack (the linker asks)

	.section .vectors,"a"
	.globl bsp_vectors
bsp_vectors:
	.long STACK_TOP			| 0: initial SSP
	.long bsp_reset			| 1: initial PC
	.set vec, 2
	.rept TIMER_VECTOR - 2
	.long bsp_stubs + 8 * (vec - 2)
	.set vec, vec + 1
	.endr
	.long bsp_timer_isr		| 64: the sample timer
	.set vec, TIMER_VECTOR + 1
	.rept 255 - TIMER_VECTOR
	.long bsp_stubs + 8 * (vec - 2)
	.set vec, vec + 1
	.endr

	.text
	.globl bsp_reset, bsp_idle, bsp_timer_isr, bsp_fault, bsp_stubs
	.weak board_init
bsp_reset:
	lea __data_load,%a0
	lea __data_start,%a1
	lea __data_end,%a2
1:	cmpa.l %a2,%a1
	bcc.s 2f
	move.l (%a0)+,(%a1)+
	bra.s 1b
2:	lea __bss_start,%a1
	lea __bss_end,%a2
3:	cmpa.l %a2,%a1
	bcc.s 4f
	clr.l (%a1)+
	bra.s 3b
4:	move.l #board_init,%d0		| 0 when the image has none (a weak symbol)
	beq.s 5f
	movea.l %d0,%a0
	jsr (%a0)
5:	move.l #SAMPLE_PERIOD_CLOCKS,TIMER_TPR_ADDR
	move.b #1,TIMER_TCR_ADDR	| the first tick one period from here
	move.w #0x2000,%sr		| supervisor, interrupts enabled
bsp_idle:
	bra.s bsp_idle

| the timer: the flag cleared first (the request withdrawn), then the C handler with the
| registers the C calling convention lets it change saved around it
bsp_timer_isr:
	movem.l %d0-%d1/%a0-%a1,-(%sp)
	move.b #1,TIMER_TSR_ADDR
	jsr timer_handler
	movem.l (%sp)+,%d0-%d1/%a0-%a1
	rte

| an unexpected exception (d0: its vector): motors to 0 V, the vector on the LED, stop;
| the exception's frame stays on the stack (SR, then the PC it stacked)
bsp_fault:
	move.w #0x2700,%sr
	move.w #DAC_MID,DAC1_ADDR
	move.w #DAC_MID,DAC2_ADDR
	move.b %d0,LED_ADDR
6:	stop #0x2700
	bra.s 6b

| one 8-byte stub per vector 2..255 (vector 64's unused): MOVE.W #n,D0; BRA.W bsp_fault
bsp_stubs:
	.set vec, 2
	.rept 254
	move.w #vec,%d0
	bra.w bsp_fault
	.set vec, vec + 1
	.endr
