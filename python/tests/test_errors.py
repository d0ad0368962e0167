"""Invalid input raises ValueError naming the key and what is allowed (the core's words)."""

import pytest

import gggv

BAD_SETUPS = [
    (dict(model="nope"), "invalid model = nope: allowed: validation, ocd-mf52"),
    (dict(v="50:30:3"), "invalid v = 50:30:3: min must not be greater than max"),
    (dict(v="30:50"), "invalid v = 30:50: expected min:max:count"),
    (dict(gz="a:b:2"), "invalid gz = a:b:2: 'a' is not a number"),
    (dict(ax=[-1, 0.5, 1]), "invalid ax = [-1, 0.5, 1]: a list must be evenly spaced"),
    (dict(mu=0), "invalid grid.mu = 0:0:1: friction scales μ must be > 0"),
    (dict(v=1), "invalid grid.v = 1:1:1: speeds must be > 1 m/s"),
    (dict(v=True), "invalid v = True: a number"),
    (dict(dt=-1), "invalid maneuver.dt_s = -1: must be a finite number in"),
    (dict(dt="fast"), "invalid dt = 'fast': expected a number"),
    (dict(ax_adaptive=-0.5), "invalid grid.ax_adaptive_tol_mps2 = -0.5"),
    (dict(speed=40), "invalid keyword = speed: allowed: model, v, gz, ax, mu, dt"),
    (dict(set={"validation.mass": 900}), "invalid --set = validation.mass=900: there is no setting 'validation.mass'"),
    (dict(set={"validation.mass_kg": -5}), "invalid validation.mass_kg = -5"),
    (dict(set={"grid.insert_zero_ax": 1}), "'grid.insert_zero_ax' takes true or false"),
    (dict(set=["validation.mass_kg"]), "invalid set = ['validation.mass_kg']: a dict"),
    (dict(model="ocd-mf52", set={"vehicle_dynamics_double_track.mass": 850}),
     "vehicle_dynamics_double_track.mass"),
    (dict(mu_axles="middle"), "invalid mu_axles = \"middle\": allowed: both, front, rear"),
    (dict(procedure="fast"), "invalid procedure = fast: allowed: gggv, reference"),
    (dict(insert_zero_ax="no"), "invalid insert_zero_ax = 'no': True or False"),
    (dict(model="/nonexistent/car.json"), "cannot read model file /nonexistent/car.json"),
]


@pytest.mark.parametrize("kwargs,message", BAD_SETUPS)
def test_bad_setups_raise_value_error_naming_the_key(kwargs, message):
    with pytest.raises(ValueError) as e:
        gggv.Setup(**kwargs)
    assert str(e.value).startswith(message) or message in str(e.value), str(e.value)


def test_bad_arguments_elsewhere():
    s = gggv.Setup(model="validation", v=40, gz=9.81, ax=0)
    with pytest.raises(ValueError, match=r"^invalid threads = 0: must be a whole number >= 1"):
        gggv.sweep(s, threads=0)
    with pytest.raises(ValueError, match=r"^invalid setup = 'validation': a gggv.Setup"):
        gggv.sweep("validation")
    r = gggv.sweep(s, progress=False)
    with pytest.raises(ValueError, match=r"^invalid export format = npz: allowed: tumrt, ggv-csv"):
        r.export("unused", ["npz"])
    with pytest.raises(ValueError, match=r"^invalid v = 'x': expected a number"):
        gggv.run(s, v="x")
    with pytest.raises(ValueError, match=r"^invalid v = 0.5: speeds must be > 1 m/s"):
        gggv.run(s, v=0.5)
    with pytest.raises(ValueError, match=r"there is no setting 'validation.mas'"):
        gggv.study(s, {"validation.mas": [1, 2]}, progress=False)
    with pytest.raises(ValueError, match=r"^invalid validation.mass_kg = \[\]"):
        gggv.study(s, {"validation.mass_kg": []}, progress=False)
    with pytest.raises(ValueError, match=r"^invalid validation.mass_kg = \[800, 800\]: each value once"):
        gggv.study(s, {"validation.mass_kg": [800, 800]}, progress=False)
    with pytest.raises(ValueError, match=r"^invalid study key = v"):
        gggv.study(s, {"v": [30, 40]}, progress=False)
    with pytest.raises(ValueError, match=r"cannot read the share link"):
        gggv.Setup.from_share("#v9=abc")
    with pytest.raises(ValueError, match=r"^cannot read \S*t\.toml: invalid TOML"):
        import os
        import tempfile

        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "t.toml")
            with open(p, "w") as f:
                f.write("[grid\n")
            gggv.Setup.load(p)


def test_setup_round_trips(tmp_path):
    s = gggv.Setup(model="ocd-mf52", v=[30, 40, 50], gz="9.81", ax="-10:10:3", dt=0.001,
                   set={"vehicle_dynamics_double_track.mass_vehicle_kg": 850})
    assert s == gggv.Setup.from_json(s.to_json())
    assert s == gggv.Setup.from_share("https://example.org/index.html" + s.share_link())
    import pickle

    assert pickle.loads(pickle.dumps(s)) == s
    toml = tmp_path / "s.toml"
    toml.write_text('model = "validation"\n[grid]\nv = "20:40:2"\n[validation]\nmass_kg = 900.0\n')
    t = gggv.Setup.load(toml, dt=0.002)
    assert t == gggv.Setup(model="validation", v="20:40:2", dt=0.002,
                           set={"validation.mass_kg": 900.0})
    g = s.grid
    assert list(g["v"]) == [30.0, 40.0, 50.0] and len(s) == 9
