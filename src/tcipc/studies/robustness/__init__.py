"""Robustness where a controller is really used (``tcipc-robustness``): the runs
(:mod:`~tcipc.studies.robustness.design`), a process pool running them
(:mod:`~tcipc.studies.robustness.run`), the metrics and rows
(:mod:`~tcipc.studies.robustness.metrics`) and the plots and report
(:mod:`~tcipc.studies.robustness.report`)."""
