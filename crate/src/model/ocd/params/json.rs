//! Reading and writing the flat OCD JSON maps (`"dotted.key": value`) with serde_json.

use serde_json::{Map, Value};

use super::schema::{Rule, Visitor};

/// Takes each visited key out of `map`, so what is left afterwards are unknown keys.
/// Records the first missing key or wrong type.
pub struct FromMap<'a> {
    /// The parsed file; visited keys are removed.
    pub map: &'a mut Map<String, Value>,
    /// The first problem found, as a message naming the key.
    pub error: Option<String>,
}

/// A short description of a JSON value for messages.
fn describe(v: &Value) -> String {
    let text = v.to_string();
    let kind = match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "an object",
    };
    if text.len() > 40 {
        kind.to_string()
    } else {
        format!("{kind} ({text})")
    }
}

impl FromMap<'_> {
    /// Removes `key` from the map (also after an error, so the keys left at the end are
    /// exactly the unknown ones); `None` once an error has been recorded.
    fn take(&mut self, key: &str) -> Option<Value> {
        let v = self.map.remove(key);
        if self.error.is_some() {
            return None;
        }
        if v.is_none() {
            self.error = Some(format!("missing key `{key}`"));
        }
        v
    }
}

impl Visitor for FromMap<'_> {
    fn number(&mut self, key: &str, value: &mut f64, _: Rule) {
        if let Some(v) = self.take(key) {
            match v.as_f64() {
                Some(x) => *value = x,
                None => {
                    self.error = Some(format!(
                        "key `{key}` must be a number, found {}",
                        describe(&v)
                    ))
                }
            }
        }
    }

    fn table(&mut self, key: &str, value: &mut Vec<f64>, _: Rule) {
        if let Some(v) = self.take(key) {
            let list = v
                .as_array()
                .and_then(|a| a.iter().map(Value::as_f64).collect::<Option<Vec<f64>>>());
            match list {
                Some(x) => *value = x,
                None => {
                    self.error = Some(format!(
                        "key `{key}` must be a list of numbers, found {}",
                        describe(&v)
                    ))
                }
            }
        }
    }
}

/// Writes every visited field into `map`.
pub struct ToMap<'a> {
    /// The output map.
    pub map: &'a mut Map<String, Value>,
}

impl Visitor for ToMap<'_> {
    fn number(&mut self, key: &str, value: &mut f64, _: Rule) {
        self.map.insert(key.to_string(), Value::from(*value));
    }

    fn table(&mut self, key: &str, value: &mut Vec<f64>, _: Rule) {
        self.map.insert(
            key.to_string(),
            Value::Array(value.iter().map(|&x| Value::from(x)).collect()),
        );
    }
}
