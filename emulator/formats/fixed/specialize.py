"""The implementation-defined choices of the fixed-point format, in one place.

The ``exact`` code follows from "the exact rational result, rounded per
``rounding`` and fitted per ``overflow``"; what that sentence leaves open is
decided here, each item used at one place.  The ``native`` code (the default,
:mod:`.native`) is defined by the 68000 code itself, and its own choices are in
that module's docstring: the mode names the rounding code around the shift
(``floor`` the bare shift, ``nearest`` half an lsb added first, ties toward +inf
in two's complement and away from zero on a magnitude), saturation is symmetric
on a magnitude, a long divisor is used by its high word, a quotient's ``even``
rounds as ``nearest``.  Items 3 and 6 hold for both codes.

  1. Rounding codes.  ``floor`` rounds toward -inf (what ``ASR`` does to the
     bits it shifts out), ``zero`` toward 0 (what ``DIVS``/``DIVU`` do to a
     quotient), ``nearest`` to nearest with ties away from zero, ``even`` to
     nearest with ties to even.  The usual 68000 idiom ``ADD #half; ASR`` gives
     ties toward +inf; 68000 code for ``nearest`` adds ``half - 1`` instead when
     the value is negative.  Used by ``rounding.round_fit``.
  2. Overflow codes.  ``saturate`` gives the nearest extreme word; ``wrap`` keeps
     the rounded result modulo 2^word_bits as ``ADD``/``SUB``/``ASL`` leave it
     (two's complement for signed words, plain residue for unsigned ones).  Either
     way the operation reports ``overflowed``.  Used by ``rounding.round_fit``.
  3. Division by zero (``div``): the 68000 traps (vector 5), so the firmware must
     test the divisor first; the format answers what such code stores: the
     extreme of the dividend's sign (the maximum for a positive dividend, the
     minimum for a negative one), under either overflow action, flagged as an
     overflow.  ``0 / 0`` gives 0, flagged: it has no sign to saturate toward,
     and 0 is the value that kicks a control law least.  Used by ``divide.div``.
  4. ``to_int`` (REAL opcode F2I) truncates toward zero and saturates to int32,
     as ``emulator.ops.F2I`` asks of every format.  Used by ``convert.to_int``.
  5. Fraction lengths: any integer in ``[-word_bits, 2 * word_bits]``.  The
     arithmetic is exact for every fraction length (shifts beyond the int64
     range are handled, not attempted); the range is bounded so that every
     admitted format has been tested: from a binary point one word above the
     word (values up to 2^(2w-1), coarse) to one word below it (values below
     2^-w, e.g. a small gain with all w bits significant).  See ``spec``.
  6. sin/cos: the table interpolates with the top ``INTERP_BITS`` bits of the
     phase below the table index, the operand width of ``MULU.W``; lower phase
     bits are dropped (floor).  See ``trig``.
"""

__all__ = ["ROUNDING", "OVERFLOW", "ZERO_BY_ZERO", "INT32_BITS", "INTERP_BITS"]

#: Item 1: rounding names -> the codes the kernels take.
FLOOR, ZERO, NEAREST, EVEN = 0, 1, 2, 3
ROUNDING = {"floor": FLOOR, "zero": ZERO, "nearest": NEAREST, "even": EVEN}

#: Item 2: overflow names -> codes.
SATURATE, WRAP = 0, 1
OVERFLOW = {"saturate": SATURATE, "wrap": WRAP}

#: Item 3: the word of 0 / 0.
ZERO_BY_ZERO = 0

#: Item 4: the int32 range of F2I.
INT32_BITS = 32

#: Item 5: allowed fraction lengths, as multiples of the word length.
FRAC_MIN_WORDS, FRAC_MAX_WORDS = -1, 2

#: Item 6: bits of the phase that take part in the interpolation (MULU.W operand).
INTERP_BITS = 16
