//! `rockfrag validate`: model sets against direct simulation on held-out bridges
//! (`rockfrag_study::validation`), for a finished study's directory, and its report
//! (`rockfrag_report::write_validation_report`).
use anyhow::Result;
use rockfrag_study::outputs::load_models;
use rockfrag_study::validation::{self, Validation};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag validate`.
#[derive(Debug, clap::Args)]
pub struct ValidateArgs {
    /// A finished study's directory (`rockfrag study --out DIR`): its configuration,
    /// motion set and model files.
    #[arg(long)]
    study: PathBuf,
    /// Model sets to check, each a built-in name or a RON file (repeatable); default:
    /// the study's own sets and the paper's two.
    #[arg(long)]
    models: Vec<String>,
    /// Output directory.
    #[arg(long, default_value = "rockfrag-validate")]
    out: PathBuf,
    /// Replace a validation already in --out.
    #[arg(long)]
    overwrite: bool,
    /// Held-out bridges K.
    #[arg(long, default_value_t = Validation::default().bridges)]
    bridges: usize,
    /// Seed of the held-out bridges and of the cloud's motions (not the study's).
    #[arg(long, default_value_t = Validation::default().seed)]
    seed: u64,
    /// Motions per bridge of the held-out cloud.
    #[arg(long, default_value_t = Validation::default().motions)]
    motions: usize,
    /// Records of the study's motion set for the stripes (0: all).
    #[arg(long, default_value_t = Validation::default().records)]
    records: usize,
    /// PGV stripes, pgv:FROM:TO:N.
    #[arg(long, default_value_t = Validation::default().stripes)]
    stripes: String,
    /// The slenderness sweep, FROM:TO:N (pi/N allowed).
    #[arg(long, default_value_t = Validation::default().alphas)]
    alphas: String,
}

/// Runs the validation and prints each model set's verdict.
pub fn validate(a: ValidateArgs) -> Result<ExitCode> {
    let v = Validation {
        bridges: a.bridges,
        seed: a.seed,
        motions: a.motions,
        records: a.records,
        stripes: a.stripes,
        alphas: a.alphas,
    };
    v.check()?;
    let sets = a.models.iter().map(|m| Ok((m.clone(), load_models(m)?))).collect::<Result<Vec<_>>>()?;
    eprintln!(
        "validating on {} held-out bridges (a cloud of {} cases and {} stripes each) ...",
        v.bridges,
        v.bridges * v.motions,
        v.stripes
    );
    let report = |r: &validation::ValidationResults, out: &std::path::Path| {
        rockfrag_report::write_validation_report(r, out).map_err(rockfrag_study::pipeline::render_error)
    };
    let bar = crate::progress::Bar::new(false);
    let r = validation::validate_study(&a.study, Some(sets), v, &a.out, a.overwrite, &report, &bar)?;
    for s in &r.verdicts {
        let f = |x: &[Option<f64>; 3]| x.map(|v| v.map(|v| format!("{v:.3}")).unwrap_or("-".into())).join(" / ");
        println!(
            "{}: {} of {} bridges within the targets; largest mean |diff| P_O/P_C/DS4 {}, largest {}; {}",
            s.set,
            s.bridges_passing,
            r.config.bridges,
            f(&s.worst_mean),
            f(&s.worst_max),
            if s.passes { "passes" } else { "fails" }
        );
    }
    println!("route: {} ({})", r.trusted.route, r.trusted.why);
    println!("written to {} in {:.1} s", a.out.display(), r.seconds);
    Ok(ExitCode::SUCCESS)
}
