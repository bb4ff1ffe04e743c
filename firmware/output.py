"""D/A output: drive voltage -> 12-bit offset-binary code, saturated."""
from __future__ import annotations

__all__ = ["dac_code"]


def dac_code(fw, volts, board):
    """Nearest code for ``volts`` (code ``dac_mid`` = 0 V), saturated to [0, dac_max].

    Conversion truncates toward zero, so ½ is added before it; below code 0 the
    truncation is wrong but the clamp makes it 0 anyway.
    """
    code = fw.to_int(volts * board.codes_per_volt + (board.dac_mid + 0.5))
    return fw.clamp(code, 0, board.dac_max)
