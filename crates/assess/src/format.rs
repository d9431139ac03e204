//! Number formatting of every table and JSON file a study or an assessment writes.

/// A float for CSV with full round-trip precision (Rust's shortest representation),
/// with an exponent where the plain form would be long (below 1e-7 or from 1e16 in
/// magnitude: `5.6e-20`, not twenty zeros); an empty cell where it is not finite (never
/// NaN in an output).
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        String::new()
    } else if x != 0.0 && (x.abs() < 1e-7 || x.abs() >= 1e16) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A float as JSON, `null` where not finite (never NaN in an output).
pub fn json_num(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64(x).map(serde_json::Value::Number).unwrap_or(serde_json::Value::Null)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Plain where short, with an exponent where the plain form is long; every form
    /// reads back to the same number.
    #[test]
    fn numbers_print_short_and_round_trip() {
        assert_eq!(num(0.05), "0.05");
        assert_eq!(num(2.0), "2");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(1.5e-7), "0.00000015");
        assert_eq!(num(5.6e-20), "5.6e-20");
        assert_eq!(num(-3.25e-9), "-3.25e-9");
        assert_eq!(num(2.5e17), "2.5e17");
        assert_eq!(num(f64::NAN), "");
        for x in [5.6e-20, 1.234_567_890_123e-8, 0.1 + 0.2, 6.02e23] {
            assert_eq!(num(x).parse::<f64>().unwrap(), x);
        }
    }
}
