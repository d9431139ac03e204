//! Stages 1-2: the inputs of a study (population, motion set, design and the IMs of
//! every record), the case list of a multiple-stripe study, and `motions.csv`.

use super::motion_store::{self, StoreOutcome};
use crate::config::{AsBuiltModel, RockingColumn, Stripes, StudyConfig};
use crate::{Context, Result, bail, motion_set};
use rayon::prelude::*;
use rockfrag_dynamics::FixedBaseColumn;
use rockfrag_motions::{IntensityMeasures, Record};
use rockfrag_sampling::{
    Bridge, Case, DesignConfig, PopulationConfig, build_design, build_design_from_list, sample_population,
};
use std::path::Path;

/// The population, the cases and the records a study runs on.
pub struct Inputs {
    /// Bridges by id.
    pub bridges: Vec<Bridge>,
    /// The population's assumptions (cover, bars, footing block, concrete weight).
    pub assumptions: rockfrag_sampling::Assumptions,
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
    pub motion_store: Option<StoreOutcome>,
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
        w.write_record(motion_set::header())?;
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
/// stored there otherwise ([`motion_store`]).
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
    // The rocking column is the as-built column (before anything reads w_n or T_n).
    let columns: Vec<rockfrag_sampling::ColumnSection> =
        pop.bridges.iter().map(|b| rockfrag_sampling::column_section(&b.sample, &pcfg.assumptions)).collect();
    let mut bridges = pop.bridges;
    let sdof = calibrate_columns(cfg, &bridges, &columns);
    match cfg.rocking_column {
        RockingColumn::FibreInitial => {
            bridges.par_iter_mut().zip(&columns).try_for_each(|(b, s)| match_rocking_column(b, s))?
        }
        RockingColumn::Hysteretic => {
            for (b, col) in bridges.iter_mut().zip(&sdof) {
                match col {
                    Ok(col) => hysteretic_rocking_column(b, col),
                    Err(e) => bail!(
                        "bridge {}: the calibrated SDOF column of the rocking bridge (rocking_column: \
                         Hysteretic): {e}",
                        b.sample.bridge_id
                    ),
                }
            }
        }
        RockingColumn::Caltrans => {}
    }
    let (n_distinct, n_motions) = cfg.motion_counts();
    let t_motions = std::time::Instant::now();
    let (set, motion_store) = match dir {
        Some(d) => {
            let (set, o) = motion_store::build_stored(&cfg.motion_source(), n_distinct, n_motions, d)?;
            (set, Some(o))
        }
        None => (motion_set::build(&cfg.motion_source(), n_distinct, n_motions)?, None),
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
        Some(st) => stripe_cases(st, &bridges, &records, &base_ims, &design.cases)?,
    };
    Ok(Inputs {
        assumptions: pcfg.assumptions.clone(),
        motion_store,
        motion_set_s,
        columns,
        sdof,
        bridges,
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

/// The SDOF column of every bridge calibrated to its fibre pushover with P-Delta
/// (`rockfrag_assess::bridge::calibrated_column`: the deck weight as axial load, the
/// study's fibre integration; then the study's hysteresis), or why it could not be; empty when neither the as-built column nor the
/// rocking column is the SDOF column.
fn calibrate_columns(
    cfg: &StudyConfig,
    bridges: &[Bridge],
    columns: &[rockfrag_sampling::ColumnSection],
) -> Vec<std::result::Result<FixedBaseColumn, String>> {
    let needed =
        cfg.asbuilt == AsBuiltModel::Sdof || cfg.compare_asbuilt || cfg.rocking_column == RockingColumn::Hysteretic;
    if !needed {
        return Vec::new();
    }
    bridges
        .par_iter()
        .zip(columns)
        .map(|(b, s)| {
            let p = &b.props;
            let col =
                rockfrag_assess::bridge::calibrated_column(s, p.he_m, p.mass_kg, b.sample.zeta, cfg.fibre_integration)
                    .map_err(|e| e.to_string())?;
            Ok(match cfg.hysteresis {
                rockfrag_dynamics::Hysteresis::Degrading => col,
                h => FixedBaseColumn { hysteresis: h, softening: None, cracking: None, ..col },
            })
        })
        .collect()
}

/// Gives the rocking bridge of `b` the calibrated SDOF column `col`
/// ([`RockingColumn::Hysteretic`], issue 44): `k_n_m` = w_n^2 m, `omega_n_rad_s` and
/// `tn_s` from its effective stiffness at yield (the secant at 0.6 of the peak
/// strength), so T_n is the effective period at yield. The Caltrans `uy_m` and the
/// cracked `ieff_over_ig` are kept (the ductility columns' yield).
pub fn hysteretic_rocking_column(b: &mut Bridge, col: &FixedBaseColumn) {
    let p = &mut b.props;
    p.omega_n_rad_s = col.omega_n_rad_s;
    p.k_n_m = col.omega_n_rad_s.powi(2) * p.mass_kg;
    p.tn_s = 2.0 * std::f64::consts::PI / col.omega_n_rad_s;
}

/// Gives the rocking bridge of `b` the as-built fibre column's small-amplitude lateral
/// stiffness ([`RockingColumn::FibreInitial`]): the lateral tangent after gravity of the
/// fibre cantilever of `section` (height H_e, the deck weight as axial load, P-Delta on),
/// which sets `k_n_m`, `omega_n_rad_s` and `tn_s`. The yield force and the Caltrans yield
/// displacement `uy_m` (a property of the section's idealised yield, used for the
/// ductility columns) are kept; `ieff_over_ig` keeps the population's cracked value.
pub fn match_rocking_column(b: &mut Bridge, section: &rockfrag_sampling::ColumnSection) -> Result<()> {
    let id = b.sample.bridge_id;
    let k = fibre_initial_stiffness_n_m(section, b.props.he_m, b.props.axial_load_n)
        .with_context(|| format!("bridge {id}: the fibre column's stiffness for the rocking column"))?;
    let p = &mut b.props;
    p.k_n_m = k;
    p.omega_n_rad_s = (k / p.mass_kg).sqrt();
    p.tn_s = 2.0 * std::f64::consts::PI / p.omega_n_rad_s;
    Ok(())
}

pub use rockfrag_assess::bridge::fibre_initial_stiffness_n_m;

/// The cases of a multiple-stripe study: every bridge x every motion the design uses x
/// every level, case id ((bridge * motions) + motion) * levels + level, scale factor =
/// level / the unscaled record's IM (Sa(T_n) computed per bridge and record).
fn stripe_cases(
    st: &Stripes,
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
