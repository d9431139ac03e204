//! A portfolio run as its inputs (file paths and options as a user gives them), shared
//! by the command line and the shard / merge steps: [`ScenarioRequest::prepare`] reads
//! and checks every input before any work, so that a bad input writes nothing.
//!
//! Sharding: `run_shard` reduces the blocks of shard K of N (blocks K*B/N .. (K+1)*B/N
//! of the B blocks) into `DIR/shards/K-of-N.json` (and its part of `gmf.csv`), beside
//! the request (`DIR/portfolio_request.json`, with the directory its relative paths are
//! relative to); `merge` joins them
//! and writes the outputs, byte-identical to one process ([`crate::scenario`]).

use crate::correlation::SpatialModel;
use crate::error::{PortfolioError, Result, invalid};
use crate::fragility::FragilitySet;
use crate::inventory::{Inventory, InventoryDefaults};
use crate::results::ScenarioResult;
use crate::rupture::Rupture;
use crate::scenario::{BLOCK, Grouping, Partial, Scenario, ScenarioOptions};
use crate::text::{num, write_atomic};
use faer::Mat;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The file of the request beside a sharded run's outputs.
pub const REQUEST_FILE: &str = "portfolio_request.json";

/// The inputs and options of a scenario run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioRequest {
    /// Inventory CSV.
    pub inventory: PathBuf,
    /// Rupture NRML (for a risk run: unused, the ruptures file names them).
    pub rupture: PathBuf,
    /// Fragility files (NRML `.xml` or pelicun `.csv`).
    pub fragility: Vec<PathBuf>,
    /// `bssa14` or `ask14`.
    pub gmm: String,
    /// `jb2009` or `none`.
    pub correlation: String,
    /// JB2009 case 2 (V_s30 clustered).
    pub vs30_clustering: bool,
    /// `none` or K (standard deviations).
    pub truncation: String,
    /// Fields.
    pub fields: usize,
    /// Seed.
    pub seed: u64,
    /// `auto` (exact up to 10^4 nodes, a grid past it), `exact`, or a cell size in km.
    pub cluster_km: String,
    /// Retrofit map CSV (`id,taxonomy`).
    pub retrofit: Option<PathBuf>,
    /// V_s30 of every bridge where the inventory has no column, m/s.
    pub vs30_m_s: Option<f64>,
    /// Taxonomy of every bridge where the inventory has no column.
    pub taxonomy: Option<String>,
    /// Repair-cost ratios per damage state (default HAZUS for four states).
    pub cost_ratios: Option<Vec<f64>>,
    /// Write `gmf.csv`.
    pub write_fields: bool,
    /// The directory relative paths are relative to (a request file records the
    /// submitting process's working directory; None: the current one). Outputs name the
    /// files as given.
    #[serde(default)]
    pub base_dir: Option<PathBuf>,
}

impl Default for ScenarioRequest {
    fn default() -> ScenarioRequest {
        ScenarioRequest {
            inventory: PathBuf::new(),
            rupture: PathBuf::new(),
            fragility: Vec::new(),
            gmm: "bssa14".into(),
            correlation: "jb2009".into(),
            vs30_clustering: false,
            truncation: "none".into(),
            fields: 10_000,
            seed: 42,
            cluster_km: "auto".into(),
            retrofit: None,
            vs30_m_s: None,
            taxonomy: None,
            cost_ratios: None,
            write_fields: false,
            base_dir: None,
        }
    }
}

/// The inputs a scenario and a risk run share: the inventory, the fragility functions
/// and the retrofit's taxonomies (with the number of bridges it changes).
pub type Common = (Inventory, FragilitySet, Option<(Vec<String>, usize)>);

/// Shard K of N.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// K, 0-based.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = PortfolioError;
    /// `K/N` with 0 <= K < N.
    fn from_str(s: &str) -> Result<Shard> {
        let bad = || invalid!("--shard {s:?}: need K/N with 0 <= K < N");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) =
            (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// The blocks of this shard among `blocks`.
    pub fn blocks(&self, blocks: usize) -> std::ops::Range<usize> {
        (self.index * blocks / self.count)..((self.index + 1) * blocks / self.count)
    }

    fn stem(&self) -> String {
        format!("{}-of-{}", self.index, self.count)
    }
}

