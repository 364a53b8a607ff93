"""The realistic-fault Monte Carlo from Python and the CLI, chunked on executors and Dask.

Determinism is the independent truth for the executors: run r draws from Rng(seed, r) and
Rng(seed, 2^40 + r) wherever it runs, so any chunking on any executor must reproduce the local
arrays bit for bit. The physics check: on the paper's error model the batch solve (ML) attains
its Cramer-Rao bound.
"""

import concurrent.futures
import json
import logging
import math

import numpy as np
import pytest

from fmcwnet import _core
from fmcwnet.calibration import FaultStudy, fault_study, montecarlo_report, paper_study

RUNS, CHUNK, SEED = 24, 6, 3  # the small study run everywhere: 4 chunks


@pytest.fixture(scope="module")
def local():
    """The reference: one local call of the whole study."""
    return fault_study("triangle", RUNS, seed=SEED)


def assert_same_study(a: FaultStudy, b: FaultStudy) -> None:
    assert (a.layout, a.radar_ids, a.faults, a.runs, a.seed) == (b.layout, b.radar_ids, b.faults, b.runs, b.seed)
    for name in FaultStudy.run_arrays():
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)  # NaN == NaN here
    assert a.summary == b.summary  # the summaries hold no NaN here (every run has a correction and a bound)


def test_local_study_is_the_core_study(local):
    core = _core.fault_montecarlo("triangle", RUNS, SEED, 0, "realistic")
    assert FaultStudy.run_arrays() and local.faults == core.faults == "clock,missed,false,height,site,range-bias"
    for name in FaultStudy.run_arrays():
        np.testing.assert_array_equal(getattr(local, name), getattr(core, name), err_msg=name)
    assert local.summary == core.summary()
    assert local.before_rad.shape == (RUNS, 3) and local.drone_height_m.shape == (RUNS,)


def test_thread_pool_chunks_are_bit_identical(local):
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        chunked = fault_study("triangle", RUNS, seed=SEED, chunk_runs=CHUNK, executor=pool)
    assert_same_study(chunked, local)
    # Chunks run here one after the other, each on all cores: the same numbers again.
    assert_same_study(fault_study("triangle", RUNS, seed=SEED, chunk_runs=7, threads=1), local)


def test_paper_study_chunks_and_report_are_unchanged():
    whole = _core.montecarlo("square", 30, 2, 0)
    with concurrent.futures.ThreadPoolExecutor(3) as pool:
        chunked = paper_study("square", 30, seed=2, chunk_runs=7, executor=pool)
    for name in chunked.RUN_ARRAYS:
        np.testing.assert_array_equal(getattr(chunked, name), getattr(whole, name), err_msg=name)
    assert chunked.summary() == whole.summary()
    a, b = montecarlo_report(whole, 1.0).to_dict(), montecarlo_report(chunked, 1.0).to_dict()
    assert a == b


def test_bad_api_arguments():
    with pytest.raises(ValueError, match="chunk_runs"):
        fault_study("triangle", 4, chunk_runs=0)
    with pytest.raises(ValueError, match="bogus"):
        fault_study("triangle", 4, faults="clock,bogus")
    with pytest.raises(ValueError, match="after_rad"):
        _core.montecarlo_summary(np.zeros((3, 2)), np.zeros((2, 2)))
    with pytest.raises(ValueError, match="crb_rad"):
        _core.fault_summary(np.zeros((3, 2)), np.zeros((3, 2)), np.zeros((3, 2)), np.zeros((3, 1)))


def test_batch_attains_the_bound_on_the_papers_error_model():
    s = fault_study("triangle", 60, seed=11, faults="none")
    assert s.faults == "none" and not s.false_plots.any()
    crb = s.crb_rad
    # RMSE^2 / CRB_rms^2 = sum(c_r^2 z_r^2) / sum(c_r^2), z_r ~ N(0, 1) for an estimator at the
    # bound: about chi2_k / k with k = (sum c^2)^2 / sum c^4 effective degrees of freedom (60 if the
    # bound were the same in every run; the drawn noise and scan rates make it vary: k = 38-40 here).
    # For k >= 35 the 99.99 % point of chi2_k / k is <= 2.15 (Wilson-Hilferty), sqrt = 1.47: 1.5
    # passes an estimator at the bound with probability > 0.9999 per radar. The same argument from
    # below: the 0.01 % point of chi2_k / k is >= 0.339 for k >= 35 ((1 - 2/9k - 3.719 sqrt(2/9k))^3),
    # sqrt = 0.582: a ratio under 0.58 (a bound inflated by ~1.7x, or a "too good" RMSE) fails.
    k_eff = np.sum(crb**2, axis=0) ** 2 / np.sum(crb**4, axis=0)
    assert np.all(k_eff >= 35), k_eff
    for r, summary in zip(s.radar_ids, s.summary):
        assert 0.58 <= summary["rmse_over_crb"] <= 1.5, (r, summary)
        assert summary["batch"]["failed_runs"] == 0


