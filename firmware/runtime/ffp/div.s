| ffp_div: Motorola Fast Floating Point division (MC68000).
|
|   in   D0 = a (dividend), D1 = b (divisor)    out  D0 = a / b, correctly rounded
|   CCR  V = 1 on overflow or division by zero, else V = 0; N, Z, C undefined.
|        Overflow: D0 = largest magnitude with the quotient's sign.  a / 0: D0 = largest
|        magnitude with the sign of a (positive for 0 / 0).
|   scratch D1, A0, A1; every other register is preserved (D2, D3 ride in A0, A1,
|   D4 on the stack).
| Rounding: to nearest, halfway cases away from zero.  Underflow gives +0 with no
| indication; 0 / b gives +0.
|
| Method: long division in base 2^16 (Knuth's algorithm D) with two DIVU.W steps.
| V = mb * 2^8 = [vh : vl] is normalised (vh >= 2^15).  A = ma * 2^7 if ma < mb, else
| ma * 2^6 (exponent + 1), so that A < V/2 and the first DIVU cannot overflow.  Each
| step estimates a quotient digit q^ = floor(R / vh) (q^ - q <= 2), forms the exact
| remainder R * 2^16 - q^ * V = (R - q^*vh) * 2^16 - q^ * vl with one MULU, and adds V
| back while it is negative.  The second step's DIVU overflows only when R >= vh * 2^16;
| then the digit is 0xFFFF or 0xFFFE, told apart by one comparison.
| Q = floor(A * 2^32 / V) in [2^30, 2^31); mantissa = floor((Q + 64) / 128), which needs
| no remainder (round-half-up only needs the guard bit) and cannot carry.

        .text
        .globl  ffp_div

ffp_div:
        move.l  %d2,%a0                 | 4
        move.l  %d3,%a1                 | 4
        move.l  %d4,-(%sp)              | 12
        move.b  %d0,%d4                 | 4
        eor.b   %d1,%d4                 | 4   bit 7: sign of the quotient
        swap    %d4                     | 4
        move.w  #64,%d4                 | 8
        moveq   #127,%d2                | 4
        and.b   %d0,%d2                 | 4
        add.w   %d2,%d4                 | 4
        moveq   #127,%d2                | 4
        and.b   %d1,%d2                 | 4
        sub.w   %d2,%d4                 | 4   D4.w = ea - eb + 64
        tst.l   %d1                     | 4
        beq.w   .Ldiv0                  | 10/12
        tst.l   %d0                     | 4
        beq.w   .Lzero                  | 10/12
        clr.b   %d0                     | 4
        clr.b   %d1                     | 4   D1 = V = [vh : vl]
        cmp.l   %d1,%d0                 | 6
        bcs.s   1f                      | 10/8
        lsr.l   #1,%d0                  | 10  ma >= mb: one more halving
        addq.w  #1,%d4                  | 4
1:      lsr.l   #1,%d0                  | 10  A < V/2
| ---- first digit
        swap    %d1                     | 4   D1.w = vh
        move.l  %d0,%d2                 | 4
        divu    %d1,%d2                 | Cwik  D2 = [r : q^]
        swap    %d1                     | 4   D1.w = vl
        move.w  %d2,%d3                 | 4
        mulu    %d1,%d3                 | 38+2n(vl)  q^ * vl
        move.w  %d2,%d0                 | 4   D0.w = q1
        clr.w   %d2                     | 4   r * 2^16
        sub.l   %d3,%d2                 | 8   remainder R1
        bcc.s   3f                      | 10/8
2:      subq.w  #1,%d0                  | 4
        add.l   %d1,%d2                 | 8
        bcc.s   2b                      | 10/8  @bound 2: q^ - q <= 2 (Knuth, Theorem B)
| ---- second digit
3:      swap    %d1                     | 4   vh
        move.l  %d2,%d3                 | 4
        divu    %d1,%d3                 | Cwik  D3 = [r : q^]
        bvs.s   .Lq0ovf                 | 10/8
        swap    %d1                     | 4   vl
        swap    %d0                     | 4
        move.w  %d3,%d0                 | 4   D0 = [q1 : q^]
        move.w  %d3,%d2                 | 4
        mulu    %d1,%d2                 | 38+2n(vl)
        clr.w   %d3                     | 4
        sub.l   %d2,%d3                 | 8
        bcc.s   .Lquot                  | 10/8
4:      subq.w  #1,%d0                  | 4
        add.l   %d1,%d3                 | 8
        bcc.s   4b                      | 10/8  @bound 2
.Lquot:                                 | D0 = Q = floor(A * 2^32 / V)
        add.l   %d0,%d0                 | 8
        add.l   #0x80,%d0               | 16
        cmp.w   #127,%d4                | 8
        bhi.s   .Lrange                 | 10/8
        move.b  %d4,%d0                 | 4
        swap    %d4                     | 4
        and.b   #0x80,%d4               | 8
        or.b    %d4,%d0                 | 4
        move.l  (%sp)+,%d4              | 12
        move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4   V = 0
        rts                             | 16
.Lq0ovf:                                | R1 >= vh * 2^16: digit 0xFFFF, or 0xFFFE when
        swap    %d1                     | 4     V < (V - R1) * 2^16
        swap    %d0                     | 4
        move.w  #-1,%d0                 | 8
        move.l  %d1,%d3                 | 4
        sub.l   %d2,%d3                 | 8   V - R1 < 2^16
        swap    %d3                     | 4
        cmp.l   %d3,%d1                 | 6
        bcc.s   .Lquot                  | 10/8
        subq.w  #1,%d0                  | 4
        bra.s   .Lquot                  | 10
.Lrange:
        tst.w   %d4                     | 4
        bmi.s   .Lzero                  | 10/8 underflow
.Lbig:  moveq   #-1,%d0                 | 4   overflow: largest magnitude
        swap    %d4                     | 4
        or.b    #0x7f,%d4               | 8
        and.b   %d4,%d0                 | 4
        move.l  (%sp)+,%d4              | 12
        move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4
        ori.b   #2,%ccr                 | 20  V
        rts                             | 16
.Ldiv0: tst.l   %d0                     | 4   a / 0: sign of a (the divisor adds none)
        bne.s   .Lbig                   | 10/8
        swap    %d4                     | 4   0 / 0: +largest
        clr.b   %d4                     | 4
        swap    %d4                     | 4
        bra.s   .Lbig                   | 10
.Lzero: moveq   #0,%d0                  | 4
        move.l  (%sp)+,%d4              | 12
        move.l  %a0,%d2                 | 4
        move.l  %a1,%d3                 | 4
        rts                             | 16
