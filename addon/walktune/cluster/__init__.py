"""Tuning many gait cycles, one task each, in this process or on a Dask cluster (bpy-free; Dask is
imported only when a cluster is used).

- ``cycle_task``: one cycle's tune as a self-contained task (the clip's bytes, the settings as plain
  numbers) and the function a worker runs; fixed chain counts make the result independent of where.
- ``runner``: the serial runner and the Dask runner (--workers: a local cluster, --scheduler: an
  existing one); results come back to the client, which writes them.
- ``tune_plan``: `tune`'s output folder: the clips of its inputs, a cycle's file name, and whether a
  previous run already finished a cycle.

docs/cluster.md describes the design, the faults handled and how to set up a cluster.
"""
