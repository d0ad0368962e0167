"""Sweeps on a Dask cluster (dask.distributed): tasks take a setup's JSON and give back the
core's JSON of the result, so workers need only the installed gggv package."""

from __future__ import annotations

import hashlib
from typing import List, Optional

from . import _gggv
from ._result import Result


def sweep_task(setup_json: str, threads: Optional[int]) -> str:
    """One whole sweep on a worker: gggv.json's text of the result of `setup_json`."""
    setup = _gggv.Setup.from_json(setup_json)
    return _gggv.run_sweep(setup, threads, None).to_json()


def shard_task(setup_json: str, index: int, count: int, threads: Optional[int]) -> str:
    """Shard `index` of `count` of a sweep on a worker (`gggv sweep --shard I/N`): the core's
    JSON of its part result."""
    setup = _gggv.Setup.from_json(setup_json)
    return _gggv.run_shard(setup, index, count, threads)


def _key(kind: str, payload: str, i: int) -> str:
    digest = hashlib.sha256(payload.encode()).hexdigest()[:16]
    return f"gggv-{kind}-{i}-{digest}"


def _gather(client, futures, progress, total_runs: int, runs_of):
    """The futures' results in order, with a progress bar over their runs; Ctrl-C cancels
    them on the cluster."""
    from ._api import _Bar

    try:
        from distributed import as_completed
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("dask.distributed is needed for client=; "
                          "install it with `pip install ./python[dask]`") from e
    try:
        with _Bar(progress, total_runs, "gggv on dask") as bar:
            if bar.callback is not None:
                done = 0
                for f in as_completed(futures):
                    done += runs_of[f.key]
                    bar.update(done, total_runs)
            return client.gather(futures)
    except KeyboardInterrupt:
        client.cancel(futures)
        raise


def sweeps(client, setups: List[_gggv.Setup], threads, progress) -> List[Result]:
    """One task per setup; the results in the setups' order."""
    payloads = [s.to_json() for s in setups]
    futures = [
        client.submit(sweep_task, p, threads, key=_key("sweep", p, i), pure=False)
        for i, p in enumerate(payloads)
    ]
    runs_of = {f.key: len(s) for f, s in zip(futures, setups)}
    texts = _gather(client, futures, progress, sum(runs_of.values()), runs_of)
    return [Result(_gggv.SweepResult.from_json(t, "a Dask task's result")) for t in texts]


def shard_count(client, setup: _gggv.Setup, shards: Optional[int]) -> int:
    """How many shards: `shards`, or one per worker of the cluster; never more than the grid
    has runs (a cube) or (g~, mu, v) slices (an adaptive sweep, sharded by whole slices)."""
    limit = setup.slices if setup.adaptive else len(setup)
    if shards is None:
        workers = len(client.scheduler_info().get("workers", {})) or 1
        return max(1, min(workers, limit))
    return shards


def sweep(client, setup: _gggv.Setup, threads, progress, shards=None) -> Result:
    """One sweep on the cluster, one task per grid shard; the shards' parts are merged by
    the core into the exact unsharded result."""
    count = shard_count(client, setup, shards)
    payload = setup.to_json()
    futures = [
        client.submit(shard_task, payload, i, count, threads, key=_key(f"shard-of-{count}", payload, i),
                      pure=False)
        for i in range(1, count + 1)
    ]
    n = len(setup)
    runs_of = {f.key: n * (i + 1) // count - n * i // count for i, f in enumerate(futures)}
    parts = _gather(client, futures, progress, len(setup), runs_of)
    return Result(_gggv.merge_shards(parts))
