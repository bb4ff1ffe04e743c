"""Host floats <-> FFP words.  The only place host floating point is used.

FFP word: bits 31..8 mantissa m (top bit set unless the word is 0), bit 7 sign,
bits 6..0 exponent e (excess 64); value (-1)^s * m/2^24 * 2^(e-64); zero = 0.
Every FFP value is exact in float64, so ``decode`` is exact; ``encode`` rounds as
the runtime does (to nearest, halfway away from zero; beyond the range the largest
magnitude; below half the smallest binade, +0).
"""
import math

import numpy as np

__all__ = ["LARGEST", "ONE", "encode_scalar", "decode_scalar", "encode", "decode"]

LARGEST = 0xFFFFFF7F            # (1 - 2^-24) * 2^63
ONE = 0x80000041


def encode_scalar(x: float) -> int:
    """Nearest FFP word to the finite float ``x``."""
    if x == 0.0:
        return 0
    if math.isinf(x):
        return LARGEST | (0x80 if x < 0 else 0)
    f, k = math.frexp(abs(x))          # |x| = f * 2^k, 1/2 <= f < 1
    m = math.floor(f * 16777216.0 + 0.5)   # exact: f * 2^24 has its ulp at 2^-29
    if m == 1 << 24:
        m >>= 1
        k += 1
    e = k + 64
    if e > 127:
        return LARGEST | (0x80 if x < 0 else 0)
    if e < 0:
        return 0
    return (m << 8) | (0x80 if x < 0 else 0) | e


def decode_scalar(w: int) -> float:
    m = w >> 8
    if m == 0:
        return 0.0
    v = math.ldexp(float(m), (w & 0x7F) - 88)
    return -v if w & 0x80 else v


_encode_v = np.vectorize(encode_scalar, otypes=[np.int64])


def _decode_v(arr):
    """Whole arrays at once (the trace decodes every probe of every sample)."""
    m = (arr >> 8).astype(np.float64)
    v = np.ldexp(m, ((arr & 0x7F) - 88).astype(np.int32))
    return np.where(arr & 0x80, -v, v)


def encode(x):
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim == 0:
        return encode_scalar(float(arr))
    return _encode_v(arr) if arr.size else np.zeros(arr.shape, dtype=np.int64)


def decode(w):
    arr = np.asarray(w, dtype=np.int64)
    if arr.ndim == 0:
        return decode_scalar(int(arr))
    return _decode_v(arr) if arr.size else np.zeros(arr.shape, dtype=np.float64)
