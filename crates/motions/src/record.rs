//! Record readers: PEER AT2/VT2/DT2 in every header style found in the wild, and plain
//! text columns.
//!
//! Header styles handled (all seen in genuine files, see `tests/data/at2-samples`):
//! * NGA-West2: `NPTS=   5372, DT=   .0100 SEC,` (optionally followed by filter text),
//! * newer NGA-West2: `NPTS=  16396, DT=   0.005 SEC` without the comma,
//! * NGA-West1: `4096    0.0100    NPTS, DT`,
//! * pre-NGA PEER: `NPTS=  4000, DT= .01000 SEC`,
//! * free-text headers whose NPTS line follows the same forms.
//!
//! The NPTS/DT line is the first of the first 12 lines that contains the word `NPTS`;
//! the lines before it are the header. The series kind comes from the header words
//! ACCELERATION, VELOCITY or DISPLACEMENT (else from the file extension AT2/VT2/DT2), and
//! the units from `UNITS OF X` or `UNITS ARE (X)`; where a header names no unit, the PEER
//! defaults apply (g, cm/s, cm). Every value after the NPTS line is read; a count that
//! differs from NPTS is an error, never a silently shortened record.

use crate::STANDARD_GRAVITY_M_S2;
use crate::error::{MotionError, Result};
use std::io::Read;
use std::path::Path;

/// What a PEER series holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SeriesKind {
    /// Ground acceleration (AT2).
    Acceleration,
    /// Ground velocity (VT2).
    Velocity,
    /// Ground displacement (DT2).
    Displacement,
}

/// The unit a file states for its values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SeriesUnit {
    /// Standard gravity, 9.80665 m/s^2.
    G,
    /// cm/s^2 (gal).
    CmPerS2,
    /// m/s^2.
    MPerS2,
    /// cm/s.
    CmPerS,
    /// m/s.
    MPerS,
    /// cm.
    Cm,
    /// m.
    M,
}

impl SeriesUnit {
    /// Factor that converts a value in this unit to SI (m/s^2, m/s or m).
    pub fn to_si(self) -> f64 {
        match self {
            SeriesUnit::G => STANDARD_GRAVITY_M_S2,
            SeriesUnit::CmPerS2 | SeriesUnit::CmPerS | SeriesUnit::Cm => 0.01,
            SeriesUnit::MPerS2 | SeriesUnit::MPerS | SeriesUnit::M => 1.0,
        }
    }

    /// The kind of quantity this unit measures.
    pub fn kind(self) -> SeriesKind {
        match self {
            SeriesUnit::G | SeriesUnit::CmPerS2 | SeriesUnit::MPerS2 => SeriesKind::Acceleration,
            SeriesUnit::CmPerS | SeriesUnit::MPerS => SeriesKind::Velocity,
            SeriesUnit::Cm | SeriesUnit::M => SeriesKind::Displacement,
        }
    }

    /// Parses a unit word as it appears in headers and on the command line
    /// (`g`, `cm/s/s`, `cm/sec/sec`, `gal`, `m/s2`, `cm/s`, `m`, ...).
    pub fn parse(word: &str) -> Option<SeriesUnit> {
        let w = word
            .trim_matches(|c: char| c == '.' || c == ',' || c == '(' || c == ')' || c == ':')
            .to_ascii_uppercase()
            .replace("SEC", "S")
            .replace("^2", "2")
            .replace("**2", "2");
        Some(match w.as_str() {
            "G" | "GS" => SeriesUnit::G,
            "CM/S/S" | "CM/S2" | "GAL" | "CMS2" => SeriesUnit::CmPerS2,
            "M/S/S" | "M/S2" => SeriesUnit::MPerS2,
            "CM/S" => SeriesUnit::CmPerS,
            "M/S" => SeriesUnit::MPerS,
            "CM" => SeriesUnit::Cm,
            "M" => SeriesUnit::M,
            _ => return None,
        })
    }

