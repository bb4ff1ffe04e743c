| ffp_sincos: sine and cosine of one Motorola Fast Floating Point argument (MC68000).
|
|   in   D0 = x                      out  D0 = sin x, D1 = cos x
|   CCR  V = 0; N, Z, C undefined.
|   scratch D1, A0, A1; every other register is preserved (D2-D7 on the stack).
| Accuracy: |x| < 256: within 0.6 ulp of the exact values (0.56 measured), also for
| the arguments closest to multiples of pi/2; larger |x|: the reduction keeps 38
| fraction bits of x*2/pi, so the error is within 0.6 ulp or 2^-35 absolute.
|
| Method (all fixed point on MULU.W partial products).
| 1. |x| < 2^-12 (e <= 52): sin x = x and cos x = 1 are the correctly rounded values.
| 2. t = |x| * 2/pi: Q = floor(Mw * W / 2^32) (64 bits, seven MULU.W; Mw = the word
|    with its low byte cleared = m * 2^8).  W = floor(2/pi * 2^64) for e <= 72, so that
|    t = Q * 2^(e-128) with a relative error ~2^-60; for e >= 73 W is the 64-bit window
|    of 2/pi whose dropped leading bits only add multiples of 4 to t: t = Q * 2^-38 mod 4.
| 3. Octant o = floor(2t) mod 8 and u = t - round(t) in [-1/2, 1/2): shift Q left by
|    s = e - 64 (e in 64..72) or 26 (table), the bits shifted out are floor(t) mod 2^s;
|    |u| is the fraction or its complement.  For e < 64, t < 1/2: o = 0, u = t.
| 4. |u| normalised: Um (bit 31 set) * 2^(-32-n).  Z = u^2 * 2^34 (u^2 < 1/4).
| 5. sin(pi|u|/2) = |u| * S(u^2), cos(pi|u|/2) = C(u^2): Horner in fixed point with
|    unsigned partial products, every intermediate positive:
|      S = a0 - z(a1 - z(a2 - z a3)),   C = b0 - z(b1 - z(b2 - z(b3 - z b4)))
|    p_i at scale 2^(31 - 2i) so that hi32(Z * p_i+1) lands at p_i's scale with no shift.
| 6. Octant: sin x takes C when (o+1) & 2, its sign is bit 2 of o xor the sign of x;
|    cos x takes S then, its sign is bit 2 of o + 2.
| Cycle counts in the comments: 68000 clocks, no wait states (taken/not taken).

        .text
        .globl  ffp_sincos

| B = hi32(A * B) ~ ah*bh + (ah*bl >> 16) + (al*bh >> 16), error < 3 units;
| A = [ah : al] and AS = A swapped, both preserved; T1, T2 scratch.   44 + 3 MULU
        .macro  MULHI a, as, b, t1, t2
        move.w  \as,\t1                 | 4
        mulu    \b,\t1                  | 38+2n(bl)   ah*bl
        swap    \b                      | 4
        move.w  \a,\t2                  | 4
        mulu    \b,\t2                  | 38+2n(bh)   al*bh
        mulu    \as,\b                  | 38+2n(ah)   ah*bh
        clr.w   \t1                     | 4
        swap    \t1                     | 4
        add.l   \t1,\b                  | 8
        clr.w   \t2                     | 4
        swap    \t2                     | 4
        add.l   \t2,\b                  | 8
        .endm

| polynomial coefficients (fixed point, see 5.)
        .set    A0, 0xc90fda9d          | sin: scale 2^31
        .set    A1, 346799058           |      2^29
        .set    A2, 10694623            |      2^27
        .set    A3, 38625               |      2^23 (16 bits)
        .set    B0, 0x80000000          | cos: 2^31
        .set    B1, 662337935           |      2^29
        .set    B2, 34046908            |      2^27
        .set    B3, 699954              |      2^25
        .set    B4, 7583                |      2^23 (16 bits)

ffp_sincos:
        moveq   #127,%d1                | 4
        and.b   %d0,%d1                 | 4   e
        cmp.b   #52,%d1                 | 8
        bhi.s   .Lgen                   | 10/8
        move.l  #0x80000041,%d1         | 12  |x| < 2^-12: sin x = x, cos x = 1
        rts                             | 16
