//! Printing a command's output (the values themselves come from the libraries).

/// Prints a command's output: its warnings to stderr, its text to stdout.
pub fn emit(p: rockfrag_study::commands::Printed) -> anyhow::Result<std::process::ExitCode> {
    use std::io::Write;
    for line in &p.stderr {
        eprintln!("{line}");
    }
    std::io::stdout().lock().write_all(p.stdout.as_bytes())?;
    Ok(std::process::ExitCode::SUCCESS)
}
