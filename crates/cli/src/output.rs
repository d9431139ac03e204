//! Printing JSON to stdout (the values themselves come from `rockfrag_study::outputs`).

/// Prints pretty JSON to stdout; a closed pipe is an error that `main` ends quietly.
pub fn print_json(v: &serde_json::Value) -> anyhow::Result<()> {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    writeln!(o, "{}", serde_json::to_string_pretty(v)?)?;
    Ok(())
}

/// A clap value parser: a positive finite number.
pub fn positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("must be positive, got {v}")),
        Err(e) => Err(format!("{s:?} is not a number: {e}")),
    }
}

/// A clap value parser: a finite number >= 0 (an axial load in compression).
pub fn non_negative(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        Ok(v) => Err(format!("must be >= 0 (compression), got {v}")),
        Err(e) => Err(format!("{s:?} is not a number: {e}")),
    }
}
