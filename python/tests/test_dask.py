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
    adaptive = gggv.Setup(model="validation", v="30:50:3", gz=9.81, ax="-30:20:6", ax_adaptive=1)
    assert gggv.sweep(adaptive, client=client, progress=False) == gggv.sweep(adaptive,
                                                                             progress=False)