impl ScenarioRequest {
    /// The run's options, each checked.
    pub fn options(&self) -> Result<ScenarioOptions> {
        let gmm = self.gmm.parse().map_err(|e: rockfrag_motions::MotionError| invalid!("--gmm: {e}"))?;
        let correlation = match self.correlation.to_ascii_lowercase().as_str() {
            "jb2009" => SpatialModel::Jb2009 { vs30_clustering: self.vs30_clustering },
            "none" => {
                if self.vs30_clustering {
                    return Err(invalid!("--vs30-clustering needs --correlation jb2009"));
                }
                SpatialModel::None
            }
            c => return Err(invalid!("--correlation {c:?}: known are jb2009 and none")),
        };
        let truncation = match self.truncation.as_str() {
            "none" => None,
            t => Some(
                t.parse::<f64>()
                    .map_err(|_| invalid!("--truncation {t:?}: give none or a number of standard deviations"))?,
            ),
        };
        let grouping = match self.cluster_km.as_str() {
            "auto" => Grouping::Auto { max_nodes: 10_000 },
            "exact" => Grouping::Exact,
            c => Grouping::Grid {
                cell_km: c
                    .parse::<f64>()
                    .map_err(|_| invalid!("--cluster-km {c:?}: give auto, exact or a cell size in km"))?,
            },
        };
        Ok(ScenarioOptions {
            gmm,
            correlation,
            truncation,
            fields: self.fields,
            seed: self.seed,
            grouping,
            cost_ratios: self.cost_ratios.clone(),
        })
    }

    /// A path of the request, resolved against `base_dir`.
    pub fn resolve(&self, p: &Path) -> PathBuf {
        match &self.base_dir {
            Some(b) if p.is_relative() => b.join(p),
            _ => p.to_path_buf(),
        }
    }

    /// Reads the inventory, the fragility files and the retrofit map.
    pub fn read_common(&self) -> Result<Common> {
        let mut inv = Inventory::read(
            &self.resolve(&self.inventory),
            &InventoryDefaults { vs30_m_s: self.vs30_m_s, taxonomy: self.taxonomy.clone() },
        )?;
        inv.source = self.inventory.display().to_string();
        if self.fragility.is_empty() {
            return Err(invalid!("no fragility file (--fragility FILE.xml|FILE.csv)"));
        }
        let mut set = FragilitySet::default();
        for f in &self.fragility {
            set.add_file(&self.resolve(f))?;
        }
        let retrofit = match &self.retrofit {
            Some(p) => Some(inv.retrofit_taxonomies(&self.resolve(p))?),
            None => None,
        };
        Ok((inv, set, retrofit))
    }

    /// Reads and checks every input and prepares the run (nothing is written).
    pub fn prepare(&self) -> Result<Scenario> {
        self.prepare_with(true)
    }

    /// [`ScenarioRequest::prepare`] without the correlation factors (a merge's outputs).
    pub fn prepare_for_outputs(&self) -> Result<Scenario> {
        self.prepare_with(false)
    }

    fn prepare_with(&self, factors: bool) -> Result<Scenario> {
        let options = self.options()?;
        let (inv, set, retrofit) = self.read_common()?;
        let mut rupture = Rupture::read(&self.resolve(&self.rupture))?;
        rupture.source = self.rupture.display().to_string();
        if factors {
            Scenario::prepare(inv, rupture, &set, retrofit, options)
        } else {
            Scenario::prepare_for_outputs(inv, rupture, &set, retrofit, options)
        }
    }

    /// The request with its base directory set (the current one, absolute, if it has
    /// none): the form a request file keeps, so that shards started elsewhere read the
    /// same files and the outputs still name them as given.
    pub fn anchored(&self) -> Result<ScenarioRequest> {
        if self.base_dir.is_some() {
            return Ok(self.clone());
        }
        let cwd = std::env::current_dir().map_err(|source| PortfolioError::Io { path: ".".into(), source })?;
        Ok(ScenarioRequest { base_dir: Some(cwd), ..self.clone() })
    }
}

/// `gmf.csv` rows of one block: `event_id,site_id,imt,value` (value in g for PGA and
/// SA, m/s for PGV).
fn gmf_rows(s: &Scenario, block: usize, fields: &[Mat<f64>], w: &mut impl Write) -> std::io::Result<()> {
    let names: Vec<String> = s.imts().iter().map(|m| m.name()).collect();
    let len = fields.first().map(|m| m.ncols()).unwrap_or(0);
    for e in 0..len {
        for (i, b) in s.inventory.bridges.iter().enumerate() {
            for (m, f) in fields.iter().enumerate() {
                writeln!(w, "{},{},{},{}", block * BLOCK + e, b.id, names[m], num(f[(i, e)].exp()))?;
            }
        }
    }
    Ok(())
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> PortfolioError + '_ {
    move |source| PortfolioError::Io { path: path.to_path_buf(), source }
}

