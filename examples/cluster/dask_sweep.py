"""A sweep on a Dask cluster: the shards run as Dask tasks, and the merged tables are exactly
what `spacearm sweep FILE --out DIR` writes on one machine.

    python examples/cluster/dask_sweep.py examples/sweep-kappa.toml out/kappa-dask [WORKERS]

This starts a LocalCluster on this machine. On a real cluster, make the client from your
cluster's object instead, for example `dask_jobqueue.SLURMCluster(...)` or a Dask Gateway or
Kubernetes cluster, with the spacearm package installed on every worker, and give the sweep
file as an absolute path the workers can read.
"""

from __future__ import annotations

import pathlib
import sys
import time

from dask.distributed import Client, LocalCluster

import spacearm


def main() -> None:
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    sweep_file = pathlib.Path(sys.argv[1]).resolve()
    out = pathlib.Path(sys.argv[2])
    workers = int(sys.argv[3]) if len(sys.argv) == 4 else 2
    with LocalCluster(n_workers=workers, threads_per_worker=1, host="127.0.0.1") as cluster:
        with Client(cluster) as client:
            print(f"dashboard: {client.dashboard_link}")
            start = time.perf_counter()
            result = spacearm.sweep(sweep_file, client=client, out=out, jobs=1)
            seconds = time.perf_counter() - start
    print(f"{len(result)} runs in {seconds:.2f} s ({len(result) / seconds:.1f} runs/s) -> {out}")


if __name__ == "__main__":
    main()
