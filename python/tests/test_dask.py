"""Studies and sweeps on a Dask LocalCluster equal the local ones, bit for bit."""

import pytest

import gggv

distributed = pytest.importorskip("distributed")
pytest.importorskip("xarray")


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        with distributed.Client(cluster) as c:
            yield c


MASSES = {"vehicle_dynamics_double_track.mass_vehicle_kg": [800, 900]}


def test_a_study_over_two_masses_on_dask_equals_the_local_study(client):
    base = gggv.Setup(model="ocd-mf52", v="30:40:2", gz=9.81, ax="-10:10:3")
    local = gggv.study(base, MASSES, progress=False)
    remote = gggv.study(base, MASSES, client=client, progress=False)
    assert remote.identical(local)
    assert tuple(local.sizes) == ("vehicle_dynamics_double_track.mass_vehicle_kg",
                                  "gz", "mu", "v", "ax")
    # The two masses give different envelopes (the comparison is not vacuous).
    heavy, light = (local.ay_max.sel({"vehicle_dynamics_double_track.mass_vehicle_kg": m})
                    for m in (900, 800))
    assert (heavy != light).any()


def test_validation_study_and_a_sweep_on_dask(client):
    base = gggv.Setup(model="validation")
    masses = {"validation.mass_kg": [800, 900]}
    assert gggv.study(base, masses, client=client, progress=False).identical(
        gggv.study(base, masses, progress=False))
    r = gggv.sweep(base, client=client, progress=False)
    assert r == gggv.sweep(base, progress=False)
    assert r.to_xarray().identical(gggv.sweep(base, progress=False).to_xarray())


@pytest.mark.parametrize("shards", [1, 2, 3, 7])
def test_a_sweep_in_shards_on_dask_is_the_local_sweep(client, shards, tmp_path):
    base = gggv.Setup(model="validation")
    local = gggv.sweep(base, progress=False)
    sharded = gggv.sweep(base, client=client, shards=shards, progress=False)
    assert sharded == local
    sharded.save(tmp_path / "dask")
    local.save(tmp_path / "local")
    for f in ("gggv.csv", "gggv.json"):
        assert (tmp_path / "dask" / f).read_bytes() == (tmp_path / "local" / f).read_bytes()


@pytest.mark.parametrize("shards", [1, 2, 3])
def test_an_adaptive_sweep_in_shards_is_the_local_sweep(client, shards):
    adaptive = gggv.Setup(model="validation", v="30:50:3", gz=9.81, ax="-30:20:6", ax_adaptive=1)
    assert gggv.sweep(adaptive, client=client, shards=shards, progress=False) == gggv.sweep(
        adaptive, progress=False)


def test_shards_are_refused_as_the_cli_refuses_them(client):
    adaptive = gggv.Setup(model="validation", v="30:50:3", gz=9.81, ax="-30:20:6", ax_adaptive=1)
    with pytest.raises(ValueError, match="shard"):
        gggv.sweep(adaptive, client=client, shards=4, progress=False)  # 3 slices
    with pytest.raises(ValueError, match=r"^invalid shards = 0: must be a whole number >= 1"):
        gggv.sweep(adaptive, client=client, shards=0, progress=False)
    s = gggv.Setup(model="validation", v=40, gz=9.81, ax="-10:10:3")
    parts = [gggv._gggv.run_shard(s, i, 3) for i in (1, 2, 3)]
    assert gggv._gggv.merge_shards(parts) == gggv.sweep(s, progress=False).core
    with pytest.raises(ValueError, match="missing"):
        gggv._gggv.merge_shards(parts[:2])
    with pytest.raises(ValueError, match="2/3"):
        gggv._gggv.merge_shards(parts + parts[1:2])


ADAPTIVE5 = dict(model="validation", v="30:50:5", gz=9.81, ax="-30:20:6", ax_adaptive=1)


def test_shard_sizes_of_an_adaptive_sweep_are_the_cores():
    import json

    from gggv import _dask

    adaptive = gggv.Setup(**ADAPTIVE5)
    assert gggv._gggv.shard_counts(adaptive) == (1, 5)
    for count in (1, 2, 3, 5):
        sizes = _dask.shard_sizes(adaptive, count)
        assert sum(sizes) == len(adaptive)
        # The coarse runs of each shard's part, as the core ran it.
        coarse = [
            sum(not r["adaptive"] for r in json.loads(gggv._gggv.run_shard(adaptive, i, count))["runs"])
            for i in range(1, count + 1)
        ]
        assert sizes == coarse, count
    with pytest.raises(ValueError, match="at most 5 shards"):
        _dask.shard_sizes(adaptive, 6)
    cube = gggv.Setup(model="validation", v="30:50:3", gz=9.81, ax="-30:20:6")
    assert gggv._gggv.shard_counts(cube) == (1, len(cube))
    assert _dask.shard_sizes(cube, 4) == [
        len(json.loads(gggv._gggv.run_shard(cube, i, 4))["runs"]) for i in range(1, 5)]


def test_progress_on_dask_counts_every_run_of_an_adaptive_sweep(client):
    adaptive = gggv.Setup(**ADAPTIVE5)
    calls = []
    r = gggv.sweep(adaptive, client=client, shards=3,
                   progress=lambda done, total: calls.append((done, total)))
    assert r == gggv.sweep(adaptive, progress=False)
    assert len(calls) == 3, "one call per finished shard"
    assert calls[-1] == (len(r), len(r)) and len(r) > len(adaptive)
    assert all(d <= t for d, t in calls)
    calls.clear()
    gggv.study(adaptive, {"validation.mass_kg": [800, 900]}, client=client,
               progress=lambda done, total: calls.append((done, total)))
    assert len(calls) == 2 and calls[-1][0] == calls[-1][1] > 2 * len(adaptive)