    fn default_for(kind: SeriesKind) -> SeriesUnit {
        match kind {
            SeriesKind::Acceleration => SeriesUnit::G,
            SeriesKind::Velocity => SeriesUnit::CmPerS,
            SeriesKind::Displacement => SeriesUnit::Cm,
        }
    }
}

/// Metadata read from a record's header lines.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Header {
    /// The header lines before the NPTS line, as written (trailing blanks removed).
    pub lines: Vec<String>,
    /// Event name (first comma field of line 2), empty when unknown.
    pub event: String,
    /// Station name, empty when unknown.
    pub station: String,
    /// Component (azimuth or direction label), empty when unknown.
    pub component: String,
    /// Unit stated in the header, or the PEER default for the kind.
    pub unit: Option<SeriesUnit>,
}

/// A uniformly sampled series of any kind in SI units, as read from a PEER file.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    /// Name of the record (usually the file name).
    pub name: String,
    /// Header metadata.
    pub header: Header,
    /// What the values are.
    pub kind: SeriesKind,
    /// Sampling interval, s.
    pub dt_s: f64,
    /// Values in SI: m/s^2, m/s or m according to `kind`.
    pub values_si: Vec<f64>,
}

/// A ground-acceleration record in SI units: the input of every analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Name of the record (usually the file name without directories).
    pub name: String,
    /// Header metadata.
    pub header: Header,
    /// Sampling interval, s.
    dt_s: f64,
    /// Ground acceleration samples, m/s^2.
    accel_m_s2: Vec<f64>,
}

impl Record {
    /// The record with every sample rounded to the nearest f32 (about 7 significant
    /// digits, what an AT2 file keeps): the form in which a study stores simulated
    /// motions, exactly, in half the space.
    pub fn rounded_to_f32(mut self) -> Record {
        for v in &mut self.accel_m_s2 {
            *v = f64::from(*v as f32);
        }
        self
    }

    /// Builds a record from samples in m/s^2, checking `dt_s > 0`, at least two samples
    /// and finite values.
    pub fn new(name: impl Into<String>, dt_s: f64, accel_m_s2: Vec<f64>) -> Result<Record> {
        let name = name.into();
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(MotionError::InvalidParameter {
                name: "dt_s",
                value: dt_s,
                reason: "the time step must be positive and finite",
            });
        }
        if accel_m_s2.len() < 2 {
            return Err(MotionError::Parse {
                source_name: name,
                line: 0,
                message: format!("a record needs at least 2 samples, got {}", accel_m_s2.len()),
            });
        }
        if let Some((index, &value)) = accel_m_s2.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(MotionError::NonFinite { source_name: name, index, value });
        }
        Ok(Record { name, header: Header::default(), dt_s, accel_m_s2 })
    }

    /// Sampling interval, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Ground acceleration samples, m/s^2.
    pub fn accel_m_s2(&self) -> &[f64] {
        &self.accel_m_s2
    }

    /// Number of samples.
    pub fn npts(&self) -> usize {
        self.accel_m_s2.len()
    }

    /// Duration (npts - 1) dt, s.
    pub fn duration_s(&self) -> f64 {
        (self.npts() - 1) as f64 * self.dt_s
    }

    /// The record as a PEER NGA-West2 AT2 file (acceleration in g, five values a line
    /// in exponent notation with ten significant digits), which [`parse_peer`] reads
    /// back to within 5e-10 relative. `description` becomes the second header line.
    pub fn to_peer_at2(&self, description: &str) -> String {
        let mut out = Vec::with_capacity(self.accel_m_s2.len() * 17 + description.len() + 128);
        // Writing into a Vec cannot fail.
        let _ = self.write_peer_at2(&mut out, description);
        // Valid UTF-8: the header came from a String and the numbers are ASCII.
        String::from_utf8(out).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
    }

    /// [`Record::to_peer_at2`] streamed into `w` (a file, say) through a 64 KiB buffer,
    /// without the whole text in memory.
    pub fn write_peer_at2(&self, w: &mut impl std::io::Write, description: &str) -> std::io::Result<()> {
        let g = crate::STANDARD_GRAVITY_M_S2;
        let desc: String = description.chars().filter(|c| *c != '\n' && *c != '\r').collect();
        let mut buf: Vec<u8> = Vec::with_capacity(1 << 16);
        buf.extend_from_slice(b"PEER NGA STRONG MOTION DATABASE RECORD\n");
        buf.extend_from_slice(desc.as_bytes());
        buf.extend_from_slice(b"\nACCELERATION TIME SERIES IN UNITS OF G\n");
        buf.extend_from_slice(format!("NPTS= {:7}, DT= {} SEC,\n", self.accel_m_s2.len(), self.dt_s).as_bytes());
        for chunk in self.accel_m_s2.chunks(5) {
            for v in chunk {
                buf.push(b' ');
                push_sci10(&mut buf, v / g);
            }
            buf.push(b'\n');
            if buf.len() > (1 << 16) - 128 {
                w.write_all(&buf)?;
                buf.clear();
            }
        }
        w.write_all(&buf)
    }

    /// The record multiplied by `factor` (amplitude scaling; the study scales by
    /// Sa(1.0 s) factors, section 3.2). The factor must be positive and finite.
    pub fn scaled(&self, factor: f64) -> Result<Record> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(MotionError::InvalidParameter {
                name: "scale_factor",
                value: factor,
                reason: "a scale factor must be positive and finite",
            });
        }
        let mut r = self.clone();
        r.accel_m_s2.iter_mut().for_each(|a| *a *= factor);
        Ok(r)
    }
}

