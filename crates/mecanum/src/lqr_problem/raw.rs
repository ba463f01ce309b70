//! The closed shape of a problem file: a JSON object whose keys are [`super::KEYS`], each at
//! most once. JSON objects may repeat a key (the last one silently wins in most readers);
//! here a repeated key is an error, since the two values may well differ.

use serde::Deserialize;
use serde_json::Value;

use super::KEYS;
use super::error::LqrProblemErrorKind;
use super::matrix::describe;

/// The keys of a problem file, each value still as JSON (checked key by key afterwards, so
/// that a message names the key, the row and the entry at fault).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawProblem {
    pub(super) a: Option<Value>,
    pub(super) b: Option<Value>,
    pub(super) q: Option<Value>,
    pub(super) r: Option<Value>,
    pub(super) c: Option<Value>,
    pub(super) discrete: Option<Value>,
}

impl RawProblem {
    /// The problem's keys from its text.
    ///
    /// # Errors
    /// Invalid JSON or a repeated key ([`LqrProblemErrorKind::Syntax`]), a top-level value
    /// that is not an object, or an unknown key.
    pub(super) fn parse(text: &str) -> Result<RawProblem, LqrProblemErrorKind> {
        let UniqueKeys(value) =
            serde_json::from_str(text).map_err(|e| LqrProblemErrorKind::Syntax(e.to_string()))?;
        let Value::Object(object) = value else {
            return Err(LqrProblemErrorKind::NotAnObject(describe(&value)));
        };
        // The first unknown key in the object's order, for a deterministic message (serde's
        // own refusal below names the same key, in its words).
        if let Some(key) = object.keys().find(|k| !KEYS.contains(&k.as_str())) {
            return Err(LqrProblemErrorKind::UnknownKey(key.clone()));
        }
        RawProblem::deserialize(Value::Object(object))
            .map_err(|e| LqrProblemErrorKind::Syntax(e.to_string()))
    }
}

/// Any JSON value, with the top-level object refused when a key repeats (nested values are
/// matrices, where an object is refused anyway).
struct UniqueKeys(Value);

impl<'de> Deserialize<'de> for UniqueKeys {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(UniqueKeysVisitor)
    }
}

struct UniqueKeysVisitor;

impl<'de> serde::de::Visitor<'de> for UniqueKeysVisitor {
    type Value = UniqueKeys;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_map<M: serde::de::MapAccess<'de>>(self, mut map: M) -> Result<UniqueKeys, M::Error> {
        let mut object = serde_json::Map::new();
        while let Some((key, value)) = map.next_entry::<String, Value>()? {
            if object.contains_key(&key) {
                return Err(serde::de::Error::custom(format!(
                    "key `{key}` appears twice (expected each of a, b, q, r, c, discrete at most \
                     once)"
                )));
            }
            object.insert(key, value);
        }
        Ok(UniqueKeys(Value::Object(object)))
    }

    // Anything else is kept as it is (refused later, with its description, where it does not
    // fit).
    fn visit_bool<E>(self, v: bool) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys(Value::Bool(v)))
    }
    fn visit_i64<E>(self, v: i64) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys(Value::from(v)))
    }
    fn visit_u64<E>(self, v: u64) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys(Value::from(v)))
    }
    fn visit_f64<E>(self, v: f64) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys(Value::from(v)))
    }
    fn visit_str<E>(self, v: &str) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys(Value::from(v)))
    }
    fn visit_unit<E>(self) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys(Value::Null))
    }
    fn visit_seq<S: serde::de::SeqAccess<'de>>(self, mut seq: S) -> Result<UniqueKeys, S::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element::<Value>()? {
            items.push(item);
        }
        Ok(UniqueKeys(Value::Array(items)))
    }
}
