//! Printing JSON to stdout (the values themselves come from `rockfrag_study::outputs`).

/// Prints pretty JSON to stdout; a closed pipe is an error that `main` ends quietly.
pub fn print_json(v: &serde_json::Value) -> anyhow::Result<()> {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    writeln!(o, "{}", serde_json::to_string_pretty(v)?)?;
    Ok(())
}
