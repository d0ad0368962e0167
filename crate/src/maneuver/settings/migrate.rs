//! Settings of before the groups: the flat keys (`maneuver.settle_max_s`, `hold.move_s`)
//! of old setup files, `gggv.json` results, share links and `--set`, moved to their groups
//! (`maneuver.settle.max_s`, `maneuver.search.move_s`) by the tables' `old` names.

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use super::ManeuverSettings;

impl Serialize for ManeuverSettings {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        ManeuverSettings::serialize(self, s)
    }
}

/// Reads grouped settings, and flat ones of before the groups ([`migrate_keys`]).
impl<'de> Deserialize<'de> for ManeuverSettings {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        use serde::de::Error as _;
        let mut value = Value::deserialize(d)?;
        if let Value::Object(m) = &mut value {
            migrate_keys(m).map_err(D::Error::custom)?;
        }
        let mut track = serde_path_to_error::Track::new();
        let tracked = serde_path_to_error::Deserializer::new(value, &mut track);
        ManeuverSettings::deserialize(tracked).map_err(|e| {
            let path = track.path().to_string();
            if path.is_empty() || path == "." {
                D::Error::custom(e)
            } else {
                D::Error::custom(format!("{path}: {e}"))
            }
        })
    }
}

/// The key a setting has in the groups for a flat manoeuvre key of before them
/// (`maneuver.yaw_err_max` → `maneuver.stop.yaw_err_max_radps`), if `key` is one.
pub fn grouped_key(key: &str) -> Option<String> {
    let old = key.strip_prefix("maneuver.")?;
    ManeuverSettings::GROUPS.iter().find_map(|g| {
        g.fields
            .iter()
            .find(|f| !f.old.is_empty() && f.old == old)
            .map(|f| format!("maneuver.{}.{}", g.key, f.name))
    })
}

/// Moves the flat keys of before the groups in a table of manoeuvre settings
/// (`settle_max_s`, `hold.move_s`) to their groups (`settle.max_s`, `search.move_s`). A
/// setting given both ways is refused; what is left of the old `hold` table goes to
/// `search`, where an unknown key is then named.
pub fn migrate_keys(m: &mut Map<String, Value>) -> std::result::Result<(), String> {
    for g in ManeuverSettings::GROUPS
        .iter()
        .filter(|g| !g.key.is_empty())
    {
        for f in g.fields.iter().filter(|f| !f.old.is_empty()) {
            let Some(value) = take(m, f.old) else {
                continue;
            };
            let table = m.entry(g.key).or_insert_with(|| Value::Object(Map::new()));
            let Value::Object(table) = table else {
                return Err(format!(
                    "{}: expected a table of settings (it holds maneuver.{})",
                    g.key, f.old
                ));
            };
            if table.contains_key(f.name) {
                return Err(format!(
                    "maneuver.{} and maneuver.{}.{} are one setting; give it once",
                    f.old, g.key, f.name
                ));
            }
            table.insert(f.name.to_string(), value);
        }
    }
    if matches!(m.get("hold"), Some(Value::Object(_))) {
        let Some(Value::Object(rest)) = m.remove("hold") else {
            unreachable!("checked above")
        };
        let search = m
            .entry("search")
            .or_insert_with(|| Value::Object(Map::new()));
        if let Value::Object(search) = search {
            search.extend(rest);
        }
    }
    Ok(())
}

/// Removes the value at the dotted `path` of `m` (and a table it leaves empty).
fn take(m: &mut Map<String, Value>, path: &str) -> Option<Value> {
    match path.split_once('.') {
        None => m.remove(path),
        Some((head, rest)) => {
            let Some(Value::Object(inner)) = m.get_mut(head) else {
                return None;
            };
            let v = take(inner, rest);
            if inner.is_empty() {
                m.remove(head);
            }
            v
        }
    }
}
