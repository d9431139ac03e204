//! Stages 1-4 of the study: population and design, IMs, the two time-history analyses of
//! every case, and the cases table written as cases complete (resumable).

use crate::cases::{AltAsBuiltCells, AsBuiltCells, CaseRow, OtherRuleCells, RockingCells, RowStatus};
use crate::config::{FootingModel, StudyConfig};
use crate::{Context, Result, bail};
use rayon::prelude::*;
use rockfrag_dynamics::{
    FixedBaseColumn, Footing, GroundMotion, RockingBridge, RockingOptions, simulate_fixed_base, simulate_rocking,
};
use rockfrag_motions::{IntensityMeasures, Record, STANDARD_GRAVITY_M_S2 as G, cav_above_threshold};
use rockfrag_sampling::{
    Bridge, Case, DesignConfig, PopulationConfig, build_design, build_design_from_list, sample_population,
};
use std::io::Write;
use std::path::Path;

/// The population, the cases and the records a study runs on.
pub struct Inputs {
    /// Bridges by id.
    pub bridges: Vec<Bridge>,
    /// Cases by id.
    pub cases: Vec<Case>,
    /// Records by suite index.
    pub records: Vec<Record>,
    /// IMs of each unscaled record (threshold irrelevant: CAV_2 is per case).
    pub base_ims: Vec<IntensityMeasures>,
    /// (record, uses) of the design.
    pub record_use: Vec<(String, usize)>,
    /// LHS correlation before and after restructuring.
    pub rank_correlation: (f64, f64),
    /// Bridges redrawn within their strata because their first column could not carry
    /// the deck: (bridge id, redraws).
    pub redrawn: Vec<(usize, usize)>,
    /// `motions.csv` rows, one per record.
    pub motion_rows: Vec<Vec<String>>,
    /// How the motion set was built (report lines).
    pub motion_notes: Vec<String>,
    /// The motions are an explicit list (scale groups not applied).
    pub explicit_motions: bool,
    /// Multiple-stripe study: the stripe index of each case (empty otherwise).
    pub case_stripe: Vec<u16>,
    /// The column section of each bridge (for the fibre as-built column).
    pub columns: Vec<rockfrag_sampling::ColumnSection>,
    /// What became of the stored motion set (`motion_set.bin.gz`) when the inputs were
    /// prepared in a study directory; None without one.
    pub motion_store: Option<crate::motion_store::StoreOutcome>,
    /// Wall time of the motion set (built, or read from the store), s.
    pub motion_set_s: f64,
    /// The SDOF as-built column of each bridge calibrated to its fibre pushover, with
    /// P-Delta (`rockfrag_dynamics::calibrate_sdof`), or why it could not be; empty when
    /// the study runs no SDOF column.
    pub sdof: Vec<std::result::Result<FixedBaseColumn, String>>,
}

impl std::fmt::Debug for Inputs {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Inputs")
            .field("bridges", &self.bridges.len())
            .field("cases", &self.cases.len())
            .field("records", &self.records.len())
            .field("explicit_motions", &self.explicit_motions)
            .finish_non_exhaustive()
    }
}

/// Writes `motions.csv`: the records the design uses, with their scenario, model
/// parameters and unscaled IMs.
pub fn write_motions(out: &Path, inp: &Inputs) -> Result<()> {
    let used: std::collections::BTreeSet<usize> = inp.cases.iter().map(|c| c.record_index).collect();
    let tmp = out.join("motions.csv.tmp");
    {
        let mut w = csv::Writer::from_path(&tmp)?;
        w.write_record(crate::motion_set::header())?;
        for i in used {
            w.write_record(&inp.motion_rows[i])?;
        }
        w.flush()?;
    }
    std::fs::rename(&tmp, out.join("motions.csv"))?;
    Ok(())
}

/// Stage 1-2 inputs (population, design, records, base IMs), building the motion set.
pub fn prepare(cfg: &StudyConfig) -> Result<Inputs> {
    prepare_in(cfg, None)
}

