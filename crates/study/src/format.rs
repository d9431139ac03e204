//! Number formatting of every table and JSON file a study writes.

/// A float for CSV with full round-trip precision (Rust's shortest representation);
/// an empty cell where it is not finite (never NaN in an output).
pub fn num(x: f64) -> String {
    if x.is_finite() { format!("{x}") } else { String::new() }
}

/// A float as JSON, `null` where not finite (never NaN in an output).
pub fn json_num(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64(x).map(serde_json::Value::Number).unwrap_or(serde_json::Value::Null)
}