/// Appends `x` exactly as `format!("{x:>16.9E}")` would (ten significant digits,
/// right-aligned in 16 columns), at a fraction of its cost: the AT2 writer's hot path.
///
/// The value is scaled by an exact power of ten (10^k, |k| <= 22, one rounding) to
/// the ten-digit integer range and rounded. The rounding is decided on the f64 product
/// only when that product is more than 1e-4 away from a rounding tie (its error is below
/// 2e-6); every other value (ties or near-ties, zero, subnormal, huge or non-finite
/// values) is formatted by the standard library, so the text is identical in all cases.
fn push_sci10(s: &mut Vec<u8>, x: f64) {
    const POW10: [f64; 23] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19,
        1e20, 1e21, 1e22,
    ];
    let fast = (|| {
        let a = x.abs();
        if !(a.is_normal() && (1e-13..1e13).contains(&a)) {
            return None;
        }
        // The decimal exponent from the binary one (log10 2 = 0.30103; off by at most
        // one, corrected below).
        let e2 = ((a.to_bits() >> 52) & 0x7ff) as i32 - 1023;
        let mut e = (e2 as f64 * std::f64::consts::LOG10_2).floor() as i32;
        // Scaled into [1e9, 1e10): a * 10^(9 - e), the power exact.
        let scale = |e: i32| {
            let k = 9 - e;
            let p = *POW10.get(k.unsigned_abs() as usize)?;
            Some(if k >= 0 { a * p } else { a / p })
        };
        let mut y = scale(e)?;
        while y >= 1e10 {
            e += 1;
            y = scale(e)?;
        }
        while y < 1e9 {
            e -= 1;
            y = scale(e)?;
        }
        let fl = y as u64;
        let frac = y - fl as f64;
        if (frac - 0.5).abs() < 1e-4 {
            return None;
        }
        let mut m = if frac > 0.5 { fl + 1 } else { fl };
        if m == 10_000_000_000 {
            m = 1_000_000_000;
            e += 1;
        }
        Some((m, e))
    })();
    let Some((m, e)) = fast else {
        s.extend_from_slice(format!("{x:>16.9E}").as_bytes());
        return;
    };
    // Sign, d.ddddddddd, 'E', exponent: at most 1 + 11 + 1 + 3 characters.
    let mut buf = [b' '; 16];
    let mut digits = [0u8; 10];
    let mut rest = m;
    for d in digits.iter_mut().rev() {
        *d = b'0' + (rest % 10) as u8;
        rest /= 10;
    }
    let ea = e.unsigned_abs();
    let len = usize::from(x < 0.0) + 12 + usize::from(e < 0) + if ea >= 10 { 2 } else { 1 };
    let mut i = 16 - len;
    if x < 0.0 {
        buf[i] = b'-';
        i += 1;
    }
    buf[i] = digits[0];
    buf[i + 1] = b'.';
    buf[i + 2..i + 11].copy_from_slice(&digits[1..]);
    buf[i + 11] = b'E';
    i += 12;
    if e < 0 {
        buf[i] = b'-';
        i += 1;
    }
    if ea >= 10 {
        buf[i] = b'0' + (ea / 10) as u8;
        i += 1;
    }
    buf[i] = b'0' + (ea % 10) as u8;
    s.extend_from_slice(&buf);
}

