"""Benchmarks: real-time factors of the loop, step and sweep speeds (figures printed, never asserted)."""
