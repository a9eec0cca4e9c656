"""Runs a `cosim sweep` file on a Dask cluster (see __main__.py)."""
