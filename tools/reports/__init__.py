"""Reports of a run: the timing budget and listing, the formats compared, the figures, the sensitivity table."""
