"""Benchmarks of the issue (python/bench.py; not run by ci.sh):

1. Python overhead against the CLI on the 4 × 41 sweep (4 designs × 41 torques at 4875 rpm):
   the CLI process (`gearopt sweep --out`, it also writes figures) against `gearopt.sweep`.
2. A 10,000-point study on a LocalCluster of 1 and of 2 worker processes
   (one thread each, RAYON_NUM_THREADS=1): the speed-up.

    GEAROPT_CLI=target/release/gearopt python python/bench.py
"""
import os
import pathlib
import subprocess
import tempfile
import time

import distributed

import gearopt
import gearopt.dask as gd

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIG = str(ROOT / "configs" / "nasa-28t.toml")
TR = "25lbin:1025lbin:25lbin"


def best(f, n=3):
    ts = []
    for _ in range(n):
        t = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t)
    return min(ts)


def overhead():
    target = os.environ.get("CARGO_TARGET_DIR", str(ROOT / "target"))
    cli = os.environ.get("GEAROPT_CLI", os.path.join(target, "release", "gearopt"))
    with tempfile.TemporaryDirectory() as d:
        args = [cli, "sweep", "--config", CONFIG, "--relief", "all", "--torque-range", TR, "--speed", "4875rpm",
                "--out", os.path.join(d, "sw"), "--force", "--json"]
        t_cli = best(lambda: subprocess.run(args, check=True, capture_output=True))
    t_py = best(lambda: gearopt.sweep(CONFIG, "all", torque_range=TR, speed="4875rpm"))
    print(f"4 x 41 sweep: CLI {t_cli:.3f} s, Python {t_py:.3f} s ({100 * (t_py / t_cli - 1):+.1f} %)")


def speedup():
    grid = dict(torque_range="10lbin:1000lbin:10lbin", speed_range="1000rpm:13375rpm:500rpm")  # 4 × 100 × 25
    times = {}
    for n in (1, 2):
        with distributed.LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                                      env={"RAYON_NUM_THREADS": "1"}) as cl, distributed.Client(cl) as c:
            c.run(lambda: gearopt.Pair.from_config(CONFIG).name)  # warm the workers' imports
            t = time.perf_counter()
            df = gd.sweep(c, CONFIG, "all", chunk_size=250, **grid)
            times[n] = time.perf_counter() - t
            print(f"{len(df)} points on {n} worker(s): {times[n]:.1f} s")
    print(f"speed-up 2 vs 1 worker: {times[1] / times[2]:.2f}x")


if __name__ == "__main__":
    overhead()
    speedup()
