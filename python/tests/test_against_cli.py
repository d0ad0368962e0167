"""The package's results against the CLI's files: the same numbers, the same bytes."""

import csv
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

import gggv

# (CLI arguments, the same setup as keywords)
SWEEPS = {
    "validation-default": (("--model", "validation"), dict(model="validation")),
    "mf52-small": (
        ("--model", "ocd-mf52", "--v", "30:40:2", "--gz", "9.81", "--ax", "-10:10:5"),
        dict(model="ocd-mf52", v="30:40:2", gz=9.81, ax=[-10, -5, 0, 5, 10]),
    ),
    "validation-mu-adaptive": (
        ("--model", "validation", "--v", "40", "--gz", "9.81", "--ax", "-30:20:6",
         "--mu", "0.8:1:2", "--ax-adaptive", "0.5"),
        dict(model="validation", v=40, gz="9.81", ax="-30:20:6", mu=[0.8, 1.0], ax_adaptive=0.5),
    ),
}


@pytest.fixture(scope="module")
def results():
    return {name: gggv.sweep(gggv.Setup(**kw), progress=False) for name, (_a, kw) in SWEEPS.items()}


def read_csv(path: Path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(field: str) -> float:
    return math.nan if field == "" else float(field)


def same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or a == b


@pytest.mark.parametrize("name", SWEEPS)
def test_result_values_equal_the_clis_csv(name, results, cli_sweep):
    rows = read_csv(cli_sweep(*SWEEPS[name][0]) / "gggv.csv")
    r = results[name]
    assert len(rows) == len(r) > 0
    columns = {
        "gz_mps2": r.gz, "v_mps": r.v, "ax_mps2": r.ax, "ay_max_mps2": r.ay_max,
        "ay_body_mps2": r.ay_body, "beta_rad": r.beta, "kappa_mps2_per_rad": r.kappa,
        "simulated_s": r.simulated_s,
    }
    if "mu" in rows[0]:
        columns["mu"] = r.mu
    else:
        assert (r.mu == 1.0).all()
    for i, row in enumerate(rows):
        for col, values in columns.items():
            assert same(number(row[col]), float(values[i])), (name, i, col, row[col], values[i])
        assert row["status"] == r.status[i]
        assert int(row["steps"]) == int(r.steps[i])
    # Not a vacuous comparison: the sweeps have limits to compare.
    assert np.isfinite(r.ay_max).sum() >= 5


@pytest.mark.parametrize("name", SWEEPS)
def test_save_writes_the_clis_bytes(name, results, cli_sweep, tmp_path):
    cli_dir = cli_sweep(*SWEEPS[name][0])
    out = tmp_path / "new" / "folder"
    written = results[name].save(out)
    assert sorted(Path(p).name for p in written) == ["gggv.csv", "gggv.json"]
    for f in ("gggv.csv", "gggv.json"):
        assert (out / f).read_bytes() == (cli_dir / f).read_bytes(), f
    assert results[name].to_csv().encode() == (cli_dir / "gggv.csv").read_bytes()


def files_below(d: Path):
    return {p.relative_to(d).as_posix(): p.read_bytes() for p in sorted(d.rglob("*"))
            if p.is_file() and p.name not in ("gggv.csv", "gggv.json")}


def test_export_writes_the_clis_bytes(cli_sweep, tmp_path):
    formats = "tumrt,ggv-csv,mlts,reference"
    cli_dir = cli_sweep("--model", "validation", "--v", "30:60:4", "--export", formats)
    result = gggv.sweep(gggv.Setup(model="validation", v="30:60:4"), progress=False)
    paths = result.export(tmp_path / "exports", formats.split(","))
    ours, theirs = files_below(tmp_path / "exports"), files_below(cli_dir)
    assert len(ours) == len(paths) == 16 + 2 + 1 + 4  # tumrt, ggv-csv, mlts, reference
    assert ours == theirs
    assert result.export_files("mlts") == {"mlts.csv": theirs["mlts.csv"]}


def test_export_refuses_what_the_cli_refuses(results, cli, tmp_path):
    cli_run = subprocess.run([str(cli), "sweep", "--model", "validation", "--export", "mlts",
                              "--out", str(tmp_path / "cli")], capture_output=True, text=True)
    assert cli_run.returncode == 2
    with pytest.raises(ValueError) as e:
        results["validation-default"].export(tmp_path / "py", ["mlts"])
    assert cli_run.stderr.strip() == f"error: {e.value}"
    assert "the mlts export needs at least 4 speeds" in str(e.value)
    assert not (tmp_path / "py").exists()


def test_a_setup_is_the_clis_setup(cli_sweep):
    import json

    for name, (args, kw) in SWEEPS.items():
        cli_json = json.loads((cli_sweep(*args) / "gggv.json").read_text())
        assert json.loads(gggv.Setup(**kw).to_json()) == cli_json["setup"], name
        assert gggv.Setup.load(cli_sweep(*args) / "gggv.json") == gggv.Setup(**kw)


def test_a_model_file_is_read_as_the_cli_reads_it(cli_sweep):
    import json

    from conftest import REPO

    car = REPO / "crate/data/ocd/OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__MF52__RIDE_HEIGHT.json"
    args = ("--model", str(car), "--v", "40", "--gz", "9.81", "--ax", "0",
            "--set", "vehicle_dynamics_double_track.mass_vehicle_kg=850")
    cli_dir = cli_sweep(*args)
    setup = gggv.Setup(model=car, v=40, gz=9.81, ax=0,
                       set={"vehicle_dynamics_double_track.mass_vehicle_kg": 850})
    assert setup.model == "ocd-file"
    assert json.loads(setup.to_json()) == json.loads((cli_dir / "gggv.json").read_text())["setup"]
    result = gggv.sweep(setup, progress=False)
    result_dir = cli_dir.parent / (cli_dir.name + "-py")
    result.save(result_dir)
    assert (result_dir / "gggv.csv").read_bytes() == (cli_dir / "gggv.csv").read_bytes()


def test_a_result_reads_back_from_the_clis_json(results, cli_sweep):
    cli_dir = cli_sweep(*SWEEPS["mf52-small"][0])
    assert gggv.Result.load(cli_dir / "gggv.json") == results["mf52-small"]


def test_run_has_the_clis_time_series(cli, tmp_path):
    pd = pytest.importorskip("pandas")
    setup = gggv.Setup(model="validation")
    out = subprocess.run([str(cli), "run", "--model", "validation", "--v", "40", "--gz", "11",
                          "--ax", "-3", "--out", str(tmp_path)], check=True, capture_output=True,
                         text=True).stdout
    theirs = pd.read_csv(tmp_path / "timeseries.csv", keep_default_na=False)
    ours = gggv.run(setup, v=40, gz=11, ax=-3)
    assert list(ours.columns) == list(theirs.columns)
    assert len(ours) == len(theirs) > 100
    for c in ours.columns:
        if c == "phase":
            assert (ours[c].astype(str) == theirs[c].astype(str)).all()
        else:
            np.testing.assert_array_equal(ours[c].to_numpy(float), theirs[c].to_numpy(float), c)
    assert ours.attrs["status"] == "understeer"
    # The CLI prints the limit in Rust's shortest round-trip form.
    line = next(ln for ln in out.splitlines() if "ay_max" in ln)
    assert float(line.split("=")[1].split()[0]) == ours.attrs["ay_max"]


def test_the_column_tables_are_the_clis_headers(cli, cli_sweep, tmp_path):
    from gggv import _gggv
    from gggv._result import AXES, VARIABLES

    out = cli_sweep(*SWEEPS["validation-mu-adaptive"][0])
    header = (out / "gggv.csv").read_text().splitlines()[0].split(",")
    assert header == [c for _n, c, _u, _l in AXES + VARIABLES]
    subprocess.run([str(cli), "run", "--model", "ocd-mf52", "--v", "40", "--out", str(tmp_path)],
                   check=True, capture_output=True)
    header = (tmp_path / "timeseries.csv").read_text().splitlines()[0].split(",")
    names = [n for n, _u, _l in _gggv.sample_columns()]
    assert header[:len(names)] == names and len(header) > len(names)
    assert all(long for _n, _u, long in _gggv.sample_columns())
    assert {n for n, *_ in _gggv.run_columns()} == set(gggv.sweep(
        gggv.Setup(model="validation", v=40, gz=9.81, ax=0), progress=False).core.columns())


def test_shard_parts_are_the_clis_and_merge_with_it(cli, cli_sweep, tmp_path):
    setup = gggv.Setup(model="validation")
    parts = [gggv._gggv.run_shard(setup, i, 3) for i in (1, 2, 3)]
    cli_part = cli_sweep("--model", "validation", "--shard", "2/3") / "gggv-part-2-of-3.json"
    assert parts[1].encode() == cli_part.read_bytes()
    # The CLI's merge of the package's parts is the unsharded sweep.
    for i, text in enumerate(parts, 1):
        (tmp_path / f"gggv-part-{i}-of-3.json").write_text(text)
    subprocess.run([str(cli), "merge", str(tmp_path), "--out", str(tmp_path / "merged")],
                   check=True, capture_output=True)
    whole = cli_sweep("--model", "validation")
    for f in ("gggv.csv", "gggv.json"):
        assert (tmp_path / "merged" / f).read_bytes() == (whole / f).read_bytes()
