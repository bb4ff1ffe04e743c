| ffp_add, ffp_sub: Motorola Fast Floating Point addition and subtraction (MC68000).
|
| FFP word: bits 31..8 mantissa m (top bit set unless the word is 0), bit 7 sign,
| bits 6..0 exponent e (excess 64); value (-1)^s * m/2^24 * 2^(e-64); zero is 0.
|
| Calling convention (the whole FFP runtime):
|   in   D0 = a, D1 = b              out  D0 = a + b (ffp_add) or a - b (ffp_sub)
|   CCR  V = 1 on overflow (D0 = largest magnitude, sign of the true result), else V = 0;
|        N, Z, C undefined.
|   scratch D1, A0, A1; every other register is preserved (D2, D3 ride in A0, A1).
| Rounding: to nearest, halfway cases away from zero (on the magnitude): the result
| is the correctly rounded sum.  Underflow gives +0 with no indication; an exact
| cancellation gives +0.
|
| Method.  The operand of larger magnitude goes to D0 (its sign/exponent byte L to D3)
| and d = ea - eb >= 0 to D2.  Mantissas are kept in place (bits 31..8, low byte 0).
| - like signs: a + b/2^d with half an ulp of a preloaded in a's low byte; the sum is
|   exact down to the guard bit, which is all that round-half-up needs.  A carry out of
|   bit 31 renormalises by one bit (ROXR) and completes the rounding at the new ulp.
| - unlike signs, d >= 2: r = a - ceil(b/2^d) = floor(a - b/2^d), computed as
|   a + asr(-b, d) (NEG, ROXR brings in the 33rd bit); floor is exact for rounding, and
|   r > 2^30 needs at most one bit of normalisation.
| - unlike signs, d <= 1: the difference is exact; normalise with a DBMI loop that also
|   counts the exponent down and detects underflow.
| - d > 25: the smaller operand is below a quarter of an ulp of the result: a.
| Cycle counts in the comments: 68000 clocks, no wait states (taken/not taken).

        .text
        .globl  ffp_add, ffp_sub

ffp_sub:
        eori.b  #0x80,%d1               | 8   b -> -b; b = 0 becomes 0x80, which adds as zero
ffp_add:
        move.l  %d2,%a0                 | 4
        move.l  %d3,%a1                 | 4
        moveq   #127,%d2                | 4
        and.b   %d0,%d2                 | 4   ea
        moveq   #127,%d3                | 4
        and.b   %d1,%d3                 | 4   eb
        sub.b   %d3,%d2                 | 4   d = ea - eb (-127..127, no overflow)
        bgt.s   .Lorder                 | 10/8
        blt.s   .Lswap                  | 10/8
| ---- equal exponents
        move.b  %d0,%d3                 | 4
        eor.b   %d1,%d3                 | 4
        bmi.s   .Leq_unlike             | 10/8
        move.b  %d0,%d3                 | 4   L = a's sign/exponent
        move.b  #0x80,%d0               | 8   half an ulp of a, for the rounding
        clr.b   %d1                     | 4
        add.l   %d1,%d0                 | 8
        bcs.s   .Lcarry                 | 10/8 always taken unless an operand is zero
        move.b  %d3,%d0                 | 4
        move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4
        rts                             | 16
.Leq_unlike:
        cmp.l   %d1,%d0                 | 6   same exponent: order by mantissa
        bcc.s   1f                      | 10/8
        exg     %d0,%d1                 | 6
1:      move.b  %d0,%d3                 | 4
        clr.b   %d0                     | 4
        clr.b   %d1                     | 4
        sub.l   %d1,%d0                 | 8   exact difference
        bmi.s   .Lround                 | 10/8 only when b is zero
        bne.w   .Lnorm                  | 10/12
        moveq   #0,%d0                  | 4   exact cancellation: +0
        move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4
        rts                             | 16
| ---- different exponents
.Lswap:
        exg     %d0,%d1                 | 6
        neg.b   %d2                     | 4
