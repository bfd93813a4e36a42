"""Running the benchmark on a cluster: the same runs, dispatched through Dask distributed.

A lab reruns the 7080 tasks x every planner on many machines. Nothing about a run changes:
each Dask task is one :func:`~.runner.run_one` call (a planner process under its limits,
then the validator), and the records come back to the one process that writes the store,
so resuming, the reports and the tables are exactly those of a local run. Two ways in:

* ``--dask``: a ``LocalCluster`` of ``jobs`` single-threaded worker processes on this
  machine, which is how the tests exercise this path;
* ``--scheduler tcp://host:8786``: an existing cluster (``dask scheduler`` and
  ``dask worker`` on the nodes). The workers need sgkit and the planners installed, and
  must see the task folder at the same path (a shared file system).
"""

from __future__ import annotations

from typing import Iterator

from .runner import Run, run_one
from .store import Record


class ClusterUnavailable(Exception):
    """Dask is not installed (the message says how to get it)."""


def dask_results(runs: list[Run], scheduler: str | None = None,
                 workers: int = 2) -> Iterator[Record]:
    """Records in the order the cluster finishes them; a LocalCluster without ``scheduler``."""
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise ClusterUnavailable("--dask and --scheduler need Dask: "
                                 "pip install 'dask[distributed]'") from None
    if not runs:
        return
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        client = Client(scheduler)
    try:
        futures = client.map(run_one, runs, pure=False)
        for future in as_completed(futures):
            yield future.result()
            future.release()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
