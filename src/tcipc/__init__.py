"""The Python side of the TCIPC/FTSMC FMUs: an fmpy co-simulation master, the paper's
experiment, a Monte Carlo sweep on Dask, and an independent oracle of the plant.

Modules: :mod:`~tcipc.fmu` (one FMU instance on fmpy), :mod:`~tcipc.master` (the closed loop),
:mod:`~tcipc.metrics`, :mod:`~tcipc.oracle` (eq. (1) of docs/model.md),
:mod:`~tcipc.reference_model` (pure-Python plant and controller), :mod:`~tcipc.cache` (a
process's FMU instances), :mod:`~tcipc.experiment`, :mod:`~tcipc.report`, :mod:`~tcipc.sweep`,
:mod:`~tcipc.compare` (FTSMC against CSMC at equal effort, fixed time in fact),
:mod:`~tcipc.cluster` (a Dask cluster of separate processes), :mod:`~tcipc.cli` (the
commands), :mod:`~tcipc.paths` (default places of the FMUs and results),
:mod:`~tcipc.bench_fmpy` and :mod:`~tcipc.work_precision` (benchmarks of ``scripts/bench``).
"""
