"""Sweep speed-up: 8 phantom frames serially vs on a LocalCluster of N worker processes (default 2).

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_sweep.py [--workers 2] [--frames 8] [--resolution 1.0]
                                                                   [--options '{"spacing_mm": 0.5}']

Prints the serial and cluster wall times, the speed-up, and whether the results are identical. A benchmark, not a
test: speed-ups depend on the machine and its load (docs/python.md quotes a measured figure and its conditions).
"""
import argparse
import json
import os
import tempfile
import time

import dask
import numpy as np

import vtrecon
from distributed import Client, LocalCluster


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--frames", type=int, default=8)
    p.add_argument("--resolution", type=float, default=1.0)
    p.add_argument("--repeat", type=int, default=3,
                   help="best of this many runs of each (default 3: the first cluster run pays the workers' start-up)")
    p.add_argument("--dask-malloc-trim", action="store_true",
                   help="keep Dask's MALLOC_TRIM_THRESHOLD_ in the workers (the slow default; see worker_config)")
    p.add_argument("--frames-per-task", type=int, default=0, help="0 = automatic (two tasks per worker)")
    p.add_argument("--options", default="{}",
                   help='reconstruction options as JSON, e.g. \'{"spacing_mm": 0.5}\' for heavier frames')
    a = p.parse_args()
    options = json.loads(a.options)
    with tempfile.TemporaryDirectory() as d:
        frames = []
        for k in range(a.frames):
            frames.append(vtrecon.phantom(resolution=a.resolution, noise_mm=0.1, seed=k + 1, out=f"{d}/f{k}")["scene_file"])
        vtrecon.reconstruct(frames[0])  # warm the file cache
        serial, t_serial = None, float("inf")
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            serial = vtrecon.sweep(frames, options, return_surface=True)
            t_serial = min(t_serial, time.perf_counter() - t0)
        config = vtrecon.sweep.worker_config() if not a.dask_malloc_trim else {}
        with dask.config.set(config), \
                LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
                Client(c) as client:
            client.run(lambda: __import__("vtrecon").__version__)  # workers started and the module imported
            t_cluster = float("inf")
            for _ in range(a.repeat):
                t0 = time.perf_counter()
                res = vtrecon.sweep(frames, options, client=client, frames_per_task=a.frames_per_task)
                t_cluster = min(t_cluster, time.perf_counter() - t0)
        same = all(np.array_equal(x["surface"]["vertices"], y["surface"]["vertices"]) and
                   np.array_equal(x["area_function"]["area_mm2"], y["area_function"]["area_mm2"])
                   for x, y in zip(serial, res))
        load = os.getloadavg()[0]
        print(f"{a.frames} frames ({a.frames_per_task or 'auto'} per task): serial {t_serial:.2f} s, {a.workers} workers {t_cluster:.2f} s, "
              f"speed-up {t_serial / t_cluster:.2f}x, identical: {same} (load average {load:.2f} on {os.cpu_count()} cores)")


if __name__ == "__main__":
    main()
