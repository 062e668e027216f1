"""Benchmarks and demos, not the library's API: the fmpy step loop (:mod:`~tcipc.bench.fmpy_loop`),
the work-precision reference (:mod:`~tcipc.bench.work_precision`), both run by ``scripts/bench``,
and the cluster demo (:mod:`~tcipc.bench.cluster_demo`)."""
