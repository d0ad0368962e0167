//! The A/B comparison's core side: share links that carry both setups, and the list of
//! settings and parameters that differ between them, in words.

use gggv::setup::{differences, Setup};
use gggv::share::{self, Link};
use serde_json::{json, Value};
use wasm_bindgen::prelude::*;

use crate::words::difference_text;

fn parse_setup(json: &str, what: &str) -> Result<Setup, JsError> {
    Setup::from_text(json, what, None, None).map_err(|e| JsError::new(&e.to_string()))
}

/// The share-link fragment (without `#`) of a setup, view and, when `compare_json` is not
/// empty, the pinned setup A of a comparison (all JSON).
#[wasm_bindgen(js_name = encodeShareLink)]
pub fn encode_share_link(
    setup_json: &str,
    view_json: &str,
    compare_json: &str,
) -> Result<String, JsError> {
    let link = Link {
        setup: parse_setup(setup_json, "the page's settings")?,
        view: serde_json::from_str(view_json).map_err(|e| JsError::new(&e.to_string()))?,
        compare: match compare_json {
            "" => None,
            a => Some(parse_setup(a, "the pinned setup A")?),
        },
    };
    share::encode_link(&link).map_err(|e| JsError::new(&e.to_string()))
}

/// Reads a share-link fragment; returns `{"setup": …, "view": …, "compare": … or null}` as
/// JSON, or throws an error saying what was wrong with the link.
#[wasm_bindgen(js_name = decodeShareLink)]
pub fn decode_share_link(fragment: &str) -> Result<String, JsError> {
    let Link {
        setup,
        view,
        compare,
    } = share::decode_link(fragment).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(json!({ "setup": setup, "view": view, "compare": compare }).to_string())
}

/// [`differences`] of two setups (JSON) in words, as a JSON list of `{key, text}` ("mass
/// vehicle: 782 → 850 kg", [`difference_text`]).
#[wasm_bindgen(js_name = differenceTexts)]
pub fn difference_texts(a_json: &str, b_json: &str) -> Result<String, JsError> {
    let a = parse_setup(a_json, "the pinned setup A")?;
    let b = parse_setup(b_json, "the setup B")?;
    let d = differences(&a, &b).map_err(|e| JsError::new(&e.to_string()))?;
    let texts: Vec<Value> = d
        .iter()
        .map(|d| json!({ "key": d.key, "text": difference_text(d) }))
        .collect();
    Ok(Value::Array(texts).to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_comparison_link_round_trips_through_the_page_api() {
        let a = r#"{"model": "validation"}"#;
        let b = r#"{"model": "validation", "validation": {"mass_kg": 850}}"#;
        let link = encode_share_link(b, "{}", a).unwrap();
        let back: Value = serde_json::from_str(&decode_share_link(&link).unwrap()).unwrap();
        assert_eq!(back["setup"]["validation"]["mass_kg"], 850.0);
        assert_eq!(back["compare"]["validation"]["mass_kg"], 782.0);
        let plain = encode_share_link(b, "{}", "").unwrap();
        let back: Value = serde_json::from_str(&decode_share_link(&plain).unwrap()).unwrap();
        assert!(back["compare"].is_null());
        let words: Value = serde_json::from_str(&difference_texts(a, b).unwrap()).unwrap();
        assert_eq!(
            words,
            json!([{"key": "validation.mass_kg", "text": "Mass m: 782 → 850 kg"}])
        );
    }
}
