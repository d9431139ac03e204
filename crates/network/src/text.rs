//! Number and text formatting shared by the files and figures.

/// Shortest round-trip text of a number.
pub fn num(x: f64) -> String {
    format!("{x:?}")
}

/// A short number for axes and sentences: 1.2e9 as "1.200e9", 11159.2 as "11159",
/// 0.0123 as "0.0123".
pub fn short(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e5 || x.abs() < 1e-3 {
        format!("{x:.3e}")
    } else if x.abs() >= 100.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.4}").trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Escapes text for SVG and HTML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// A CSV cell, quoted when it needs to be.
pub fn cell(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}
