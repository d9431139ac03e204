//! `rockfrag fragility` and `rockfrag design`.
use anyhow::{Result, bail};
use rockfrag_fragility::{Capacities, Method, SampleCase, alpha_sweep, fragility_curves, pgv_levels};
use rockfrag_report::plot::render_svg;
use std::path::PathBuf;
use std::process::ExitCode;

/// The bridge, model and method options shared by both commands.
#[derive(Debug, clap::Args)]
pub struct CaseArgs {
    /// Model set: `study` (the default: the paper's equation forms refitted by the
    /// default study, whose decision the study reports), `study-stepwise`,
    /// `paper-as-printed` (Eqs. (10)-(15) as printed), `paper-corrected` (Eq. (15)'s
    /// omega_p sign flipped), or a RON file (e.g. a study's models.ron).
    #[arg(long)]
    models: Option<String>,
    /// PGV levels FROM:TO:N (m/s, log-spaced).
    #[arg(long, default_value = "0.02:2.0:50", value_parser = parse_pgv)]
    pgv: Values,
    /// Slenderness alpha, rad (default pi/15).
    #[arg(long)]
    alpha: Option<f64>,
    /// Frequency parameter f_r, rad/s.
    #[arg(long, default_value_t = 1.1)]
    fr: f64,
    /// Column frequency omega_n, rad/s.
    #[arg(long, default_value_t = 10.0)]
    omega_n: f64,
    /// Damping ratio zeta_n.
    #[arg(long, default_value_t = 0.045)]
    zeta: f64,
    /// omega_p, rad/s.
    #[arg(long, default_value_t = 20.0)]
    omega_p: f64,
    /// omega_v, rad/s (default 5 f_r).
    #[arg(long)]
    omega_v: Option<f64>,
    /// CAV_2, m/s.
    #[arg(long, default_value_t = 3.0)]
    cav2: f64,
    /// How P(D > C) is computed: closed-form (Phi((mu_D - ln C_m) / sqrt(s_D^2 +
    /// beta_C^2)), exact for lognormal demand and capacity) or monte-carlo (the paper's
    /// section 4.3 procedure).
    #[arg(long, default_value = "closed-form", value_parser = ["closed-form", "monte-carlo"])]
    method: String,
    /// Monte Carlo samples per level (with --method monte-carlo).
    #[arg(long, default_value_t = 1_000_000)]
    samples: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Independent random streams per level instead of common random numbers.
    #[arg(long)]
    independent_levels: bool,
    /// Draw the curves into this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// CSV output (the default and only format).
    #[arg(long)]
    csv: bool,
}

impl CaseArgs {
    /// The model set of `--models` (default `study`), with a warning on stderr for the
    /// paper's equations as printed.
    fn models(&self) -> Result<rockfrag_fragility::ModelSet> {
        let m = rockfrag_study::outputs::load_models(self.models.as_deref().unwrap_or("study"))?;
        if m.is_paper_as_printed() {
            eprintln!("{}", rockfrag_study::outputs::PAPER_AS_PRINTED_WARNING);
        }
        Ok(m)
    }

    fn case(&self) -> SampleCase {
        SampleCase {
            alpha_rad: self.alpha.unwrap_or(std::f64::consts::PI / 15.0),
            fr_rad_s: self.fr,
            omega_n_rad_s: self.omega_n,
            zeta: self.zeta,
            omega_p_rad_s: self.omega_p,
            omega_v_rad_s: self.omega_v.unwrap_or(5.0 * self.fr),
            cav2_m_s: self.cav2,
        }
    }

    fn pgvs(&self) -> Vec<f64> {
        self.pgv.0.clone()
    }
}

/// The values of a `FROM:TO:N` option (one clap value, not a list of them).
#[derive(Debug, Clone)]
pub struct Values(pub Vec<f64>);

/// `--pgv FROM:TO:N`: log-spaced positive levels, checked before any work.
fn parse_pgv(s: &str) -> Result<Values, String> {
    let (a, b, n) = rockfrag_study::outputs::parse_range(s, "--pgv").map_err(|e| e.to_string())?;
    pgv_levels(a, b, n).map(Values).map_err(|e| e.to_string())
}

