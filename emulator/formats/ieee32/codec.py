"""Host floats <-> binary32 words.  The only place host floating point is used."""
import numpy as np

__all__ = ["encode", "decode"]


def encode(x):
    """Round float64 ``x`` (scalar or array) to the nearest binary32 (ties to even): its word(s).

    Exactly what ``numpy.asarray(x, float64).astype(float32)`` does, including
    subnormals, overflow to infinity, and signed zeros; a NaN encodes as numpy's
    quiet NaN 0x7FC00000 (sign kept).  Scalars give an int, arrays an int64 array.
    """
    arr = np.asarray(x, dtype=np.float64)
    with np.errstate(over="ignore"):  # beyond the range: infinity, as the cast does
        words = arr.astype(np.float32).view(np.uint32).astype(np.int64)
    return int(words) if arr.ndim == 0 else words


def decode(words):
    """The float value(s) of binary32 word(s) 0 .. 2^32 - 1 (exact in float64)."""
    arr = np.asarray(words).astype(np.uint32).view(np.float32).astype(np.float64)
    return float(arr) if arr.ndim == 0 else arr
