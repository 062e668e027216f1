"""The Python side of the TCIPC/FTSMC FMUs: the closed loop on fmpy and on the native engine,
the paper's experiment and the studies, Dask sweeps, and an independent oracle of the plant.

Subpackages by role: :mod:`~tcipc.fmi` (the FMUs on fmpy: instances, statuses, log messages, a
process's cache), :mod:`~tcipc.sim` (scenario and result, both masters, the metrics, the oracle
of eq. (1) and the pure-Python models), :mod:`~tcipc.studies` (one subpackage per study, each with
its design, runs, aggregation and report apart), :mod:`~tcipc.dask` (the cluster plumbing),
:mod:`~tcipc.cli` (the commands) and :mod:`~tcipc.bench` (benchmarks and the cluster demo, not
the library's API); :mod:`~tcipc.paths` (default places of the FMUs and results) and
:mod:`~tcipc.plots` (the figures' common look), :mod:`~tcipc.table` (the CSV tables and the
reports' numbers).
"""
