//! `rockfrag-outdir`: the output-directory rule of every rockfrag command that writes a
//! directory (`study`, `validate`, `assess`, `portfolio scenario` and `risk`; issue 42).
//!
//! A run records what it is and what it wrote in the directory's manifest,
//! [`MANIFEST`] (`.rockfrag-run.json`): the command, its options as JSON (the *key*),
//! and, once it completes, the files it wrote. Before a run writes anything,
//! [`claim`] reads the directory:
//! - missing or empty: it is created and claimed;
//! - the manifest of the same command and key: a rerun of the same (a resumed study,
//!   the same assessment again), claimed, nothing removed;
//! - the manifest of another command or key: refused, naming the command and the
//!   options that differ, unless `overwrite`; with `overwrite` every file the earlier
//!   run recorded is removed first (so nothing of it is left beside the new results);
//! - files but no manifest (not written by a rockfrag run, or by one older than the
//!   manifest): refused unless `overwrite`; with `overwrite` they are kept (rockfrag
//!   removes only what a rockfrag run recorded), named in [`Claim::kept`] for the
//!   caller to say so, and left out of the new run's manifest unless the run rewrites
//!   them.
//!
//! When the run is done, [`complete`] lists what is in the directory and records it.
//! A run that stops half-way leaves a manifest marked incomplete; the next run of the
//! same key reclaims the directory, and of another key needs `overwrite`.
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("rockfrag-outdir-doc-{}", std::process::id()));
//! let key = serde_json::json!({"records": 20});
//! rockfrag_outdir::claim(&dir, "assess", &key, false)?;
//! std::fs::write(dir.join("decision.json"), "{}").unwrap();
//! rockfrag_outdir::complete(&dir)?;
//! // Another run with other options is refused, naming what differs ...
//! let other = serde_json::json!({"records": 40});
//! let e = rockfrag_outdir::claim(&dir, "assess", &other, false).unwrap_err().to_string();
//! assert!(e.contains("differing: records"), "{e}");
//! // ... and with overwrite the first run's files are gone before the second writes.
//! let c = rockfrag_outdir::claim(&dir, "assess", &other, true)?;
//! assert_eq!(c.removed, ["decision.json"]);
//! assert!(!dir.join("decision.json").exists());
//! # std::fs::remove_dir_all(&dir).ok();
//! # Ok::<(), rockfrag_outdir::OutDirError>(())
//! ```

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::UNIX_EPOCH;

/// The manifest's file name in an output directory.
pub const MANIFEST: &str = ".rockfrag-run.json";

/// An output directory that cannot be claimed or recorded.
#[derive(Debug, thiserror::Error)]
pub enum OutDirError {
    /// It holds another run's results and `overwrite` was not given.
    #[error("{dir} holds {what}; give another --out, or --overwrite to replace it")]
    Occupied {
        /// The directory.
        dir: PathBuf,
        /// What it holds, e.g. "the results of `rockfrag assess` with other options
        /// (differing: records)".
        what: String,
    },
    /// The path exists and is not a directory.
    #[error("{0} is not a directory")]
    NotADirectory(PathBuf),
    /// Reading or writing the directory failed.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The manifest does not read.
    #[error("{path}: not a rockfrag run manifest ({message}); remove it, or give --overwrite")]
    Manifest {
        /// The manifest.
        path: PathBuf,
        /// serde_json's message.
        message: String,
    },
}

type Result<T> = std::result::Result<T, OutDirError>;

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutDirError + '_ {
    move |source| OutDirError::Io { path: path.to_path_buf(), source }
}

/// A file that was in the directory before the run and that no rockfrag run recorded.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct KeptFile {
    /// Its path relative to the directory, `/`-separated.
    pub path: String,
    /// Its modification time then, ns since the epoch (a file the run rewrites has
    /// another and becomes the run's).
    pub modified_ns: u128,
}

/// The manifest ([`MANIFEST`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The rockfrag version that wrote it.
    pub rockfrag: String,
    /// The command, e.g. `assess` or `portfolio scenario`.
    pub command: String,
    /// The run's options.
    pub key: serde_json::Value,
    /// The run completed ([`complete`]).
    pub complete: bool,
    /// The files the run wrote, relative to the directory, `/`-separated, sorted.
    pub files: Vec<String>,
    /// Files that were there before and are not the run's.
    #[serde(default)]
    pub kept: Vec<KeptFile>,
}

/// What [`claim`] did.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Claim {
    /// The earlier run's files removed (with `overwrite`).
    pub removed: Vec<String>,
    /// Files no rockfrag run recorded, kept.
    pub kept: Vec<String>,
    /// The directory held a run of the same command and key.
    pub same_run: bool,
}