/// [`prepare`] in a study directory: a simulated motion set is read from the
/// directory's `motion_set.bin.gz` when it holds this configuration's set, and built and
/// stored there otherwise ([`crate::motion_store`]).
pub fn prepare_in(cfg: &StudyConfig, dir: Option<&Path>) -> Result<Inputs> {
    let mut pcfg = match &cfg.population_file {
        Some(f) => {
            let t = std::fs::read_to_string(f).with_context(|| format!("reading population file {f}"))?;
            PopulationConfig::from_ron(&t, f)?
        }
        None => PopulationConfig::study_default(),
    };
    pcfg.n = cfg.n_bridges;
    pcfg.seed = cfg.population_seed;
    let pop = sample_population(&pcfg)?;
    let n_motions = cfg.n_bridges * cfg.motions_per_bridge;
    let n_distinct = cfg.scale_groups.first().map(|g| g.count).unwrap_or(n_motions);
    let t_motions = std::time::Instant::now();
    let (set, motion_store) = match dir {
        Some(d) => {
            let (set, o) = crate::motion_store::build_stored(&cfg.motion_source(), n_distinct, n_motions, d)?;
            (set, Some(o))
        }
        None => (crate::motion_set::build(&cfg.motion_source(), n_distinct, n_motions)?, None),
    };
    let motion_set_s = t_motions.elapsed().as_secs_f64();
    let records = set.records;
    let names: Vec<String> = records.iter().map(|r| r.name.clone()).collect();
    let design = match &set.explicit {
        Some(list) => {
            let l: Vec<(usize, String, f64)> = list.iter().map(|(i, s)| (*i, names[*i].clone(), *s)).collect();
            build_design_from_list(cfg.n_bridges, &l, names.len(), cfg.motions_per_bridge, cfg.design_seed)?
        }
        None => {
            let dcfg = DesignConfig {
                groups: cfg.scale_groups.clone(),
                motions_per_bridge: cfg.motions_per_bridge,
                seed: cfg.design_seed,
            };
            build_design(cfg.n_bridges, &names, &dcfg)?
        }
    };
    // IMs of every record (threshold 0.1 g; CAV_2 is computed per case), from the motion set.
    let base_ims = set.ims;
    let (cases, case_stripe) = match &cfg.stripes {
        None => (design.cases, Vec::new()),
        Some(st) => stripe_cases(st, &pop.bridges, &records, &base_ims, &design.cases)?,
    };
    let columns: Vec<rockfrag_sampling::ColumnSection> =
        pop.bridges.iter().map(|b| rockfrag_sampling::column_section(&b.sample, &pcfg.assumptions)).collect();
    let sdof = if cfg.asbuilt == crate::config::AsBuiltModel::Sdof || cfg.compare_asbuilt {
        use rayon::prelude::*;
        pop.bridges
            .par_iter()
            .zip(&columns)
            .map(|(b, s)| {
                let fs = s.fibre_section(rockfrag_sampling::FIBRE_LAYERS).map_err(|e| e.to_string())?;
                let p = &b.props;
                let (col, _) = rockfrag_dynamics::calibrate_sdof(&fs, p.he_m, p.mass_kg, p.axial_load_n, b.sample.zeta)
                    .map_err(|e| e.to_string())?;
                Ok(match cfg.hysteresis {
                    rockfrag_dynamics::Hysteresis::Degrading => col,
                    h => FixedBaseColumn { hysteresis: h, softening: None, ..col },
                })
            })
            .collect()
    } else {
        Vec::new()
    };
    Ok(Inputs {
        motion_store,
        motion_set_s,
        columns,
        sdof,
        bridges: pop.bridges,
        cases,
        case_stripe,
        records,
        base_ims,
        record_use: design.record_use,
        rank_correlation: (pop.max_rank_correlation_before, pop.max_rank_correlation_after),
        redrawn: pop.redrawn.clone(),
        motion_rows: set.rows,
        motion_notes: set.notes,
        explicit_motions: set.explicit.is_some(),
    })
}

