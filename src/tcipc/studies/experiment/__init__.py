"""The paper's experiment and the fixed-time study (``tcipc-experiment``): the scenarios
(:mod:`~tcipc.studies.experiment.design`), their runs on a process pool
(:mod:`~tcipc.studies.experiment.run`), the study's table (:mod:`~tcipc.studies.experiment.aggregate`),
the figures (:mod:`~tcipc.studies.experiment.plots`) and REPORT.md
(:mod:`~tcipc.studies.experiment.report`)."""