fn parse_err(source_name: &str, line: usize, message: impl Into<String>) -> MotionError {
    MotionError::Parse { source_name: source_name.to_string(), line, message: message.into() }
}

fn parse_number(tok: &str) -> Option<f64> {
    let v: f64 = match tok.parse() {
        Ok(v) => v,
        Err(_) => tok.replace(['D', 'd'], "E").parse().ok()?,
    };
    Some(v)
}

/// First number after `key` in `line` (e.g. `NPTS=` or `DT=`).
fn number_after<'a>(line: &'a str, key: &str) -> Option<&'a str> {
    let upper = line.to_ascii_uppercase();
    let pos = upper.find(key)? + key.len();
    let rest = line[pos..].trim_start();
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == '+' || c == 'E' || c == 'e'))
        .unwrap_or(rest.len());
    Some(&rest[..end])
}

fn kind_from_name(name: &str) -> Option<SeriesKind> {
    let upper = name.to_ascii_uppercase();
    let stem = upper.strip_suffix(".GZ").unwrap_or(&upper);
    if stem.ends_with(".AT2") {
        Some(SeriesKind::Acceleration)
    } else if stem.ends_with(".VT2") {
        Some(SeriesKind::Velocity)
    } else if stem.ends_with(".DT2") {
        Some(SeriesKind::Displacement)
    } else {
        None
    }
}

fn unit_from_header(text: &str) -> Option<SeriesUnit> {
    let upper = text.to_ascii_uppercase();
    for key in ["UNITS OF", "UNITS ARE", "UNITS:", "UNIT:", "IN UNITS"] {
        if let Some(pos) = upper.find(key) {
            let rest = &upper[pos + key.len()..];
            if let Some(u) = rest.split_whitespace().next().and_then(SeriesUnit::parse) {
                return Some(u);
            }
        }
    }
    None
}

fn metadata_from(line: &str) -> (String, String, String) {
    let fields: Vec<&str> = line.split(',').map(str::trim).filter(|f| !f.is_empty()).collect();
    match fields.len() {
        0 => (String::new(), String::new(), String::new()),
        1 | 2 => (fields[0].to_string(), fields.get(1).unwrap_or(&"").to_string(), String::new()),
        3 => (fields[0].to_string(), fields[1].to_string(), fields[2].to_string()),
        n => (fields[0].to_string(), fields[n - 2].to_string(), fields[n - 1].to_string()),
    }
}