/// The cases of a multiple-stripe study: every bridge x every motion the design uses x
/// every level, case id ((bridge * motions) + motion) * levels + level, scale factor =
/// level / the unscaled record's IM (Sa(T_n) computed per bridge and record).
fn stripe_cases(
    st: &crate::config::Stripes,
    bridges: &[Bridge],
    records: &[Record],
    base_ims: &[IntensityMeasures],
    design: &[Case],
) -> Result<(Vec<Case>, Vec<u16>)> {
    use crate::config::StripeIm;
    let motions: Vec<usize> =
        design.iter().map(|c| c.record_index).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    let nl = st.levels.len();
    if nl > u16::MAX as usize {
        bail!("stripes: at most {} levels", u16::MAX);
    }
    // The unscaled IM of (bridge, motion).
    let ims: Vec<Vec<f64>> = bridges
        .par_iter()
        .map(|b| -> Result<Vec<f64>> {
            motions
                .iter()
                .map(|&r| -> Result<f64> {
                    Ok(match st.im {
                        StripeIm::Pgv => base_ims[r].pgv_m_s,
                        StripeIm::Sa1 => base_ims[r].sa_1p0_g,
                        StripeIm::SaTn => {
                            rockfrag_motions::sa_at_period_m_s2(&records[r], b.props.tn_s, 0.05)?
                                / rockfrag_motions::STANDARD_GRAVITY_M_S2
                        }
                    })
                })
                .collect()
        })
        .collect::<Result<_>>()?;
    let mut cases = Vec::with_capacity(bridges.len() * motions.len() * nl);
    let mut stripe = Vec::with_capacity(cases.capacity());
    for (bi, b) in bridges.iter().enumerate() {
        for (mi, &r) in motions.iter().enumerate() {
            let im = ims[bi][mi];
            if !(im.is_finite() && im > 0.0) {
                bail!(
                    "stripes: record {} has {} = {im}, which no scale factor brings to a level",
                    records[r].name,
                    st.im.as_str()
                );
            }
            for (li, level) in st.levels.iter().enumerate() {
                cases.push(Case {
                    case_id: cases.len(),
                    bridge_id: b.sample.bridge_id,
                    motion_id: mi,
                    record: records[r].name.clone(),
                    record_index: r,
                    scale_factor: level / im,
                });
                stripe.push(li as u16);
            }
        }
    }
    Ok((cases, stripe))
}

/// The full header of `cases.csv` for `cfg` ([`CaseRow::header`]).
pub fn header(cfg: &StudyConfig) -> Vec<String> {
    CaseRow::header(cfg)
}

/// IMs of the scaled motion of a case: amplitude IMs scale with the factor (Arias and
/// I_V with its square, frequencies and ratios not at all), which is exact for a linear
/// scaling; CAV_2 and the exceedance time are computed at g tan(alpha).
pub fn case_ims(base: &IntensityMeasures, rec: &Record, scale: f64, alpha: f64) -> IntensityMeasures {
    let s = scale;
    let (cav2, t) = cav_above_threshold(rec.accel_m_s2(), rec.dt_s(), G * alpha.tan() / s);
    IntensityMeasures {
        pga_g: base.pga_g * s,
        pgv_m_s: base.pgv_m_s * s,
        pgd_m: base.pgd_m * s,
        cav_m_s: base.cav_m_s * s,
        cad_m: base.cad_m * s,
        arias_m_s: base.arias_m_s * s * s,
        iv_m2_s: base.iv_m2_s * s * s,
        sa_0p2_g: base.sa_0p2_g * s,
        sa_1p0_g: base.sa_1p0_g * s,
        psv_0p2_m_s: base.psv_0p2_m_s * s,
        psv_1p0_m_s: base.psv_1p0_m_s * s,
        cav2_m_s: cav2 * s,
        t_exceed_s: t,
        ..base.clone()
    }
}

/// The rocking bridge of a sampled bridge: the paper's massless footing, or the
/// bridge's own footing per unit deck mass (`FootingModel::Sampled`).
pub fn rocking_bridge(cfg: &StudyConfig, b: &rockfrag_sampling::Bridge) -> Result<RockingBridge> {
    let p = &b.props;
    let bridge = RockingBridge::from_he_b(p.omega_n_rad_s, b.sample.zeta, p.he_m, p.b_m)?;
    Ok(match cfg.footing {
        FootingModel::Massless => bridge,
        FootingModel::Sampled => bridge.with_footing(Footing::new(
            p.footing_mass_kg / p.mass_kg,
            p.footing_inertia_kg_m2 / p.mass_kg,
            p.footing_height_m,
        )?)?,
    })
}

