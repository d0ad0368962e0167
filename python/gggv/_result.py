"""The result of a sweep: numpy arrays, xarray / pandas views and the core's files."""

from __future__ import annotations

import os
from typing import Iterable, List, Sequence, Union

import numpy as np

from . import _gggv

# The core's run columns that Python holds, from its one column table (the Rust core's
# `export::columns`): (name, gggv.csv column or None, units, long name, grid axis?).
_RUN_COLUMNS = tuple(_gggv.run_columns())

# Result variables: (name, gggv.csv column, units, long name): gggv.csv's columns besides
# the grid axes.
VARIABLES = tuple((n, csv, u, long) for n, csv, u, long, axis in _RUN_COLUMNS if csv and not axis)

# Grid axes: (name, gggv.csv column, units, long name), in grid order (g~ slowest).
AXES = tuple((n, csv, u, long) for n, csv, u, long, axis in _RUN_COLUMNS if axis)

# Every column's long name by its name.
_LONG_NAMES = {n: long for n, _csv, _u, long, _axis in _RUN_COLUMNS}


def _require(module: str, extra: str):
    try:
        return __import__(module)
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            f"{module} is needed for this; install it with `pip install ./python[{extra}]` "
            f"(or `pip install {module}`)"
        ) from e


def _formats(formats: Union[str, Iterable[str]]) -> List[str]:
    if isinstance(formats, str):
        formats = formats.split(",")
    names = [str(f).strip() for f in formats]
    if not names:
        raise ValueError(
            "invalid formats = []: name at least one of " + ", ".join(_gggv.export_formats())
        )
    return names


def _frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


