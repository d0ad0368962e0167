"""sweep, run and study: the core's sweeps from Python, locally or on a Dask cluster."""

from __future__ import annotations

import itertools
import json
import numbers
from typing import Mapping, Optional, Sequence

import numpy as np

from . import _dask, _gggv
from ._progress import ProgressArg, _Bar
from ._result import AXES, VARIABLES, Result, _require


def _check_setup(setup) -> _gggv.Setup:
    if not isinstance(setup, _gggv.Setup):
        raise ValueError(
            f"invalid setup = {setup!r}: a gggv.Setup, e.g. gggv.Setup(model=\"validation\")"
        )
    return setup


def _check_threads(threads) -> Optional[int]:
    if threads is None:
        return None
    if isinstance(threads, bool) or not isinstance(threads, numbers.Integral) or threads < 1:
        # The CLI's words for --threads.
        raise ValueError(f"invalid threads = {threads!r}: must be a whole number >= 1")
    return int(threads)


def _check_shards(shards) -> Optional[int]:
    if shards is None:
        return None
    if isinstance(shards, bool) or not isinstance(shards, numbers.Integral) or shards < 1:
        raise ValueError(f"invalid shards = {shards!r}: must be a whole number >= 1")
    return int(shards)


def sweep(setup: _gggv.Setup, threads: Optional[int] = None, progress: ProgressArg = True,
          client=None, shards: Optional[int] = None) -> Result:
    """Runs the sweep of `setup` and returns its :class:`Result`.

    Locally it runs on the core's thread pool (`threads` workers, default all cores) with
    the GIL released; `progress` shows a tqdm bar where tqdm is installed (or calls a
    callable with (done, total)); Ctrl-C cancels the runs and raises ``KeyboardInterrupt``
    within a second. With a ``dask.distributed.Client`` as `client` the sweep runs on its
    cluster, one task per grid shard (`shards`, default one per worker; as ``gggv sweep
    --shard I/N``), each multithreaded in Rust, and the core merges the parts: the result is
    the local one bit for bit.
    """
    _check_setup(setup)
    threads = _check_threads(threads)
    if client is not None:
        return _dask.sweep(client, setup, threads, progress, _check_shards(shards))
    with _Bar(progress, len(setup), f"gggv {setup.model}") as bar:
        core = _gggv.run_sweep(setup, threads, bar.callback)
    return Result(core)


def _finite_number(name: str, x) -> float:
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise ValueError(f"invalid {name} = {x!r}: expected a number")
    return float(x)


def run(setup: _gggv.Setup, v, gz=9.81, ax=0.0, mu=1.0, *, holds: bool = False):
    """One run of `setup` at speed `v` [m/s], g~ `gz` [m/s^2], a_x `ax` [m/s^2] and friction
    scale `mu` (``gggv run``), with its time series as a ``pandas.DataFrame``: the columns of
    the CLI's timeseries.csv (t_s, phase, delta_rad, v_mps, ...) and the model's signals.
    ``attrs`` hold the run's result (status, ay_max, ay_body, beta, kappa, steps, ...) and
    the core's full record as JSON (``attrs["record"]``). With ``holds=True`` the stability
    search's held-steering tests follow as rows with ``hold`` = 1, 2, ... (0: the run).
    """
    pd = _require("pandas", "xarray")
    _check_setup(setup)
    values = {k: _finite_number(k, x) for k, x in (("v", v), ("gz", gz), ("ax", ax), ("mu", mu))}
    record, series, hold_series = _gggv.run_single(
        setup, values["gz"], values["mu"], values["v"], values["ax"])

    def frame(d):
        return pd.DataFrame({c: d[c] for c in d["columns"]})

    df = frame(series)
    if holds:
        parts = [df.assign(hold=0)]
        parts += [frame(h).assign(hold=k + 1) for k, h in enumerate(hold_series)]
        df = pd.concat(parts, ignore_index=True)
        df = df[["hold"] + [c for c in df.columns if c != "hold"]]
    r = json.loads(record)
    t = r["target"]
    limit = r.get("limit") or {}
    df.attrs = {
        "model": setup.model,
        "gz": t["gz_mps2"], "mu": t["mu"], "v": t["v_mps"], "ax": t["ax_mps2"],
        "status": r["status"],
        "stop_reason": r["stop_reason"],
        "ay_max": r["ay_corr_mps2"],
        "ay_body": r["ay_body_mps2"],
        "beta": r["beta_rad"],
        "kappa": r["kappa_mps2_per_rad"],
        "steps": r["steps"],
        "simulated_s": r["simulated_s"],
        "limit_method": limit.get("method"),
        "holds": len(hold_series),
        "record": record,
        "setup": setup.to_json(),
    }
    return df


