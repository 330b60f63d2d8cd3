"""Ctrl-C during fingerforge.design: KeyboardInterrupt once the run has stored what it computed,
and a rerun on the same store finishes with the uninterrupted run's results."""
import _thread
import json
import os
import signal
import threading

import numpy as np
import pytest

import fingerforge as ff


def same_results(a, b):
    ja, jb = dict(a.json), dict(b.json)
    ja.pop("provenance"), jb.pop("provenance")
    assert ja == jb
    for k, v in a.poses.items():
        np.testing.assert_array_equal(b.poses[k], v, err_msg=k)


def interrupt_after_first_search_progress(how):
    sent = []

    def progress(stage, done, total):
        if stage == "search" and not sent:
            sent.append(done)
            how()

    return progress, sent


@pytest.mark.parametrize("how", ["interrupt_main", "sigint"])
def test_ctrl_c_stops_the_run_and_a_rerun_finishes_it(job_dir, tmp_path, how):
    whole = ff.design(job_dir / "job.yaml", tmp_path / "whole")
    if how == "interrupt_main":
        send = _thread.interrupt_main
    else:  # a real SIGINT, from another thread, as a terminal's Ctrl-C would be
        def send():
            threading.Thread(target=os.kill, args=(os.getpid(), signal.SIGINT)).start()
    progress, sent = interrupt_after_first_search_progress(send)
    db = tmp_path / "store.db"
    with pytest.raises(KeyboardInterrupt):
        ff.design(job_dir / "job.yaml", tmp_path / "out", db=db, progress=progress)
    assert sent and not (tmp_path / "out" / "result.json").exists()
    again = ff.design(job_dir / "job.yaml", tmp_path / "out", db=db)
    assert again.reused_rows > 0, "the interrupted run stored nothing"
    assert again.reused_rows + again.computed_rows == whole.computed_rows
    same_results(whole, again)
    assert json.loads((tmp_path / "out" / "result.json").read_text())["chosen"] == whole.json["chosen"]


def test_an_exception_in_the_progress_callback_stops_the_run(job_dir, tmp_path):
    def progress(stage, done, total):
        if stage == "search":
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        ff.design(job_dir / "job.yaml", tmp_path, progress=progress)
    again = ff.design(job_dir / "job.yaml", tmp_path)
    assert again.reused_rows > 0


def test_progress_reports_both_stages(job_dir):
    seen = {}

    def progress(stage, done, total):
        seen.setdefault(stage, []).append((done, total))

    ff.design(job_dir / "job.yaml", progress=progress)
    assert set(seen) == {"load", "search"}
    assert max(d for d, _ in seen["search"]) == seen["search"][0][1] == 3 * 63


def test_ctrl_c_stops_the_optimiser_too(job_dir, tmp_path):
    # optimiser: nlopt runs one design's search at a time, each polling the stop hook.
    job = ff.Job("finger: {d_f: {from: 5, to: 29, step: 2}}\noptimiser: {method: nlopt, max_evaluations: 6}\n"
                 "parts:\n  - {name: rect, file: parts/rect.stl, mass: 100}\n", base_dir=job_dir)
    whole = ff.design(job, tmp_path / "whole")
    progress, sent = interrupt_after_first_search_progress(_thread.interrupt_main)
    with pytest.raises(KeyboardInterrupt):
        ff.design(job, tmp_path / "out", db=tmp_path / "store.db", progress=progress)
    assert sent
    again = ff.design(job, tmp_path / "out", db=tmp_path / "store.db")
    assert again.reused_rows > 0
    same_results(whole, again)


def test_ctrl_c_stops_quality():
    rng = np.random.default_rng(0)
    p = rng.uniform(-20, 20, (200_000, 3, 3))
    timer = threading.Timer(0.05, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            # ε at about a millisecond per grasp: minutes, were it not stopped
            ff.quality(p, -p, 0.6, threads=1, epsilon=True, torque_scale=20)
    finally:
        timer.cancel()
