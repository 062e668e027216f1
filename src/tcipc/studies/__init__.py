"""The studies, one subpackage each, each with its design, runs, aggregation and report (and
plots) in modules of their own: the paper's experiment and fixed-time study
(:mod:`~tcipc.studies.experiment`), the Monte Carlo sweep on Dask (:mod:`~tcipc.studies.sweep`),
FTSMC against CSMC at equal effort (:mod:`~tcipc.studies.compare`) and the robustness study
(:mod:`~tcipc.studies.robustness`)."""
