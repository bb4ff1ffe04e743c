"""Fixed-point design: scalings proposed from range logs and checked in a run."""
