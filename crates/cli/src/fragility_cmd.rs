//! `rockfrag fragility` and `rockfrag design`.
use crate::output::{json_num, num};
use anyhow::{Context, Result, bail};
use rockfrag_fragility::{Capacities, Method, ModelSet, SampleCase, alpha_sweep, fragility_curves, pgv_levels};
use rockfrag_report::plot::{Chart, Series, Style, render_svg};
use std::path::PathBuf;
use std::process::ExitCode;

/// The bridge, model and method options shared by both commands.
#[derive(Debug, clap::Args)]
pub struct CaseArgs {
    /// Model set: `paper`, `paper_corrected` or a RON file (e.g. a study's models.ron).
    #[arg(long, default_value = "paper")]
    models: String,
    /// PGV levels FROM:TO:N (m/s, log-spaced).
    #[arg(long, default_value = "0.02:2.0:50")]
    pgv: String,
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

    fn pgvs(&self) -> Result<Vec<f64>> {
        let (a, b, n) = parse_range(&self.pgv, "--pgv")?;
        Ok(pgv_levels(a, b, n)?)
    }
}

/// Parses FROM:TO:N.
pub fn parse_range(s: &str, flag: &str) -> Result<(f64, f64, usize)> {
    Ok(rockfrag_study::outputs::parse_range(s, flag)?)
}

