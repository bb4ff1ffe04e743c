"""The world around the board: the arm with its drives, the scenarios, the closed loop."""
import smc68k.emulator  # noqa: F401  (keys numba's cache to the source first)
