"""The command lines, one module per command: ``tcipc-cosim`` (:mod:`~tcipc.cli.cosim`),
``tcipc-sweep``, ``tcipc-experiment``, ``tcipc-robustness`` and ``tcipc-compare`` (and the
``scripts/`` wrappers of the same names)."""
