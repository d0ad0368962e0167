//! `gggv sweep --shard I/N` and `gggv merge`, as a scheduler without Python calls them: the
//! merged parts are the bytes of the unsharded sweep, and parts that do not make one sweep
//! are refused with exit code 2, nothing written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use gggv::export;
use gggv::setup::Setup;
use gggv::sweep::{self, Hooks, Part, PartResult, Shard};

fn gggv(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gggv"))
        .args(args)
        .output()
        .expect("gggv runs")
}

fn ok(args: &[&str]) -> String {
    let o = gggv(args);
    assert!(
        o.status.success(),
        "gggv {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn refused(args: &[&str], words: &[&str]) {
    let o = gggv(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "gggv {args:?}: {stderr}");
    for w in words {
        assert!(stderr.contains(w), "gggv {args:?}: {stderr:?} lacks {w:?}");
    }
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gggv-shards-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs `grid` whole and in N shards (each into its own folder, as an array job's tasks
/// would), merges them, and checks gggv.csv and gggv.json byte for byte.
fn sharded_equals_whole(name: &str, grid: &[&str], counts: &[usize]) {
    let whole = temp_dir(&format!("{name}-whole"));
    let mut args: Vec<&str> = vec!["sweep", "--out", s(&whole)];
    args.extend(grid);
    ok(&args);
    for &n in counts {
        let root = temp_dir(&format!("{name}-{n}"));
        let mut folders = Vec::new();
        for i in 1..=n {
            let dir = root.join(format!("task-{i}"));
            let shard = format!("{i}/{n}");
            let mut args: Vec<&str> = vec!["sweep", "--shard", &shard, "--out", s(&dir)];
            args.extend(grid);
            let out = ok(&args);
            assert!(out.contains(&format!("shard {shard}")), "{out}");
            let part = dir.join(format!("gggv-part-{i}-of-{n}.json"));
            assert!(part.exists(), "{}", part.display());
            assert!(
                !dir.join("gggv.csv").exists(),
                "a shard writes only its part"
            );
            folders.push(dir);
        }
        let merged = root.join("merged");
        let mut args: Vec<&str> = vec!["merge", "--out", s(&merged)];
        args.extend(folders.iter().map(|f| s(f)));
        ok(&args);
        for file in ["gggv.csv", "gggv.json"] {
            assert!(
                read(&merged.join(file)) == read(&whole.join(file)),
                "{name}: {file} of {n} merged shards differs from the unsharded sweep"
            );
        }
        let _ = std::fs::remove_dir_all(&root);
    }
    let _ = std::fs::remove_dir_all(&whole);
}

#[test]
fn shards_of_the_default_validation_grid_merge_into_its_bytes() {
    sharded_equals_whole("validation", &["--model", "validation"], &[1, 2, 3, 7]);
}

#[test]
fn shards_of_an_mf52_grid_merge_into_its_bytes() {
    sharded_equals_whole(
        "mf52",
        &[
            "--model", "ocd-mf52", "--v", "30:50:2", "--gz", "9.81", "--ax", "-20:10:4",
        ],
        &[1, 2, 3, 7],
    );
}

#[test]
fn shards_of_an_adaptive_sweep_are_whole_slices_and_merge_into_its_bytes() {
    let grid = [
        "--model",
        "validation",
        "--v",
        "30:50:3",
        "--gz",
        "9.81",
        "--ax",
        "-30:20:9",
        "--ax-adaptive",
        "0.5",
    ];
    sharded_equals_whole("adaptive", &grid, &[1, 2, 3]);
    // Three slices: a fourth shard would be empty.
    let dir = temp_dir("adaptive-4");
    let mut args = vec!["sweep", "--shard", "1/4", "--out", s(&dir)];
    args.extend(grid);
    refused(&args, &["shard", "slices", "at most 3 shards"]);
    assert!(!dir.exists(), "a refused shard writes nothing");
}

fn setup_of(grid: &str) -> Setup {
    Setup::from_text(grid, "test", None, None).unwrap()
}

/// Every part non-empty, every run in exactly one part, and the parts' expected costs
/// balanced: their model steps (independent of the machine) within 25 % of the mean.
#[test]
fn shards_are_balanced_and_never_empty() {
    let setup = setup_of(r#"{"model": "validation"}"#);
    let whole = sweep::run_setup(&setup, &Hooks::default()).unwrap();
    for n in [2, 3, 7, 50] {
        let parts: Vec<PartResult> = (1..=n)
            .map(|i| {
                sweep::run_part(
                    &setup,
                    Part::Shard(Shard::new(i, n).unwrap()),
                    &Hooks::default(),
                )
                .unwrap()
            })
            .collect();
        assert!(parts.iter().all(|p| !p.runs.is_empty()));
        let runs: usize = parts.iter().map(|p| p.runs.len()).sum();
        assert_eq!(runs, whole.runs.len());
        let steps: Vec<u64> = parts
            .iter()
            .map(|p| p.runs.iter().map(|r| r.steps).sum())
            .collect();
        let mean = steps.iter().sum::<u64>() as f64 / n as f64;
        for (i, &st) in steps.iter().enumerate() {
            assert!(
                (st as f64 - mean).abs() <= 0.25 * mean,
                "{n} shards: shard {} has {st} steps, the mean is {mean:.0}",
                i + 1
            );
        }
        assert_eq!(sweep::merge(parts).unwrap(), whole);
    }
    // One shard per run at most.
    let tiny = setup_of(r#"{"grid": {"gz": "9.81", "v": "40", "ax": "-10:10:2"}}"#);
    let e = sweep::run_part(
        &tiny,
        Part::Shard(Shard::new(1, 4).unwrap()),
        &Hooks::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("at most one shard per run"), "{e}");
}

/// Writes shard I/N of `grid` into `dir` through the CLI.
fn shard(dir: &Path, i: usize, n: usize, grid: &[&str]) {
    let spec = format!("{i}/{n}");
    let mut args = vec!["sweep", "--shard", &spec, "--out", s(dir)];
    args.extend(grid);
    ok(&args);
}

#[test]
fn merge_refuses_parts_that_do_not_make_one_sweep() {
    let root = temp_dir("refusals");
    let grid = ["--model", "validation", "--v", "30:50:3", "--gz", "9.81"];
    // All three parts in one folder.
    let parts = root.join("parts");
    for i in 1..=3 {
        shard(&parts, i, 3, &grid);
    }
    let out = root.join("out");
    let p = |i: usize| parts.join(format!("gggv-part-{i}-of-3.json"));

    // A missing part.
    refused(
        &["merge", "--out", s(&out), s(&p(1)), s(&p(3))],
        &["shard 2/3 missing", "2 of 3 given"],
    );
    // A doubled one.
    refused(
        &["merge", "--out", s(&out), s(&p(1)), s(&p(2)), s(&p(2))],
        &["shard 2/3 given more than once"],
    );
    // A part of another setup (another mass), naming the setting.
    let other = root.join("other");
    let mut heavier = grid.to_vec();
    heavier.extend(["--set", "validation.mass_kg=900"]);
    shard(&other, 2, 3, &heavier);
    refused(
        &[
            "merge",
            "--out",
            s(&out),
            s(&p(1)),
            s(&other.join("gggv-part-2-of-3.json")),
            s(&p(3)),
        ],
        &["different setup", "validation.mass_kg"],
    );
    // A part of another split.
    let halves = root.join("halves");
    shard(&halves, 2, 2, &grid);
    refused(
        &["merge", "--out", s(&out), s(&p(1)), s(&halves)],
        &["split the grid differently"],
    );
    // A folder without parts, a file that is not a part.
    refused(
        &["merge", "--out", s(&out), s(&root.join("out-none"))],
        &["cannot read"],
    );
    std::fs::create_dir_all(root.join("empty")).unwrap();
    refused(
        &["merge", "--out", s(&out), s(&root.join("empty"))],
        &["holds no part files"],
    );
    let whole = root.join("whole");
    ok(&["sweep", "--out", s(&whole), "--v", "40", "--gz", "9.81"]);
    refused(
        &["merge", "--out", s(&out), s(&whole.join("gggv.json"))],
        &["not a gggv shard result"],
    );
    assert!(!out.exists(), "a refused merge writes nothing");

    // Bad shard specifications and a shard with --export.
    for bad in ["0/3", "4/3", "1/0", "x/3", "2"] {
        refused(
            &["sweep", "--shard", bad, "--out", s(&out)],
            &["--shard", "I/N"],
        );
    }
    refused(
        &[
            "sweep",
            "--shard",
            "1/2",
            "--export",
            "mlts",
            "--out",
            s(&out),
        ],
        &["--export needs the whole sweep", "gggv merge"],
    );
    assert!(!out.exists());

    // And all three from one folder merge.
    ok(&["merge", "--out", s(&out), s(&parts)]);
    assert!(out.join("gggv.csv").exists());
    let _ = std::fs::remove_dir_all(&root);
}

/// The part file reads back bit for bit; a part of another gggv version is refused.
#[test]
fn part_results_read_back_and_versions_are_not_mixed() {
    let setup = setup_of(r#"{"grid": {"gz": "9.81", "v": "30:50:3", "ax": "-30:20:7"}}"#);
    let parts: Vec<PartResult> = (1..=2)
        .map(|i| {
            let p = sweep::run_part(
                &setup,
                Part::Shard(Shard::new(i, 2).unwrap()),
                &Hooks::default(),
            )
            .unwrap();
            let back = export::part_from_json(&export::part_to_json(&p), "part").unwrap();
            assert_eq!(back, p);
            back
        })
        .collect();
    let mut old = parts.clone();
    old[1].generator = "gggv 0.0.1".into();
    let e = sweep::merge(old).unwrap_err();
    assert!(e.to_string().contains("merge parts of one version"), "{e}");
    assert_eq!(
        export::to_csv(&sweep::merge(parts).unwrap()),
        export::to_csv(&sweep::run_setup(&setup, &Hooks::default()).unwrap())
    );
}
