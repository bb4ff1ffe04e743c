| fix_sin_phase: the sine of a binary angle from the ROM table, with linear interpolation.
|
| Written for the fixed-point format of smc68k from the MC68000 programmer's manual.
| The table (fix_sine_tab, made by the format unit with its size) covers a quarter
| wave in 2^N intervals: 2^N + 1 words sin(k pi/2 / 2^N) with 14 fraction bits, and one
| word more so that the entry after the last can be read (it is multiplied by 0 there).
| fix_sine_sh holds 30 - N (the index's shift) and fix_sine_ush 14 - N (the shift that
| leaves the 16 interpolation bits in the low word).  N is 2 .. 14.
|
| In:  D0 = the phase p, one turn = 2^32.
| Out: D0 = |sin| times 2^30 (14 table fraction bits and 16 interpolation bits),
|      D4 = its sign mask (-1 in the second half turn, else 0).
| Uses D1-D3, D5, D6, A0; no branch, so its clocks depend on the data only through
| the MULU.W (two clocks per one bit of the interpolation bits, its source).
|
| Each instruction's comment names its instruction form (emulator/formats/fixed/forms.py):
| the cost model reads this file for the routine's clocks.
	.text
	.globl	fix_sin_phase
fix_sin_phase:
	move.l	d0,d1			| move.l dn,dn
	moveq	#30,d2			| moveq
	lsr.l	d2,d1			| shift.l dn / bits 30
	move.l	#0x3fffffff,d3		| move.l #,dn
	and.l	d3,d0			| and.l dn,dn
	moveq	#1,d3			| moveq
	and.l	d1,d3			| and.l dn,dn
	neg.l	d3			| neg.l dn
	eor.l	d3,d0			| eor.l dn,dn
	sub.l	d3,d0			| sub.l dn,dn
	move.l	#0x40000000,d2		| move.l #,dn
	and.l	d3,d2			| and.l dn,dn
	add.l	d2,d0			| add.l dn,dn
	lsr.l	#1,d1			| shift.l #1
	neg.l	d1			| neg.l dn
	move.l	d1,d4			| move.l dn,dn
	move.l	d0,d3			| move.l dn,dn
	move.w	fix_sine_ush,d2		| move.w abs,dn
	lsr.l	d2,d3			| shift.l dn / bits ush
	move.w	fix_sine_sh,d2		| move.w abs,dn
	lsr.l	d2,d0			| shift.l dn / bits sh
	lea	fix_sine_tab,a0		| lea abs,an
	add.l	d0,d0			| add.l dn,dn
	moveq	#0,d5			| moveq
	moveq	#0,d6			| moveq
	move.w	0(a0,d0.l),d5		| move.w (an,dn),dn
	move.w	2(a0,d0.l),d6		| move.w (an,dn),dn
	sub.l	d5,d6			| sub.l dn,dn
	mulu.w	d3,d6			| mulu.w dn,dn / per one of u
	swap	d5			| swap
	add.l	d6,d5			| add.l dn,dn
	move.l	d5,d0			| move.l dn,dn
	rts				| rts