/// Parses a PEER series (AT2, VT2 or DT2) of any header style. `source_name` names the
/// text in errors and decides the kind when the header does not (by its extension).
pub fn parse_peer_series(text: &str, source_name: &str) -> Result<TimeSeries> {
    let lines: Vec<&str> = text.split('\n').map(|l| l.trim_end_matches(['\r', ' ', '\t'])).collect();
    if lines.iter().all(|l| l.trim().is_empty()) {
        return Err(parse_err(source_name, 0, "empty file"));
    }
    let idx = lines
        .iter()
        .take(12)
        .position(|l| l.to_ascii_uppercase().split(|c: char| !c.is_ascii_alphanumeric()).any(|w| w == "NPTS"))
        .ok_or_else(|| parse_err(source_name, 0, "no line with NPTS in the first 12 lines: not a PEER record"))?;
    let npts_line = lines[idx];
    let lineno = idx + 1;
    let upper = npts_line.to_ascii_uppercase();
    let (npts_tok, dt_tok) = if upper.contains("NPTS=") || upper.contains("NPTS =") {
        let key_n = if upper.contains("NPTS=") { "NPTS=" } else { "NPTS =" };
        let n = number_after(npts_line, key_n);
        let d = if upper.contains("DT=") {
            number_after(npts_line, "DT=")
        } else if upper.contains("DT =") {
            number_after(npts_line, "DT =")
        } else {
            None
        };
        (n, d)
    } else {
        let mut toks = npts_line.split_whitespace();
        (toks.next(), toks.next())
    };
    let npts_tok =
        npts_tok.filter(|t| !t.is_empty()).ok_or_else(|| parse_err(source_name, lineno, "NPTS is missing"))?;
    let npts: i64 = npts_tok
        .trim_end_matches(',')
        .parse()
        .map_err(|_| parse_err(source_name, lineno, format!("NPTS {npts_tok:?} is not an integer")))?;
    if npts <= 0 {
        return Err(parse_err(source_name, lineno, format!("NPTS = {npts} must be positive")));
    }
    let dt_tok = dt_tok
        .map(|t| t.trim_end_matches(','))
        .filter(|t| !t.is_empty())
        .ok_or_else(|| parse_err(source_name, lineno, "DT is missing"))?;
    let dt =
        parse_number(dt_tok).ok_or_else(|| parse_err(source_name, lineno, format!("DT {dt_tok:?} is not a number")))?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(parse_err(source_name, lineno, format!("DT = {dt} must be positive")));
    }
    let header_text = lines[..idx].join("\n");
    let header_upper = header_text.to_ascii_uppercase();
    let kind = if header_upper.contains("ACCELERATION") {
        SeriesKind::Acceleration
    } else if header_upper.contains("VELOCITY") {
        SeriesKind::Velocity
    } else if header_upper.contains("DISPLACEMENT") {
        SeriesKind::Displacement
    } else {
        kind_from_name(source_name).ok_or_else(|| {
            parse_err(
                source_name,
                0,
                "the header names no ACCELERATION, VELOCITY or DISPLACEMENT and the extension is not AT2/VT2/DT2",
            )
        })?
    };
    let unit = match unit_from_header(&header_text) {
        Some(u) if u.kind() != kind => {
            return Err(parse_err(source_name, 0, format!("the header's unit {u:?} does not measure {kind:?}")));
        }
        Some(u) => u,
        None => SeriesUnit::default_for(kind),
    };
    let npts = npts as usize;
    let mut values = Vec::with_capacity(npts);
    for (k, line) in lines.iter().enumerate().skip(idx + 1) {
        let mut col = 0usize;
        let bytes = line.as_bytes();
        while col < bytes.len() {
            if bytes[col].is_ascii_whitespace() {
                col += 1;
                continue;
            }
            let start = col;
            while col < bytes.len() && !bytes[col].is_ascii_whitespace() {
                col += 1;
            }
            let tok = &line[start..col];
            let v = parse_number(tok).ok_or_else(|| {
                parse_err(source_name, k + 1, format!("column {}: {tok:?} is not a number", start + 1))
            })?;
            if !v.is_finite() {
                return Err(parse_err(
                    source_name,
                    k + 1,
                    format!("column {}: value {tok:?} is not finite", start + 1),
                ));
            }
            values.push(v * unit.to_si());
        }
    }
    if values.len() != npts {
        return Err(parse_err(
            source_name,
            lineno,
            format!("NPTS = {npts} but the file holds {} values", values.len()),
        ));
    }
    let (event, station, component) = metadata_from(lines.get(1).filter(|_| idx >= 2).copied().unwrap_or(""));
    let header = Header {
        lines: lines[..idx].iter().map(|s| s.to_string()).collect(),
        event,
        station,
        component,
        unit: Some(unit),
    };
    Ok(TimeSeries { name: source_name.to_string(), header, kind, dt_s: dt, values_si: values })
}

