//! `rockfrag fragility`, `rockfrag design` and `rockfrag risk`: the curves of a model
//! set for one bridge (Eqs. (5)-(7)), the slenderness sweep of section 5 and its
//! decision, and the annual rates of the damage states from a hazard curve.

use super::Printed;
use crate::{Result, bail, outputs};
use rockfrag_fragility::{
    Capacities, CurvePoint, DecisionRule, DesignPoint, Method, ModelSet, SampleCase, alpha_sweep, fragility_curves,
    pgv_levels,
};
use std::path::PathBuf;

/// The values of a `FROM:TO:N` option (one flag value, not a list of them).
#[derive(Debug, Clone, PartialEq)]
pub struct Values(pub Vec<f64>);

/// `--pgv FROM:TO:N`: log-spaced positive levels, checked before any work.
pub fn parse_pgv(s: &str) -> std::result::Result<Values, String> {
    let (a, b, n) = outputs::parse_range(s, "--pgv").map_err(|e| e.to_string())?;
    pgv_levels(a, b, n).map(Values).map_err(|e| e.to_string())
}

/// `--alphas FROM:TO:N`: at least one alpha (rad, linear).
pub fn parse_alphas(s: &str) -> std::result::Result<Values, String> {
    let (lo, hi, n) = outputs::parse_range(s, "--alphas").map_err(|e| e.to_string())?;
    if n == 0 {
        return Err("--alphas needs at least one value".into());
    }
    Ok(Values(rockfrag_fragility::alpha_grid(lo, hi, n)))
}

/// The bridge, the model set and the method shared by the three commands.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct CaseRequest {
    /// Model set: `study` (the default: the paper's equation forms refitted by the
    /// default study, whose decision the study reports), `study-stepwise`,
    /// `paper-as-printed` (Eqs. (10)-(15) as printed), `paper-corrected` (Eq. (15)'s
    /// omega_p sign flipped), or a RON file (e.g. a study's models.ron).
    #[cfg_attr(feature = "clap", arg(long))]
    pub models: Option<String>,
    /// PGV levels FROM:TO:N (m/s, log-spaced).
    #[cfg_attr(feature = "clap", arg(long, default_value = "0.02:2.0:50", value_parser = parse_pgv))]
    pub pgv: Values,
    /// Slenderness alpha, rad (default pi/15; the defaults are the Fig. 21 bridge's,
    /// `SampleCase::default()`).
    #[cfg_attr(feature = "clap", arg(long))]
    pub alpha: Option<f64>,
    /// Frequency parameter f_r, rad/s.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = SampleCase::default().fr_rad_s))]
    pub fr: f64,
    /// Column frequency omega_n, rad/s.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = SampleCase::default().omega_n_rad_s))]
    pub omega_n: f64,
    /// Damping ratio zeta_n.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = SampleCase::default().zeta))]
    pub zeta: f64,
    /// omega_p, rad/s.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = SampleCase::default().omega_p_rad_s))]
    pub omega_p: f64,
    /// omega_v, rad/s (default 5 f_r).
    #[cfg_attr(feature = "clap", arg(long))]
    pub omega_v: Option<f64>,
    /// CAV_2, m/s.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = SampleCase::default().cav2_m_s))]
    pub cav2: f64,
    /// How P(D > C) is computed: closed-form (Phi((mu_D - ln C_m) / sqrt(s_D^2 +
    /// beta_C^2)), exact for lognormal demand and capacity) or monte-carlo (the paper's
    /// section 4.3 procedure).
    #[cfg_attr(feature = "clap", arg(long, default_value = "closed-form", value_parser = ["closed-form", "monte-carlo"]))]
    pub method: String,
    /// Monte Carlo samples per level (with --method monte-carlo).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1_000_000))]
    pub samples: usize,
    /// Seed.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 1))]
    pub seed: u64,
    /// Independent random streams per level instead of common random numbers.
    #[cfg_attr(feature = "clap", arg(long))]
    pub independent_levels: bool,
}

impl CaseRequest {
    /// The model set of `--models` (default `study`), with a warning for the paper's
    /// equations as printed.
    pub fn models(&self) -> Result<(ModelSet, Vec<String>)> {
        let m = outputs::load_models(self.models.as_deref().unwrap_or("study"))?;
        let warn = if m.is_paper_as_printed() { vec![outputs::PAPER_AS_PRINTED_WARNING.to_string()] } else { vec![] };
        Ok((m, warn))
    }