.Lorder:                                | D0 = larger magnitude, D2 = d >= 1
        move.b  %d0,%d3                 | 4   L
        eor.b   %d0,%d1                 | 4   bit 7: signs differ
        bmi.s   .Lunlike                | 10/8
        cmp.b   #25,%d2                 | 8
        bhi.s   .Lexit                  | 10/8 d > 25: b below half an ulp of a
        move.b  #0x80,%d0               | 8
        clr.b   %d1                     | 4
        lsr.l   %d2,%d1                 | 8+2d  @count 25 (d <= 25 here)
        add.l   %d1,%d0                 | 8
        bcs.s   .Lcarry                 | 10/8
        move.b  %d3,%d0                 | 4
.Lexit: move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4   V = 0
        rts                             | 16

.Lcarry:                                | X = 1: (a + half ulp + b') overflowed 32 bits
        roxr.l  #1,%d0                  | 10  renormalise (the carry comes back as bit 31)
        moveq   #64,%d1                 | 4
        add.l   %d1,%d0                 | 8   the other half of half an ulp, at the new ulp
        addq.b  #1,%d3                  | 4   exponent + 1
        moveq   #127,%d1                | 4
        and.b   %d3,%d1                 | 4
        beq.s   .Lovf                   | 10/8 exponent was 127
        move.b  %d3,%d0                 | 4
        move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4
        rts                             | 16
.Lovf:                                  | D3 = L + 1: exponent bits 0, sign bit flipped
        not.b   %d3                     | 4   original sign | 0x7F
        moveq   #-1,%d0                 | 4
        move.b  %d3,%d0                 | 4   largest magnitude
        move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4
        ori.b   #2,%ccr                 | 20  V
        rts                             | 16

.Lunlike:
        subq.b  #1,%d2                  | 4   d - 1
        beq.s   .Lnear1                 | 10/8
        cmp.b   #24,%d2                 | 8
        bhi.s   .Lexit                  | 10/8 d > 25: a
        clr.b   %d0                     | 4
        clr.b   %d1                     | 4
        neg.l   %d1                     | 6   -b (X = 1 unless b = 0)
        roxr.l  #1,%d1                  | 10  -b/2 as a signed long, exact
        asr.l   %d2,%d1                 | 8+2(d-1)  floor(-b/2^d) = -ceil(b/2^d)  @count 24
        add.l   %d1,%d0                 | 8   r = floor(a - b/2^d), 2^30 < r < 2^32 - 2^8
        bpl.s   .Lfar1                  | 10/8
.Lround:                                | r >= 2^31, guard bit 7; no carry is possible
        add.l   #0x80,%d0               | 16
        move.b  %d3,%d0                 | 4
        move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4
        rts                             | 16
.Lfar1:                                 | one bit of normalisation (ea >= 2: no underflow)
        add.l   %d0,%d0                 | 8
        add.l   #0x80,%d0               | 16
        bcs.s   .Lfar1c                 | 10/8
        subq.b  #1,%d3                  | 4
        move.b  %d3,%d0                 | 4
        move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4
        rts                             | 16
.Lfar1c:                                | rounded up to 2^32: mantissa 0x800000, exponent kept
        roxr.l  #1,%d0                  | 10
        move.b  %d3,%d0                 | 4
        move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4
        rts                             | 16

.Lnear1:                                | d = 1: exact difference
        clr.b   %d0                     | 4
        clr.b   %d1                     | 4
        lsr.l   #1,%d1                  | 10
        sub.l   %d1,%d0                 | 8
        bmi.s   .Lround                 | 10/8
.Lnorm:                                 | 0 < r < 2^31, exact: shift left k >= 1 bits
        moveq   #127,%d2                | 4
        and.b   %d3,%d2                 | 4   e
        subq.w  #1,%d2                  | 4
        bmi.s   .Lzero                  | 10/8 e = 0: underflow
1:      add.l   %d0,%d0                 | 8
        dbmi    %d2,1b                  | 12 normalised / 10 loop / 14 counter expired; @bound 24: r >= 2^7
        tst.w   %d2                     | 4   D2 = e - k, or -1 when k > e
        bmi.s   .Lzero                  | 10/8
        and.b   #0x80,%d3               | 8
        or.b    %d2,%d3                 | 4
        move.b  %d3,%d0                 | 4
        move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4
        rts                             | 16
.Lzero: moveq   #0,%d0                  | 4   underflow: +0
        move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4
        rts                             | 16
