"""Overhead of the Python package, measured in one run (issue 10's targets).

1. CPU of ``gggv.sweep`` on the default validation grid against the CLI's
   (``gggv sweep --model validation``, its printed in-process CPU of the sweep), alternating
   the two, median of each (target: ratio <= 1.05). The same for a 10x larger a_x grid,
   where the fixed costs matter less.
2. Wall time of a study of 8 small setups (8 masses; validation and MF52) on a Dask LocalCluster
   (n_workers=2, threads_per_worker=1) against the same study run locally, cluster start-up
   excluded (target: ratio <= 2).

    .venv/bin/python python/bench/overhead.py [--cli target/release/gggv] [--repeat 15]
"""

import argparse
import os
import re
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import gggv

REPO = Path(__file__).resolve().parents[2]


def cli_cpu(cli: Path, args, out: str) -> float:
    text = subprocess.run([str(cli), "sweep", *args, "--out", out], check=True,
                          capture_output=True, text=True).stdout
    return float(re.search(r"CPU ([0-9.]+) s", text).group(1))


def py_cpu(setup) -> float:
    t0 = time.process_time()
    gggv.sweep(setup, progress=False)
    return time.process_time() - t0


def cpu_ratio(cli: Path, args, setup, repeat: int):
    with tempfile.TemporaryDirectory() as out:
        py_cpu(setup)  # the thread pool starts once per process
        cli_s, py_s = [], []
        for _ in range(repeat):
            cli_s.append(cli_cpu(cli, args, out))
            py_s.append(py_cpu(setup))
    c, p = statistics.median(cli_s), statistics.median(py_s)
    return c, p, p / c


def dask_ratio(base, key, n_setups: int = 8):
    import distributed

    masses = {key: [760 + 20 * i for i in range(n_setups)]}
    t0 = time.perf_counter()
    local = gggv.study(base, masses, progress=False)
    local_s = time.perf_counter() - t0
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        client.run(lambda: __import__("gggv") and None)  # start-up: workers import gggv
        t0 = time.perf_counter()
        remote = gggv.study(base, masses, client=client, progress=False)
        dask_s = time.perf_counter() - t0
    assert remote.identical(local)
    return local_s, dask_s, dask_s / local_s


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    ap.add_argument("--cli", type=Path, default=target / "release" / "gggv")
    ap.add_argument("--repeat", type=int, default=15)
    a = ap.parse_args()
    print(f"cores: {os.cpu_count()}, gggv {gggv.__version__}")
    for name, args, setup in [
        ("default validation grid (306 runs)", ["--model", "validation"],
         gggv.Setup(model="validation")),
        ("validation, a_x -30:20:500 (3,006 runs)", ["--model", "validation", "--ax", "-30:20:500"],
         gggv.Setup(model="validation", ax="-30:20:500")),
    ]:
        c, p, r = cpu_ratio(a.cli, args, setup, a.repeat)
        print(f"sweep CPU, {name}: CLI {c:.4f} s, gggv.sweep {p:.4f} s, ratio {r:.3f} "
              f"(median of {a.repeat}, alternating)")
    for name, base, key in [
        ("8 validation setups (default grid, 306 runs each)", gggv.Setup(model="validation"),
         "validation.mass_kg"),
        ("8 MF52 setups (v 30:50:3, a_x -10:10:5: 15 runs each)",
         gggv.Setup(model="ocd-mf52", v="30:50:3", gz=9.81, ax="-10:10:5"),
         "vehicle_dynamics_double_track.mass_vehicle_kg"),
    ]:
        lo, da, r = dask_ratio(base, key)
        print(f"study of {name}, masses 760..900 kg: local {lo:.3f} s, Dask "
              f"LocalCluster(2 workers x 1 thread) {da:.3f} s, ratio {r:.2f} "
              "(start-up excluded)")


if __name__ == "__main__":
    main()