/// Reduces `blocks`, streaming `gmf.csv` rows to `gmf_path` when given (written to a
/// temporary name and renamed at the end).
fn reduce(
    s: &Scenario,
    blocks: std::ops::Range<usize>,
    gmf_path: Option<&Path>,
    header: bool,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Partial> {
    match gmf_path {
        None => s.run_blocks(blocks, None, progress),
        Some(path) => {
            let tmp = path.with_extension("csv.tmp");
            if let Some(d) = tmp.parent() {
                std::fs::create_dir_all(d).map_err(io_err(d))?;
            }
            let file = std::fs::File::create(&tmp).map_err(io_err(&tmp))?;
            let mut w = std::io::BufWriter::new(file);
            if header {
                writeln!(w, "event_id,site_id,imt,value").map_err(io_err(&tmp))?;
            }
            let mut cb = |b: usize, f: &[Mat<f64>]| gmf_rows(s, b, f, &mut w).map_err(io_err(&tmp));
            let p = s.run_blocks(blocks, Some(&mut cb), progress)?;
            w.flush().map_err(io_err(&tmp))?;
            drop(w);
            std::fs::rename(&tmp, path).map_err(io_err(path))?;
            Ok(p)
        }
    }
}

/// A whole run into `out`: prepared (every input checked) before anything is written.
/// Returns the scenario, its result and the files written.
pub fn run_scenario(
    req: &ScenarioRequest,
    out: &Path,
    overwrite: bool,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<(Scenario, ScenarioResult, Vec<String>)> {
    let s = req.prepare()?;
    let (r, files, _) = run_prepared_into(req, &s, out, overwrite, progress)?;
    Ok((s, r, files))
}

/// The output directory's key of a run ([`rockfrag_outdir`]): the request with its
/// paths anchored, and for a risk run its rupture list.
fn run_key(req: &ScenarioRequest, ruptures: Option<&Path>) -> Result<serde_json::Value> {
    let mut v = serde_json::to_value(req.anchored()?).map_err(|e| invalid!("{e}"))?;
    if let (Some(r), Some(m)) = (ruptures, v.as_object_mut()) {
        m.insert("ruptures".into(), serde_json::Value::from(r.to_string_lossy().to_string()));
    }
    Ok(v)
}

/// The scenario `s` of `req` into `out` under the output-directory rule
/// ([`rockfrag_outdir::claim`]: another run's results refused unless `overwrite`, and
/// then removed first; the run recorded when done). Returns the result, the files and
/// what the claim removed or kept.
pub fn run_prepared_into(
    req: &ScenarioRequest,
    s: &Scenario,
    out: &Path,
    overwrite: bool,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<(ScenarioResult, Vec<String>, rockfrag_outdir::Claim)> {
    let claim = rockfrag_outdir::claim(out, "portfolio scenario", &run_key(req, None)?, overwrite)?;
    let (r, files) = run_prepared(s, req.write_fields, out, progress)?;
    rockfrag_outdir::complete(out)?;
    Ok((r, files, claim))
}

/// A prepared run into `out`.
pub fn run_prepared(
    s: &Scenario,
    write_fields: bool,
    out: &Path,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<(ScenarioResult, Vec<String>)> {
    let gmf = out.join("gmf.csv");
    let p = reduce(s, 0..s.blocks(), write_fields.then_some(gmf.as_path()), true, progress)?;
    let r = ScenarioResult::new(s, &p)?;
    let mut files = crate::output::write_all(s, &r, out)?;
    if write_fields {
        files.push("gmf.csv".into());
    }
    Ok((r, files))
}

/// Shard `shard` of a run: `DIR/shards/K-of-N.json` (and `gmf-K-of-N.csv` with fields)
/// beside `DIR/portfolio_request.json`. Returns the blocks it reduced.
pub fn run_shard(
    req: &ScenarioRequest,
    out: &Path,
    shard: Shard,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<std::ops::Range<usize>> {
    let s = req.prepare()?;
    let blocks = shard.blocks(s.blocks());
    let dir = out.join("shards");
    let gmf = dir.join(format!("gmf-{}.csv", shard.stem()));
    let p = reduce(&s, blocks.clone(), req.write_fields.then_some(gmf.as_path()), false, progress)?;
    let text = serde_json::to_string(&p).map_err(|e| invalid!("{e}"))?;
    write_atomic(&dir.join(format!("{}.json", shard.stem())), &text)?;
    let rq = serde_json::to_string_pretty(&req.anchored()?).map_err(|e| invalid!("{e}"))? + "\n";
    write_atomic(&out.join(REQUEST_FILE), &rq)?;
    Ok(blocks)
}

/// Reads a request file (`portfolio_request.json`).
pub fn read_request(path: &Path) -> Result<ScenarioRequest> {
    let text = crate::error::read_text(path)?;
    serde_json::from_str(&text)
        .map_err(|e| crate::error::parse_err(&path.display().to_string(), e.line(), e.to_string()))
}

/// Joins the shards in `out/shards` and writes the outputs. Returns the number of shards
/// and the files written.
pub fn merge(out: &Path) -> Result<(usize, Vec<String>)> {
    let req = read_request(&out.join(REQUEST_FILE))?;
    let s = req.prepare_for_outputs()?;
    let dir = out.join("shards");
    let mut parts = Vec::new();
    let mut stems = Vec::new();
    let entries = std::fs::read_dir(&dir).map_err(io_err(&dir))?;
    for e in entries {
        let path = e.map_err(io_err(&dir))?.path();
        if path.extension().is_some_and(|x| x == "json") {
            let text = crate::error::read_text(&path)?;
            let p: Partial = serde_json::from_str(&text)
                .map_err(|e| crate::error::parse_err(&path.display().to_string(), e.line(), e.to_string()))?;
            stems.push((p.blocks.start, path.file_stem().map(|x| x.to_string_lossy().to_string()).unwrap_or_default()));
            parts.push(p);
        }
    }
    let n = parts.len();
    let p = Partial::merge(parts)?;
    // The merged run is the directory's: claimed (with the shards' own request as key)
    // unless a whole run of the same request did, recorded when written.
    if rockfrag_outdir::read_manifest(out)?.is_none() {
        rockfrag_outdir::claim(out, "portfolio scenario", &run_key(&req, None)?, true)?;
    }
    let r = ScenarioResult::new(&s, &p)?;
    let mut files = crate::output::write_all(&s, &r, out)?;
    if req.write_fields {
        stems.sort();
        let path = out.join("gmf.csv");
        let tmp = path.with_extension("csv.tmp");
        let mut w = std::io::BufWriter::new(std::fs::File::create(&tmp).map_err(io_err(&tmp))?);
        writeln!(w, "event_id,site_id,imt,value").map_err(io_err(&tmp))?;
        for (_, stem) in &stems {
            let part = dir.join(format!("gmf-{stem}.csv"));
            let mut f = std::fs::File::open(&part).map_err(io_err(&part))?;
            std::io::copy(&mut f, &mut w).map_err(io_err(&part))?;
        }
        w.flush().map_err(io_err(&tmp))?;
        drop(w);
        std::fs::rename(&tmp, &path).map_err(io_err(&path))?;
        files.push("gmf.csv".into());
    }
    rockfrag_outdir::complete(out)?;
    Ok((n, files))
}

/// A risk run: every rupture of `ruptures` (CSV `rupture,annual_rate[,name]`) as a
/// scenario of `req` (its `rupture` unused), each with its own seed; per-rupture
/// outputs in `out/ruptures/NAME/`, the risk files in `out`, under the output-directory
/// rule ([`rockfrag_outdir::claim`], as [`run_prepared_into`]).
pub fn run_risk(
    req: &ScenarioRequest,
    ruptures: &Path,
    out: &Path,
    overwrite: bool,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<(crate::risk::RiskResult, Vec<String>)> {
    let list = crate::risk::read_ruptures(ruptures)?;
    let rups = crate::risk::read_rupture_files(&list)?;
    let options = req.options()?;
    let (inv, set, retrofit) = req.read_common()?;
    let mut it = rups.into_iter();
    let first = it.next().expect("read_ruptures refuses an empty list");
    let seed = |k: usize| rockfrag_learn::seed::stream_seed(options.seed, 1_000_003 + k as u64);
    let s0 = Scenario::prepare(inv, first, &set, retrofit, ScenarioOptions { seed: seed(0), ..options.clone() })?;
    let mut scenarios = vec![];
    for (k, r) in it.enumerate() {
        scenarios.push(s0.with_rupture(r, seed(k + 1))?);
    }
    scenarios.insert(0, s0);
    rockfrag_outdir::claim(out, "portfolio risk", &run_key(req, Some(ruptures))?, overwrite)?;
    let mut results = Vec::new();
    let mut files = Vec::new();
    for (l, s) in list.iter().zip(&scenarios) {
        let dir = out.join("ruptures").join(&l.name);
        let (r, f) = run_prepared(s, false, &dir, progress)?;
        files.extend(f.into_iter().map(|x| format!("ruptures/{}/{x}", l.name)));
        results.push(r);
    }
    let risk = crate::risk::RiskResult::new(&list, &scenarios, &results);
    files.extend(risk.write(out)?);
    rockfrag_outdir::complete(out)?;
    Ok((risk, files))
}
