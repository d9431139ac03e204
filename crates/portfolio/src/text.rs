//! Number formatting and atomic file writes shared by the outputs and the figures.

use crate::error::{PortfolioError, Result};
use std::path::Path;

/// A float as text: shortest round-trip form, exponent form for tiny values.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        String::new()
    } else if x != 0.0 && (x.abs() < 1e-7 || x.abs() >= 1e16) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Writes `text` to `path` atomically (temporary file, then rename).
pub fn write_atomic(path: &Path, text: &str) -> Result<()> {
    let io = |source| PortfolioError::Io { path: path.to_path_buf(), source };
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d).map_err(io)?;
    }
    let tmp = path.with_extension(format!("{}.tmp", path.extension().and_then(|e| e.to_str()).unwrap_or("")));
    std::fs::write(&tmp, text).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}

/// The file name of `path` (the whole path when it has none): how the summary and the
/// page name the file an assumption is stated by.
pub fn file_name(path: &Path) -> String {
    path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_else(|| path.display().to_string())
}

/// The assumptions a CSV input states about itself (issue 42): its leading lines that
/// start with `#` are comments, and those of the form `# assumption: TEXT` are
/// assumptions baked into the file, which the run's `summary.json` (`assumed`) and
/// report repeat. Returns the assumptions, the text after the comment lines, and the
/// number of lines skipped (for line numbers in messages).
pub fn split_assumptions(text: &str) -> (Vec<String>, &str, usize) {
    let mut assumptions = Vec::new();
    let mut rest = text;
    let mut skipped = 0;
    while rest.starts_with('#') {
        let (line, tail) = rest.split_once('\n').unwrap_or((rest, ""));
        if let Some(a) = line.trim_start_matches('#').trim().strip_prefix("assumption:") {
            assumptions.push(a.trim().to_string());
        }
        rest = tail;
        skipped += 1;
    }
    (assumptions, rest, skipped)
}

#[cfg(test)]
mod tests {
    #[test]
    fn assumptions_are_read_from_the_leading_comment_lines() {
        let (a, rest, n) = super::split_assumptions("# a note\n# assumption: V_s30 360 m/s\nid,lon\n# not a comment\n");
        assert_eq!((a, rest, n), (vec!["V_s30 360 m/s".to_string()], "id,lon\n# not a comment\n", 2));
        assert_eq!(super::split_assumptions("id\n"), (vec![], "id\n", 0));
    }
}
