//! The embedded FEMA P695 record suite and directory loading.
//!
//! The crate ships the 100 horizontal components of the FEMA P695 (2009) far-field (44)
//! and near-field (56, half pulse-like) sets as gzip-compressed AT2 files with their
//! metadata (`data/fema-p695/records.csv`, origin and licence in `SOURCE.md`). They are
//! compiled into the library, so the default study needs no files at run time.

use crate::error::{MotionError, Result};
use crate::record::{Record, decode, parse_peer, read_record};
use std::path::Path;

include!(concat!(env!("OUT_DIR"), "/embedded.rs"));

/// One record of a suite with its metadata.
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteRecord {
    /// The record (name = file name, e.g. `FF01a_RSN953_NORTHR_MUL009.AT2`).
    pub record: Record,
    /// `far-field`, `near-field-pulse` or `near-field-no-pulse` (empty if unknown).
    pub set: String,
    /// Event name.
    pub event: String,
    /// Moment magnitude (NaN-free: 0 when unknown).
    pub magnitude: f64,
    /// Station name.
    pub station: String,
}

/// The `records.csv` table of the embedded suite.
pub fn embedded_metadata() -> &'static str {
    EMBEDDED_METADATA
}

/// Decodes the embedded suite, in file-name order.
pub fn embedded_suite() -> Result<Vec<SuiteRecord>> {
    let mut meta = std::collections::BTreeMap::new();
    let mut rdr = csv::Reader::from_reader(EMBEDDED_METADATA.as_bytes());
    let headers = rdr.headers().map_err(|e| csv_err(e.to_string()))?.clone();
    let col = |name: &str| headers.iter().position(|h| h == name).ok_or_else(|| csv_err(format!("no column {name}")));
    let (cf, cs, ce, cm, cst) = (col("file")?, col("set")?, col("event")?, col("magnitude")?, col("station")?);
    for row in rdr.records() {
        let row = row.map_err(|e| csv_err(e.to_string()))?;
        let get = |i: usize| row.get(i).unwrap_or("").to_string();
        let mag = row.get(cm).and_then(|m| m.parse::<f64>().ok()).filter(|m| m.is_finite()).unwrap_or(0.0);
        meta.insert(get(cf), (get(cs), get(ce), mag, get(cst)));
    }
    EMBEDDED
        .iter()
        .map(|(name, bytes)| {
            let text = decode(bytes, true).map_err(|e| csv_err(format!("{name}: {e}")))?;
            let record = parse_peer(&text, name)?;
            let (set, event, magnitude, station) = meta.get(*name).cloned().unwrap_or_default();
            Ok(SuiteRecord { record, set, event, magnitude, station })
        })
        .collect()
}

fn csv_err(message: String) -> MotionError {
    MotionError::Parse { source_name: "records.csv".into(), line: 0, message }
}

/// Reads every `*.AT2` and `*.AT2.gz` file of `dir` (not recursive), sorted by file
/// name. An empty directory is an error; the first unreadable record stops the load
/// with its file named.
pub fn load_record_dir(dir: &Path) -> Result<Vec<Record>> {
    let entries = std::fs::read_dir(dir).map_err(|source| MotionError::Io { path: dir.to_path_buf(), source })?;
    let mut paths: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let n = p.file_name().map(|n| n.to_string_lossy().to_ascii_uppercase()).unwrap_or_default();
            n.ends_with(".AT2") || n.ends_with(".AT2.GZ")
        })
        .collect();
    paths.sort();
    if paths.is_empty() {
        return Err(MotionError::EmptyRecordDir(dir.to_path_buf()));
    }
    paths.iter().map(|p| read_record(p)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_suite_is_complete() {
        let s = embedded_suite().unwrap();
        assert_eq!(s.len(), 100);
        assert_eq!(s.iter().filter(|r| r.set == "far-field").count(), 44);
        assert_eq!(s.iter().filter(|r| r.set == "near-field-pulse").count(), 28);
        let ff01a = &s[0];
        assert_eq!(ff01a.record.name, "FF01a_RSN953_NORTHR_MUL009.AT2");
        assert_eq!(ff01a.record.npts(), 2999);
        assert!((ff01a.magnitude - 6.7).abs() < 1e-12);
    }

    #[test]
    fn an_empty_record_folder_is_named_as_such() {
        let d = std::env::temp_dir().join(format!("rockfrag-emptyrec-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let e = load_record_dir(&d).unwrap_err().to_string();
        assert_eq!(e, format!("{}: no *.AT2 or *.AT2.gz record in this folder", d.display()));
        std::fs::remove_dir_all(&d).ok();
    }
}