/// Runs one case: its row, with the bridge, the IMs of its scaled motion and every
/// response (an out-of-range stripe case keeps the bridge and IMs, with no response).
fn run_case(cfg: &StudyConfig, inp: &Inputs, c: &Case) -> Result<CaseRow> {
    let b = &inp.bridges[c.bridge_id];
    let p = &b.props;
    let rec = &inp.records[c.record_index];
    let ims = case_ims(&inp.base_ims[c.record_index], rec, c.scale_factor, p.alpha_rad);
    let stripe = cfg.stripes.as_ref().map(|st| {
        let li = inp.case_stripe[c.case_id] as usize;
        (li, st.levels[li])
    });
    let mut row = CaseRow {
        case_id: c.case_id,
        bridge_id: c.bridge_id,
        record: c.record.clone(),
        scale_factor: c.scale_factor,
        bridge: b.csv_values().into_iter().skip(1).collect(),
        ims: Some(ims),
        rocking: None,
        asbuilt: None,
        asbuilt_alt: None,
        other_rules: Vec::new(),
        stripe,
        status: RowStatus::Ok,
    };
    if let Some(st) = &cfg.stripes
        && !(st.scale_min..=st.scale_max).contains(&c.scale_factor)
    {
        // Counted per stripe, never analysed, never dropped: the row keeps the bridge
        // and the IMs the scaled motion would have, with empty responses.
        row.status = RowStatus::OutOfRange(format!(
            "scale factor {} outside [{}, {}]",
            c.scale_factor, st.scale_min, st.scale_max
        ));
        return Ok(row);
    }
    let scaled = rec.scaled(c.scale_factor)?;
    let motion = GroundMotion::new(scaled.dt_s(), scaled.accel_m_s2().to_vec())?;
    let bridge = rocking_bridge(cfg, b).with_context(|| format!("case {}: bridge {}", c.case_id, c.bridge_id))?;
    let opts = RockingOptions {
        impact_rule: cfg.impact_rule,
        tail_s: cfg.rocking_tail_s,
        omega_h: cfg.rocking_omega_h,
        ..Default::default()
    };
    let r =
        simulate_rocking(&bridge, &motion, &opts).with_context(|| format!("case {}: rocking analysis", c.case_id))?;
    let main = asbuilt(cfg, inp, c, &motion, cfg.asbuilt)?;
    if cfg.compare_asbuilt {
        let alt = asbuilt(cfg, inp, c, &motion, cfg.asbuilt.other())?;
        row.asbuilt_alt = Some(AltAsBuiltCells { drift_ratio: alt.drift_ratio, collapsed: alt.collapsed });
    }
    for rule in cfg.other_rules() {
        let a = simulate_rocking(&bridge, &motion, &RockingOptions { impact_rule: rule, ..opts })
            .with_context(|| format!("case {}: rocking analysis (impact rule {})", c.case_id, rule.as_str()))?;
        row.other_rules.push((
            rule,
            Some(OtherRuleCells {
                class: a.class,
                drift_ratio: a.drift_ratio,
                theta_ratio: a.theta_ratio,
                impacts: a.impacts,
                energy_gain_impacts: a.energy_gain_impacts,
                truncated_sequences: a.truncated_sequences,
            }),
        ));
    }
    row.rocking = Some(RockingCells {
        class: r.class,
        drift_ratio: r.drift_ratio,
        u_max_m: r.u_max_m,
        theta_ratio: r.theta_ratio,
        theta_max_rad: r.theta_max_rad,
        impacts: r.impacts,
        impacts_1pct: r.impacts_1pct,
        uplift_time_s: r.uplift_time_s,
        overturn_time_s: r.overturn_time_s,
        energy_gain_impacts: r.energy_gain_impacts,
        landings_flat: r.landings_flat,
        landings_corner: r.landings_corner,
        truncated_sequences: r.truncated_sequences,
        coarse_sampling: r.coarse_sampling,
    });
    row.asbuilt = Some(main);
    Ok(row)
}