.Lgen:
        movem.l %d2-%d7,-(%sp)          | 56
        move.w  %d1,%d7                 | 4   e
        move.b  %d0,%d6                 | 4   bit 7: sign of x
        clr.b   %d0                     | 4   Mw = [mh : ml']
        cmp.b   #72,%d1                 | 8
        bhi.w   .Ltable                 | 10/12
        lea     .LW0(%pc),%a0           | 8
| ---- Q = Mw * W / 2^32: columns of 16-bit partial products
.Lprod:
        move.w  (%a0)+,%d3              | 8   w3
        move.w  %d3,%d4                 | 4
        mulu    %d0,%d4                 | 38+2n(ml')  ml'*w3
        swap    %d0                     | 4
        move.w  %d3,%d1                 | 4
        mulu    %d0,%d1                 | 38+2n(mh)   mh*w3
        move.w  (%a0)+,%d3              | 8   w2
        move.w  %d3,%d5                 | 4
        mulu    %d0,%d5                 | 38+2n(mh)   mh*w2
        add.l   %d5,%d4                 | 8   M = ml'*w3 + mh*w2, X = bit 32
        moveq   #0,%d5                  | 4
        addx.w  %d5,%d5                 | 4
        swap    %d5                     | 4
        swap    %d4                     | 4
        move.w  %d4,%d5                 | 4   M >> 16
        clr.w   %d4                     | 4   (M mod 2^16) << 16
        add.l   %d5,%d1                 | 8   Q1
        swap    %d0                     | 4
        move.w  %d3,%d2                 | 4
        mulu    %d0,%d2                 | 38+2n(ml')  ml'*w2
        move.w  (%a0)+,%d3              | 8   w1
        swap    %d0                     | 4
        move.w  %d3,%d5                 | 4
        mulu    %d0,%d5                 | 38+2n(mh)   mh*w1
        add.l   %d5,%d2                 | 8   Q0
        moveq   #0,%d5                  | 4
        addx.l  %d5,%d1                 | 8
        add.l   %d4,%d2                 | 8
        addx.l  %d5,%d1                 | 8
        move.w  (%a0),%d4               | 8   w0
        mulu    %d0,%d4                 | 38+2n(mh)   mh*w0
        swap    %d0                     | 4
        mulu    %d0,%d3                 | 38+2n(ml')  ml'*w1
        add.l   %d4,%d3                 | 8
        clr.w   %d3                     | 4
        addx.w  %d5,%d3                 | 4
        swap    %d3                     | 4   (ml'*w1 + mh*w0) >> 16
        add.l   %d3,%d2                 | 8
        addx.l  %d5,%d1                 | 8   Q = [D1 : D2]
| ---- octant and |u|
        move.b  %d7,%d3                 | 4
        sub.b   #64,%d3                 | 8
        bcs.w   .Lsmall                 | 10/12 e < 64
        cmp.b   #8,%d3                  | 8
        bls.s   1f                      | 10/8
        moveq   #26,%d3                 | 4   table: t = Q * 2^-38
1:      move.l  %d1,%d4                 | 4   shift Q left by s = D3; floor(t) mod 2^s -> D4
        rol.l   %d3,%d4                 | 8+2s  @count 26
        lsl.l   %d3,%d1                 | 8+2s  @count 26
        move.l  %d2,%d5                 | 4
        rol.l   %d3,%d5                 | 8+2s  @count 26
        lsl.l   %d3,%d2                 | 8+2s  @count 26
        moveq   #-1,%d0                 | 4
        lsl.l   %d3,%d0                 | 8+2s  @count 26
        not.l   %d0                     | 6   2^s - 1
        and.l   %d0,%d5                 | 8
        or.l    %d5,%d1                 | 8
        and.l   %d0,%d4                 | 8
        add.b   %d4,%d4                 | 4   o = 2 floor(t) + (frac >= 1/2)
        tst.l   %d1                     | 4
        bpl.s   2f                      | 10/8
        addq.b  #1,%d4                  | 4
        not.l   %d1                     | 6   |u| = 1 - frac (less 2^-64)
        not.l   %d2                     | 6
2:      moveq   #0,%d7                  | 4   n
| ---- normalise |u| = [D1 : D2] * 2^(-64-n), D1 bit 31 clear.  D1 is never zero, so there
| is no 32-bit step: over every FFP word it is at least 5 after the reduction (e >= 64)
| and above 2^30 for e < 64 (Q >= Mw * W0 / 2^32 with Mw >= 2^31), by an exhaustive run
| of steps 2-3 (tools.checks.ffp_paths.least_reduced_top_long; the truncated partial products
| move it by at most 1).  So .Ln16 leaves D1 >= 2^16 and the bit loop ends.
.Lnorm:
        cmp.l   #0xffff,%d1             | 14
        bls.w   .Ln16                   | 10/12
.Lnloop:
        addq.w  #1,%d7                  | 4
        add.l   %d2,%d2                 | 8
        addx.l  %d1,%d1                 | 8
        bpl.s   .Lnloop                 | 10/8  @bound 15: D1 >= 2^16 on entry
.Lnormed:                               | Um = D1, |u| = Um * 2^(-32-n), n = D7
        and.b   #7,%d4                  | 8
        and.b   #0x80,%d6               | 8
        or.b    %d4,%d6                 | 4   D6 = sign of x | o
        move.w  %d7,%a1                 | 4   n
        move.l  %d1,%a0                 | 4   Um
| ---- Z = u^2 * 2^34
        move.l  %d1,%d3                 | 4
        swap    %d3                     | 4   uh
        move.w  %d3,%d2                 | 4
        mulu    %d1,%d2                 | 38+2n(ul)   uh*ul
        mulu    %d3,%d3                 | 38+2n(uh)   uh^2
        clr.w   %d2                     | 4
        swap    %d2                     | 4
        add.l   %d2,%d3                 | 8
        add.l   %d2,%d3                 | 8   hi32(Um^2)
        add.w   %d7,%d7                 | 4
        subq.w  #2,%d7                  | 4   2n - 2
        cmp.w   #31,%d7                 | 8
        bhi.w   .Lz0                    | 10/12
        lsr.l   %d7,%d3                 | 8+2(2n-2)  @count 30 (2n - 2 <= 31, even)
.Lzok:  move.l  %d3,%d5                 | 4   Z
        move.l  %d3,%d1                 | 4
        swap    %d1                     | 4   Z swapped: D1.w = zh
| ---- S(z), scale 2^31
        move.w  %d1,%d0                 | 4
        mulu    #A3,%d0                 | 42+2n(A3)  zh*a3
        clr.w   %d0                     | 4
        swap    %d0                     | 4
        lsl.l   #2,%d0                  | 12  scale 2^27
        move.l  #A2,%d2                 | 12
        sub.l   %d0,%d2                 | 8   p2
        MULHI   %d5,%d1,%d2,%d0,%d3
        move.l  #A1,%d4                 | 12
        sub.l   %d2,%d4                 | 8   p1
        MULHI   %d5,%d1,%d4,%d0,%d3
        move.l  #A0,%d2                 | 12
        sub.l   %d4,%d2                 | 8   S
        move.l  %a0,%d4                 | 4   Um
        move.l  %d4,%d7                 | 4
        swap    %d7                     | 4
        MULHI   %d4,%d7,%d2,%d0,%d3     |     H = hi32(Um * S)
| ---- C(z), scale 2^31
        move.w  %d1,%d0                 | 4
        mulu    #B4,%d0                 | 42+2n(B4)  zh*b4
        clr.w   %d0                     | 4
        swap    %d0                     | 4   scale 2^25
        move.l  #B3,%d4                 | 12
        sub.l   %d0,%d4                 | 8   p3
        MULHI   %d5,%d1,%d4,%d0,%d3
        move.l  #B2,%d7                 | 12
        sub.l   %d4,%d7                 | 8   p2
        MULHI   %d5,%d1,%d7,%d0,%d3
        move.l  #B1,%d4                 | 12
        sub.l   %d7,%d4                 | 8   p1
        MULHI   %d5,%d1,%d4,%d0,%d3
        move.l  #B0,%d7                 | 12
        sub.l   %d4,%d7                 | 8   C
| ---- pack sin(pi|u|/2) = H * 2^(-31-n)
        move.w  %a1,%d3                 | 4   n
        moveq   #65,%d0                 | 4
        sub.w   %d3,%d0                 | 4
        tst.l   %d2                     | 4
        bmi.s   3f                      | 10/8
        add.l   %d2,%d2                 | 8
        subq.w  #1,%d0                  | 4
3:      add.l   #0x80,%d2               | 16
        bcc.s   4f                      | 10/8
        roxr.l  #1,%d2                  | 10
        addq.w  #1,%d0                  | 4
4:      move.b  %d0,%d2                 | 4
| ---- pack cos(pi|u|/2) = C * 2^-31
        moveq   #65,%d0                 | 4
        tst.l   %d7                     | 4
        bmi.s   5f                      | 10/8
        add.l   %d7,%d7                 | 8
        subq.w  #1,%d0                  | 4
5:      add.l   #0x80,%d7               | 16
        bcc.s   6f                      | 10/8
        roxr.l  #1,%d7                  | 10
        addq.w  #1,%d0                  | 4
6:      move.b  %d0,%d7                 | 4
| ---- octant
        move.b  %d6,%d0                 | 4
        addq.b  #1,%d0                  | 4
        btst    #1,%d0                  | 10
        beq.s   7f                      | 10/8
        exg     %d2,%d7                 | 6
7:      move.b  %d6,%d0                 | 4
        lsl.b   #5,%d0                  | 16  bit 2 of o to bit 7
        eor.b   %d6,%d0                 | 4   ... xor the sign of x
        and.b   #0x80,%d0               | 8
        eor.b   %d0,%d2                 | 4
        move.b  %d6,%d0                 | 4
        addq.b  #2,%d0                  | 4
        lsl.b   #5,%d0                  | 16
        and.b   #0x80,%d0               | 8
        eor.b   %d0,%d7                 | 4
        move.l  %d2,%d0                 | 4
        move.l  %d7,%d1                 | 4   V = 0
        movem.l (%sp)+,%d2-%d7          | 60
        rts                             | 16

| ---- rare paths
.Ltable:                                | e >= 73: W = 64-bit window of 2/pi
        lea     .Ltab(%pc),%a0          | 8
        sub.b   #73,%d1                 | 8
        lsl.w   #3,%d1                  | 12
        adda.w  %d1,%a0                 | 8
        bra.w   .Lprod                  | 10
.Lsmall:                                | e < 64: o = 0, |u| = t = Q * 2^(e-128)
        moveq   #0,%d4                  | 4
        moveq   #64,%d3                 | 4
        sub.w   %d7,%d3                 | 4
        move.w  %d3,%d7                 | 4   n = 64 - e so far
        tst.l   %d1                     | 4
        bmi.w   .Lnormed                | 10/12
        bra.w   .Lnorm                  | 10
.Ln16:                                  | top 16 bits zero: shift by 16
        swap    %d1                     | 4
        swap    %d2                     | 4
        move.w  %d2,%d1                 | 4
        clr.w   %d2                     | 4
        add.w   #16,%d7                 | 8
        tst.l   %d1                     | 4
        bmi.w   .Lnormed                | 10/12
        bra.w   .Lnloop                 | 10
.Lz0:   moveq   #0,%d3                  | 4   u^2 < 2^-34
        bra.w   .Lzok                   | 10

        .balign 2
.LW0:   .word   0xa2f9, 0x836e, 0x4e44, 0x1529      | floor(2/pi * 2^64)
| 2/pi windows for e = 73 .. 127: floor(2/pi * 2^(e-26)) mod 2^64 (dropped bits add multiples of 4)
.Ltab:
        .word   0x0000, 0x517c, 0xc1b7, 0x2722          | e = 73
        .word   0x0000, 0xa2f9, 0x836e, 0x4e44          | e = 74
        .word   0x0001, 0x45f3, 0x06dc, 0x9c88          | e = 75
        .word   0x0002, 0x8be6, 0x0db9, 0x3910          | e = 76
        .word   0x0005, 0x17cc, 0x1b72, 0x7220          | e = 77
        .word   0x000a, 0x2f98, 0x36e4, 0xe441          | e = 78
        .word   0x0014, 0x5f30, 0x6dc9, 0xc882          | e = 79
        .word   0x0028, 0xbe60, 0xdb93, 0x9105          | e = 80
        .word   0x0051, 0x7cc1, 0xb727, 0x220a          | e = 81
        .word   0x00a2, 0xf983, 0x6e4e, 0x4415          | e = 82
        .word   0x0145, 0xf306, 0xdc9c, 0x882a          | e = 83
        .word   0x028b, 0xe60d, 0xb939, 0x1054          | e = 84
        .word   0x0517, 0xcc1b, 0x7272, 0x20a9          | e = 85
        .word   0x0a2f, 0x9836, 0xe4e4, 0x4152          | e = 86
        .word   0x145f, 0x306d, 0xc9c8, 0x82a5          | e = 87
        .word   0x28be, 0x60db, 0x9391, 0x054a          | e = 88
        .word   0x517c, 0xc1b7, 0x2722, 0x0a94          | e = 89
        .word   0xa2f9, 0x836e, 0x4e44, 0x1529          | e = 90
        .word   0x45f3, 0x06dc, 0x9c88, 0x2a53          | e = 91
        .word   0x8be6, 0x0db9, 0x3910, 0x54a7          | e = 92
        .word   0x17cc, 0x1b72, 0x7220, 0xa94f          | e = 93
        .word   0x2f98, 0x36e4, 0xe441, 0x529f          | e = 94
        .word   0x5f30, 0x6dc9, 0xc882, 0xa53f          | e = 95
        .word   0xbe60, 0xdb93, 0x9105, 0x4a7f          | e = 96
        .word   0x7cc1, 0xb727, 0x220a, 0x94fe          | e = 97
        .word   0xf983, 0x6e4e, 0x4415, 0x29fc          | e = 98
        .word   0xf306, 0xdc9c, 0x882a, 0x53f8          | e = 99
        .word   0xe60d, 0xb939, 0x1054, 0xa7f0          | e = 100
        .word   0xcc1b, 0x7272, 0x20a9, 0x4fe1          | e = 101
        .word   0x9836, 0xe4e4, 0x4152, 0x9fc2          | e = 102
        .word   0x306d, 0xc9c8, 0x82a5, 0x3f84          | e = 103
        .word   0x60db, 0x9391, 0x054a, 0x7f09          | e = 104
        .word   0xc1b7, 0x2722, 0x0a94, 0xfe13          | e = 105
        .word   0x836e, 0x4e44, 0x1529, 0xfc27          | e = 106
        .word   0x06dc, 0x9c88, 0x2a53, 0xf84e          | e = 107
        .word   0x0db9, 0x3910, 0x54a7, 0xf09d          | e = 108
        .word   0x1b72, 0x7220, 0xa94f, 0xe13a          | e = 109
        .word   0x36e4, 0xe441, 0x529f, 0xc275          | e = 110
        .word   0x6dc9, 0xc882, 0xa53f, 0x84ea          | e = 111
        .word   0xdb93, 0x9105, 0x4a7f, 0x09d5          | e = 112
        .word   0xb727, 0x220a, 0x94fe, 0x13ab          | e = 113
        .word   0x6e4e, 0x4415, 0x29fc, 0x2757          | e = 114
        .word   0xdc9c, 0x882a, 0x53f8, 0x4eaf          | e = 115
        .word   0xb939, 0x1054, 0xa7f0, 0x9d5f          | e = 116
        .word   0x7272, 0x20a9, 0x4fe1, 0x3abe          | e = 117
        .word   0xe4e4, 0x4152, 0x9fc2, 0x757d          | e = 118
        .word   0xc9c8, 0x82a5, 0x3f84, 0xeafa          | e = 119
        .word   0x9391, 0x054a, 0x7f09, 0xd5f4          | e = 120
        .word   0x2722, 0x0a94, 0xfe13, 0xabe8          | e = 121
        .word   0x4e44, 0x1529, 0xfc27, 0x57d1          | e = 122
        .word   0x9c88, 0x2a53, 0xf84e, 0xafa3          | e = 123
        .word   0x3910, 0x54a7, 0xf09d, 0x5f47          | e = 124
        .word   0x7220, 0xa94f, 0xe13a, 0xbe8f          | e = 125
        .word   0xe441, 0x529f, 0xc275, 0x7d1f          | e = 126
        .word   0xc882, 0xa53f, 0x84ea, 0xfa3e          | e = 127
