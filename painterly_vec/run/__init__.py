"""Where tasks run: this process, local worker processes or a Dask cluster, the same bytes on
each."""
