"""The progress bar of sweeps and studies, local and on Dask: (done, total) calls shown by
tqdm where it is installed, passed to a callable of the caller's, or dropped."""

from __future__ import annotations

from typing import Callable, Union

#: What ``progress=`` takes: True (a tqdm bar where tqdm is installed), False or None
#: (nothing), or a callable of (done, total).
ProgressArg = Union[bool, None, Callable[[int, int], None]]


class _Bar:
    """Progress as (done, total) calls: tqdm where installed (tqdm.auto: notebooks too),
    a callable of the caller's, or nothing. A study's sweeps count on from each other."""

    def __init__(self, progress: ProgressArg, total: int, desc: str):
        self._bar = None
        self._call = None
        self._offset = 0  # runs of the sweeps before this one
        self._rest = 0  # coarse runs of the sweeps after this one
        if callable(progress):
            self._call = progress
        elif progress:
            try:
                from tqdm.auto import tqdm
            except ImportError:
                tqdm = None
            if tqdm is not None:
                self._bar = tqdm(total=total, desc=desc, unit="run", leave=False)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self._bar is not None:
            self._bar.close()
        return False

    def part(self, offset: int, rest: int):
        """The next sweep of a study starts after `offset` runs; `rest` coarse runs follow."""
        self._offset, self._rest = offset, rest

    def update(self, done: int, total: int):
        # The core's total grows with an adaptive refinement's rounds.
        done += self._offset
        total += self._offset + self._rest
        if self._call is not None:
            self._call(done, total)
        if self._bar is not None:
            self._bar.total = total
            self._bar.n = done
            self._bar.refresh()

    @property
    def callback(self):
        return self.update if (self._bar is not None or self._call is not None) else None
