| int32 <-> IEEE binary32 conversions for the MC68000 (C convention: argument at
| 4(sp), result in d0; d0-d1/a0-a1 scratch).  Written for smc68k (clean room);
| bit-exact with emulator.formats.ieee32.from_int / to_int.

        .text
        .globl  __floatsisf, __fixsfsi

| __floatsisf: int32 -> binary32, round to nearest, ties to even.
| Normalise the magnitude so its leading one is bit 31 (counting the shifts into
| the exponent), keep the top 24 bits as the significand and round on the 8 bits
| below it.  Packing adds the significand (hidden bit included) to
| (biased exponent - 1) << 23, so a significand that rounds up to 2^24 carries
| into the exponent by itself.
__floatsisf:
        move.l  4(sp),d0
        beq.s   9f                      | 0 -> +0.0
        move.l  d0,a0                   | a0: the sign, in bit 31 (MOVEA sets no flags)
        bpl.s   1f
        neg.l   d0                      | magnitude, unsigned (-2^31 stays 0x80000000)
1:      move.l  d2,-(sp)
        move.l  #157,d1                 | biased exponent - 1 when the leading one is bit 31
        cmp.l   #0x10000,d0
        bcc.s   2f
        swap    d0                      | below 2^16: shift by 16 at once
        sub.w   #16,d1
2:      cmp.l   #0x1000000,d0
        bcc.s   3f
        lsl.l   #8,d0                   | below 2^24: shift by 8
        subq.w  #8,d1
3:      tst.l   d0
        bmi.s   5f
4:      subq.w  #1,d1                   | the last up to 7 places one by one
        add.l   d0,d0
        bpl.s   4b                      | @bound 7: here 2^24 <= D0 < 2^31
5:      moveq   #0,d2
        move.b  d0,d2                   | the 8 bits below the significand
        lsr.l   #8,d0                   | 24-bit significand, bit 23 set
        cmp.w   #0x80,d2
        bcs.s   7f                      | below one half: truncate
        bhi.s   6f                      | above one half: round up
        btst    #0,d0                   | exactly one half: to even
        beq.s   7f
6:      addq.l  #1,d0
7:      swap    d1
        lsl.l   #7,d1                   | (biased exponent - 1) << 23
        add.l   d1,d0
        move.l  a0,d2
        bpl.s   8f
        bset    #31,d0
8:      move.l  (sp)+,d2
9:      rts

| __fixsfsi: binary32 -> int32, truncated toward zero.  |a| >= 2^31, infinities
| and NaNs saturate by the sign bit to 0x7FFFFFFF / 0x80000000; |a| < 1 gives 0.
__fixsfsi:
        move.l  4(sp),d0
        move.l  d0,d1
        swap    d1
        lsr.w   #7,d1
        and.w   #0xFF,d1                | biased exponent
        sub.w   #127,d1                 | unbiased exponent e
        bmi.s   .Lzero                  | |a| < 1, zeros and subnormals included
        cmp.w   #31,d1
        bcc.s   .Lsat                   | e >= 31
        move.l  d0,a0                   | a0: the sign, in bit 31
        and.l   #0x7FFFFF,d0
        bset    #23,d0                  | significand 1.f * 2^23
        sub.w   #23,d1
        bmi.s   1f
        lsl.l   d1,d0                   | e >= 23: exact (shift <= 7)  @count 7
        bra.s   2f
1:      neg.w   d1
        lsr.l   d1,d0                   | e < 23: the fraction bits fall off  @count 23
2:      move.l  a0,d1
        bpl.s   3f
        neg.l   d0
3:      rts
.Lzero: moveq   #0,d0
        rts
.Lsat:  tst.l   d0
        bmi.s   4f
        move.l  #0x7FFFFFFF,d0
        rts
4:      move.l  #0x80000000,d0
        rts