/// Parses a PEER acceleration record (AT2). A velocity or displacement file is an error.
pub fn parse_peer(text: &str, source_name: &str) -> Result<Record> {
    let s = parse_peer_series(text, source_name)?;
    into_record(s)
}

fn into_record(s: TimeSeries) -> Result<Record> {
    if s.kind != SeriesKind::Acceleration {
        return Err(parse_err(&s.name, 0, format!("holds {:?}, not an acceleration record", s.kind)));
    }
    let mut r = Record::new(s.name, s.dt_s, s.values_si)?;
    r.header = s.header;
    Ok(r)
}

/// Parses a plain text record: one value per line, or two columns `time value` (whose
/// time column must step by `dt_s`, to 1e-6 relative). Blank lines and lines starting
/// with `#` are skipped. `unit` must be an acceleration unit.
pub fn parse_plain(text: &str, source_name: &str, dt_s: f64, unit: SeriesUnit) -> Result<Record> {
    if unit.kind() != SeriesKind::Acceleration {
        return Err(parse_err(source_name, 0, format!("unit {unit:?} is not an acceleration unit")));
    }
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(MotionError::InvalidParameter {
            name: "dt_s",
            value: dt_s,
            reason: "the time step must be positive and finite",
        });
    }
    let mut values = Vec::new();
    let mut first_t: Option<f64> = None;
    let mut columns: Option<usize> = None;
    for (k, raw) in text.split('\n').enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let toks: Vec<&str> =
            line.split(|c: char| c.is_whitespace() || c == ',' || c == ';').filter(|t| !t.is_empty()).collect();
        if toks.is_empty() {
            continue;
        }
        match columns {
            None => columns = Some(toks.len()),
            Some(c) if c != toks.len() => {
                return Err(parse_err(
                    source_name,
                    k + 1,
                    format!("{} columns where earlier lines have {c}", toks.len()),
                ));
            }
            _ => {}
        }
        if toks.len() > 2 {
            return Err(parse_err(source_name, k + 1, "a plain record has one or two columns"));
        }
        let mut nums = [0.0; 2];
        for (j, t) in toks.iter().enumerate() {
            let v = parse_number(t)
                .ok_or_else(|| parse_err(source_name, k + 1, format!("column {}: {t:?} is not a number", j + 1)))?;
            if !v.is_finite() {
                return Err(parse_err(source_name, k + 1, format!("column {}: {t:?} is not finite", j + 1)));
            }
            nums[j] = v;
        }
        if toks.len() == 2 {
            let t0 = *first_t.get_or_insert(nums[0]);
            let expect = t0 + values.len() as f64 * dt_s;
            if (nums[0] - expect).abs() > 1e-6 * dt_s.max(expect.abs()) + 1e-9 {
                return Err(parse_err(
                    source_name,
                    k + 1,
                    format!("time {} where the step dt = {dt_s} s gives {expect}", nums[0]),
                ));
            }
            values.push(nums[1] * unit.to_si());
        } else {
            values.push(nums[0] * unit.to_si());
        }
    }
    if values.is_empty() {
        return Err(parse_err(source_name, 0, "empty file"));
    }
    Record::new(source_name, dt_s, values)
}

fn read_text(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|source| MotionError::Io { path: path.to_path_buf(), source })?;
    let is_gz = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gz"));
    decode(&bytes, is_gz).map_err(|source| MotionError::Io { path: path.to_path_buf(), source })
}

