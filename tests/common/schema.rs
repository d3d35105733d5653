//! The part of JSON Schema (2020-12) that docs/summary.schema.json uses, to validate what
//! pbrcheck writes against what it documents: type, enum, required, properties,
//! additionalProperties (false), items, minItems, maxItems, minimum, oneOf and local $ref.

use serde_json::Value;

/// The schema documented under docs/.
pub fn summary_schema() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/summary.schema.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Every place where `value` breaks `schema` (a node of `root`), by JSON pointer.
pub fn violations(root: &Value, schema: &Value, value: &Value, at: &str) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(r) = schema.get("$ref").and_then(Value::as_str) {
        let target = root
            .pointer(r.trim_start_matches('#'))
            .unwrap_or_else(|| panic!("{at}: no {r} in the schema"));
        return violations(root, target, value, at);
    }
    if let Some(options) = schema.get("oneOf").and_then(Value::as_array) {
        let fits = options
            .iter()
            .filter(|o| violations(root, o, value, at).is_empty())
            .count();
        if fits != 1 {
            out.push(format!(
                "{at}: fits {fits} of oneOf's {} options",
                options.len()
            ));
        }
    }
    if let Some(t) = schema.get("type") {
        let types: Vec<&str> = match t {
            Value::String(s) => vec![s.as_str()],
            Value::Array(a) => a.iter().filter_map(Value::as_str).collect(),
            _ => vec![],
        };
        let is = |t: &str| match t {
            "object" => value.is_object(),
            "array" => value.is_array(),
            "string" => value.is_string(),
            "boolean" => value.is_boolean(),
            "null" => value.is_null(),
            "number" => value.is_number(),
            "integer" => value.is_u64() || value.is_i64(),
            _ => false,
        };
        if !types.iter().any(|t| is(t)) {
            out.push(format!("{at}: {value} is not {types:?}"));
            return out;
        }
    }
    if let Some(e) = schema.get("enum").and_then(Value::as_array) {
        if !e.contains(value) {
            out.push(format!("{at}: {value} is not one of {e:?}"));
        }
    }
    if let (Some(m), Some(x)) = (
        schema.get("minimum").and_then(Value::as_f64),
        value.as_f64(),
    ) {
        if x < m {
            out.push(format!("{at}: {x} < {m}"));
        }
    }
    if let (Some(m), Some(x)) = (
        schema.get("maximum").and_then(Value::as_f64),
        value.as_f64(),
    ) {
        if x > m {
            out.push(format!("{at}: {x} > {m}"));
        }
    }
    if let (Some(m), Some(x)) = (
        schema.get("exclusiveMinimum").and_then(Value::as_f64),
        value.as_f64(),
    ) {
        if x <= m {
            out.push(format!("{at}: {x} ≤ {m}"));
        }
    }
    if let Some(obj) = value.as_object() {
        let props = schema.get("properties").and_then(Value::as_object);
        for r in schema
            .get("required")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let r = r.as_str().unwrap();
            if !obj.contains_key(r) {
                out.push(format!("{at}: no {r:?}"));
            }
        }
        for (k, v) in obj {
            match props.and_then(|p| p.get(k)) {
                Some(s) => out.extend(violations(root, s, v, &format!("{at}/{k}"))),
                None if schema.get("additionalProperties") == Some(&Value::Bool(false)) => {
                    out.push(format!("{at}: {k:?} is not in the schema"))
                }
                None => {}
            }
        }
    }
    if let Some(items) = value.as_array() {
        let n = items.len() as u64;
        if schema
            .get("minItems")
            .and_then(Value::as_u64)
            .is_some_and(|m| n < m)
        {
            out.push(format!("{at}: {n} items, fewer than minItems"));
        }
        if schema
            .get("maxItems")
            .and_then(Value::as_u64)
            .is_some_and(|m| n > m)
        {
            out.push(format!("{at}: {n} items, more than maxItems"));
        }
        if let Some(s) = schema.get("items") {
            for (i, v) in items.iter().enumerate() {
                out.extend(violations(root, s, v, &format!("{at}/{i}")));
            }
        }
    }
    out
}

/// Panics with every violation when `value` breaks the schema node at `pointer` ("" for the
/// whole summary, "/$defs/scene" for a scene's).
pub fn assert_valid(value: &Value, pointer: &str) {
    let root = summary_schema();
    let schema = root.pointer(pointer).unwrap();
    let v = violations(&root, schema, value, "");
    assert!(
        v.is_empty(),
        "summary.json breaks docs/summary.schema.json:\n{}",
        v.join("\n")
    );
}
