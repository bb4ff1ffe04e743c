"""The one error of the analysis: an image it cannot bound, said in one line."""
from __future__ import annotations

__all__ = ["WcetError"]


class WcetError(ValueError):
    """The image cannot be bounded as it stands (an unbounded loop, an indirect call with no
    fact, recursion, an instruction the timing model does not know); the message is one
    line naming the address and the function."""