pub(crate) fn decode(bytes: &[u8], gz: bool) -> std::io::Result<String> {
    if gz {
        let mut out = Vec::new();
        flate2::read::GzDecoder::new(bytes).read_to_end(&mut out)?;
        Ok(String::from_utf8_lossy(&out).into_owned())
    } else {
        Ok(String::from_utf8_lossy(bytes).into_owned())
    }
}

fn display_name(path: &Path) -> String {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| path.display().to_string());
    name.strip_suffix(".gz").map(str::to_string).unwrap_or(name)
}

/// Reads a PEER series (AT2, VT2, DT2, optionally `.gz`) from a file. Errors name the
/// file's path.
pub fn read_series(path: &Path) -> Result<TimeSeries> {
    let text = read_text(path)?;
    let mut s = parse_peer_series(&text, &path.display().to_string())?;
    s.name = display_name(path);
    Ok(s)
}

/// Reads a PEER acceleration record (`.AT2` or `.AT2.gz`) from a file.
pub fn read_record(path: &Path) -> Result<Record> {
    let text = read_text(path)?;
    let mut r = into_record(parse_peer_series(&text, &path.display().to_string())?)?;
    r.name = display_name(path);
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn sci10(x: f64) -> String {
        let mut s = Vec::new();
        push_sci10(&mut s, x);
        String::from_utf8(s).expect("ASCII")
    }

    /// The fast AT2 number writer against the standard library's `{:>16.9E}` on the
    /// edge cases: ties (an exactly representable half), rounding up to the next power
    /// of ten, powers of ten, zero, subnormal, huge and non-finite values.
    #[test]
    fn at2_number_text_equals_the_standard_formatting() {
        let cases = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            1e-13,
            9.99999999e-14,
            1e13,
            1234567890.5,
            -1234567890.5,
            1234567891.5,
            9.99999999996,
            9.99999999994,
            -9.999999999951,
            0.99999999995,
            1e-9,
            1e-10,
            12345.678905,
            5e-324,
            1e-300,
            1e300,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for x in cases {
            assert_eq!(sci10(x), format!("{x:>16.9E}"), "{x:e}");
        }
        // 200 000 accelerations of a record's range (1e-8 to 10 g), SplitMix64 bits.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..200_000 {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^= z >> 31;
            let u = (z >> 11) as f64 / (1u64 << 53) as f64;
            let x = 10f64.powf(-8.0 + 9.0 * u) * if z & 1 == 1 { -1.0 } else { 1.0 };
            assert_eq!(sci10(x), format!("{x:>16.9E}"), "{x:e}");
        }
    }

    proptest::proptest! {
        #[test]
        fn at2_number_text_equals_the_standard_formatting_everywhere(
            mant in 1.0f64..10.0, exp in -16i32..16, neg in proptest::bool::ANY, bits in 0u64..4096,
        ) {
            // Values at every scale, and their neighbours a few ulps apart.
            let x = mant * 10f64.powi(exp) * if neg { -1.0 } else { 1.0 };
            let y = f64::from_bits(x.to_bits() ^ (bits & 0xff));
            proptest::prop_assert_eq!(sci10(x), format!("{x:>16.9E}"));
            proptest::prop_assert_eq!(sci10(y), format!("{y:>16.9E}"));
        }
    }

    #[test]
    fn nga_west2_header() {
        let text = "PEER NGA STRONG MOTION DATABASE RECORD\nImperial Valley-02, 5/19/1940, El Centro Array #9, 180\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=      3, DT=   .0100 SEC,   \n   .1000000E+00  -.2000000E+00   .5000000E-01\n";
        let r = parse_peer(text, "x.AT2").unwrap();
        assert_eq!(r.npts(), 3);
        assert_relative_eq!(r.dt_s(), 0.01);
        assert_relative_eq!(r.accel_m_s2()[1], -0.2 * 9.80665);
        assert_eq!(r.header.event, "Imperial Valley-02");
        assert_eq!(r.header.station, "El Centro Array #9");
        assert_eq!(r.header.component, "180");
    }

    #[test]
    fn nga_west1_header_and_crcrlf() {
        let text = "PEER NGA STRONG MOTION DATABASE RECORD\r\r\nKOBE 01/16/95 2046, NISHI-AKASHI, 090 (CUE)\r\r\nACCELERATION TIME HISTORY IN UNITS OF G\r\r\n2    0.0050    NPTS, DT\r\r\n   0.233833E-06  -0.1E-01\r\r\n";
        let r = parse_peer(text, "NIS090.AT2").unwrap();
        assert_eq!(r.npts(), 2);
        assert_relative_eq!(r.dt_s(), 0.005);
        assert_eq!(r.header.station, "NISHI-AKASHI");
    }

    #[test]
    fn displacement_in_cm() {
        let text = "PEER\nX, Y, Z\nDISPLACEMENT TIME HISTORY IN UNITS OF CM. FILTER POINTS\nNPTS=  2, DT= .01000 SEC\n 1.0 2.5\n";
        let s = parse_peer_series(text, "x.DT2").unwrap();
        assert_eq!(s.kind, SeriesKind::Displacement);
        assert_relative_eq!(s.values_si[1], 0.025);
        assert!(parse_peer(text, "x.DT2").is_err());
    }

    #[test]
    fn errors_name_line() {
        let base = "A\nB, C, D\nACCELERATION IN UNITS OF G\n";
        let e = parse_peer(&format!("{base}NPTS= 3, DT= .01\n 1 2 x\n"), "f.AT2").unwrap_err().to_string();
        assert!(e.contains("f.AT2:5") && e.contains("column 6") && e.contains("\"x\""), "{e}");
        let e = parse_peer(&format!("{base}NPTS= 3, DT= .01\n 1 2\n"), "f.AT2").unwrap_err().to_string();
        assert!(e.contains("NPTS = 3 but the file holds 2 values"), "{e}");
        let e = parse_peer(&format!("{base}NPTS= 2, DT= -.01\n 1 2\n"), "f.AT2").unwrap_err().to_string();
        assert!(e.contains("f.AT2:4") && e.contains("DT"), "{e}");
        let e = parse_peer(&format!("{base}NPTS= 2\n 1 2\n"), "f.AT2").unwrap_err().to_string();
        assert!(e.contains("DT is missing"), "{e}");
        let e = parse_peer(&format!("{base}NPTS= 2, DT=.01\n 1 NaN\n"), "f.AT2").unwrap_err().to_string();
        assert!(e.contains("not finite"), "{e}");
        let e = parse_peer("", "f.AT2").unwrap_err().to_string();
        assert!(e.contains("empty"), "{e}");
    }

    #[test]
    fn plain_two_columns() {
        let r = parse_plain("# t a\n0.0 1.0\n0.02 2.0\n0.04 -1.0\n", "p.txt", 0.02, SeriesUnit::CmPerS2).unwrap();
        assert_eq!(r.npts(), 3);
        assert_relative_eq!(r.accel_m_s2()[1], 0.02);
        assert!(parse_plain("0 1\n0.03 2\n", "p.txt", 0.02, SeriesUnit::G).is_err());
        assert!(parse_plain("1\n2\n", "p.txt", 0.02, SeriesUnit::Cm).is_err());
    }

    #[test]
    fn unit_words() {
        assert_eq!(SeriesUnit::parse("CM/SEC/SEC"), Some(SeriesUnit::CmPerS2));
        assert_eq!(SeriesUnit::parse("(g)"), Some(SeriesUnit::G));
        assert_eq!(SeriesUnit::parse("CM."), Some(SeriesUnit::Cm));
        assert_eq!(SeriesUnit::parse("furlong"), None);
    }
}
