"""Ctrl-C during a long sweep stops it within about a second and raises KeyboardInterrupt."""

import os
import signal
import threading
import time

import pytest

import gggv


@pytest.mark.skipif(not hasattr(signal, "SIGINT"), reason="needs SIGINT")
def test_ctrl_c_cancels_a_long_sweep():
    # ~40,000 validation runs: tens of seconds on two cores.
    long = gggv.Setup(model="validation", v="30:50:20", gz="9:12:4", ax="-30:20:500")
    sent = {}

    def interrupt():
        sent["t"] = time.monotonic()
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.5, interrupt)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        gggv.sweep(long, progress=False)
    stopped = time.monotonic()
    timer.join()
    assert "t" in sent
    assert stopped - sent["t"] < 1.0, f"stopped {stopped - sent['t']:.2f} s after Ctrl-C"
    assert stopped - start < 5.0
    # The package is usable afterwards.
    small = gggv.sweep(gggv.Setup(model="validation", v=40, gz=9.81, ax=0), progress=False)
    assert small.status[0] == "understeer"
