//! Replays the fuzzers' found cases and tricky seeds (`fuzz/regressions/<target>/*`) through
//! the fuzz targets' own entry points (`fuzz/src/lib.rs`), so every input that once crashed,
//! aborted or hung a parser stays fixed in a plain `cargo test`. Each must load or return
//! the crate's error without panicking, and quickly.

#[path = "../../fuzz/src/lib.rs"]
#[allow(dead_code)]
mod harness;

use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Slower than this is a hang (the fuzz script's `-timeout` is 10 s; the cases here take
/// milliseconds).
const SLOW: Duration = Duration::from_secs(10);

fn replay(target: &str, run: fn(&[u8])) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzz/regressions")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|f| f.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(files.len() >= 5, "{}: too few cases", dir.display());
    let mut failed = Vec::new();
    for file in &files {
        let data = std::fs::read(file).unwrap();
        let start = Instant::now();
        let outcome = std::panic::catch_unwind(|| run(&data));
        let took = start.elapsed();
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        if outcome.is_err() {
            failed.push(format!("{name}: panicked"));
        } else if took > SLOW {
            failed.push(format!("{name}: took {took:?}"));
        }
    }
    assert!(failed.is_empty(), "{target}: {failed:#?}");
}

#[test]
fn share_links_found_by_fuzzing_decode_or_fail_cleanly() {
    replay("share_decode", harness::share_decode);
}

#[test]
fn setups_found_by_fuzzing_load_or_fail_cleanly() {
    replay("setup_load", harness::setup_load);
}

#[test]
fn ocd_parameter_files_found_by_fuzzing_load_or_fail_cleanly() {
    replay("ocd_params", harness::ocd_params);
}

/// Found while writing the targets: a setup whose `maneuver` is not a table (`maneuver = 1`)
/// panicked in `Setup::from_text` (indexing a JSON number), in the CLI and behind a share link.
#[test]
fn a_maneuver_that_is_not_a_table_is_an_error_naming_it() {
    use base64::engine::general_purpose::URL_SAFE_NO_PAD;
    use base64::Engine as _;
    use gggv::setup::Setup;
    for (text, found) in [
        ("maneuver = 1", "a number"),
        ("maneuver = \"fast\"", "a string"),
        ("{\"maneuver\": [1]}", "a list"),
        ("{\"maneuver\": null}", "null"),
    ] {
        let e = Setup::from_text(text, "f.toml", None, None)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("f.toml") && e.contains("maneuver: expected a table") && e.contains(found),
            "{text}: {e}"
        );
    }
    let link = format!("v1={}", URL_SAFE_NO_PAD.encode("{\"maneuver\":true}"));
    let e = gggv::share::decode(&link).unwrap_err().to_string();
    assert!(e.contains("share link") && e.contains("maneuver"), "{e}");
}