impl Claim {
    /// A line for the terminal when something was removed or kept (None otherwise).
    pub fn note(&self, dir: &Path) -> Option<String> {
        let mut parts = Vec::new();
        if !self.removed.is_empty() {
            parts.push(format!("removed the earlier run's {} files", self.removed.len()));
        }
        if !self.kept.is_empty() {
            let shown: Vec<&str> = self.kept.iter().take(5).map(String::as_str).collect();
            let more = if self.kept.len() > 5 { format!(" and {} more", self.kept.len() - 5) } else { String::new() };
            parts.push(format!("kept {} files no rockfrag run recorded ({}{more})", self.kept.len(), shown.join(", ")));
        }
        (!parts.is_empty()).then(|| format!("{}: {}", dir.display(), parts.join("; ")))
    }
}

/// Every file under `dir` (not the manifest), relative and `/`-separated, sorted.
fn files_under(dir: &Path) -> Result<Vec<String>> {
    fn walk(root: &Path, d: &Path, out: &mut Vec<String>) -> Result<()> {
        for e in std::fs::read_dir(d).map_err(io(d))? {
            let e = e.map_err(io(d))?;
            let p = e.path();
            if e.file_type().map_err(io(&p))?.is_dir() {
                walk(root, &p, out)?;
            } else {
                let rel = p.strip_prefix(root).unwrap_or(&p);
                let rel = rel.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/");
                if rel != MANIFEST {
                    out.push(rel);
                }
            }
        }
        Ok(())
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out)?;
    out.sort();
    Ok(out)
}

fn modified_ns(p: &Path) -> u128 {
    std::fs::metadata(p)
        .and_then(|m| m.modified())
        .ok()
        .and_then(|t| t.duration_since(UNIX_EPOCH).ok())
        .map(|d| d.as_nanos())
        .unwrap_or(0)
}

/// Reads the manifest of `dir` (None without one).
pub fn read_manifest(dir: &Path) -> Result<Option<Manifest>> {
    let p = dir.join(MANIFEST);
    match std::fs::read_to_string(&p) {
        Ok(text) => {
            serde_json::from_str(&text).map(Some).map_err(|e| OutDirError::Manifest { path: p, message: e.to_string() })
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(OutDirError::Io { path: p, source: e }),
    }
}

fn write_manifest(dir: &Path, m: &Manifest) -> Result<()> {
    let p = dir.join(MANIFEST);
    let tmp = dir.join(format!("{MANIFEST}.{}.tmp", std::process::id()));
    let text = serde_json::to_string_pretty(m).unwrap_or_default();
    std::fs::write(&tmp, text).map_err(io(&tmp))?;
    std::fs::rename(&tmp, &p).map_err(io(&p))
}

/// The top-level keys whose values differ between two keys (all of them when either
/// is not an object).
pub fn differing_keys(old: &serde_json::Value, new: &serde_json::Value) -> Vec<String> {
    match (old.as_object(), new.as_object()) {
        (Some(a), Some(b)) => {
            let mut keys: Vec<String> = a.keys().chain(b.keys()).filter(|k| a.get(*k) != b.get(*k)).cloned().collect();
            keys.sort();
            keys.dedup();
            keys
        }
        _ => vec!["the options".into()],
    }
}

/// Removes `rel` under `dir` and the directories it leaves empty.
fn remove(dir: &Path, rel: &str) -> Result<bool> {
    let p = dir.join(rel);
    match std::fs::remove_file(&p) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(OutDirError::Io { path: p, source: e }),
    }
    let mut d = p.parent();
    while let Some(x) = d.filter(|x| *x != dir && x.starts_with(dir)) {
        if std::fs::remove_dir(x).is_err() {
            break;
        }
        d = x.parent();
    }
    Ok(true)
}

/// Claims `dir` for a run of `command` with options `key` (module docs): refuses
/// another run's directory unless `overwrite`, removes the earlier run's files with it,
/// and writes an incomplete manifest.
pub fn claim(dir: &Path, command: &str, key: &serde_json::Value, overwrite: bool) -> Result<Claim> {
    claim_reusing(dir, command, key, overwrite, &[])
}

