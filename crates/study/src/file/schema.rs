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

/// A field's schema without its words and default (its type).
fn type_of(v: &Value) -> Value {
    let mut m = object(v.clone());
    m.remove("description");
    m.remove("default");
    Value::Object(m)
}

/// A field's description ("" without one).
fn description(v: &Value) -> String {
    v.get("description")
        .and_then(Value::as_str)
        .unwrap_or("")
        .to_string()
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
    // Fields that kinds spell the same but type differently: the top-level
    // property takes any of the types, and each kind's rule pins its own.
    let mut retyped: Vec<String> = Vec::new();
    for (kind, schema) in &kinds {
        if let Some(Value::Object(d)) = schema.get("$defs") {
            for (k, v) in d {
                let clash = defs.get(k).is_some_and(|w| w != v);
                assert!(!clash, "two wire types share the schema name {k}");
                defs.entry(k.clone()).or_insert_with(|| v.clone());
            }
        }
        if let Some(Value::Object(p)) = schema.get("properties") {
            for (k, v) in p {
                match properties.get_mut(k) {
                    None => {
                        properties.insert(k.clone(), v.clone());
                    }
                    Some(w) if type_of(w) != type_of(v) => {
                        let mut types = match w.get("anyOf") {
                            Some(Value::Array(a)) if retyped.contains(k) => a.clone(),
                            _ => vec![type_of(w)],
                        };
                        types.push(type_of(v));
                        *w = json!({ "anyOf": types, "description": description(w) });
                        if !retyped.contains(k) {
                            retyped.push(k.clone());
                        }
                    }
                    Some(_) => {}
                }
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
            let mut forbidden = forbidden;
            for name in retyped.iter().filter(|n| own.contains(n)) {
                if let Some(v) = schema.get("properties").and_then(|p| p.get(name.as_str())) {
                    forbidden.insert(name.clone(), v.clone());
                }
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
    /// two kinds spell the same has the same type in both, or (the design
    /// sweep's `objective` is a string, the design optimisation's an
    /// object) each kind's rule pins it to its own type, so neither kind's
    /// field is described with the other's type.
    #[test]
    fn prop_fields_shared_by_kinds_have_one_type_or_are_pinned() {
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
        let mut differing: Vec<(String, StudyKind, StudyKind)> = Vec::new();
        for k in StudyKind::all() {
            let schema = object(k.dispatch(WireSchema).to_value());
            if let Some(Value::Object(p)) = schema.get("properties") {
                for (name, v) in p {
                    let v = strip(v);
                    if let Some((_, other, w)) = seen.iter().find(|(n, _, _)| n == name) {
                        if &v != w {
                            differing.push((name.clone(), k, *other));
                        }
                    } else {
                        seen.push((name.clone(), k, v));
                    }
                }
            }
        }
        assert!(seen.len() > 5);
        // A field typed differently by two kinds is pinned to each kind's
        // type in that kind's rule.
        let schema: Value = serde_json::from_str(&study_schema_json()).unwrap();
        for (name, a, b) in &differing {
            for k in [a, b] {
                let rule = schema["allOf"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|r| r["if"]["properties"]["kind"]["const"] == json!(k.wire_name()))
                    .unwrap();
                let own = object(k.dispatch(WireSchema).to_value())["properties"][name].clone();
                assert_eq!(
                    rule["then"]["properties"][name], own,
                    "field {name} of {k} is not pinned to its own type"
                );
            }
        }
    }
}
