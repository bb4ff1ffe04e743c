| lb1sf68's entries for the Pascal calling convention of the `pascal` code profile
| (emulator/costs/profiles.py): the caller pushes the REAL arguments left to right and
| pops them after the call, the result in D0.  lb1sf68 follows the C convention (first
| argument at 4(sp), D0-D1/A0-A1 free to change), so each entry saves D1/A0-A1 with
| MOVEM, pushes the arguments again in C order and calls the routine.

        .text
        .globl  pas_addsf3, pas_subsf3, pas_mulsf3, pas_divsf3, pas_cmpsf2
        .globl  pas_floatsisf, pas_fixsfsi

| binary: 4(sp) after the return address is b, 8(sp) is a; 12 bytes saved above them
pas_addsf3:
        movem.l d1/a0-a1,-(sp)
        move.l  16(sp),-(sp)
        move.l  24(sp),-(sp)
        jsr     __addsf3
        addq.l  #8,sp
        movem.l (sp)+,d1/a0-a1
        rts

pas_subsf3:
        movem.l d1/a0-a1,-(sp)
        move.l  16(sp),-(sp)
        move.l  24(sp),-(sp)
        jsr     __subsf3
        addq.l  #8,sp
        movem.l (sp)+,d1/a0-a1
        rts

pas_mulsf3:
        movem.l d1/a0-a1,-(sp)
        move.l  16(sp),-(sp)
        move.l  24(sp),-(sp)
        jsr     __mulsf3
        addq.l  #8,sp
        movem.l (sp)+,d1/a0-a1
        rts

pas_divsf3:
        movem.l d1/a0-a1,-(sp)
        move.l  16(sp),-(sp)
        move.l  24(sp),-(sp)
        jsr     __divsf3
        addq.l  #8,sp
        movem.l (sp)+,d1/a0-a1
        rts

pas_cmpsf2:
        movem.l d1/a0-a1,-(sp)
        move.l  16(sp),-(sp)
        move.l  24(sp),-(sp)
        jsr     __cmpsf2
        addq.l  #8,sp
        movem.l (sp)+,d1/a0-a1
        rts

| unary: 4(sp) after the return address is the argument
pas_floatsisf:
        movem.l d1/a0-a1,-(sp)
        move.l  16(sp),-(sp)
        jsr     __floatsisf
        addq.l  #4,sp
        movem.l (sp)+,d1/a0-a1
        rts

pas_fixsfsi:
        movem.l d1/a0-a1,-(sp)
        move.l  16(sp),-(sp)
        jsr     __fixsfsi
        addq.l  #4,sp
        movem.l (sp)+,d1/a0-a1
        rts
