"""Sweeps on a Dask cluster (dask.distributed): tasks take a setup's JSON and give back the
core's JSON of the result with its number of runs, so workers need only the installed gggv
package. How a sweep is sharded, and how many runs each shard starts with, is the core's
(``gggv sweep --shard I/N`` deals them so)."""

from __future__ import annotations

import hashlib
from typing import Dict, List, Optional, Tuple

from . import _gggv
from ._progress import _Bar
from ._result import Result


def sweep_task(setup_json: str, threads: Optional[int]) -> Tuple[str, int]:
    """One whole sweep on a worker: gggv.json's text of the result of `setup_json`, and its
    number of runs."""
    setup = _gggv.Setup.from_json(setup_json)
    result = _gggv.run_sweep(setup, threads, None)
    return result.to_json(), len(result)


def shard_task(setup_json: str, index: int, count: int,
               threads: Optional[int]) -> Tuple[str, int]:
    """Shard `index` of `count` of a sweep on a worker (``gggv sweep --shard I/N``): the
    core's JSON of its part result, and its number of runs (an adaptive refinement's too:
    the job's last progress)."""
    setup = _gggv.Setup.from_json(setup_json)
    runs = [0]

    def seen(done: int, total: int):
        runs[0] = total

    text = _gggv.run_shard(setup, index, count, threads, seen)
    return text, runs[0]


def _key(kind: str, payload: str, i: int) -> str:
    digest = hashlib.sha256(payload.encode()).hexdigest()[:16]
    return f"gggv-{kind}-{i}-{digest}"


def _gather(client, futures, progress, runs_of: Dict[str, int]) -> List[str]:
    """The futures' texts in order, with a progress bar over their runs: `runs_of` holds, by
    key, the runs each task starts with; a finished task counts the runs it ran (an adaptive
    refinement adds to them, as the local bar's total grows). Ctrl-C cancels the tasks on
    the cluster."""
    try:
        from distributed import as_completed
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("dask.distributed is needed for client=; "
                          "install it with `pip install ./python[dask]`") from e
    total = sum(runs_of.values())
    try:
        with _Bar(progress, total, "gggv on dask") as bar:
            if bar.callback is None:
                return [text for text, _runs in client.gather(futures)]
            texts = {}
            done = 0
            for f, (text, runs) in as_completed(futures, with_results=True):
                texts[f.key] = text
                done += runs
                total += runs - runs_of[f.key]
                bar.update(done, total)
            return [texts[f.key] for f in futures]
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
    # The grid's runs (for an adaptive sweep the coarse start).
    runs_of = {f.key: len(s) for f, s in zip(futures, setups)}
    texts = _gather(client, futures, progress, runs_of)
    return [Result(_gggv.SweepResult.from_json(t, "a Dask task's result")) for t in texts]


def shard_count(client, setup: _gggv.Setup, shards: Optional[int]) -> int:
    """How many shards: `shards`, or one per worker of the cluster within the counts the
    core allows for the grid (at most one per run of a cube, one per (g~, mu, v) slice of an
    adaptive sweep)."""
    if shards is not None:
        return shards
    least, most = _gggv.shard_counts(setup)
    workers = len(client.scheduler_info().get("workers", {})) or 1
    return max(least, min(workers, most))


def shard_sizes(setup: _gggv.Setup, count: int) -> List[int]:
    """The runs each of `count` shards starts with, shard 1 first, as the core deals them;
    a count the grid does not allow is refused in the words of ``--shard``."""
    return _gggv.shard_sizes(setup, count)


def sweep(client, setup: _gggv.Setup, threads, progress, shards=None) -> Result:
    """One sweep on the cluster, one task per grid shard; the shards' parts are merged by
    the core into the exact unsharded result."""
    count = shard_count(client, setup, shards)
    sizes = shard_sizes(setup, count)
    payload = setup.to_json()
    futures = [
        client.submit(shard_task, payload, i, count, threads,
                      key=_key(f"shard-of-{count}", payload, i), pure=False)
        for i in range(1, count + 1)
    ]
    runs_of = {f.key: n for f, n in zip(futures, sizes)}
    parts = _gather(client, futures, progress, runs_of)
    return Result(_gggv.merge_shards(parts))
