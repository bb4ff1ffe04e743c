| The FFP runtime's entries for the Pascal calling convention of the `pascal` code
| profile (emulator/costs/profiles.py): the caller pushes the REAL arguments left to
| right and pops them after the call; the result comes back in D0 (SINCOS, a procedure
| sincos(x; var s, c): the addresses of s and c pushed after x).  Each entry saves with
| MOVEM the registers its routine changes besides the result (firmware/runtime/ffp:
| scratch D1, A0, A1 in add, sub, mul, div, sincos; D1 in from_int, to_int; none in
| cmp, neg, abs), loads the routine's registers from the stack and calls it.  MOVEM
| to restore leaves the routine's CCR (its V flag) as the routine set it.

        .text
        .globl  pas_ffp_add, pas_ffp_sub, pas_ffp_mul, pas_ffp_div, pas_ffp_cmp
        .globl  pas_ffp_neg, pas_ffp_abs, pas_ffp_from_int, pas_ffp_to_int, pas_ffp_sincos

| binary: 4(sp) after the return address is b, 8(sp) is a; 12 bytes saved above them
pas_ffp_add:
        movem.l d1/a0-a1,-(sp)
        move.l  20(sp),d0
        move.l  16(sp),d1
        jsr     ffp_add
        movem.l (sp)+,d1/a0-a1
        rts

pas_ffp_sub:
        movem.l d1/a0-a1,-(sp)
        move.l  20(sp),d0
        move.l  16(sp),d1
        jsr     ffp_sub
        movem.l (sp)+,d1/a0-a1
        rts

pas_ffp_mul:
        movem.l d1/a0-a1,-(sp)
        move.l  20(sp),d0
        move.l  16(sp),d1
        jsr     ffp_mul
        movem.l (sp)+,d1/a0-a1
        rts

pas_ffp_div:
        movem.l d1/a0-a1,-(sp)
        move.l  20(sp),d0
        move.l  16(sp),d1
        jsr     ffp_div
        movem.l (sp)+,d1/a0-a1
        rts

| cmp changes nothing but D0 (its result): it is called with its registers loaded
pas_ffp_cmp:
        move.l  d1,-(sp)
        move.l  12(sp),d0
        move.l  8(sp),d1
        jsr     ffp_cmp
        move.l  (sp)+,d1
        rts

pas_ffp_neg:
        move.l  4(sp),d0
        jsr     ffp_neg
        rts

pas_ffp_abs:
        move.l  4(sp),d0
        jsr     ffp_abs
        rts

pas_ffp_from_int:
        move.l  d1,-(sp)
        move.l  8(sp),d0
        jsr     ffp_from_int
        move.l  (sp)+,d1
        rts

pas_ffp_to_int:
        move.l  d1,-(sp)
        move.l  8(sp),d0
        jsr     ffp_to_int
        move.l  (sp)+,d1
        rts

| sincos(x; var s, c): 4(sp) &c, 8(sp) &s, 12(sp) x; 16 bytes saved above them
pas_ffp_sincos:
        movem.l d0-d1/a0-a1,-(sp)
        move.l  28(sp),d0
        jsr     ffp_sincos
        movea.l 24(sp),a0
        move.l  d0,(a0)
        movea.l 20(sp),a0
        move.l  d1,(a0)
        movem.l (sp)+,d0-d1/a0-a1
        rts
