"""FTSMC against CSMC at equal actuator effort, under actuator limits, and what it takes for the
FTSMC to be fixed-time in fact (``tcipc-compare``, ``scripts/compare``; ``scripts/experiment``
runs the reduced grid).

1. **Speed against effort.** Families of gain settings: FTSMC with all manifold gains
   ``C_ij, B_ij`` times a factor, and ``zeta``; CSMC with ``lambda`` and ``zeta``. Each setting
   runs from the paper's ``x0`` (the state set ``paper``) and from seeded random states (angles
   in +-``THETA_BOX`` rad, rates in +-``DTHETA_BOX`` rad/s, the set ``random``). Per setting and
   set: the worst and the median settling time to 1e-3 rad (and 1e-2), how many states settled
   by the end, the peak ``|U|`` over all runs; each law's Pareto front of worst settling time
   against peak torque, and the two fronts compared at equal peak torque.
2. **Under an actuator limit** ``U_max``: per limit and law, the fastest setting of part 1 whose
   unsaturated peak torque is within the limit, and the paper's gains, from the random states.
3. **Fixed time, in fact.** FTSMC candidates: ``beta_i2`` with ``beta_i1 = beta_i2/(2 - beta_i2)``
   and the ``B_ij`` times a factor, with the fixed-time reaching extension and the start on the
   manifold, from the paper's ``x0`` times 0.1 .. 1000 at a small step; the slope of the
   settling time per decade of scale over x10 .. x1000, whether it levels off, and the peak torque.

The runs go to ``dask.distributed`` (a ``LocalCluster`` by default, ``--scheduler`` for a real
cluster) on the sweep's worker plugin and FMU cache (:mod:`tcipc.studies.sweep`), with the master of
:mod:`tcipc.sim.master` and the metrics of :func:`tcipc.sim.metrics.run_metrics`. Every figure of the
generated report comes from the runs of the same call, printed with its command line and run time.
"""
