//! `rockfrag-study`: the study of *Seismic fragilities of single-column highway bridges
//! with rocking column-footing* as a library, with no command line and no printing.
//!
//! Stages: (1) population and design, (2) IMs, (3) rocking and as-built time-history
//! analyses of every case, (4) `cases.csv` (streamed, resumable, shardable, merged
//! byte-identically), (5) learning and bootstrap ([`fit`]). The analyses of the report
//! (curves, design, outcome fragility, IM choice, stripes) and the report itself are
//! rendered by `rockfrag-report` from what these stages return. Every output is written
//! to a temporary name and renamed; `cases.csv` is built from `cases.partial.csv`,
//! appended as cases complete, so a resumed run gives byte-identical outputs.
//!
//! Progress goes through the [`Progress`] trait (the CLI wires a progress bar to it);
//! errors are [`StudyError`]s that name the file, case or value.
//!
//! ```no_run
//! use rockfrag_study::{StudyConfig, Shard, run, NoProgress};
//! let cfg = StudyConfig::default_study();
//! let inputs = run::prepare(&cfg)?;
//! let opts = run::RunOptions { resume: false, keep_going: false };
//! let failed = run::run_cases(&cfg, &inputs, "out/cases.csv".as_ref(), Shard::ALL, opts, &NoProgress)?;
//! # Ok::<(), rockfrag_study::StudyError>(())
//! ```

pub mod analysis;
pub mod cases;
pub mod config;
mod error;
pub mod fit;
pub mod format;
pub mod merge;
pub mod motion_files;
pub mod motion_set;
pub mod motion_store;
pub mod outputs;
pub mod parquet_out;
pub mod plan;
pub mod run;
pub mod selection;

pub use config::StudyConfig;
pub use error::{Context, Result, StudyError};
pub use run::{Inputs, Shard};

/// Progress of a long stage (the time-history analyses); implemented by the CLI's
/// progress bar. Calls come from worker threads.
pub trait Progress: Sync {
    /// A stage of `total` items starts.
    fn start(&self, stage: &str, total: u64);
    /// `n` more items are done.
    fn inc(&self, n: u64);
    /// The stage is over.
    fn finish(&self);
}

/// Progress that is not shown.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&self, _stage: &str, _total: u64) {}
    fn inc(&self, _n: u64) {}
    fn finish(&self) {}
}

/// The resolved configuration's file in a study directory.
pub const CONFIG_FILE: &str = "study_config.ron";

/// The configuration as RON (what `study_config.ron` holds and the hash covers).
pub fn config_ron(cfg: &StudyConfig) -> Result<String> {
    Ok(ron::ser::to_string_pretty(cfg, ron::ser::PrettyConfig::default())?)
}

/// FNV-1a 64 of the configuration's RON and the rockfrag version: shards of one
/// configuration carry the same hash, and the merge refuses a mismatch.
pub fn config_hash(cfg: &StudyConfig) -> Result<String> {
    Ok(fnv1a_hex(&format!("{}\n{}", env!("CARGO_PKG_VERSION"), config_ron(cfg)?)))
}

/// FNV-1a 64 of a text, as 16 hex digits: the configuration and motion-set hashes.
pub(crate) fn fnv1a_hex(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// Creates the study directory and writes the resolved configuration beside the
/// outputs (shards and the merge read it). A shard (`shard = true`) never replaces the
/// configuration of the shards already in the directory: a directory of another
/// configuration is refused. Returns the configuration hash.
pub fn prepare_dir(cfg: &StudyConfig, out: &std::path::Path, shard: bool) -> Result<String> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let cfg_path = out.join(CONFIG_FILE);
    let ron_text = config_ron(cfg)?;
    let hash = config_hash(cfg)?;
    let on_disk = std::fs::read_to_string(&cfg_path).ok();
    if shard
        && let Some(old) = &on_disk
        && let Ok(old_cfg) = StudyConfig::from_ron(old, &cfg_path.to_string_lossy())
    {
        let old_hash = config_hash(&old_cfg)?;
        if old_hash != hash {
            bail!(
                "{} holds a study of another configuration (hash {old_hash} against this one's {hash}): give this shard another --out, or remove the directory",
                out.display()
            );
        }
    }
    if on_disk.as_deref() != Some(ron_text.as_str()) {
        run::write_atomic(&cfg_path, &ron_text)?;
    }
    Ok(hash)
}

/// Runs shard `shard` of the study into `out/shards/K-of-N.csv` and its metadata
/// `K-of-N.json` (written last: a shard without it is incomplete). Returns the number
/// of failed analyses.
pub fn run_shard(
    cfg: &StudyConfig,
    inp: &Inputs,
    out: &std::path::Path,
    shard: Shard,
    hash: &str,
    opts: run::RunOptions,
    progress: &dyn Progress,
) -> Result<(usize, std::path::PathBuf)> {
    let dir = out.join("shards");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let csv_path = dir.join(format!("{}.csv", shard.name()));
    let meta_path = dir.join(format!("{}.json", shard.name()));
    std::fs::remove_file(&meta_path).ok();
    let failures = run::run_cases(cfg, inp, &csv_path, shard, opts, progress)?;
    let meta = serde_json::json!({
        "config_hash": hash,
        "shard": shard.index,
        "shards": shard.count,
        "cases": shard.len_of(inp.cases.len()),
        "failed": failures,
        "rockfrag": env!("CARGO_PKG_VERSION"),
    });
    run::write_atomic(&meta_path, &serde_json::to_string_pretty(&meta)?)?;
    Ok((failures, csv_path))
}
