"""Distributed gearopt studies on Dask: the same DataFrame as the local call, bit for bit.

A study (an operating grid, or a seeded Monte Carlo tolerance study) is split into
chunks of consecutive points (or draws); each chunk is one task mapped over a
``distributed.Client``; the chunks are gathered and concatenated in chunk order. Every
point is computed exactly as in the local call (the library evaluates each point
independently of the others), and tolerance draw ``i`` depends on ``(seed, i)`` only,
so the result does not depend on the chunk size or the number of workers.

Works with any ``distributed`` cluster: ``LocalCluster`` on one machine, or
``dask_jobqueue.SLURMCluster`` on a Slurm cluster (docs/python.md). The pair is pickled
as its config source (path or text) and built once per worker process.

Each task uses the library's thread pool (rayon, all cores of its process by default).
With several worker processes on one machine set ``RAYON_NUM_THREADS`` per worker
(e.g. ``LocalCluster(n_workers=2, threads_per_worker=1, env={"RAYON_NUM_THREADS": "1"})``).
"""
from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Optional, Tuple, Union

import pandas as pd

from . import GearoptError, Pair, _dyn_opts, _dynamic_defaults, _frame, _restore, tolerance_designs

__all__ = ["sweep", "tolerance", "chunks"]


def chunks(n: int, chunk_size: int) -> List[Tuple[int, int]]:
    """``[start, stop)`` ranges of ``chunk_size`` consecutive items covering ``0..n``."""
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise GearoptError(f"chunk_size: must be an integer ≥ 1, got {chunk_size!r}")
    return [(a, min(a + chunk_size, n)) for a in range(0, n, chunk_size)]


def _pair(config: Union[str, os.PathLike, Pair]) -> Pair:
    return config if isinstance(config, Pair) else Pair.from_config(config)


def _sweep_chunk(source, designs: str, torques, speeds, start: int, stop: int, opts: Dict[str, Any]):
    pair = _restore(source)
    return pair._native.study_chunk(designs, torques, speeds, start, stop, **opts)


def _tolerance_chunk(source, base: str, tolerances, seed: int, start: int, stop: int, torques, speeds, opts):
    pair = _restore(source)
    designs = tolerance_designs(base, tolerances[0], tolerances[1], seed, start, stop)
    return pair._native.study(designs, torques, speeds, **opts)


def _gather(client, fn, args: List[tuple]) -> pd.DataFrame:
    futures = [client.submit(fn, *a, pure=False) for a in args]
    parts = client.gather(futures)
    frames = [_frame(h, r) for h, r in parts]
    return pd.concat(frames, ignore_index=True)


def sweep(client, config: Union[str, os.PathLike, Pair], relief="all", chunk_size: int = 64, torque_range=None,
          speed=None, speed_range=None, **dynamic) -> pd.DataFrame:
    """:func:`gearopt.sweep` over ``client``: the grid designs × torques × speeds in
    chunks of ``chunk_size`` consecutive points (grid order)."""
    pair = _pair(config)
    designs, t, w = pair.grid(relief, torque_range, speed, speed_range)
    opts = _dyn_opts(**_dynamic_defaults(dynamic))
    n = len(json.loads(designs)) * len(t) * len(w)
    args = [(pair._source, designs, t, w, a, b, opts) for a, b in chunks(n, chunk_size)]
    return _gather(client, _sweep_chunk, args)


def tolerance(client, config: Union[str, os.PathLike, Pair], relief="medium", amount_tolerance="3 um",
              length_tolerance="0.5 mm", draws: int = 200, seed: int = 0, chunk_size: int = 10, torque_range=None,
              speed=None, speed_range=None, **dynamic) -> pd.DataFrame:
    """:func:`gearopt.tolerance` over ``client``: the draws in chunks of ``chunk_size``
    consecutive draws, each chunk drawing its own designs from ``(seed, i)``."""
    pair = _pair(config)
    base, t, w = pair.grid(relief, torque_range, speed, speed_range)
    opts = _dyn_opts(**_dynamic_defaults(dynamic))
    tolerance_designs(base, amount_tolerance, length_tolerance, seed, 0, 0)  # refuse bad input here
    tol = (amount_tolerance, length_tolerance)
    args = [(pair._source, base, tol, seed, a, b, t, w, opts) for a, b in chunks(draws, chunk_size)]
    if not args:
        raise GearoptError(f"draws: must be ≥ 1, got {draws}")
    return _gather(client, _tolerance_chunk, args)