/// [`claim`], except that the earlier run's files named in `reusable` are not removed
/// by an overwrite: caches the new run checks itself and reuses or rewrites (the
/// study's stored motion set, which carries the hash of the configuration that made
/// it).
pub fn claim_reusing(
    dir: &Path,
    command: &str,
    key: &serde_json::Value,
    overwrite: bool,
    reusable: &[&str],
) -> Result<Claim> {
    if dir.exists() && !dir.is_dir() {
        return Err(OutDirError::NotADirectory(dir.to_path_buf()));
    }
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let old = match read_manifest(dir) {
        Ok(m) => m,
        Err(e @ OutDirError::Manifest { .. }) if !overwrite => return Err(e),
        Err(OutDirError::Manifest { .. }) => None,
        Err(e) => return Err(e),
    };
    let present = files_under(dir)?;
    // The earlier run's files: those it recorded, or, for a run that never completed,
    // everything there but the files it kept from before it.
    let old_files: Vec<String> = match &old {
        Some(m) if m.complete => m.files.clone(),
        Some(m) => {
            let kept: std::collections::BTreeSet<&str> = m.kept.iter().map(|k| k.path.as_str()).collect();
            present.iter().filter(|f| !kept.contains(f.as_str())).cloned().collect()
        }
        None => Vec::new(),
    };
    let mut claim = Claim::default();
    let mut kept = Vec::new();
    let files = match &old {
        Some(m) if m.command == command && &m.key == key => {
            claim.same_run = true;
            kept = m.kept.clone();
            old_files
        }
        Some(m) => {
            if !overwrite {
                let what = if m.command == command {
                    format!(
                        "the results of `rockfrag {command}` with other options (differing: {})",
                        differing_keys(&m.key, key).join(", ")
                    )
                } else {
                    format!("the results of `rockfrag {}`", m.command)
                };
                return Err(OutDirError::Occupied { dir: dir.to_path_buf(), what });
            }
            for f in old_files.iter().filter(|f| !reusable.contains(&f.as_str())) {
                if remove(dir, f)? {
                    claim.removed.push(f.clone());
                }
            }
            // The reusable files stay the run's (not kept as the user's).
            let recorded: std::collections::BTreeSet<&String> = old_files.iter().collect();
            kept = present
                .iter()
                .filter(|f| !recorded.contains(f))
                .map(|f| KeptFile { path: f.clone(), modified_ns: modified_ns(&dir.join(f)) })
                .collect();
            Vec::new()
        }
        None if present.is_empty() => Vec::new(),
        None => {
            if !overwrite {
                let shown: Vec<&str> = present.iter().take(3).map(String::as_str).collect();
                let what = format!(
                    "{} files that no rockfrag run recorded ({}{})",
                    present.len(),
                    shown.join(", "),
                    if present.len() > 3 { ", ..." } else { "" }
                );
                return Err(OutDirError::Occupied { dir: dir.to_path_buf(), what });
            }
            kept =
                present.iter().map(|f| KeptFile { path: f.clone(), modified_ns: modified_ns(&dir.join(f)) }).collect();
            Vec::new()
        }
    };
    claim.kept = kept.iter().map(|k| k.path.clone()).collect();
    let m = Manifest {
        rockfrag: env!("CARGO_PKG_VERSION").into(),
        command: command.into(),
        key: key.clone(),
        complete: false,
        files,
        kept,
    };
    write_manifest(dir, &m)?;
    Ok(claim)
}