    /// The bridge's predictors.
    pub fn case(&self) -> SampleCase {
        SampleCase {
            alpha_rad: self.alpha.unwrap_or(SampleCase::default().alpha_rad),
            fr_rad_s: self.fr,
            omega_n_rad_s: self.omega_n,
            zeta: self.zeta,
            omega_p_rad_s: self.omega_p,
            omega_v_rad_s: self.omega_v.unwrap_or(5.0 * self.fr),
            cav2_m_s: self.cav2,
            // The Fig. 21 bridge's footing block per unit deck mass (read only by a model
            // with a footing predictor).
            footing: SampleCase::default().footing,
        }
    }

    /// The method of P(D > C) (`closed-form` or `monte-carlo`).
    pub fn method(&self) -> Result<Method> {
        match self.method.as_str() {
            "closed-form" => Ok(Method::ClosedForm),
            "monte-carlo" if self.samples == 0 => bail!("--samples must be at least 1"),
            "monte-carlo" => {
                Ok(Method::MonteCarlo { samples: self.samples, seed: self.seed, common: !self.independent_levels })
            }
            other => bail!("--method {other:?}: use closed-form or monte-carlo"),
        }
    }
}

/// The options of `rockfrag fragility`.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct FragilityRequest {
    #[cfg_attr(feature = "clap", command(flatten))]
    pub case: CaseRequest,
    /// A study's cases.csv: the curves of its paper-form refit with the 5 % and 95 %
    /// bootstrap percentiles as `<column>_lo` and `<column>_hi` (replaces --models).
    #[cfg_attr(feature = "clap", arg(long))]
    pub bootstrap_cases: Option<PathBuf>,
    /// Bootstrap replicates (with --bootstrap-cases).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 500))]
    pub bootstrap: usize,
    /// Bootstrap seed.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 13))]
    pub bootstrap_seed: u64,
    /// Rerun the stepwise selection in every replicate.
    #[cfg_attr(feature = "clap", arg(long))]
    pub bootstrap_reselect: bool,
}

/// The curves and how they are named, for a chart.
#[derive(Debug, Clone)]
pub struct Curves {
    /// The CSV and warnings.
    pub printed: Printed,
    /// The points (empty for a bootstrap table).
    pub points: Vec<CurvePoint>,
    /// A chart title.
    pub title: String,
}

impl FragilityRequest {
    /// The curves as CSV, with the points for a chart.
    pub fn run(&self) -> Result<Curves> {
        let (case, pgvs) = (self.case.case(), &self.case.pgv.0);
        if let Some(path) = &self.bootstrap_cases {
            if self.case.models.is_some() {
                bail!("--bootstrap-cases refits the models of the cases: leave --models out");
            }
            let mut cfg = crate::StudyConfig::default_study();
            cfg.bootstrap = self.bootstrap;
            cfg.bootstrap_seed = self.bootstrap_seed;
            cfg.bootstrap_reselect = self.bootstrap_reselect;
            let table = crate::table::Table::read(path)?;
            let csv = crate::analysis::bootstrap_cases_curves(&cfg, &table, &case, pgvs)?;
            let note =
                format!("paper-form refit of {} with B = {} bootstrap replicates", path.display(), cfg.bootstrap);
            return Ok(Curves {
                printed: Printed { stdout: csv, stderr: vec![format!("rockfrag fragility: {note}")] },
                points: vec![],
                title: note,
            });
        }
        let (models, warnings) = self.case.models()?;
        let points = fragility_curves(&models, &Capacities::default(), &case, pgvs, self.case.method()?)?;
        let title = format!(
            "Fragility, models {}, alpha = {:.4} rad, f_r = {} rad/s",
            models.name, case.alpha_rad, case.fr_rad_s
        );
        Ok(Curves { printed: Printed { stdout: outputs::curves_csv(&points)?, stderr: warnings }, points, title })
    }
}

/// The options of `rockfrag design`.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct DesignRequest {
    #[cfg_attr(feature = "clap", command(flatten))]
    pub case: CaseRequest,
    /// alpha values FROM:TO:N (rad, linear; default pi/30 to pi/8 in 46 steps).
    #[cfg_attr(feature = "clap", arg(long, value_parser = parse_alphas))]
    pub alphas: Option<Values>,
    /// Print the design answer as JSON (admissible range, the paper's reading and the
    /// risk-optimal alpha, as `summary.json`'s `design_answer`, plus the cost-optimal
    /// alpha and every alpha's binding criterion) instead of the CSV sweep.
    #[cfg_attr(feature = "clap", arg(long))]
    pub json: bool,
    /// Hazard curve of the risk-optimal and cost-optimal alphas (with --json): `example`
    /// or a CSV file of `im,annual_rate` (PGV in m/s).
    #[cfg_attr(feature = "clap", arg(long, default_value = "example"))]
    pub hazard: String,
    /// A criterion fails only where P_rocking - P_as-built exceeds this absolute
    /// probability (default 0.01: the binomial standard error of a 1 % share from 100
    /// records; `rockfrag_fragility::decision`).
    #[cfg_attr(feature = "clap", arg(long, default_value_t = rockfrag_fragility::DEFAULT_DECISION_TOLERANCE))]
    pub tolerance: f64,
}

