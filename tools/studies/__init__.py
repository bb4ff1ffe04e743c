"""Studies over many runs on Dask: the sweep, its specification, its table and reports, the packaged presets."""