class Result:
    """A finished sweep.

    Arrays hold one value per run, in the order of gggv.csv's rows (grid order: g~ slowest,
    then mu, v, a_x fastest; an adaptive sweep slice after slice, each sorted by a_x);
    missing values are NaN: ``gz``, ``mu``, ``v``, ``ax`` (the run's target), ``ay_max``
    (gggv.csv's ``ay_max_mps2``, the core's a_y,corr), ``ay_body``, ``beta``, ``kappa``,
    ``status`` (strings), ``steps``, ``simulated_s``, ``adaptive`` (probe of the refinement).
    """

    def __init__(self, core: _gggv.SweepResult):
        if not isinstance(core, _gggv.SweepResult):
            raise TypeError("Result wraps a gggv.SweepResult (use gggv.sweep(setup))")
        self._core = core
        c = core.columns()
        self.gz = _frozen(c["gz"])
        self.mu = _frozen(c["mu"])
        self.v = _frozen(c["v"])
        self.ax = _frozen(c["ax"])
        self.ay_max = _frozen(c["ay_max"])
        self.ay_body = _frozen(c["ay_body"])
        self.beta = _frozen(c["beta"])
        self.kappa = _frozen(c["kappa"])
        self.status = _frozen(np.array(c["status"], dtype=str))
        self.stop_reason = _frozen(np.array(c["stop_reason"], dtype=str))
        self.steps = _frozen(c["steps"])
        self.simulated_s = _frozen(c["simulated_s"])
        self.adaptive = _frozen(c["adaptive"])

    # -- what was run ---------------------------------------------------------------------

    @property
    def core(self) -> _gggv.SweepResult:
        """The core's result (its ``to_json``, ``to_csv``, ``run_json(i)``, ...)."""
        return self._core

    @property
    def setup(self) -> _gggv.Setup:
        """The setup that was run."""
        return self._core.setup

    @property
    def grid(self) -> dict:
        """The grid's axis values (gz, mu, v, ax; for an adaptive sweep ax is the coarse start)."""
        return self._core.grid

    @property
    def is_adaptive(self) -> bool:
        """Whether a_x was refined adaptively (then ``to_xarray`` is a long table)."""
        return self._core.adaptive

    @property
    def shape(self):
        """(n_gz, n_mu, n_v, n_ax) of the cube; None for an adaptive sweep."""
        if self.is_adaptive:
            return None
        g = self.grid
        return tuple(len(g[a]) for a, *_ in AXES)

    def __len__(self) -> int:
        return len(self._core)

    def __eq__(self, other) -> bool:
        return isinstance(other, Result) and self._core == other._core

    __hash__ = None

    def __repr__(self) -> str:
        counts = {str(s): int((self.status == s).sum()) for s in np.unique(self.status)}
        return f"gggv.Result({len(self)} runs of {self.setup!r}: {counts})"

    def __reduce__(self):
        return (Result.from_json, (self.to_json(),))

    # -- files: the core's writers --------------------------------------------------------

    def to_csv(self) -> str:
        """gggv.csv's text."""
        return self._core.to_csv()

    def to_json(self) -> str:
        """gggv.json's text (``Setup.load`` and ``gggv sweep --config`` read it)."""
        return self._core.to_json()

    @classmethod
    def from_json(cls, text: str) -> "Result":
        """The result of a gggv.json's text."""
        return cls(_gggv.SweepResult.from_json(text))

    @classmethod
    def load(cls, path: Union[str, os.PathLike]) -> "Result":
        """Reads a gggv.json (of the CLI, the page or ``save``)."""
        with open(path, encoding="utf-8") as f:
            return cls(_gggv.SweepResult.from_json(f.read(), os.fspath(path)))

    def save(self, dir: Union[str, os.PathLike]) -> List[str]:
        """Writes DIR/gggv.csv and DIR/gggv.json, byte-identical to ``gggv sweep --out DIR``
        (DIR created if missing); returns the paths."""
        return [os.fspath(p) for p in self._core.save(os.fspath(dir))]

    def export(self, dir: Union[str, os.PathLike], formats: Union[str, Sequence[str]]) -> List[str]:
        """Writes planner formats below DIR, the bytes of ``gggv sweep --export FORMATS``:
        any of tumrt, ggv-csv, mlts, reference (a list or a comma-separated string)."""
        return [os.fspath(p) for p in self._core.write_exports(_formats(formats), os.fspath(dir))]

    def export_files(self, formats: Union[str, Sequence[str]]) -> dict:
        """The files of ``export`` in memory: {relative path: bytes}."""
        return dict(self._core.export_files(_formats(formats)))

    # -- labelled views -------------------------------------------------------------------

    def _attrs(self) -> dict:
        s = self.setup
        return {
            "title": "g-g-g-v diagram",
            "model": s.model,
            "setup": s.to_json(),
            "adaptive": int(self.is_adaptive),
            "ay_max": "gggv.csv's ay_max_mps2 (a_y,corr); NaN where the run found no limit",
        }

    def to_xarray(self):
        """The result as an ``xarray.Dataset``.

        A cube has dims (gz, mu, v, ax) with the grid's values as coordinates. An adaptive
        sweep, whose a_x differ per (gz, mu, v) slice, is a ragged long table instead: one
        dim ``run`` (gggv.csv's rows), gz, mu, v, ax as coordinates along it, and the variable
        ``adaptive`` (probe or coarse point). Units and long names are in each variable's
        ``attrs``; the Dataset's attrs carry the model and the setup's JSON, never timings or
        host names, so two runs of one setup are ``Dataset.identical``.
        """
        xr = _require("xarray", "xarray")
        if self.is_adaptive:
            dims = ("run",)
            coords = {
                name: (dims, getattr(self, name), {"units": units, "long_name": long})
                for name, _csv, units, long in AXES
            }
            shape = (len(self),)
        else:
            dims = tuple(a for a, *_ in AXES)
            g = self.grid
            coords = {
                name: ((name,), g[name], {"units": units, "long_name": long})
                for name, _csv, units, long in AXES
            }
            shape = self.shape
        data = {}
        for name, _csv, units, long in VARIABLES:
            attrs = {"long_name": long}
            if units:
                attrs["units"] = units
            data[name] = (dims, getattr(self, name).reshape(shape), attrs)
        if self.is_adaptive:
            data["adaptive"] = (dims, self.adaptive, {"long_name": _LONG_NAMES["adaptive"]})
        return xr.Dataset(data, coords=coords, attrs=self._attrs())

    def to_dataframe(self):
        """The result as a long ``pandas.DataFrame``: one row per run in gggv.csv's order,
        columns named as gggv.csv's (always with mu), then ``adaptive``; units and the setup
        in ``attrs``."""
        pd = _require("pandas", "xarray")
        columns = {}
        for name, csv, _units, _long in AXES + VARIABLES:
            columns[csv] = getattr(self, name)
        columns["adaptive"] = self.adaptive
        df = pd.DataFrame(columns)
        df.attrs = dict(self._attrs(), units={csv: u for _n, csv, u, _l in AXES + VARIABLES if u})
        return df
