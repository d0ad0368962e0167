"""g-g-g-v diagrams by quasi-steady-state black-box simulation, on gggv's Rust core.

>>> import gggv
>>> setup = gggv.Setup(model="validation")        # the CLI's default sweep
>>> result = gggv.sweep(setup)                    # all cores, GIL released, Ctrl-C cancels
>>> result.ay_max                                 # one value per run, gggv.csv's row order
>>> ds = result.to_xarray()                       # dims gz, mu, v, ax; units in attrs
>>> result.save("out")                            # gggv.csv, gggv.json: the CLI's bytes

Everything is computed by the core: setups are built and checked by it (invalid input
raises ``ValueError`` with the CLI's message, naming the key and what is allowed), sweeps
run on its thread pool and files are its writers' bytes. xarray, pandas, tqdm and
dask.distributed are optional (``pip install ./python[xarray]``, ``[dask]``).
"""

from ._gggv import Setup, SweepResult, __version__
from ._gggv import export_formats as _export_formats
from ._gggv import models as _models
from ._result import Result
from ._api import run, study, sweep

#: The listed models, name -> title (what ``Setup(model=...)`` takes besides a file path).
MODELS = dict(_models())
#: The names ``Result.export`` takes.
EXPORT_FORMATS = tuple(_export_formats())

__all__ = [
    "EXPORT_FORMATS",
    "MODELS",
    "Result",
    "Setup",
    "SweepResult",
    "run",
    "study",
    "sweep",
    "__version__",
]
