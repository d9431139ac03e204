//! Stage 4: the cases of a study or of one shard analysed in parallel and streamed to
//! the cases table as chunks complete, with resume; the study directory and a shard's
//! metadata.

use super::case::{failed_row, header, run_case};
use super::inputs::Inputs;
use crate::config::{CONFIG_FILE, StudyConfig, config_hash, config_ron};
use crate::io::write_atomic;
use crate::progress::Progress;
use crate::table::CaseRow;
use crate::{Context, Result, StudyError, bail};
use rayon::prelude::*;
use rockfrag_sampling::Case;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Which cases a run analyses: all of them, or shard K of N (0 <= K < N), the cases
/// whose id is K modulo N. The assignment depends on the case id only, so a case's row
/// is the same whatever N, K or the thread count, and shard K's rows are in increasing
/// case-id order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// K, 0-based.
    pub index: usize,
    /// N >= 1.
    pub count: usize,
}

impl Shard {
    /// The whole study.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `K/N`, with 0 <= K < N.
    pub fn parse(s: &str) -> Result<Shard> {
        let (k, n) = s.split_once('/').with_context(|| format!("--shard {s:?}: expected K/N, e.g. 0/8"))?;
        let k: usize = k.trim().parse().with_context(|| format!("--shard {s:?}: K must be a whole number"))?;
        let n: usize = n.trim().parse().with_context(|| format!("--shard {s:?}: N must be a whole number"))?;
        if n == 0 {
            bail!("--shard {s:?}: N must be at least 1");
        }
        if k >= n {
            bail!("--shard {s:?}: K must lie in 0..{n} (shards are numbered from 0)");
        }
        Ok(Shard { index: k, count: n })
    }

    /// Whether case `id` belongs to this shard.
    pub fn has(&self, id: usize) -> bool {
        id % self.count == self.index
    }

    /// The number of the `n` cases in this shard.
    pub fn len_of(&self, n: usize) -> usize {
        if n > self.index { (n - self.index).div_ceil(self.count) } else { 0 }
    }

    /// `K-of-N`.
    pub fn name(&self) -> String {
        format!("{}-of-{}", self.index, self.count)
    }
}

/// Resume: checks the header of `partial`, keeps its complete rows (a killed run can
/// leave a truncated last line) as long as they are the expected cases in order, and
/// rewrites it with those rows only (streaming). Returns how many rows it kept.
fn resume_partial(partial: &Path, header: &[String], expected: &mut dyn Iterator<Item = usize>) -> Result<usize> {
    if !partial.exists() {
        return Ok(0);
    }
    let kept = partial.with_extension("kept.tmp");
    let mut n = 0usize;
    {
        let mut r = csv::ReaderBuilder::new().flexible(true).from_path(partial)?;
        let h: Vec<String> = r.headers()?.iter().map(String::from).collect();
        if h != header {
            bail!("{}: its header does not match this study's; remove it or run without --resume", partial.display());
        }
        let mut w = csv::Writer::from_path(&kept)?;
        w.write_record(header)?;
        for rec in r.records() {
            let Ok(rec) = rec else { break };
            if rec.len() != header.len() {
                break;
            }
            let Some(want) = expected.next() else { break };
            if rec.get(0).and_then(|x| x.parse::<usize>().ok()) != Some(want) {
                break;
            }
            w.write_record(&rec)?;
            n += 1;
        }
        w.flush()?;
    }
    std::fs::rename(&kept, partial)?;
    Ok(n)
}

/// Options of [`run_cases`].
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    /// Skip the cases already in the partial table (complete rows only).
    pub resume: bool,
    /// Record a failed analysis in its row's status and go on.
    pub keep_going: bool,
}

/// Stage 3-4: every case of `shard`, appended to `<final>.partial` as chunks complete
/// (rows in case-id order, never all held in memory), then renamed to `final_path`.
/// Returns the number of failed analyses.
pub fn run_cases(
    cfg: &StudyConfig,
    inp: &Inputs,
    final_path: &Path,
    shard: Shard,
    opts: RunOptions,
    progress: &dyn Progress,
) -> Result<usize> {
    let RunOptions { resume, keep_going } = opts;
    let header = header(cfg);
    let partial = final_path.with_extension("partial.csv");
    let ids: Vec<usize> = (0..inp.cases.len()).filter(|&i| shard.has(inp.cases[i].case_id)).collect();
    let done =
        if resume { resume_partial(&partial, &header, &mut ids.iter().map(|&i| inp.cases[i].case_id))? } else { 0 };
    if done == 0 {
        let mut w = csv::Writer::from_path(&partial)?;
        w.write_record(&header)?;
        w.flush()?;
    }
    let todo: Vec<&Case> = ids[done..].iter().map(|&i| &inp.cases[i]).collect();
    progress.start("time-history analyses", todo.len() as u64);
    let mut failures = 0usize;
    let file = std::fs::OpenOptions::new().append(true).open(&partial)?;
    let mut w = csv::Writer::from_writer(std::io::BufWriter::new(file));
    for chunk in todo.chunks(64) {
        let rows: Vec<Result<CaseRow>> = chunk
            .par_iter()
            .map(|c| {
                let r = run_case(cfg, inp, c);
                progress.inc(1);
                r
            })
            .collect();
        for (c, r) in chunk.iter().zip(rows) {
            let row = match r {
                Ok(row) => row,
                Err(e) if keep_going => {
                    failures += 1;
                    failed_row(c, &e.chain())
                }
                Err(e) => {
                    return Err(e.context(format!(
                        "case {} failed (use --keep-going to record failures and go on)",
                        c.case_id
                    )));
                }
            };
            w.write_record(row.cells(cfg))?;
        }
        w.flush()?;
    }
    progress.finish();
    w.into_inner().map_err(|e| StudyError::Invalid(format!("{e}")))?.flush()?;
    if resume && done > 0 {
        // Failures of the rows kept from the earlier run.
        let mut r = csv::Reader::from_path(&partial)?;
        let last = header.len() - 1;
        failures =
            r.records().filter_map(|x| x.ok()).filter(|x| x.get(last).is_some_and(|s| s.starts_with("failed"))).count();
    }
    std::fs::rename(&partial, final_path)?;
    Ok(failures)
}

