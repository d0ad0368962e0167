"""Sweeps run as the core's jobs: progress is the job's (its total grows with an adaptive
refinement), Ctrl-C sets the job's cancel flag and raises KeyboardInterrupt, and an error of
the progress callback stops the sweep too."""

import os
import signal
import threading
import time

import pytest

import gggv
from gggv import _gggv

CUBE = dict(model="validation", v="30:50:3", gz=9.81, ax="-30:20:6")
ADAPTIVE = dict(CUBE, ax_adaptive=1)
# ~40,000 validation runs: tens of seconds on two cores.
LONG = dict(model="validation", v="30:50:20", gz="9:12:4", ax="-30:20:500")


def _calls(setup, **kw):
    calls = []
    result = gggv.sweep(setup, progress=lambda done, total: calls.append((done, total)), **kw)
    return result, calls


@pytest.mark.parametrize("threads", [None, 1, 2])
def test_progress_counts_every_run_of_a_cube(threads):
    setup = gggv.Setup(**CUBE)
    result, calls = _calls(setup, threads=threads)
    assert calls, "no progress reported"
    assert calls[-1] == (len(setup), len(setup)) == (len(result), len(result))
    assert all(total == len(setup) for _done, total in calls)
    assert [d for d, _t in calls] == sorted(d for d, _t in calls)
    assert len(set(calls)) == len(calls), "a progress call is made only when it moved"


def test_progress_of_an_adaptive_sweep_grows_with_its_refinement():
    setup = gggv.Setup(**ADAPTIVE)
    result, calls = _calls(setup)
    assert len(result) > len(setup), "the refinement adds runs"
    assert calls[0][1] >= len(setup)
    assert calls[-1] == (len(result), len(result))
    totals = [t for _d, t in calls]
    assert totals == sorted(totals)
    assert all(d <= t for d, t in calls)


def test_a_study_counts_on_from_sweep_to_sweep():
    pytest.importorskip("xarray")
    setup = gggv.Setup(**CUBE)
    calls = []
    gggv.study(setup, {"validation.mass_kg": [800, 900]},
               progress=lambda done, total: calls.append((done, total)))
    assert calls[-1] == (2 * len(setup), 2 * len(setup))
    assert all(t == 2 * len(setup) for _d, t in calls)


def test_a_shard_reports_the_progress_of_its_job():
    setup = gggv.Setup(**ADAPTIVE)
    calls = []
    _gggv.run_shard(setup, 1, 2, None, lambda done, total: calls.append((done, total)))
    sizes = _gggv.shard_sizes(setup, 2)
    assert calls[0][1] >= sizes[0]
    assert calls[-1][0] == calls[-1][1] > sizes[0]


class Stop(Exception):
    pass


def test_an_error_of_the_progress_callback_stops_the_sweep():
    def progress(done, total):
        if done > 0:
            raise Stop("enough")

    start = time.monotonic()
    with pytest.raises(Stop, match="enough"):
        gggv.sweep(gggv.Setup(**LONG), progress=progress)
    assert time.monotonic() - start < 5.0


def _interrupt_after(seconds):
    sent = {}

    def interrupt():
        sent["t"] = time.monotonic()
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(seconds, interrupt)
    timer.start()
    return timer, sent


@pytest.mark.skipif(not hasattr(signal, "SIGINT"), reason="needs SIGINT")
@pytest.mark.parametrize("how", ["sweep", "threads", "adaptive", "shard", "progress"])
def test_ctrl_c_cancels_the_job(how):
    long = gggv.Setup(**LONG)
    seen = []
    timer, sent = _interrupt_after(0.5)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        if how == "sweep":
            gggv.sweep(long, progress=False)
        elif how == "threads":
            gggv.sweep(long, threads=1, progress=False)
        elif how == "adaptive":
            gggv.sweep(gggv.Setup(**dict(LONG, ax="-30:20:250", ax_adaptive=0.1)), progress=False)
        elif how == "shard":
            _gggv.run_shard(long, 1, 2)
        else:
            gggv.sweep(long, progress=lambda done, total: seen.append(done))
    stopped = time.monotonic()
    timer.join()
    assert "t" in sent
    assert stopped - sent["t"] < 1.0, f"stopped {stopped - sent['t']:.2f} s after Ctrl-C"
    assert stopped - start < 5.0
    if how == "progress":
        assert seen and seen[-1] < len(long)
    # The package is usable afterwards.
    assert len(gggv.sweep(gggv.Setup(**CUBE), progress=False)) == len(gggv.Setup(**CUBE))
