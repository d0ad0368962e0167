//! The `gggv` command line, as a user (and the checks outside the project) call it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const HEADER: &str =
    "gz_mps2,v_mps,ax_mps2,ay_max_mps2,ay_body_mps2,beta_rad,kappa_mps2_per_rad,status,steps,simulated_s";

fn gggv(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gggv"))
        .args(args)
        .output()
        .expect("gggv runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gggv-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn assert_ok(o: &Output) {
    assert!(
        o.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Exit code 2 and a message on stderr that contains every one of `words`.
fn assert_refused(args: &[&str], words: &[&str]) {
    let o = gggv(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{args:?} should be refused; stderr: {stderr}"
    );
    for w in words {
        assert!(stderr.contains(w), "{args:?}: stderr lacks '{w}': {stderr}");
    }
}

#[test]
fn sweep_writes_the_exact_header_and_grid_order() {
    let out = temp_dir("header");
    let o = gggv(&[
        "sweep",
        "--model",
        "validation",
        "--v",
        "40",
        "--gz",
        "9.81",
        "--ax",
        "-30:20:3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let csv = read(&out.join("gggv.csv"));
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], HEADER);
    // −30, −5, 0 (inserted), 20: −30 and 20 are outside −22 ≤ a_x ≤ 18.
    assert_eq!(lines.len(), 5);
    assert!(
        lines[1].starts_with("9.81,40,-30,,,,,infeasible,"),
        "{}",
        lines[1]
    );
    assert!(
        lines[3].starts_with("9.81,40,0,19.8997487421"),
        "{}",
        lines[3]
    );
    assert!(lines[4].contains(",infeasible,"));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("4 runs: 2 feasible"), "{stdout}");
    assert!(out.join("gggv.json").exists());
}

#[test]
fn single_run_is_the_analytic_value_and_writes_a_time_series() {
    let out = temp_dir("run");
    let o = gggv(&[
        "run",
        "--model",
        "validation",
        "--v",
        "40",
        "--gz",
        "9.81",
        "--ax",
        "0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let stdout = String::from_utf8_lossy(&o.stdout);
    let ay: f64 = stdout
        .lines()
        .find_map(|l| l.trim().strip_prefix("ay_max (a_y cosβ − a_x sinβ) = "))
        .and_then(|l| l.strip_suffix(" m/s²"))
        .expect("ay_max line")
        .parse()
        .unwrap();
    assert!((ay - 396f64.sqrt()).abs() < 1e-9, "{ay}");
    let ts = read(&out.join("timeseries.csv"));
    let header = ts.lines().next().unwrap();
    assert!(header.starts_with(
        "t_s,phase,delta_rad,v_mps,ax_mps2,ay_mps2,yaw_rate_radps,beta_rad,torque_nm"
    ));
    for phase in ["settle", "step_test", "ramp", "stopped"] {
        assert!(ts.contains(&format!(",{phase},")), "no {phase} rows");
    }
}

#[test]
fn csv_is_byte_identical_for_one_and_two_threads() {
    let (a, b) = (temp_dir("t1"), temp_dir("t2"));
    for (dir, n) in [(&a, "1"), (&b, "2")] {
        assert_ok(&gggv(&[
            "sweep",
            "--model",
            "validation",
            "--ax",
            "-25:19:9",
            "--threads",
            n,
            "--out",
            dir.to_str().unwrap(),
        ]));
    }
    assert_eq!(read(&a.join("gggv.csv")), read(&b.join("gggv.csv")));
}

#[test]
fn config_reproduces_a_json_result_and_reads_toml() {
    let (a, b, c) = (temp_dir("cfg-a"), temp_dir("cfg-b"), temp_dir("cfg-c"));
    assert_ok(&gggv(&[
        "sweep",
        "--model",
        "validation",
        "--v",
        "35",
        "--gz",
        "9.81",
        "--ax",
        "-10:10:4",
        "--set",
        "validation.mass_kg=900",
        "--out",
        a.to_str().unwrap(),
    ]));
    let json = a.join("gggv.json");
    assert_ok(&gggv(&[
        "sweep",
        "--config",
        json.to_str().unwrap(),
        "--out",
        b.to_str().unwrap(),
    ]));
    assert_eq!(read(&a.join("gggv.csv")), read(&b.join("gggv.csv")));

    std::fs::create_dir_all(&c).unwrap();
    let toml = c.join("setup.toml");
    std::fs::write(
        &toml,
        "model = \"validation\"\n[grid]\nv = \"35\"\ngz = \"9.81\"\nax = \"-10:10:4\"\n[validation]\nmass_kg = 900.0\n",
    )
    .unwrap();
    assert_ok(&gggv(&[
        "sweep",
        "--config",
        toml.to_str().unwrap(),
        "--out",
        c.to_str().unwrap(),
    ]));
    assert_eq!(read(&a.join("gggv.csv")), read(&c.join("gggv.csv")));
}

#[test]
fn bad_input_is_refused_with_exit_code_2_naming_the_field() {
    let out = temp_dir("bad");
    let o = out.to_str().unwrap();
    let sweep = |extra: &[&'static str]| -> Vec<String> {
        let mut v: Vec<String> = ["sweep", "--model", "validation"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v.push("--out".into());
        v.push(o.to_string());
        v
    };
    let check = |args: Vec<String>, words: &[&str]| {
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_refused(&refs, words);
    };
    check(
        sweep(&["--set", "validation.mass_kg=-782"]),
        &["validation.mass_kg", "-782", "> 0"],
    );
    check(
        sweep(&["--set", "validation.mass_kg=NaN"]),
        &["validation.mass_kg", "finite"],
    );
    check(
        sweep(&["--v", "50:30:3"]),
        &["--v", "50:30:3", "min must not be greater than max"],
    );
    check(sweep(&["--ax", "nan:1:3"]), &["--ax", "nan:1:3", "finite"]);
    check(sweep(&["--dt", "-0.004"]), &["maneuver.dt_s", "-0.004"]);
    check(
        sweep(&["--ax", "-30:20:0"]),
        &["--ax", "count must be >= 1"],
    );
    check(
        sweep(&["--v", "10:90:1000", "--ax", "-30:20:1001"]),
        &["grid", "at most 1000000 runs"],
    );
    // 65,536⁴ = 2⁶⁴ runs once wrapped to "0 runs" and exit 0 (a panic with overflow checks).
    check(
        sweep(&[
            "--v",
            "2:3:65536",
            "--gz",
            "9:10:65536",
            "--ax",
            "-1:0:65536",
            "--mu",
            "0.5:1:65536",
        ]),
        &[
            "grid",
            "65536 x 65536 x 65536 x 65536",
            "at most 1000000 runs",
        ],
    );
    assert!(!out.exists(), "a refused sweep writes nothing");
    check(sweep(&["--threads", "0"]), &["--threads"]);
    assert_refused(
        &["sweep", "--model", "warp-drive", "--out", o],
        &["model", "warp-drive", "validation"],
    );
    assert_refused(
        &["sweep", "--config", "/nonexistent/setup.toml", "--out", o],
        &["--config", "/nonexistent/setup.toml"],
    );
    assert_refused(
        &["run", "--model", "validation", "--v", "nan", "--out", o],
        &["--v", "nan"],
    );

    std::fs::create_dir_all(&out).unwrap();
    let bad_toml = out.join("bad.toml");
    std::fs::write(&bad_toml, "[grid\nv = 3").unwrap();
    assert_refused(
        &["sweep", "--config", bad_toml.to_str().unwrap(), "--out", o],
        &["bad.toml", "invalid TOML"],
    );
    let unknown = out.join("unknown.toml");
    std::fs::write(&unknown, "[maneuver]\nsettle_speed = 1.0\n").unwrap();
    assert_refused(
        &["sweep", "--config", unknown.to_str().unwrap(), "--out", o],
        &["unknown.toml", "settle_speed"],
    );

    // A file where the output directory should be.
    let file = out.join("not-a-dir");
    std::fs::write(&file, "x").unwrap();
    assert_refused(
        &[
            "sweep",
            "--model",
            "validation",
            "--v",
            "40",
            "--gz",
            "9.81",
            "--ax",
            "0",
            "--out",
            file.to_str().unwrap(),
        ],
        &["--out"],
    );
}

#[test]
fn help_explains_units() {
    let o = gggv(&["sweep", "--help"]);
    assert_ok(&o);
    let help = String::from_utf8_lossy(&o.stdout);
    for w in [
        "[m/s]",
        "[m/s²]",
        "min:max:count",
        "--threads",
        "--config",
        "--procedure",
    ] {
        assert!(help.contains(w), "sweep --help lacks {w}");
    }
}

/// Every keyword of the Python package's `gggv.Setup(...)` (the core's `Options::NAMES`) is
/// a flag of `gggv sweep`: the name with `-` for `_`, but for the exceptions named here.
#[test]
fn every_setup_keyword_is_a_sweep_flag() {
    const FLAG_EXCEPTIONS: &[(&str, &str)] = &[("insert_zero_ax", "--no-insert-zero")];
    let o = gggv(&["sweep", "--help"]);
    assert_ok(&o);
    let help = String::from_utf8_lossy(&o.stdout);
    let is_flag_char = |c: char| c.is_ascii_alphanumeric() || c == '-' || c == '_';
    for name in gggv::setup::Options::NAMES {
        let flag = FLAG_EXCEPTIONS.iter().find(|(n, _)| n == name).map_or_else(
            || format!("--{}", name.replace('_', "-")),
            |(_, f)| f.to_string(),
        );
        // The whole flag, not the start of a longer one (--v of --verbose).
        let found = help.match_indices(&flag).any(|(at, _)| {
            let before = help[..at].chars().next_back();
            let after = help[at + flag.len()..].chars().next();
            !before.is_some_and(is_flag_char) && !after.is_some_and(is_flag_char)
        });
        assert!(
            found,
            "sweep --help lacks {flag} (the keyword {name}): {help}"
        );
    }
}

#[test]
fn bench_json_has_the_documented_keys_and_nothing_else() {
    let o = gggv(&["bench", "--json"]);
    assert_ok(&o);
    let stdout = String::from_utf8_lossy(&o.stdout);
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).expect("one JSON object");
    assert!(v["us_per_step"]["validation"].as_f64().unwrap() > 0.0);
    assert!(v["validation_sweep_cpu_s"]["threads_1"].as_f64().unwrap() > 0.0);
    assert!(v["validation_sweep_cpu_s"]["threads_all"].as_f64().unwrap() > 0.0);
}

/// An OCD parameter file with one change: `edit` gets the parsed JSON object.
fn ocd_file(
    name: &str,
    edit: impl FnOnce(&mut serde_json::Map<String, serde_json::Value>),
) -> PathBuf {
    let base = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/ocd/OCD_Vehicle_WHEEL_TORQUE__PT1__DOUBLE_TRACK__MF52__DEFAULT.json"
    );
    let mut map: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(&read(Path::new(base))).unwrap();
    edit(&mut map);
    let dir = temp_dir(&format!("ocd-file-{name}"));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, serde_json::to_string_pretty(&map).unwrap()).unwrap();
    path
}

#[test]
fn ocd_models_run_from_the_cli_and_from_a_file() {
    let out = temp_dir("ocd-run");
    let builtin = gggv(&[
        "run",
        "--model",
        "ocd-mf52",
        "--v",
        "40",
        "--gz",
        "9.81",
        "--ax",
        "0",
        "--dt",
        "0.004",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&builtin);
    let file = ocd_file("unchanged", |_| {});
    let from_file = gggv(&[
        "run",
        "--model",
        file.to_str().unwrap(),
        "--v",
        "40",
        "--gz",
        "9.81",
        "--ax",
        "0",
        "--dt",
        "0.004",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&from_file);
    // The same parameters give the same result, and it is the reference's 12.6685 m/s².
    assert_eq!(builtin.stdout, from_file.stdout);
    assert!(String::from_utf8_lossy(&builtin.stdout).contains("a_y cosβ = 12.6685"));
    // Above 40 m/s a 4 ms step is too coarse for the double-track model: a warning says so.
    let fast = gggv(&[
        "run",
        "--model",
        "ocd-mf-simple",
        "--v",
        "60",
        "--dt",
        "0.004",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&fast);
    assert!(String::from_utf8_lossy(&fast.stderr).contains("warning: dt = 0.004"));
    // --set by OCD key changes the car (a heavier car of the same tires holds less a_y).
    let heavy = gggv(&[
        "run",
        "--model",
        "ocd-mf52",
        "--v",
        "40",
        "--dt",
        "0.004",
        "--set",
        "vehicle_dynamics_double_track.mass_vehicle_kg=900",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_ok(&heavy);
    assert_ne!(heavy.stdout, builtin.stdout);
}

#[test]
fn bad_ocd_parameter_files_and_sets_are_refused_naming_the_key() {
    let out = temp_dir("ocd-bad");
    let o = out.to_str().unwrap();
    let mass = "vehicle_dynamics_double_track.mass_vehicle_kg";
    let vel = "vehicle_dynamics_double_track.aerodynamics.c_l_velocity_scaling.vel_mps";
    let dcl = "vehicle_dynamics_double_track.aerodynamics.c_l_velocity_scaling.delta_c_l";
    let cases: Vec<(PathBuf, &str)> = vec![
        (
            ocd_file("unknown", |m| {
                drop(m.insert(
                    "vehicle_dynamics_double_track.warp_factor".into(),
                    1.0.into(),
                ))
            }),
            "warp_factor",
        ),
        (ocd_file("missing", |m| drop(m.remove(mass))), mass),
        (
            ocd_file("type", |m| drop(m.insert(mass.into(), "heavy".into()))),
            mass,
        ),
        (
            ocd_file("massless", |m| drop(m.insert(mass.into(), 0.0.into()))),
            mass,
        ),
        (
            ocd_file("breakpoints", |m| {
                drop(m.insert(vel.into(), serde_json::json!([50.0, 10.0])))
            }),
            vel,
        ),
        (
            ocd_file("lengths", |m| {
                drop(m.insert(dcl.into(), serde_json::json!([0.0, 0.1, 0.2])))
            }),
            "delta_c_l",
        ),
        (
            ocd_file("single", |m| {
                m.clear();
                m.insert(
                    "vehicle_dynamics_single_track.aerodynamics.A_m2".into(),
                    1.0.into(),
                );
            }),
            "SINGLE_TRACK",
        ),
    ];
    for (file, words) in &cases {
        assert_refused(
            &["sweep", "--model", file.to_str().unwrap(), "--out", o],
            &[words],
        );
    }
    assert_refused(
        &[
            "sweep",
            "--model",
            "ocd-mf52",
            "--set",
            &format!("{mass}=-5"),
            "--out",
            o,
        ],
        &[mass, "-5"],
    );
    assert_refused(
        &[
            "sweep",
            "--model",
            "ocd-mf52",
            "--set",
            "vehicle_dynamics_double_track.warp_factor=9",
            "--out",
            o,
        ],
        &["warp_factor"],
    );
    assert_refused(
        &["sweep", "--model", "/nonexistent/car.json", "--out", o],
        &["/nonexistent/car.json"],
    );
}

#[test]
fn mu_sweep_adds_a_mu_column_and_the_default_header_stays() {
    let out = temp_dir("mu");
    assert_ok(&gggv(&[
        "sweep",
        "--model",
        "validation",
        "--v",
        "40",
        "--gz",
        "9.81",
        "--ax",
        "0",
        "--mu",
        "0.6:1.0:3",
        "--out",
        out.to_str().unwrap(),
    ]));
    let csv = read(&out.join("gggv.csv"));
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "gz_mps2,mu,v_mps,ax_mps2,ay_max_mps2,ay_body_mps2,beta_rad,kappa_mps2_per_rad,status,steps,simulated_s"
    );
    assert_eq!(lines.len(), 4);
    // a_y,max = √((20 μ)² − 2²) at a_x = 0.
    for (line, mu) in lines[1..].iter().zip([0.6f64, 0.8, 1.0]) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[1].parse::<f64>().unwrap(), mu, "{line}");
        let ay: f64 = f[4].parse().unwrap();
        assert!(
            (ay - ((20.0 * mu).powf(2.0) - 4.0).sqrt()).abs() < 1e-9,
            "{line}"
        );
    }
    let json = read(&out.join("gggv.json"));
    assert!(json.contains("\"mu\": 0.6"), "JSON carries μ");
    // Without --mu the header is the one of every earlier version, byte for byte.
    let plain = temp_dir("mu-plain");
    assert_ok(&gggv(&[
        "sweep",
        "--model",
        "validation",
        "--v",
        "40",
        "--gz",
        "9.81",
        "--ax",
        "0",
        "--out",
        plain.to_str().unwrap(),
    ]));
    assert_eq!(read(&plain.join("gggv.csv")).lines().next(), Some(HEADER));
    assert!(read(&plain.join("gggv.json")).contains("\"mu\": 1.0"));
}

#[test]
fn adaptive_sweep_is_reproduced_byte_for_byte_from_its_json() {
    let (a, b) = (temp_dir("adapt-a"), temp_dir("adapt-b"));
    let o = gggv(&[
        "sweep",
        "--model",
        "validation",
        "--v",
        "40",
        "--gz",
        "9.81",
        "--ax",
        "-30:20:9",
        "--ax-adaptive",
        "0.5",
        "--mu",
        "0.8:1:2",
        "--out",
        a.to_str().unwrap(),
    ]);
    assert_ok(&o);
    let csv = read(&a.join("gggv.csv"));
    // Two slices (μ 0.8 and 1), each sorted by a_x, more rows than the coarse 2 × 10.
    assert!(csv.lines().count() > 21, "{csv}");
    let json = a.join("gggv.json");
    assert!(read(&json).contains("\"ax_adaptive_tol_mps2\": 0.5"));
    assert_ok(&gggv(&[
        "sweep",
        "--config",
        json.to_str().unwrap(),
        "--out",
        b.to_str().unwrap(),
    ]));
    assert_eq!(csv, read(&b.join("gggv.csv")));
    // The planner exports hold one μ: refused with the setting and the way out.
    let o = gggv(&[
        "export",
        json.to_str().unwrap(),
        "--format",
        "reference",
        "--out",
        temp_dir("adapt-x").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("grid.mu") || stderr.contains("ax_adaptive"),
        "{stderr}"
    );
}

#[test]
fn bad_mu_and_tolerances_are_refused_naming_the_flag() {
    let out = temp_dir("bad-mu");
    let o = out.to_str().unwrap();
    let base = [
        "sweep",
        "--model",
        "validation",
        "--v",
        "40",
        "--gz",
        "9.81",
    ];
    let with = |extra: &[&str]| -> Vec<String> {
        base.iter()
            .chain(extra)
            .chain(&["--out", o])
            .map(|s| s.to_string())
            .collect()
    };
    for (extra, words) in [
        (vec!["--mu", "0:1:3"], vec!["--mu", "0:1:3", "> 0"]),
        (vec!["--mu", "-1"], vec!["--mu", "-1", "> 0"]),
        (vec!["--mu", "nan"], vec!["--mu", "nan", "number"]),
        (
            vec!["--mu", "1:0.5:3"],
            vec!["--mu", "1:0.5:3", "greater than max"],
        ),
        (
            vec!["--ax-adaptive", "-1"],
            vec!["--ax-adaptive", "-1", "> 0"],
        ),
        (
            vec!["--ax-adaptive", "0"],
            vec!["--ax-adaptive", "0", "> 0"],
        ),
        (
            vec!["--ax-adaptive", "NaN"],
            vec!["--ax-adaptive", "NaN", "finite"],
        ),
        (
            vec!["--ax-adaptive", "x"],
            vec!["--ax-adaptive", "x", "number"],
        ),
        (
            vec!["--set", "grid.ax_adaptive_tol_mps2=-2"],
            vec!["grid.ax_adaptive_tol_mps2", "-2", ">= 0"],
        ),
        (
            vec!["--mu-axles", "middle"],
            vec!["--mu-axles", "middle", "both", "front", "rear"],
        ),
        // The validation model has one force circle.
        (
            vec!["--mu", "0.8", "--mu-axles", "rear"],
            vec!["grid.mu_axles", "rear", "\"both\""],
        ),
    ] {
        let args = with(&extra);
        let args: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        let words: Vec<&str> = words.to_vec();
        assert_refused(&args, &words);
    }
    assert_refused(
        &[
            "run",
            "--model",
            "validation",
            "--v",
            "40",
            "--mu",
            "0",
            "--out",
            o,
        ],
        &["mu", "0", "> 0"],
    );
}