/// `--alphas FROM:TO:N`: at least one alpha (rad, linear).
fn parse_alphas(s: &str) -> Result<Values, String> {
    let (lo, hi, n) = rockfrag_study::outputs::parse_range(s, "--alphas").map_err(|e| e.to_string())?;
    if n == 0 {
        return Err("--alphas needs at least one value".into());
    }
    Ok(Values(rockfrag_fragility::alpha_grid(lo, hi, n)))
}

/// Arguments of `rockfrag fragility`.
#[derive(Debug, clap::Args)]
pub struct FragilityArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// A study's cases.csv: the curves of its paper-form refit with the 5 % and 95 %
    /// bootstrap percentiles as `<column>_lo` and `<column>_hi` (replaces --models).
    #[arg(long)]
    bootstrap_cases: Option<PathBuf>,
    /// Bootstrap replicates (with --bootstrap-cases).
    #[arg(long, default_value_t = 500)]
    bootstrap: usize,
    /// Bootstrap seed.
    #[arg(long, default_value_t = 13)]
    bootstrap_seed: u64,
    /// Rerun the stepwise selection in every replicate.
    #[arg(long)]
    bootstrap_reselect: bool,
}

/// Arguments of `rockfrag design`.
#[derive(Debug, clap::Args)]
pub struct DesignArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// alpha values FROM:TO:N (rad, linear; default pi/30 to pi/8 in 46 steps).
    #[arg(long, value_parser = parse_alphas)]
    alphas: Option<Values>,
    /// Print the design answer as JSON (admissible range, the paper's reading and the
    /// risk-optimal alpha, as `summary.json`'s `design_answer`, plus the cost-optimal
    /// alpha and every alpha's binding criterion) instead of the CSV sweep.
    #[arg(long)]
    json: bool,
    /// Hazard curve of the risk-optimal and cost-optimal alphas (with --json): `example`
    /// or a CSV file of `im,annual_rate` (PGV in m/s).
    #[arg(long, default_value = "example")]
    hazard: String,
    /// A criterion fails only where P_rocking - P_as-built exceeds this absolute
    /// probability (default 0.01: the binomial standard error of a 1 % share from 100
    /// records; `rockfrag_fragility::decision`).
    #[arg(long, default_value_t = rockfrag_fragility::DEFAULT_DECISION_TOLERANCE)]
    tolerance: f64,
}

fn method(c: &CaseArgs) -> Result<Method> {
    if c.method == "closed-form" {
        Ok(Method::ClosedForm)
    } else {
        if c.samples == 0 {
            bail!("--samples must be at least 1");
        }
        Ok(Method::MonteCarlo { samples: c.samples, seed: c.seed, common: !c.independent_levels })
    }
}

fn fragility_bootstrap(a: &FragilityArgs, path: &std::path::Path) -> Result<ExitCode> {
    if a.case.models.is_some() {
        bail!("--bootstrap-cases refits the models of the cases: leave --models out");
    }
    let mut cfg = rockfrag_study::StudyConfig::default_study();
    cfg.bootstrap = a.bootstrap;
    cfg.bootstrap_seed = a.bootstrap_seed;
    cfg.bootstrap_reselect = a.bootstrap_reselect;
    let table = rockfrag_study::table::Table::read(path)?;
    let csv = rockfrag_study::analysis::bootstrap_cases_curves(&cfg, &table, &a.case.case(), &a.case.pgvs())?;
    std::io::Write::write_all(&mut std::io::stdout().lock(), csv.as_bytes())?;
    eprintln!(
        "rockfrag fragility: paper-form refit of {} with B = {} bootstrap replicates",
        path.display(),
        cfg.bootstrap
    );
    Ok(ExitCode::SUCCESS)
}