/// Loads a built-in set or a RON file.
pub fn load_models(spec: &str) -> Result<ModelSet> {
    Ok(rockfrag_study::outputs::load_models(spec)?)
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
    #[arg(long)]
    alphas: Option<String>,
    /// Print the design answer as JSON (admissible range, the paper's reading and the
    /// risk-optimal alpha, as `summary.json`'s `design_answer`, plus the cost-optimal
    /// alpha and every alpha's binding criterion) instead of the CSV sweep.
    #[arg(long)]
    json: bool,
    /// Hazard curve of the risk-optimal and cost-optimal alphas (with --json): `example`
    /// or a CSV file of `im,annual_rate` (PGV in m/s).
    #[arg(long, default_value = "example")]
    hazard: String,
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
    if a.case.models != "paper" {
        bail!("--bootstrap-cases refits the models of the cases: leave --models out");
    }
    let mut cfg = rockfrag_study::StudyConfig::default_study();
    cfg.bootstrap = a.bootstrap;
    cfg.bootstrap_seed = a.bootstrap_seed;
    cfg.bootstrap_reselect = a.bootstrap_reselect;
    let table = rockfrag_study::fit::Table::read(path)?;
    let csv = rockfrag_study::analysis::bootstrap_cases_curves(&cfg, &table, &a.case.case(), &a.case.pgvs()?)?;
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
    let models = load_models(&a.case.models)?;
    let case = a.case.case();
    let pts = fragility_curves(&models, &Capacities::default(), &case, &a.case.pgvs()?, method(&a.case)?)?;
    std::io::Write::write_all(&mut std::io::stdout().lock(), rockfrag_study::outputs::curves_csv(&pts)?.as_bytes())?;
    if let Some(path) = &a.case.svg {
        let title = format!(
            "Fragility, models {}, alpha = {:.4} rad, f_r = {} rad/s",
            models.name, case.alpha_rad, case.fr_rad_s
        );
        std::fs::write(path, render_svg(&rockfrag_report::plot::curves_chart(&title, &pts)))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(ExitCode::SUCCESS)
}

pub fn design(a: DesignArgs) -> Result<ExitCode> {
    let models = load_models(&a.case.models)?;
    let pi = std::f64::consts::PI;
    let (lo, hi) = rockfrag_fragility::DESIGN_ALPHA_RANGE_RAD;
    let (lo, hi, n) = match &a.alphas {
        Some(s) => parse_range(s, "--alphas")?,
        None => (lo, hi, rockfrag_fragility::DESIGN_ALPHA_COUNT),
    };
    if n == 0 {
        bail!("--alphas needs at least one value");
    }
    let alphas = rockfrag_fragility::alpha_grid(lo, hi, n);
    if a.json {
        let hazard = read_hazard(&a.hazard)?;
        let caps = Capacities::default();
        let m = method(&a.case)?;
        let curves = |c: &rockfrag_fragility::SampleCase, p: &[f64]| {
            rockfrag_fragility::fragility_curves(&models, &caps, c, p, m)
        };
        let d = rockfrag_fragility::decide(&curves, &a.case.case(), &alphas, &a.case.pgvs()?, &hazard)?;
        let pair = |x: Option<(f64, f64)>| x.map(|x| serde_json::json!([json_num(x.0), json_num(x.1)]));
        let opt = |x: Option<f64>| x.map(json_num);
        let rows: Vec<_> = d
            .rows
            .iter()
            .map(|r| {
                serde_json::json!({
                    "alpha_rad": json_num(r.alpha_rad),
                    "binding": r.binding,
                    "overturn_excess": json_num(r.overturn.max_excess),
                    "overturn_pgv_m_s": json_num(r.overturn.pgv_m_s),
                    "column_excess": json_num(r.column.max_excess),
                    "column_pgv_m_s": json_num(r.column.pgv_m_s),
                    "overturn_rate": json_num(r.overturn_rate),
                    "asbuilt_ds4_rate": json_num(r.asbuilt_ds4_rate),
                    "rocking_cost": json_num(r.rocking_cost),
                    "asbuilt_cost": json_num(r.asbuilt_cost),
                })
            })
            .collect();
        crate::output::print_json(&serde_json::json!({
            "model_set": models.name,
            "admissible": pair(d.admissible),
            "paper_reading": pair(d.paper_reading),
            "risk_optimal_alpha": opt(d.risk_optimal_alpha),
            "lower_end": opt(d.lower_end),
            "upper_end": opt(d.upper_end),
            "least_overturning_alpha": json_num(d.least_overturning_alpha),
            "cost_optimal_alpha": json_num(d.cost_optimal_alpha),
            "rocking_cheaper": d.rocking_cheaper,
            "alphas": rows,
        }))?;
        return Ok(ExitCode::SUCCESS);
    }
    let (pts, range) =
        alpha_sweep(&models, &Capacities::default(), &a.case.case(), &alphas, &a.case.pgvs()?, method(&a.case)?)?;
    let mut w = csv::Writer::from_writer(std::io::stdout().lock());
    w.write_record(["alpha_rad", "alpha_over_pi", "max_overturn_excess", "max_column_excess", "admissible"])?;
    for p in &pts {
        w.write_record([
            num(p.alpha_rad),
            num(p.alpha_rad / pi),
            num(p.max_overturn_excess),
            num(p.max_column_excess),
            p.admissible.to_string(),
        ])?;
    }
    w.flush()?;
    match range {
        Some((a0, a1)) => {
            eprintln!("admissible alpha: {a0:.4} to {a1:.4} rad (pi/{:.1} to pi/{:.1})", pi / a0, pi / a1)
        }
        None => eprintln!("no admissible alpha in the sweep"),
    }
    if let Some(path) = &a.case.svg {
        let chart = Chart {
            title: format!("Slenderness design, models {}", models.name),
            x_label: "alpha (rad)".into(),
            y_label: "Largest excess over the PGV range".into(),
            x_log: false,
            y_range: None,
            x_range: None,
            diagonal: false,
            series: vec![
                Series {
                    name: "P_O - as-built DS4".into(),
                    points: pts.iter().map(|p| (p.alpha_rad, p.max_overturn_excess)).collect(),
                    style: Style::Line,
                    color: None,
                },
                Series {
                    name: "P_C - as-built DS1".into(),
                    points: pts.iter().map(|p| (p.alpha_rad, p.max_column_excess)).collect(),
                    style: Style::Line,
                    color: None,
                },
                Series { name: "zero".into(), points: vec![(lo, 0.0), (hi, 0.0)], style: Style::Dashed, color: None },
            ],
        };
        std::fs::write(path, render_svg(&chart)).with_context(|| format!("writing {}", path.display()))?;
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
    #[arg(long, requires = "fragility_beta")]
    fragility_median: Option<f64>,
    /// Its dispersion.
    #[arg(long, requires = "fragility_median")]
    fragility_beta: Option<f64>,
    /// Print JSON (the only format).
    #[arg(long)]
    json: bool,
}

/// Reads a hazard curve: `example` or a CSV file (errors name the file and line).
pub fn read_hazard(spec: &str) -> Result<rockfrag_fragility::HazardCurve> {
    if spec == "example" {
        return Ok(rockfrag_fragility::HazardCurve::example());
    }
    let text = std::fs::read_to_string(spec).with_context(|| format!("reading {spec}"))?;
    Ok(rockfrag_fragility::HazardCurve::from_csv(&text, spec)?)
}

pub fn risk(a: RiskArgs) -> Result<ExitCode> {
    let hazard = read_hazard(&a.hazard)?;
    let p50 = |l: f64| rockfrag_fragility::probability_in_years(l, 50.0);
    let out = if let (Some(m), Some(b)) = (a.fragility_median, a.fragility_beta) {
        if !(m.is_finite() && m > 0.0 && b.is_finite() && b > 0.0) {
            bail!("--fragility-median and --fragility-beta must be positive, got {m} and {b}");
        }
        let nd = statrs::distribution::Normal::standard();
        use statrs::distribution::ContinuousCDF;
        let l = hazard.mean_annual_frequency(|x| nd.cdf((x / m).ln() / b));
        serde_json::json!({"annual_rate": crate::output::json_num(l), "p_50_years": crate::output::json_num(p50(l))})
    } else {
        let models = load_models(&a.case.models)?;
        let rates = rockfrag_fragility::damage_state_rates(&models, &a.case.case(), &hazard)?;
        let mut m = serde_json::Map::new();
        m.insert("models".into(), serde_json::json!(models.name));
        for (k, l) in rates {
            m.insert(k, serde_json::json!({"annual_rate": crate::output::json_num(l), "p_50_years": crate::output::json_num(p50(l))}));
        }
        serde_json::Value::Object(m)
    };
    crate::output::print_json(&out)?;
    Ok(ExitCode::SUCCESS)
}
