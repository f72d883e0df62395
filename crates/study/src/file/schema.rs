//! The JSON Schema of study files, generated from the wire types: the
//! common sections, every kind's own fields, and per kind (`if kind is K`)
//! the fields it requires and those it does not take, with the kind's own
//! rules ([`crate::kinds::Kind::schema_rules`]). Numeric ranges come from
//! `schemars` attributes of the wire types and the transforms of
//! `file::ranges`. A copy
//! is committed as `studies/study.schema.json`; a test fails when it is
//! stale.

use serde_json::{json, Map, Value};

use super::CommonFile;
use crate::kinds::{SchemaRules, StudyKind, WireSchema};

fn object(v: Value) -> Map<String, Value> {
    match v {
        Value::Object(m) => m,
        _ => Map::new(),
    }
}

/// The schema as pretty JSON text with a trailing newline.
pub(crate) fn study_schema_json() -> String {
    let mut root = object(schemars::schema_for!(CommonFile).to_value());
    let mut defs = root.remove("$defs").map(object).unwrap_or_default();
    let mut properties = root.remove("properties").map(object).unwrap_or_default();
    let common_keys: Vec<String> = properties.keys().cloned().collect();
    let kinds: Vec<(StudyKind, Map<String, Value>)> = StudyKind::all()
        .into_iter()
        .map(|k| (k, object(k.dispatch(WireSchema).to_value())))
        .collect();
    let mut owners: Vec<(String, Vec<StudyKind>)> = Vec::new();
    for (kind, schema) in &kinds {
        if let Some(Value::Object(d)) = schema.get("$defs") {
            for (k, v) in d {
                defs.entry(k.clone()).or_insert_with(|| v.clone());
            }
        }
        if let Some(Value::Object(p)) = schema.get("properties") {
            for (k, v) in p {
                properties.entry(k.clone()).or_insert_with(|| v.clone());
                match owners.iter_mut().find(|(name, _)| name == k) {
                    Some((_, ks)) => ks.push(*kind),
                    None => owners.push((k.clone(), vec![*kind])),
                }
            }
        }
    }
    // Say in each kind-specific field which kinds take it.
    for (name, ks) in &owners {
        if let Some(Value::Object(p)) = properties.get_mut(name) {
            let list: Vec<String> = ks.iter().map(|k| k.wire_name()).collect();
            let note = format!(" (kinds: {})", list.join(", "));
            let d = p
                .get("description")
                .and_then(Value::as_str)
                .unwrap_or("")
                .to_string();
            p.insert("description".into(), json!(d + &note));
        }
    }
    let rules: Vec<Value> = kinds
        .iter()
        .map(|(kind, schema)| {
            let own: Vec<&String> = schema
                .get("properties")
                .and_then(Value::as_object)
                .map(|p| p.keys().collect())
                .unwrap_or_default();
            let forbidden: Map<String, Value> = owners
                .iter()
                .filter(|(name, _)| !own.contains(&name) && !common_keys.contains(name))
                .map(|(name, _)| (name.clone(), Value::Bool(false)))
                .collect();
            let mut then = Map::new();
            if let Some(req) = schema.get("required") {
                then.insert("required".into(), req.clone());
            }
            then.insert("properties".into(), Value::Object(forbidden));
            then.insert("allOf".into(), kind.dispatch(SchemaRules));
            json!({
                "if": { "properties": { "kind": { "const": kind.wire_name() } }, "required": ["kind"] },
                "then": Value::Object(then),
            })
        })
        .collect();
    root.insert("title".into(), json!("spamd study file"));
    root.insert("properties".into(), Value::Object(properties));
    root.insert("additionalProperties".into(), json!(false));
    root.insert("allOf".into(), Value::Array(rules));
    root.insert("$defs".into(), Value::Object(defs));
    serde_json::to_string_pretty(&Value::Object(root)).unwrap_or_default() + "\n"
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The merged schema has one sub-schema per field name: a field that
    /// two kinds spell the same must have the same type in both (else the
    /// schema would describe one kind's field with the other's type).
    #[test]
    fn prop_fields_shared_by_kinds_have_one_type() {
        // The type, without the words and the default; an optional field
        // (`anyOf [T, null]`) has the type T.
        let strip = |v: &Value| {
            let mut m = object(v.clone());
            m.remove("description");
            m.remove("default");
            if let Some(Value::Array(a)) = m.get("anyOf") {
                if let [t, n] = a.as_slice() {
                    if n == &json!({"type": "null"}) {
                        return t.clone();
                    }
                }
            }
            Value::Object(m)
        };
        let mut seen: Vec<(String, StudyKind, Value)> = Vec::new();
        for k in StudyKind::all() {
            let schema = object(k.dispatch(WireSchema).to_value());
            if let Some(Value::Object(p)) = schema.get("properties") {
                for (name, v) in p {
                    let v = strip(v);
                    if let Some((_, other, w)) = seen.iter().find(|(n, _, _)| n == name) {
                        assert_eq!(&v, w, "field {name}: {k} and {other} differ");
                    } else {
                        seen.push((name.clone(), k, v));
                    }
                }
            }
        }
        assert!(seen.len() > 5);
    }
}
