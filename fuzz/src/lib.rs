//! The entry points of the fuzz targets, one per parser, shared with the regression test
//! `crate/tests/fuzz_regressions.rs` (which includes this file), so a found case is replayed
//! through exactly the code that found it.
//!
//! Each takes the fuzzer's bytes, feeds them to the parser, and checks that the input either
//! loads or returns the crate's `Error`; a panic (or an abort, or a hang caught by libFuzzer's
//! `-timeout`) is the bug. What loads must also pass its own checks and survive a round trip,
//! as the CLI and the page rely on both.
//!
//! The first byte of the input chooses how the rest is read (documented per function), so the
//! fuzzer can reach the deeper parsers without first guessing base64 or a whole parameter set.

use std::sync::OnceLock;

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine as _;
use serde_json::{Map, Value};

use gggv::maneuver::Procedure;
use gggv::model::ocd::BUILTIN_NAMES;
use gggv::model::{FrictionAxles, OcdParams, VehicleModel};
use gggv::registry::{ModelVisitor, Params, MODELS};
use gggv::setup::Setup;
use gggv::share;

/// Builds a model and drops it: constructing a model from checked parameters must not panic.
struct Build;

impl ModelVisitor for Build {
    type Output = f64;
    fn visit<M: VehicleModel + Clone + Send + Sync + 'static>(self, model: M) -> f64 {
        model.mass_kg()
    }
}

/// The share-link decoder, `share::decode`.
///
/// First byte odd: the rest is the JSON payload, wrapped as `v1=` + base64 (so the fuzzer
/// explores the JSON and setup behind the link); even: the rest is the fragment itself (lossy
/// UTF-8). A link that decodes must encode again and decode to the same setup and view.
pub fn share_decode(data: &[u8]) {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let fragment = if mode & 1 == 1 {
        format!("v1={}", URL_SAFE_NO_PAD.encode(rest))
    } else {
        String::from_utf8_lossy(rest).into_owned()
    };
    let Ok((setup, view)) = share::decode(&fragment) else {
        return;
    };
    let link = share::encode(&setup, &view).expect("a decoded setup encodes");
    let again = share::decode(&link).expect("an encoded link decodes");
    assert_eq!(again, (setup, view), "the link {link} does not round-trip");
}

/// The setup loader as `gggv --config FILE [--model M] [--procedure P] [--set K=V]...` runs
/// it: `Setup::from_text`, then `Setup::with_overrides`, then `Setup::validate`.
///
/// First byte: `b % 8` picks the `--model` (0 none, else `MODELS[b % 8 - 1]` when there is one),
/// `b / 8 % 3` the `--procedure` (none, gggv, reference). The rest (lossy UTF-8) is split at
/// NUL bytes: the config text (TOML or JSON), then one `--set` per part. A setup that
/// validates must build its grid and model and re-read from its own JSON unchanged.
pub fn setup_load(data: &[u8]) {
    let Some((&choice, rest)) = data.split_first() else {
        return;
    };
    let model = match choice % 8 {
        0 => None,
        i => MODELS.get(usize::from(i) - 1).map(|e| e.name),
    };
    let procedure = match choice / 8 % 3 {
        0 => None,
        1 => Some(Procedure::Gggv),
        _ => Some(Procedure::Reference),
    };
    let text = String::from_utf8_lossy(rest);
    let mut parts = text.split('\0');
    let config = parts.next().unwrap_or_default();
    let sets: Vec<&str> = parts.collect();
    let Ok(setup) = Setup::from_text(config, "the fuzz input", model, procedure) else {
        return;
    };
    let _ = setup.validate();
    let Ok(setup) = setup.with_overrides(&sets) else {
        return;
    };
    if setup.validate().is_err() {
        return;
    }
    setup.grid.values().expect("a valid setup's grid builds");
    let params = setup.model_params().expect("a valid setup has parameters");
    params
        .build(setup.grid.mu_axles, Build)
        .expect("a valid setup's model builds");
    let json = serde_json::to_string(&setup).expect("a setup serialises");
    let again = Setup::from_text(&json, "its own JSON", None, None).expect("a setup re-reads");
    assert_eq!(again, setup, "the setup does not round-trip through {json}");
}

/// The built-in OCD parameter sets, parsed once.
fn builtins() -> &'static [OcdParams] {
    static SETS: OnceLock<Vec<OcdParams>> = OnceLock::new();
    SETS.get_or_init(|| {
        BUILTIN_NAMES
            .iter()
            .map(|n| OcdParams::builtin(n).expect("a built-in set"))
            .collect()
    })
}

/// The OCD parameter loader.
///
/// First byte `b`: `b % 3` picks the mode, `b / 3` (mod their number) a built-in set for the
/// modes that start from one. Mode 0: the rest is a parameter file for
/// `OcdParams::from_json_str`. Mode 1: the rest is a JSON object patched over the built-in
/// set's keys (`null` removes a key) and read with `OcdParams::from_map`. Mode 2: each line
/// `KEY=VALUE` of the rest is applied with `OcdParams::set`. Parameters that load must pass
/// `validate`, re-read from their own map unchanged and build a model.
pub fn ocd_params(data: &[u8]) {
    let Some((&choice, rest)) = data.split_first() else {
        return;
    };
    let sets = builtins();
    let base = || sets[usize::from(choice / 3) % sets.len()].clone();
    let text = String::from_utf8_lossy(rest);
    let loaded = match choice % 3 {
        0 => OcdParams::from_json_str(&text, "the fuzz input"),
        1 => {
            let Ok(patch) = serde_json::from_str::<Map<String, Value>>(&text) else {
                return;
            };
            let mut map = base().to_json_map();
            for (k, v) in patch {
                if v.is_null() {
                    map.remove(&k);
                } else {
                    map.insert(k, v);
                }
            }
            OcdParams::from_map(map)
        }
        _ => {
            let mut p = base();
            for line in text.lines() {
                if let Some((key, value)) = line.split_once('=') {
                    let before = p.clone();
                    if p.set(key, value).is_err() {
                        assert_eq!(p, before, "a failed set of {line} changed the parameters");
                    }
                }
            }
            Ok(p)
        }
    };
    let Ok(p) = loaded else {
        return;
    };
    p.validate().expect("loaded parameters are valid");
    let again = OcdParams::from_map(p.to_json_map()).expect("written parameters re-read");
    assert_eq!(again, p, "the parameters do not round-trip");
    Params::Ocd(Box::new(p))
        .build(FrictionAxles::Both, Build)
        .expect("valid parameters build a model");
}