/// The as-built column of case `c` under `motion`: the SDOF column of the bridge's
/// idealised section, or the fibre beam-column of its section (height H_e, where the
/// deck mass sits; the deck segment from H to H_e taken as column adds 0.1 % to the
/// flexibility of a rigid segment, see `cantilever_stiffness_n_m`), with P-Delta, the
/// deck weight as axial load and the bridge's damping ratio.
fn asbuilt(
    cfg: &StudyConfig,
    inp: &Inputs,
    c: &Case,
    motion: &GroundMotion,
    model: crate::config::AsBuiltModel,
) -> Result<AsBuiltCells> {
    let b = &inp.bridges[c.bridge_id];
    let p = &b.props;
    match model {
        crate::config::AsBuiltModel::Sdof => {
            let col = match inp.sdof.get(c.bridge_id) {
                Some(Ok(col)) => *col,
                Some(Err(e)) => bail!("case {}: bridge {}: SDOF calibration: {e}", c.case_id, c.bridge_id),
                None => bail!("case {}: the SDOF columns were not calibrated", c.case_id),
            };
            let fb = simulate_fixed_base(&col, motion, cfg.fixed_base_tail_s)
                .with_context(|| format!("case {}: as-built analysis", c.case_id))?;
            let drift =
                if fb.collapsed { fb.drift_ratio.max(rockfrag_dynamics::COLLAPSE_DRIFT) } else { fb.drift_ratio };
            Ok(AsBuiltCells {
                drift_ratio: drift,
                ductility: fb.ductility,
                residual_m: fb.residual_m,
                collapsed: fb.collapsed,
            })
        }
        crate::config::AsBuiltModel::Fibre => {
            let opts = rockfrag_dynamics::ColumnOptions::default();
            let fs = inp.columns[c.bridge_id]
                .fibre_section(rockfrag_sampling::FIBRE_LAYERS)
                .with_context(|| format!("case {}: bridge {}: fibre section", c.case_id, c.bridge_id))?;
            let r = rockfrag_dynamics::simulate_fibre_column(
                &fs,
                p.he_m,
                p.mass_kg,
                p.axial_load_n,
                b.sample.zeta,
                motion,
                cfg.fixed_base_tail_s,
                opts,
            )
            .with_context(|| format!("case {}: fibre as-built analysis", c.case_id))?;
            let drift = if r.collapsed { r.drift_ratio.max(opts.collapse_drift) } else { r.drift_ratio };
            Ok(AsBuiltCells {
                drift_ratio: drift,
                ductility: drift * p.he_m / p.uy_m,
                residual_m: r.residual_m,
                collapsed: r.collapsed,
            })
        }
    }
}

/// The row of a failed case: the case's own cells and the error.
fn failed_row(c: &Case, msg: &str) -> CaseRow {
    CaseRow {
        case_id: c.case_id,
        bridge_id: c.bridge_id,
        record: c.record.clone(),
        scale_factor: c.scale_factor,
        bridge: Vec::new(),
        ims: None,
        rocking: None,
        asbuilt: None,
        asbuilt_alt: None,
        other_rules: Vec::new(),
        stripe: None,
        status: RowStatus::Failed(msg.to_string()),
    }
}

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
#[allow(clippy::too_many_arguments)]
pub fn run_cases(
    cfg: &StudyConfig,
    inp: &Inputs,
    final_path: &Path,
    shard: Shard,
    opts: RunOptions,
    progress: &dyn crate::Progress,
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
    w.into_inner().map_err(|e| crate::StudyError::Invalid(format!("{e}")))?.flush()?;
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

/// Writes `text` to `path` through a temporary file and a rename, so a killed run never
/// leaves a half-written file.
pub fn write_atomic(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    // The process id in the temporary name: shards running at once in one directory
    // never share a temporary file.
    let name = path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp).with_context(|| format!("writing {}", tmp.display()))?;
        f.write_all(bytes.as_ref())?;
        f.sync_all().ok();
    }
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rockfrag_motions::ImOptions;

    #[test]
    fn scaled_ims_equal_the_ims_of_the_scaled_record() {
        let suite = rockfrag_motions::embedded_suite().unwrap();
        let rec = &suite[7].record;
        let base = IntensityMeasures::compute(rec, &ImOptions::default()).unwrap();
        let (scale, alpha) = (1.7, 0.2f64);
        let fast = case_ims(&base, rec, scale, alpha);
        let opts = ImOptions { threshold_g: alpha.tan(), ..ImOptions::default() };
        let direct = IntensityMeasures::compute(&rec.scaled(scale).unwrap(), &opts).unwrap();
        for (k, (a, b)) in IntensityMeasures::COLUMNS.iter().zip(fast.values().iter().zip(direct.values())) {
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1e-12), "{k}: {a} vs {b}");
        }
    }
}
