"""The Dask plumbing of the studies: the worker plugin and caches (:mod:`~tcipc.dask.workers`),
the client side (:mod:`~tcipc.dask.client`) and a cluster of separate processes
(:mod:`~tcipc.dask.cluster`)."""