def _study_params(params: Mapping[str, Sequence]):
    if not isinstance(params, Mapping) or not params:
        raise ValueError(
            f"invalid params = {params!r}: a dict of setting keys (as set= takes them) to "
            "lists of values, e.g. {\"validation.mass_kg\": [800, 900]}")
    keys, values = [], []
    for key, vals in params.items():
        if not isinstance(key, str):
            raise ValueError(f"invalid study key = {key!r}: keys are strings, as set= takes them")
        if key in {a for a, *_ in AXES} or key == "run" or key in {n for n, *_ in VARIABLES}:
            raise ValueError(
                f"invalid study key = {key}: the name of a result dim or variable; vary a setting "
                "by its key in gggv.json's \"setup\" (grid ranges are the sweep's own dims)")
        if isinstance(vals, (str, bytes)) or not isinstance(vals, (Sequence, np.ndarray)):
            raise ValueError(f"invalid {key} = {vals!r}: a list of values to study")
        vals = list(vals.tolist() if isinstance(vals, np.ndarray) else vals)
        if not vals:
            raise ValueError(f"invalid {key} = []: a list of at least one value")
        for x in vals:
            if not isinstance(x, (numbers.Real, str)):
                raise ValueError(
                    f"invalid {key} = {vals!r}: study values are numbers, strings or booleans "
                    "(they become the coordinates of the dim)")
        if len(set(vals)) != len(vals):
            raise ValueError(f"invalid {key} = {vals!r}: each value once")
        keys.append(key)
        values.append(vals)
    return keys, values


def study(setup: _gggv.Setup, params: Mapping[str, Sequence], client=None,
          threads: Optional[int] = None, progress: ProgressArg = True):
    """The sweep of `setup` for every combination of `params` ({key: [values...]}, keys as
    ``set=`` takes them), as one ``xarray.Dataset`` with one more dim per key (named by the
    key, in the order given) before gz, mu, v, ax. Adaptive sweeps give a long table along
    ``run`` with the keys as coordinates instead. Every setup is built and checked before
    the first runs. With a ``dask.distributed.Client`` as `client`, one task per setup.
    """
    xr = _require("xarray", "xarray")
    _check_setup(setup)
    threads = _check_threads(threads)
    keys, values = _study_params(params)
    combos = list(itertools.product(*values))
    setups = [setup.with_set(dict(zip(keys, combo))) for combo in combos]
    if client is not None:
        results = _dask.sweeps(client, setups, threads, progress)
    else:
        results = []
        sizes = [len(s) for s in setups]
        with _Bar(progress, sum(sizes), f"gggv study {setup.model}") as bar:
            done = 0
            for k, s in enumerate(setups):
                bar.part(done, sum(sizes[k + 1:]))
                results.append(Result(_gggv.run_sweep(s, threads, bar.callback)))
                done += len(results[-1])
    return _combine(xr, setup, keys, values, combos, results)


def _combine(xr, setup, keys, values, combos, results):
    parts = [r.to_xarray() for r in results]
    first = parts[0]
    attrs = dict(first.attrs)
    attrs["setup"] = setup.to_json()
    attrs["study"] = json.dumps(dict(zip(keys, values)))
    key_coords = {k: ((k,), np.asarray(v), {"long_name": f"study: setting {k}"})
                  for k, v in zip(keys, values)}
    if results[0].is_adaptive:
        n = [len(p["run"]) for p in parts]
        dims = ("run",)
        coords = {}
        for name, *_ in AXES:
            coords[name] = (dims, np.concatenate([p[name].values for p in parts]),
                            first[name].attrs)
        for i, k in enumerate(keys):
            col = np.concatenate([np.full(m, combo[i]) for m, combo in zip(n, combos)])
            coords[k] = (dims, col, {"long_name": f"study: setting {k}"})
        data = {name: (dims, np.concatenate([p[name].values for p in parts]), first[name].attrs)
                for name in first.data_vars}
        return xr.Dataset(data, coords=coords, attrs=attrs)
    for p, combo in zip(parts, combos):
        for a, *_ in AXES:
            if not np.array_equal(p[a].values, first[a].values):
                changed = ", ".join(f"{k}={x!r}" for k, x in zip(keys, combo))
                raise ValueError(
                    f"invalid study = {changed}: it changes the grid's {a} values; a study "
                    "varies settings over one grid")
    shape = tuple(len(v) for v in values)
    dims = tuple(keys) + tuple(a for a, *_ in AXES)
    coords = dict(key_coords)
    for a, *_ in AXES:
        coords[a] = ((a,), first[a].values, first[a].attrs)
    data = {}
    for name in first.data_vars:
        stacked = np.stack([p[name].values for p in parts])
        data[name] = (dims, stacked.reshape(shape + stacked.shape[1:]), first[name].attrs)
    return xr.Dataset(data, coords=coords, attrs=attrs)