/// Creates the study directory and writes the resolved configuration beside the
/// outputs (shards and the merge read it), after the configuration's input files have
/// been checked (nothing is written for a study that cannot run). A directory that holds
/// a study of another configuration is refused, naming the keys that differ: always for
/// a shard (it must join the shards already there), and for a whole study unless
/// `overwrite`. Returns the configuration hash.
pub fn prepare_dir(cfg: &StudyConfig, out: &Path, shard: bool, overwrite: bool) -> Result<String> {
    cfg.check_inputs()?;
    let cfg_path = out.join(CONFIG_FILE);
    let ron_text = config_ron(cfg)?;
    let hash = config_hash(cfg)?;
    let on_disk = std::fs::read_to_string(&cfg_path).ok();
    if let Some(old) = on_disk.as_deref().filter(|old| *old != ron_text) {
        let differing = match StudyConfig::from_ron(old, &cfg_path.to_string_lossy()) {
            Ok(old_cfg) if config_hash(&old_cfg)? == hash => None,
            Ok(old_cfg) => Some(format!("differing keys: {}", differing_keys(&old_cfg, cfg)?.join(", "))),
            Err(e) => Some(format!("its {CONFIG_FILE} does not read: {}", e.chain())),
        };
        if let Some(why) = differing {
            if shard {
                bail!(
                    "{} holds a study of another configuration ({why}): give this shard another --out, or remove the directory",
                    out.display()
                );
            }
            if !overwrite {
                bail!(
                    "{} holds a study of another configuration ({why}); give another --out, or --overwrite to replace it",
                    out.display()
                );
            }
        }
    }
    // The output-directory rule of every command (`rockfrag_outdir`): the study's check
    // above decides (it names the differing keys, and shards never replace), so the
    // claim is made with overwrite; a study of another configuration being replaced
    // loses every file it recorded, and nothing of it is left beside the new one.
    // Shards share the directory and do not claim it; the merge's publication does.
    if !shard {
        // Past the check above, a directory with a configuration holds this one's, or
        // `overwrite` replaces it: either way the claim may go ahead. The stored motion
        // set checks its own configuration hash and is reused by a study of the same
        // motions (`motion_store`), so an overwrite keeps it.
        let decided = overwrite || on_disk.is_some();
        rockfrag_outdir::claim_reusing(out, "study", &run_key(&hash), decided, &[super::motion_store::STORE_FILE])?;
    }
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    if on_disk.as_deref() != Some(ron_text.as_str()) {
        write_atomic(&cfg_path, &ron_text)?;
    }
    Ok(hash)
}

/// The output directory's key of a study ([`rockfrag_outdir`]): its configuration hash.
pub fn run_key(hash: &str) -> serde_json::Value {
    serde_json::json!({ "config_hash": hash })
}

/// Records a published study in its directory's manifest ([`rockfrag_outdir::complete`]),
/// claiming it first when no whole run did (a study made of shards).
pub fn record_run(cfg: &StudyConfig, out: &Path) -> Result<()> {
    if rockfrag_outdir::read_manifest(out)?.is_none() {
        rockfrag_outdir::claim(out, "study", &run_key(&config_hash(cfg)?), true)?;
    }
    rockfrag_outdir::complete(out)?;
    Ok(())
}

/// The top-level keys whose values differ between two configurations.
fn differing_keys(a: &StudyConfig, b: &StudyConfig) -> Result<Vec<String>> {
    let (a, b) = (serde_json::to_value(a)?, serde_json::to_value(b)?);
    let (Some(a), Some(b)) = (a.as_object(), b.as_object()) else { return Ok(Vec::new()) };
    Ok(a.iter().filter(|(k, v)| b.get(*k) != Some(*v)).map(|(k, _)| k.clone()).collect())
}

/// Runs shard `shard` of the study into `out/shards/K-of-N.csv` and its metadata
/// `K-of-N.json` (written last: a shard without it is incomplete). Returns the number
/// of failed analyses.
pub fn run_shard(
    cfg: &StudyConfig,
    inp: &Inputs,
    out: &Path,
    shard: Shard,
    hash: &str,
    opts: RunOptions,
    progress: &dyn Progress,
) -> Result<(usize, PathBuf)> {
    let dir = out.join("shards");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let csv_path = dir.join(format!("{}.csv", shard.name()));
    let meta_path = dir.join(format!("{}.json", shard.name()));
    std::fs::remove_file(&meta_path).ok();
    let failures = run_cases(cfg, inp, &csv_path, shard, opts, progress)?;
    let meta = serde_json::json!({
        "config_hash": hash,
        "shard": shard.index,
        "shards": shard.count,
        "cases": shard.len_of(inp.cases.len()),
        "failed": failures,
        "rockfrag": env!("CARGO_PKG_VERSION"),
    });
    write_atomic(&meta_path, &serde_json::to_string_pretty(&meta)?)?;
    Ok((failures, csv_path))
}
