"""to_xarray / to_dataframe: dims, coordinates, units; determinism."""

import json

import numpy as np
import pytest

import gggv

xr = pytest.importorskip("xarray")
pd = pytest.importorskip("pandas")


@pytest.fixture(scope="module")
def default():
    return gggv.sweep(gggv.Setup(model="validation"), progress=False)


def test_xarray_dims_coords_and_units(default):
    ds = default.to_xarray()
    assert tuple(ds.sizes) == ("gz", "mu", "v", "ax")
    assert dict(ds.sizes) == {"gz": 2, "mu": 1, "v": 3, "ax": 51}
    np.testing.assert_array_equal(ds.gz, [10.0, 12.0])
    np.testing.assert_array_equal(ds.mu, [1.0])
    np.testing.assert_array_equal(ds.v, [30.0, 40.0, 50.0])
    # -30:20:50 with 0 inserted before the first positive value, as the CLI.
    ax = np.linspace(-30, 20, 50)
    np.testing.assert_array_equal(ds.ax, np.sort(np.append(ax, 0.0)))
    assert ds.gz.attrs["units"] == "m/s^2" and ds.v.attrs["units"] == "m/s"
    assert ds.ax.attrs["units"] == "m/s^2" and ds.mu.attrs["units"] == "1"
    units = {k: ds[k].attrs.get("units") for k in ds.data_vars}
    assert units == {"ay_max": "m/s^2", "ay_body": "m/s^2", "beta": "rad",
                     "kappa": "m/s^2/rad", "status": None, "steps": "1", "simulated_s": "s"}
    assert ds.attrs["model"] == "validation"
    assert gggv.Setup.from_json(ds.attrs["setup"]) == default.setup
    # The cube's values are the flat arrays in grid order (a_x fastest).
    np.testing.assert_array_equal(ds.ay_max.values.ravel(), default.ay_max)
    point = ds.sel(gz=12.0, mu=1.0, v=40.0, ax=0.0)
    i = np.flatnonzero((default.gz == 12) & (default.v == 40) & (default.ax == 0))[0]
    assert float(point.ay_max) == default.ay_max[i] and str(point.status.values) == "understeer"


def test_two_runs_of_one_setup_are_identical(default):
    again = gggv.sweep(gggv.Setup(model="validation"), threads=1, progress=False)
    assert again == default
    assert again.to_xarray().identical(default.to_xarray())
    for key in ("setup", "model", "title"):
        assert key in default.to_xarray().attrs
    text = json.dumps({k: str(v) for k, v in default.to_xarray().attrs.items()})
    assert "wall" not in text and "cpu" not in text.lower() and "host" not in text


def test_adaptive_sweeps_are_a_long_table():
    r = gggv.sweep(gggv.Setup(model="validation", v="30:40:2", gz=9.81, ax="-30:20:6",
                              ax_adaptive=0.5), progress=False)
    ds = r.to_xarray()
    assert tuple(ds.sizes) == ("run",) and ds.sizes["run"] == len(r)
    assert r.adaptive.any() and not r.adaptive.all()
    for a in ("gz", "mu", "v", "ax"):
        assert ds[a].dims == ("run",)
    np.testing.assert_array_equal(ds.ax.values, r.ax)
    assert ds.ay_max.attrs["units"] == "m/s^2"
    assert r.shape is None


def test_dataframe_is_the_csv_as_a_table(default):
    import io

    df = default.to_dataframe()
    assert len(df) == len(default)
    csv = pd.read_csv(io.StringIO(default.to_csv()), keep_default_na=False)
    for c in csv.columns:
        if c == "status":
            assert (df[c].astype(str) == csv[c].astype(str)).all()
        else:
            a = pd.to_numeric(csv[c].replace("", np.nan)).to_numpy(float)
            np.testing.assert_array_equal(df[c].to_numpy(float), a, c)
    assert df.attrs["units"]["ay_max_mps2"] == "m/s^2"


def test_progress_reports_every_run():
    calls = []
    setup = gggv.Setup(model="validation", ax="-30:20:400")
    gggv.sweep(setup, progress=lambda done, total: calls.append((done, total)))
    assert calls and calls[-1] == (len(setup), len(setup))
    assert all(d <= t for d, t in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)


def test_study_adds_one_dim_per_key_in_order():
    base = gggv.Setup(model="validation", v="30:40:2", gz=9.81, ax="-10:10:3")
    ds = gggv.study(base, {"validation.mass_kg": [800, 900],
                           "maneuver.target_ay_rate_mps3": [1.0, 0.5, 2.0]}, progress=False)
    assert tuple(ds.sizes) == ("validation.mass_kg", "maneuver.target_ay_rate_mps3",
                               "gz", "mu", "v", "ax")
    np.testing.assert_array_equal(ds["maneuver.target_ay_rate_mps3"], [1.0, 0.5, 2.0])
    one = gggv.sweep(base.with_set({"validation.mass_kg": 900,
                                    "maneuver.target_ay_rate_mps3": 0.5}), progress=False)
    sel = ds.isel({"validation.mass_kg": 1, "maneuver.target_ay_rate_mps3": 1})
    np.testing.assert_array_equal(sel.ay_max.values.ravel(), one.ay_max)
    assert json.loads(ds.attrs["study"]) == {"validation.mass_kg": [800, 900],
                                             "maneuver.target_ay_rate_mps3": [1.0, 0.5, 2.0]}


def test_progress_true_shows_a_tqdm_bar(capsys):
    pytest.importorskip("tqdm")
    setup = gggv.Setup(model="validation")
    gggv.sweep(setup, progress=True)
    err = capsys.readouterr().err
    assert f"{len(setup)}/{len(setup)}" in err and "run" in err
    gggv.sweep(setup, progress=False)
    assert capsys.readouterr().err == ""


def test_a_studys_progress_counts_over_all_its_sweeps():
    calls = []
    base = gggv.Setup(model="validation", v="30:40:2", gz=9.81, ax="-10:10:3")
    gggv.study(base, {"validation.mass_kg": [800, 900, 1000]},
               progress=lambda done, total: calls.append((done, total)))
    assert calls[-1] == (3 * len(base), 3 * len(base))
    assert all(t == 3 * len(base) for _, t in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
