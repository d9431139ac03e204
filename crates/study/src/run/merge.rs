//! `rockfrag merge DIR`: joins the shards of a sharded study into `DIR/cases.csv`,
//! byte-identical to an unsharded run of the same configuration, then runs the learning
//! stage, the curves and the report.
//!
//! Shard K of N holds the cases whose id is K modulo N in increasing order, so the merge
//! reads the shards round-robin, one row at a time: its memory does not grow with the
//! number of cases (the learning stage that follows reads the whole table).

use super::case::header;
use super::inputs::{Inputs, prepare_in, write_motions};
use super::shard::Shard;
use crate::config::{CONFIG_FILE, StudyConfig, config_hash};
use crate::table::{self, Format};
use crate::{Context, Result, bail};
use std::path::Path;

/// The plan's shard count, from the shards' metadata (all must agree).
fn shard_count(dir: &Path) -> Result<usize> {
    let sdir = dir.join("shards");
    let mut n: Option<usize> = None;
    let entries = std::fs::read_dir(&sdir).with_context(|| format!("{}: no shards to merge", sdir.display()))?;
    for e in entries {
        let name = e?.file_name().to_string_lossy().to_string();
        let Some(stem) = name.strip_suffix(".csv").or_else(|| name.strip_suffix(".json")) else { continue };
        let Some((_, count)) = stem.split_once("-of-") else { continue };
        let Ok(c) = count.parse::<usize>() else { continue };
        match n {
            None => n = Some(c),
            Some(m) if m != c => {
                bail!("{}: shards of two plans ({m} and {c} shards); remove the other plan's files", sdir.display())
            }
            _ => {}
        }
    }
    n.with_context(|| format!("{}: no shard files (K-of-N.csv)", sdir.display()))
}

/// What a merge found and wrote.
#[derive(Debug)]
pub struct Merged {
    /// The study's configuration (from `study_config.ron`).
    pub cfg: StudyConfig,
    /// Its inputs (population, motions, cases).
    pub inputs: Inputs,
    /// Number of shards joined.
    pub shards: usize,
    /// Failed analyses over all shards.
    pub failures: usize,
}

/// Joins the shards of the study in `dir` into `dir/cases.csv` (byte-identical to an
/// unsharded run), writes `motions.csv` and, with `format` Parquet, `cases.parquet`.
/// A missing, incomplete, foreign, short, long or duplicated shard is refused with the
/// command that rebuilds it.
pub fn merge(dir: &Path, format: Format) -> Result<Merged> {
    let cfg_path = dir.join(CONFIG_FILE);
    let text = std::fs::read_to_string(&cfg_path).with_context(|| {
        format!("{}: not a study directory (run `rockfrag study --shard` first)", cfg_path.display())
    })?;
    let cfg = StudyConfig::from_ron(&text, &cfg_path.to_string_lossy())?;
    let hash = config_hash(&cfg)?;
    if format == Format::Parquet {
        table::parquet::ensure_available()?;
    }
    let n = shard_count(dir)?;
    let inp = prepare_in(&cfg, Some(dir))?;
    let n_cases = inp.cases.len();
    let rebuild = |k: usize| {
        format!(
            "rebuild it with `rockfrag study --config {} --out {} --shard {k}/{n}`",
            cfg_path.display(),
            dir.display()
        )
    };
    // Every shard present, complete and of this configuration.
    let mut paths = Vec::new();
    for k in 0..n {
        let sh = Shard { index: k, count: n };
        let csv_path = dir.join("shards").join(format!("{}.csv", sh.name()));
        let meta_path = dir.join("shards").join(format!("{}.json", sh.name()));
        if !csv_path.exists() || !meta_path.exists() {
            let partial = csv_path.with_extension("partial.csv");
            let state = if partial.exists() { "is incomplete (only its partial file exists)" } else { "is missing" };
            bail!("shard {k} of {n} {state}: {} (add --resume to continue it)", rebuild(k));
        }
        let meta: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&meta_path)?)
            .with_context(|| format!("{}: unreadable shard metadata; {}", meta_path.display(), rebuild(k)))?;
        if meta["config_hash"].as_str() != Some(hash.as_str()) {
            bail!(
                "shard {k} of {n} ({}) was run with another configuration (hash {} against {hash}); {}",
                csv_path.display(),
                meta["config_hash"],
                rebuild(k)
            );
        }
        if meta["cases"].as_u64() != Some(sh.len_of(n_cases) as u64) {
            bail!(
                "shard {k} of {n}: {} cases recorded, {} expected; {}",
                meta["cases"],
                sh.len_of(n_cases),
                rebuild(k)
            );
        }
        paths.push(csv_path);
    }
    let header = header(&cfg);
    let mut readers = Vec::new();
    for p in &paths {
        let mut r = csv::ReaderBuilder::new()
            .flexible(true)
            .from_path(p)
            .with_context(|| format!("opening {}", p.display()))?;
        let h: Vec<String> = r.headers()?.iter().map(String::from).collect();
        if h != header {
            bail!("{}: its header is not this configuration's", p.display());
        }
        readers.push(r.into_records());
    }
    let tmp = dir.join("cases.csv.tmp");
    let mut failures = 0usize;
    {
        let mut w = csv::Writer::from_writer(std::io::BufWriter::new(std::fs::File::create(&tmp)?));
        w.write_record(&header)?;
        let status = header.len() - 1;
        for (id, case) in inp.cases.iter().enumerate() {
            let k = case.case_id % n;
            let rec = match readers[k].next() {
                Some(Ok(r)) => r,
                Some(Err(e)) => bail!("{}: unreadable row ({e}); {}", paths[k].display(), rebuild(k)),
                None => bail!("{}: ends before case {}; {}", paths[k].display(), case.case_id, rebuild(k)),
            };
            if rec.len() != header.len() || rec.get(0).and_then(|x| x.parse::<usize>().ok()) != Some(case.case_id) {
                bail!(
                    "{}: row {} is not case {} (a hole, a duplicate or a truncated line); {}",
                    paths[k].display(),
                    id / n + 1,
                    case.case_id,
                    rebuild(k)
                );
            }
            if rec.get(status).is_some_and(|s| s.starts_with("failed")) {
                failures += 1;
            }
            w.write_record(&rec)?;
        }
        for (k, r) in readers.iter_mut().enumerate() {
            if r.next().is_some() {
                bail!(
                    "{}: more rows than its {} cases; {}",
                    paths[k].display(),
                    Shard { index: k, count: n }.len_of(n_cases),
                    rebuild(k)
                );
            }
        }
        w.flush()?;
    }
    std::fs::rename(&tmp, dir.join("cases.csv"))?;
    if format == Format::Parquet {
        table::parquet::write(&dir.join("cases.csv"), &dir.join("cases.parquet"))?;
    }
    write_motions(dir, &inp)?;
    Ok(Merged { cfg, inputs: inp, shards: n, failures })
}
