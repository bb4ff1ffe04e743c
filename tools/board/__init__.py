"""The board: the firmware as burnt into the EPROM."""
