"""The closed loop: a run's scenario and result (:mod:`~tcipc.sim.scenario`), the fmpy master
(:mod:`~tcipc.sim.master`), the native engine (:mod:`~tcipc.sim.native`), the metrics of a run
(:mod:`~tcipc.sim.metrics`), eq. (1) written from docs/model.md (:mod:`~tcipc.sim.oracle`) and
the pure-Python plant and controller (:mod:`~tcipc.sim.reference_model`)."""