/// A sweep for a chart: the points, the model set's name and the alpha range.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The CSV (or JSON) and the notes: warnings and the admissible range.
    pub printed: Printed,
    /// The points (empty with `--json`).
    pub points: Vec<DesignPoint>,
    /// The model set's name.
    pub models: String,
    /// The first and last alpha, rad.
    pub alpha_range_rad: (f64, f64),
}

impl DesignRequest {
    /// The sweep (CSV, with the admissible range as a note) or the decision (JSON).
    pub fn run(&self) -> Result<Sweep> {
        let (models, mut warnings) = self.case.models()?;
        let (pi, range) = (std::f64::consts::PI, rockfrag_fragility::DESIGN_ALPHA_RANGE_RAD);
        let alphas = self.alphas.clone().map(|v| v.0).unwrap_or_else(|| {
            rockfrag_fragility::alpha_grid(range.0, range.1, rockfrag_fragility::DESIGN_ALPHA_COUNT)
        });
        let (case, pgvs, m) = (self.case.case(), &self.case.pgv.0, self.case.method()?);
        let rule = DecisionRule { tolerance: self.tolerance, data_range: None };
        rule.validate()?;
        let alpha_range_rad = (alphas[0], alphas[alphas.len() - 1]);
        let caps = Capacities::default();
        if self.json {
            let hazard = outputs::load_hazard(&self.hazard)?;
            let curves = |c: &SampleCase, p: &[f64]| fragility_curves(&models, &caps, c, p, m);
            let d = rockfrag_fragility::decide(&curves, &case, &alphas, pgvs, &hazard, &rule)?;
            let mut printed = Printed::json(&outputs::design_json(&models.name, &d))?;
            printed.stderr = warnings;
            return Ok(Sweep { printed, points: vec![], models: models.name, alpha_range_rad });
        }
        let (points, admissible) = alpha_sweep(&models, &caps, &case, &alphas, pgvs, m, &rule)?;
        warnings.push(match admissible {
            Some((a0, a1)) => {
                format!("admissible alpha: {a0:.4} to {a1:.4} rad (pi/{:.1} to pi/{:.1})", pi / a0, pi / a1)
            }
            None => "no admissible alpha in the sweep".to_string(),
        });
        let printed = Printed { stdout: outputs::sweep_csv(&points)?, stderr: warnings };
        Ok(Sweep { printed, points, models: models.name, alpha_range_rad })
    }
}

/// The options of `rockfrag risk`.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct RiskRequest {
    #[cfg_attr(feature = "clap", command(flatten))]
    pub case: CaseRequest,
    /// Hazard curve CSV with columns `im,annual_rate` (IM increasing, rate decreasing;
    /// PGV in m/s for the model sets); `example` is the shipped example curve
    /// (`crates/fragility/data/hazard_example_pgv.md`).
    #[cfg_attr(feature = "clap", arg(long))]
    pub hazard: String,
    /// Integrate one lognormal fragility with this median instead of a model set.
    #[cfg_attr(feature = "clap", arg(long, requires = "fragility_beta", value_parser = super::positive, allow_hyphen_values = true))]
    pub fragility_median: Option<f64>,
    /// Its dispersion.
    #[cfg_attr(feature = "clap", arg(long, requires = "fragility_median", value_parser = super::positive, allow_hyphen_values = true))]
    pub fragility_beta: Option<f64>,
}

impl RiskRequest {
    /// The annual rates as JSON.
    pub fn run(&self) -> Result<Printed> {
        let hazard = outputs::load_hazard(&self.hazard)?;
        if let (Some(m), Some(b)) = (self.fragility_median, self.fragility_beta) {
            return Printed::json(&outputs::lognormal_risk_json(&hazard, m, b)?);
        }
        let (models, warnings) = self.case.models()?;
        let mut p = Printed::json(&outputs::damage_state_risk_json(&models, &self.case.case(), &hazard)?)?;
        p.stderr = warnings;
        Ok(p)
    }
}
