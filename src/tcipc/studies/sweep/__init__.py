"""The Monte Carlo sweep on Dask (``tcipc-sweep``): the samples
(:mod:`~tcipc.studies.sweep.design`), the disturbed master and the batches on the workers
(:mod:`~tcipc.studies.sweep.run`), the rows and their summary
(:mod:`~tcipc.studies.sweep.aggregate`) and the figures (:mod:`~tcipc.studies.sweep.plots`)."""
