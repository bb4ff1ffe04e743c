| ffp_from_int: signed 32-bit integer to Motorola Fast Floating Point (MC68000).
|
|   in   D0 = i (int32)              out  D0 = i as FFP; integers beyond 24 bits are
|                                         rounded to nearest, halfway cases away from zero
|   CCR  V = 0; N, Z, C undefined.   scratch D1.
| Method: magnitude in D0 (-2^31 negates to 2^31 unsigned), normalised by a 16-bit
| step (SWAP), an 8-bit step and single bits, the exponent counted down from
| 96 = 64 + 32 in D1 (with the sign in bit 7); then round at bit 7.

        .text
        .globl  ffp_from_int

ffp_from_int:
        moveq   #96,%d1                 | 4   exponent of i / 2^32 ... positive
        tst.l   %d0                     | 4
        bgt.s   1f                      | 10/8
        beq.s   .Lret                   | 10/8
        moveq   #-32,%d1                | 4   0xE0: sign | 96
        neg.l   %d0                     | 6
1:      cmp.l   #0xffff,%d0             | 14
        bhi.s   2f                      | 10/8
        swap    %d0                     | 4   i < 2^16: shift by 16
        sub.b   #16,%d1                 | 8
2:      cmp.l   #0xffffff,%d0           | 14
        bhi.s   3f                      | 10/8
        lsl.l   #8,%d0                  | 24
        subq.b  #8,%d1                  | 4
3:      tst.l   %d0                     | 4
        bmi.s   5f                      | 10/8
4:      subq.b  #1,%d1                  | 4
        add.l   %d0,%d0                 | 8
        bpl.s   4b                      | 10/8  @bound 7: here 2^24 <= D0 < 2^31
5:      add.l   #0x80,%d0               | 16
        bcc.s   6f                      | 10/8
        roxr.l  #1,%d0                  | 10  rounded up to 2^32: mantissa 0x800000
        addq.b  #1,%d1                  | 4
6:      move.b  %d1,%d0                 | 4
.Lret:  rts                             | 16