def test_cli_fault_study_prints_both_methods_and_writes_summary(run_cli, tmp_path):
    proc = run_cli("montecarlo", "--layout", "triangle", "--faults", "realistic", "--runs", "20", "--seed", "5",
                   "-o", tmp_path, check=True)
    for text in ("R1 paper", "R1 batch", "R3 batch", "Standard deviation", "99th percentile", "Worst", "Got worse",
                 "Max worsening", "RMSE / CRB", "RMS CRB", "runs/s", "false plots injected"):
        assert text in proc.stdout, text
    doc = json.loads((tmp_path / "summary.json").read_text())
    assert (doc["layout"], doc["faults"], doc["seed"], doc["runs"]) == \
        ("triangle", "clock,missed,false,height,site,range-bias", 5, 20)
    core = _core.fault_montecarlo("triangle", 20, 5, 0, "realistic").summary()
    for entry, s in zip(doc["radars"], core):
        for m in ("paper", "batch"):
            for key in ("mean", "std", "rmse", "p99", "worst", "max_worsening"):
                assert entry[m][f"{key}_deg"] == math.degrees(s[m][f"{key}_rad"]), (m, key)
            assert entry[m]["worse_fraction"] == s[m]["worse_fraction"]
            assert entry[m]["failed_runs"] == s[m]["failed_runs"]
        assert entry["crb_rms_deg"] == math.degrees(s["crb_rms_rad"])
        assert entry["rmse_over_crb"] == s["rmse_over_crb"]
    assert doc["plots"]["false_injected"] > 0 and doc["elapsed_s"] > 0 and doc["runs_per_s"] > 0
    assert (tmp_path / "errors_cdf.png").stat().st_size > 10000


@pytest.mark.parametrize("args,must", [
    (["--faults", "clock,bogus"], ["--faults", "bogus"]),
    (["--chunk-runs", "0"], ["--chunk-runs"]),
    (["--faults", "none", "--chunk-runs", "-2"], ["--chunk-runs"]),
    (["--dask", "tcp://127.0.0.1:1", "--dask-timeout-s", "1"], ["--dask", "127.0.0.1:1"]),
    (["--dask-timeout-s", "0"], ["--dask-timeout-s"]),
])
def test_cli_errors(run_cli, assert_one_line_error, args, must):
    assert_one_line_error(run_cli("montecarlo", "--layout", "triangle", "--runs", "2", *args, timeout=60), *must)


# --- Dask --------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def dask_cluster():
    """A local Dask cluster: 2 worker processes of 1 thread. The workers import fmcwnet from the
    PYTHONPATH they inherit (processes=True), as workers on other machines would."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  silence_logs=logging.ERROR) as cluster:
        with distributed.Client(cluster) as client:
            yield cluster, client


def test_dask_study_is_bit_identical(local, dask_cluster):
    _, client = dask_cluster
    study = fault_study("triangle", RUNS, seed=SEED, chunk_runs=CHUNK, executor=client.get_executor())
    assert_same_study(study, local)


def test_cli_on_dask(run_cli, local, dask_cluster, tmp_path):
    cluster, _ = dask_cluster
    run_cli("montecarlo", "--layout", "triangle", "--faults", "realistic", "--runs", RUNS, "--seed", SEED,
            "--chunk-runs", CHUNK, "--dask", cluster.scheduler_address, "-o", tmp_path / "fault", check=True)
    doc = json.loads((tmp_path / "fault" / "summary.json").read_text())
    expected = local.to_dict()
    for d in (doc, expected):
        del d["elapsed_s"], d["runs_per_s"]
    assert doc == expected

    # The paper's study too: the same tables as the local command (but the timing line).
    paper = ["montecarlo", "--layout", "square", "--runs", "40", "--seed", "4"]
    here = run_cli(*paper, check=True).stdout
    there = run_cli(*paper, "--chunk-runs", "9", "--dask", cluster.scheduler_address, check=True).stdout
    strip = lambda text: [line for line in text.splitlines() if " runs in " not in line]  # noqa: E731
    assert strip(here) == strip(there) and "Mean value" in here
