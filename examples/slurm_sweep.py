"""A Monte Carlo tolerance study on a Slurm cluster through dask-jobqueue (docs/python.md)."""
from dask_jobqueue import SLURMCluster
from distributed import Client
import gearopt.dask

cluster = SLURMCluster(
    queue="compute", account="myproject",       # your partition and account
    cores=32, processes=1, memory="16GB",        # one worker process per node, 32 rayon threads
    walltime="02:00:00",
    job_script_prologue=["source ~/gearopt/.venv/bin/activate", "export RAYON_NUM_THREADS=32"],
)
cluster.scale(jobs=8)                            # 8 nodes
with Client(cluster) as client:
    df = gearopt.dask.tolerance(client, "/shared/gearopt/configs/nasa-28t.toml", "medium",
                                draws=1000, seed=1, chunk_size=10,
                                torque_range="100lbin:900lbin:100lbin", speed_range="1000rpm:10000rpm:500rpm")
df.to_parquet("tolerance.parquet")
