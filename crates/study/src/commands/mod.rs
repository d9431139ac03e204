//! The commands of the `rockfrag` binary as requests: each struct holds one command's
//! options (with the `clap` feature they are its flags, with their help and defaults)
//! and one method runs it, so that the binary only parses and prints, and a library
//! user or a test runs exactly what the command runs.

pub mod case;
pub mod gmm;
pub mod learn;
pub mod pushover;
pub mod select;
pub mod simulate;
pub mod synth;

/// A flag's value parser: a positive finite number.
pub fn positive(s: &str) -> std::result::Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("must be positive, got {v}")),
        Err(e) => Err(format!("{s:?} is not a number: {e}")),
    }
}

/// A flag's value parser: a finite number >= 0 (an axial load in compression).
pub fn non_negative(s: &str) -> std::result::Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        Ok(v) => Err(format!("must be >= 0 (compression), got {v}")),
        Err(e) => Err(format!("{s:?} is not a number: {e}")),
    }
}

/// What a command prints: its JSON or text for stdout, and warnings for stderr.
#[derive(Debug, Clone, PartialEq)]
pub struct Printed {
    /// stdout.
    pub stdout: String,
    /// Lines for stderr, as printed (warnings begin `rockfrag: warning:`).
    pub stderr: Vec<String>,
}

impl Printed {
    /// Pretty JSON with a newline, no warnings.
    pub fn json(v: &serde_json::Value) -> crate::Result<Printed> {
        Ok(Printed { stdout: format!("{}\n", serde_json::to_string_pretty(v)?), stderr: Vec::new() })
    }

    /// Text, no warnings.
    pub fn text(s: String) -> Printed {
        Printed { stdout: s, stderr: Vec::new() }
    }

    /// Adds a warning line (`rockfrag: warning: ...`).
    pub fn warn(&mut self, w: String) {
        self.stderr.push(format!("rockfrag: warning: {w}"));
    }
}
