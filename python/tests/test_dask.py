"""gearopt.dask: the same DataFrame as the local call, in the same order, bit for bit,
for any number of workers and any chunk size; seeded draws independent of the split."""
import json

import numpy as np
import pandas as pd
import pytest

distributed = pytest.importorskip("distributed")

import gearopt
import gearopt.dask as gd
from conftest import CONFIG

GRID = dict(torque_range="100lbin:400lbin:100lbin", speed_range="3000rpm:6000rpm:1500rpm")


def bitwise_equal(a: pd.DataFrame, b: pd.DataFrame):
    assert list(a.columns) == list(b.columns)
    assert len(a) == len(b)
    for c in a.columns:
        x, y = a[c].to_numpy(), b[c].to_numpy()
        if x.dtype == np.float64:
            assert y.dtype == np.float64, c
            assert (x.view(np.uint64) == y.view(np.uint64)).all(), f"column {c} differs"
        else:
            assert (x == y).all(), f"column {c} differs"


@pytest.fixture(scope="module", params=[1, 2], ids=["1-worker", "2-workers"])
def client(request):
    with distributed.LocalCluster(n_workers=request.param, threads_per_worker=1, processes=False,
                                  dashboard_address=":0") as cluster, distributed.Client(cluster) as c:
        yield c


@pytest.fixture(scope="module")
def local_sweep(pair):
    return pair.sweep("all", **GRID)


@pytest.mark.parametrize("chunk_size", [1, 7, 48])
def test_sweep_equals_local(client, pair, local_sweep, chunk_size):
    assert len(local_sweep) == 4 * 4 * 3
    bitwise_equal(gd.sweep(client, pair, "all", chunk_size=chunk_size, **GRID), local_sweep)


def test_sweep_from_a_path_and_toml_text(client, local_sweep):
    bitwise_equal(gd.sweep(client, CONFIG, "all", chunk_size=5, **GRID), local_sweep)
    text = open(CONFIG).read()
    p = gearopt.Pair.from_toml(text, CONFIG)
    bitwise_equal(gd.sweep(client, p, "all", chunk_size=11, **GRID), local_sweep)


TOL = dict(amount_tolerance="3 um", length_tolerance="0.5 mm", seed=7, torque_range=["400 lbin"], speed="4875rpm")


@pytest.fixture(scope="module")
def local_tolerance(pair):
    return pair.tolerance("medium", draws=200, **TOL)


@pytest.mark.parametrize("chunk_size", [13, 50])
def test_tolerance_200_draws_equals_local(client, pair, local_tolerance, chunk_size):
    bitwise_equal(gd.tolerance(client, pair, "medium", draws=200, chunk_size=chunk_size, **TOL), local_tolerance)


def test_tolerance_draws_are_seeded_and_within_the_band(pair, local_tolerance):
    base = pair.designs("medium")[0]
    designs = json.loads(gearopt.tolerance_designs(json.dumps([base]), "3 um", "0.5 mm", 7, 0, 200))
    assert [d["name"] for d in designs] == [f"medium#{i}" for i in range(200)]
    assert list(local_tolerance["design"]) == [d["name"] for d in designs]
    for side in ("pinion", "gear"):
        da = np.array([d[side]["amount_m"] - base[side]["amount_m"] for d in designs])
        dl = np.array([d[side]["length_m"] - base[side]["length_m"] for d in designs])
        assert np.abs(da).max() <= 3e-6 and np.abs(dl).max() <= 0.5e-3
        # uniform on ±tolerance: mean ≈ 0 (σ/√200 ≈ 0.04 of the band), spread fills the band
        assert abs(da.mean()) < 0.25e-6 and da.max() > 2.7e-6 and da.min() < -2.7e-6
        assert abs(dl.mean()) < 0.05e-3
    # a chunk of draws is the same draws as the whole (draw i depends on (seed, i) only)
    part = json.loads(gearopt.tolerance_designs(json.dumps([base]), "3 um", "0.5 mm", 7, 150, 160))
    assert part == designs[150:160]
    other = json.loads(gearopt.tolerance_designs(json.dumps([base]), "3 um", "0.5 mm", 8, 0, 200))
    assert other != designs
    # the tolerances spread the dynamic response: p-p DTE varies across draws
    dte = local_tolerance["dte_pp_m"]
    assert (local_tolerance["status"] == "converged").all()
    assert dte.std() > 0.01 * dte.mean()


def test_bad_chunk_size_raises(client, pair):
    with pytest.raises(gearopt.GearoptError, match="chunk_size"):
        gd.sweep(client, pair, "all", chunk_size=0, **GRID)


def test_two_worker_processes_equal_local(pair, local_sweep, local_tolerance):
    """The issue's set-up: a LocalCluster of 2 worker processes (the pair pickled as its source)."""
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  env={"RAYON_NUM_THREADS": "1"}) as cluster, distributed.Client(cluster) as c:
        bitwise_equal(gd.sweep(c, pair, "all", chunk_size=6, **GRID), local_sweep)
        bitwise_equal(gd.tolerance(c, pair, "medium", draws=200, chunk_size=25, **TOL), local_tolerance)