pub fn fragility(a: FragilityArgs) -> Result<ExitCode> {
    if let Some(p) = a.bootstrap_cases.clone() {
        return fragility_bootstrap(&a, &p);
    }
    let models = a.case.models()?;
    let case = a.case.case();
    let pts = fragility_curves(&models, &Capacities::default(), &case, &a.case.pgvs(), method(&a.case)?)?;
    std::io::Write::write_all(&mut std::io::stdout().lock(), rockfrag_study::outputs::curves_csv(&pts)?.as_bytes())?;
    if let Some(path) = &a.case.svg {
        let title = format!(
            "Fragility, models {}, alpha = {:.4} rad, f_r = {} rad/s",
            models.name, case.alpha_rad, case.fr_rad_s
        );
        rockfrag_study::io::write_atomic(path, render_svg(&rockfrag_report::plot::curves_chart(&title, &pts)))?;
    }
    Ok(ExitCode::SUCCESS)
}

pub fn design(a: DesignArgs) -> Result<ExitCode> {
    use rockfrag_study::outputs::{design_json, sweep_csv};
    let models = a.case.models()?;
    let (pi, range) = (std::f64::consts::PI, rockfrag_fragility::DESIGN_ALPHA_RANGE_RAD);
    let alphas =
        a.alphas.clone().map(|v| v.0).unwrap_or_else(|| {
            rockfrag_fragility::alpha_grid(range.0, range.1, rockfrag_fragility::DESIGN_ALPHA_COUNT)
        });
    let (case, pgvs, m) = (a.case.case(), a.case.pgvs(), method(&a.case)?);
    let rule = rockfrag_fragility::DecisionRule { tolerance: a.tolerance, data_range: None };
    rule.validate()?;
    if a.json {
        let hazard = rockfrag_study::outputs::load_hazard(&a.hazard)?;
        let caps = Capacities::default();
        let curves = |c: &SampleCase, p: &[f64]| fragility_curves(&models, &caps, c, p, m);
        let d = rockfrag_fragility::decide(&curves, &case, &alphas, &pgvs, &hazard, &rule)?;
        crate::output::print_json(&design_json(&models.name, &d))?;
        return Ok(ExitCode::SUCCESS);
    }
    let (pts, admissible) = alpha_sweep(&models, &Capacities::default(), &case, &alphas, &pgvs, m, &rule)?;
    std::io::Write::write_all(&mut std::io::stdout().lock(), sweep_csv(&pts)?.as_bytes())?;
    match admissible {
        Some((a0, a1)) => {
            eprintln!("admissible alpha: {a0:.4} to {a1:.4} rad (pi/{:.1} to pi/{:.1})", pi / a0, pi / a1)
        }
        None => eprintln!("no admissible alpha in the sweep"),
    }
    if let Some(path) = &a.case.svg {
        let (lo, hi) = (alphas[0], alphas[alphas.len() - 1]);
        rockfrag_study::io::write_atomic(
            path,
            render_svg(&rockfrag_report::plot::design_chart(&models.name, &pts, (lo, hi))),
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Arguments of `rockfrag risk`.
#[derive(Debug, clap::Args)]
pub struct RiskArgs {
    #[command(flatten)]
    case: CaseArgs,
    /// Hazard curve CSV with columns `im,annual_rate` (IM increasing, rate decreasing;
    /// PGV in m/s for the model sets); `example` is the shipped example curve
    /// (`crates/fragility/data/hazard_example_pgv.md`).
    #[arg(long)]
    hazard: String,
    /// Integrate one lognormal fragility with this median instead of a model set.
    #[arg(long, requires = "fragility_beta", value_parser = crate::output::positive, allow_hyphen_values = true)]
    fragility_median: Option<f64>,
    /// Its dispersion.
    #[arg(long, requires = "fragility_median", value_parser = crate::output::positive, allow_hyphen_values = true)]
    fragility_beta: Option<f64>,
    /// Print JSON (the only format).
    #[arg(long)]
    json: bool,
}

pub fn risk(a: RiskArgs) -> Result<ExitCode> {
    let hazard = rockfrag_study::outputs::load_hazard(&a.hazard)?;
    let out = if let (Some(m), Some(b)) = (a.fragility_median, a.fragility_beta) {
        rockfrag_study::outputs::lognormal_risk_json(&hazard, m, b)?
    } else {
        rockfrag_study::outputs::damage_state_risk_json(&a.case.models()?, &a.case.case(), &hazard)?
    };
    crate::output::print_json(&out)?;
    Ok(ExitCode::SUCCESS)
}
