//! Reading the JSON files (paths, plans) by named fields only: serde also takes a struct
//! written as a positional array (`[[0.25, 0], 0, [...]]` for a path), which would let a file
//! whose fields are in the wrong order pass; these readers refuse an array wherever an object
//! stands.

use crate::error::{Error, Result};
use serde::de::DeserializeOwned;
use serde_json::Value;

/// Parses `text` as a `T` (`what` names the source in errors), first checking that an object,
/// not an array, stands at each of `objects`: dotted field names from the top, `[]` for every
/// element of an array ("" is the top itself, e.g. "path.segments[].arc").
pub fn from_named<T: DeserializeOwned>(text: &str, what: &str, objects: &[&str]) -> Result<T> {
    let json = |source| Error::Json {
        what: what.to_string(),
        source,
    };
    let value: Value = serde_json::from_str(text).map_err(json)?;
    for at in objects {
        if let Some(bad) = array_at(&value, at) {
            return Err(Error::NotAnObject {
                what: what.to_string(),
                at: bad,
            });
        }
    }
    // parsed again from the text, so that errors keep their line and column
    serde_json::from_str(text).map_err(json)
}

/// Where below `v` an array stands at the dotted place `at` (named with its indices), if
/// anywhere.
fn array_at(v: &Value, at: &str) -> Option<String> {
    let mut here: Vec<(String, &Value)> = vec![(String::new(), v)];
    for part in at.split('.').filter(|p| !p.is_empty()) {
        let (name, each) = match part.strip_suffix("[]") {
            Some(n) => (n, true),
            None => (part, false),
        };
        let mut next = Vec::new();
        for (place, node) in here {
            let Some(child) = node.get(name) else {
                continue;
            };
            let place = if place.is_empty() {
                name.to_string()
            } else {
                format!("{place}.{name}")
            };
            match (each, child) {
                (true, Value::Array(items)) => next.extend(
                    items
                        .iter()
                        .enumerate()
                        .map(|(i, item)| (format!("{place}[{i}]"), item)),
                ),
                (true, _) => {}
                (false, c) => next.push((place, c)),
            }
        }
        here = next;
    }
    here.into_iter()
        .find(|(_, node)| node.is_array())
        .map(|(place, _)| {
            if place.is_empty() {
                "the file".to_string()
            } else {
                place
            }
        })
}