/// Records the completed run in `dir`'s manifest: every file now there except those
/// kept from before and not rewritten. Returns the run's files. A directory without a
/// manifest (a run that did not [`claim`] it) is an error.
pub fn complete(dir: &Path) -> Result<Vec<String>> {
    let Some(mut m) = read_manifest(dir)? else {
        return Err(OutDirError::Manifest {
            path: dir.join(MANIFEST),
            message: "missing: the run never claimed it".into(),
        });
    };
    let kept: std::collections::BTreeMap<&str, u128> =
        m.kept.iter().map(|k| (k.path.as_str(), k.modified_ns)).collect();
    let files: Vec<String> = files_under(dir)?
        .into_iter()
        .filter(|f| !f.ends_with(".tmp"))
        .filter(|f| kept.get(f.as_str()).is_none_or(|&t| t != modified_ns(&dir.join(f))))
        .collect();
    m.kept.retain(|k| !files.contains(&k.path) && dir.join(&k.path).exists());
    m.files = files.clone();
    m.complete = true;
    write_manifest(dir, &m)?;
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("rockfrag-outdir-{name}-{}", std::process::id()));
        std::fs::remove_dir_all(&d).ok();
        d
    }

    fn write(dir: &Path, rel: &str) {
        let p = dir.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, rel).unwrap();
    }

    #[test]
    fn same_key_reclaims_other_key_is_refused_then_replaced() {
        let d = tmp("keys");
        let k1 = json!({"records": 20, "alphas": "pi/30:pi/8:4"});
        assert_eq!(claim(&d, "assess", &k1, false).unwrap(), Claim::default());
        for f in ["decision.json", "surrogate.csv", "figs/a.svg"] {
            write(&d, f);
        }
        assert_eq!(complete(&d).unwrap(), ["decision.json", "figs/a.svg", "surrogate.csv"]);
        // The same run again: claimed, nothing removed.
        let c = claim(&d, "assess", &k1, false).unwrap();
        assert!(c.same_run && c.removed.is_empty());
        complete(&d).unwrap();
        // Other options: refused, naming the key; another command: named.
        let k2 = json!({"records": 40, "alphas": "pi/30:pi/8:4"});
        let e = claim(&d, "assess", &k2, false).unwrap_err().to_string();
        assert!(
            e.contains("`rockfrag assess` with other options (differing: records)") && e.contains("--overwrite"),
            "{e}"
        );
        let e = claim(&d, "portfolio scenario", &k2, false).unwrap_err().to_string();
        assert!(e.contains("the results of `rockfrag assess`"), "{e}");
        // Nothing was lost by the refusals.
        assert!(d.join("surrogate.csv").exists() && d.join("figs/a.svg").exists());
        // With overwrite: the first run's files go (and its emptied folder), the second's
        // are recorded alone.
        let c = claim(&d, "assess", &k2, true).unwrap();
        assert_eq!(c.removed, ["decision.json", "figs/a.svg", "surrogate.csv"]);
        assert!(!d.join("figs").exists());
        // A reusable file (a cache the run checks itself) survives an overwrite.
        write(&d, "cache.bin");
        complete(&d).unwrap();
        let c = claim_reusing(&d, "assess", &k1, true, &["cache.bin"]).unwrap();
        assert!(d.join("cache.bin").exists() && !c.removed.contains(&"cache.bin".to_string()));
        claim(&d, "assess", &k2, true).unwrap();
        write(&d, "decision.json");
        assert_eq!(complete(&d).unwrap(), ["decision.json"]);
        assert_eq!(files_under(&d).unwrap(), ["decision.json"]);
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn an_interrupted_run_leaves_nothing_behind_an_overwrite() {
        let d = tmp("interrupted");
        write(&d, "mine.txt");
        claim(&d, "assess", &json!({"a": 1}), true).unwrap();
        write(&d, "assess.csv"); // the run stops here, never completing
        let e = claim(&d, "assess", &json!({"a": 2}), false).unwrap_err().to_string();
        assert!(e.contains("differing: a"), "{e}");
        let c = claim(&d, "assess", &json!({"a": 2}), true).unwrap();
        assert_eq!((c.removed, c.kept), (vec!["assess.csv".to_string()], vec!["mine.txt".to_string()]));
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn files_no_run_recorded_are_refused_then_kept() {
        let d = tmp("foreign");
        write(&d, "notes.txt");
        write(&d, "report.md");
        let e = claim(&d, "study", &json!({}), false).unwrap_err().to_string();
        assert!(e.contains("2 files that no rockfrag run recorded (notes.txt, report.md)"), "{e}");
        let c = claim(&d, "study", &json!({}), true).unwrap();
        assert_eq!(c.kept, ["notes.txt", "report.md"]);
        assert!(c.note(&d).unwrap().contains("kept 2 files"));
        // The run rewrites report.md (a later modification time) and writes summary.json.
        std::thread::sleep(std::time::Duration::from_millis(20));
        std::fs::write(d.join("report.md"), "new").unwrap();
        write(&d, "summary.json");
        assert_eq!(complete(&d).unwrap(), ["report.md", "summary.json"]);
        // A later overwrite removes the run's files and keeps notes.txt.
        let c = claim(&d, "study", &json!({"n": 1}), true).unwrap();
        assert_eq!(c.removed, ["report.md", "summary.json"]);
        assert_eq!(files_under(&d).unwrap(), ["notes.txt"]);
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn a_file_is_not_a_directory_and_a_bad_manifest_is_named() {
        let d = tmp("bad");
        std::fs::create_dir_all(&d).unwrap();
        let f = d.join("plain");
        std::fs::write(&f, "x").unwrap();
        assert!(matches!(claim(&f, "assess", &json!({}), true), Err(OutDirError::NotADirectory(_))));
        std::fs::write(d.join(MANIFEST), "{not json").unwrap();
        let e = claim(&d, "assess", &json!({}), false).unwrap_err().to_string();
        assert!(e.contains(".rockfrag-run.json: not a rockfrag run manifest"), "{e}");
        assert!(claim(&d, "assess", &json!({}), true).is_ok());
        assert_eq!(differing_keys(&json!({"a": 1, "b": 2}), &json!({"a": 1, "c": 2})), ["b", "c"]);
        std::fs::remove_dir_all(&d).ok();
    }
}
