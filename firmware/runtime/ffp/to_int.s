| ffp_to_int: Motorola Fast Floating Point to signed 32-bit integer (MC68000).
|
|   in   D0 = a                      out  D0 = a truncated toward zero (int32)
|   CCR  V = 1 on overflow (|a| >= 2^31, except a = -2^31 exactly): D0 = 0x7FFFFFFF
|        for a > 0, 0x80000000 for a < 0; else V = 0.  N, Z, C undefined.
|   scratch D1.
| Method: |a| = m * 2^(e - 88); with the mantissa in place (bits 31..8) the integer
| part is (m << 8) >> s, s = 96 - e.  e <= 64 gives 0, e > 96 overflows, e = 96 fits
| only for -2^31.

        .text
        .globl  ffp_to_int

ffp_to_int:
        moveq   #127,%d1                | 4
        and.b   %d0,%d1                 | 4   e
        sub.b   #96,%d1                 | 8   e - 96
        bge.s   .Lbig                   | 10/8
        neg.b   %d1                     | 4   s = 96 - e (1..96)
        cmp.b   #31,%d1                 | 8
        bhi.s   .Lzero                  | 10/8 e < 65: |a| < 1
        tst.b   %d0                     | 4
        bmi.s   .Lneg                   | 10/8
        clr.b   %d0                     | 4
        lsr.l   %d1,%d0                 | 8+2s  @count 31
        rts                             | 16
.Lneg:  clr.b   %d0                     | 4
        lsr.l   %d1,%d0                 | 8+2s  @count 31
        neg.l   %d0                     | 6   (< 2^31: no overflow)
        rts                             | 16
.Lzero: moveq   #0,%d0                  | 4
        rts                             | 16
.Lbig:  bne.s   .Lovf                   | 10/8 e > 96
        tst.b   %d0                     | 4   e = 96: 2^31 <= |a| < 2^32
        bpl.s   .Lovfp                  | 10/8
        clr.b   %d0                     | 4
        cmp.l   #0x80000000,%d0         | 14  only -2^31 fits
        bne.s   .Lovfn                  | 10/8
        rts                             | 16  (V = 0 from CMP)
.Lovf:  tst.b   %d0                     | 4
        bmi.s   .Lovfn                  | 10/8
.Lovfp: move.l  #0x7fffffff,%d0         | 12
        ori.b   #2,%ccr                 | 20  V
        rts                             | 16
.Lovfn: move.l  #0x80000000,%d0         | 12
        ori.b   #2,%ccr                 | 20  V
        rts                             | 16
