//! `rockfrag pushover` and `rockfrag simulate --fixed-base --column fibre`: the as-built
//! column as a fibre beam-column with P-Delta (rockfrag_dynamics::column).
use crate::dynamics_cmd::SimulateArgs;
use anyhow::{Context, Result, bail};
use rockfrag_dynamics::{ColumnOptions, GroundMotion, STANDARD_GRAVITY_M_S2, pushover, simulate_fibre_column};
use rockfrag_sampling::FIBRE_LAYERS;
use rockfrag_study::outputs;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag pushover`.
#[derive(Debug, clap::Args)]
pub struct PushoverArgs {
    /// The section: a RON `ColumnSection` file (shape, width_m, depth_m, cover_m,
    /// rho_long, bar_diameter_m, hoop_diameter_m, hoop_spacing_m, fc_pa, fy_pa, fyh_pa,
    /// es_pa, hardening_ratio, eps_su).
    #[arg(long)]
    section: PathBuf,
    /// Column height h, m (the load at the top).
    #[arg(long, allow_hyphen_values = true)]
    height_m: f64,
    /// Axial load, kN (compression), applied before the lateral load.
    #[arg(long, allow_hyphen_values = true)]
    axial_load_kn: f64,
    /// Largest drift ratio of the displacement-controlled pushover.
    #[arg(long, default_value_t = 0.06, allow_hyphen_values = true)]
    drift_to: f64,
    /// Steps to the largest drift.
    #[arg(long, default_value_t = 60)]
    steps: usize,
    /// Without P-Delta.
    #[arg(long)]
    no_p_delta: bool,
    /// Fibre strips across the section.
    #[arg(long, default_value_t = FIBRE_LAYERS)]
    layers: usize,
    /// Print the fibres of the section (height, area, material and its parameters) as
    /// JSON and stop: the layout to rebuild the same section in OpenSees.
    #[arg(long)]
    fibres: bool,
    /// Print CSV (drift_ratio, base_shear_kn, base_moment_knm, base_curvature_1_m,
    /// axial_displacement_m); without it, JSON.
    #[arg(long)]
    csv: bool,
}

/// Reads a `ColumnSection` RON file; errors name the file and the line, column or field.
fn positive(x: f64, what: &str) -> Result<f64> {
    if x.is_finite() && x > 0.0 { Ok(x) } else { bail!("{what} must be positive, got {x}") }
}

pub fn pushover_cmd(a: PushoverArgs) -> Result<ExitCode> {
    let sec = outputs::read_section(&a.section)?;
    positive(a.height_m, "--height-m")?;
    if !(a.axial_load_kn.is_finite() && a.axial_load_kn >= 0.0) {
        bail!("--axial-load-kn must be >= 0 (compression), got {}", a.axial_load_kn);
    }
    let fs = sec.fibre_section(a.layers)?;
    if a.fibres {
        crate::output::print_json(&outputs::fibres_json(&fs))?;
        return Ok(ExitCode::SUCCESS);
    }
    let opts = ColumnOptions { p_delta: !a.no_p_delta, ..Default::default() };
    let pts = pushover(&fs, a.height_m, a.axial_load_kn * 1e3, a.drift_to, a.steps, opts)
        .with_context(|| format!("pushover of {}", a.section.display()))?;
    if pts.len() < a.steps + 1 {
        eprintln!(
            "rockfrag: warning: the pushover stopped at drift {} (the column cannot follow the imposed displacement further)",
            pts.last().map(|p| p.drift_ratio).unwrap_or(0.0)
        );
    }
    if a.csv {
        std::io::Write::write_all(&mut std::io::stdout().lock(), outputs::pushover_csv(&pts)?.as_bytes())?;
    } else {
        crate::output::print_json(&outputs::pushover_json(&pts))?;
    }
    Ok(ExitCode::SUCCESS)
}

pub fn simulate_fibre(a: &SimulateArgs, motion: &GroundMotion) -> Result<ExitCode> {
    if a.omega_n.is_some() {
        bail!("--omega-n does not apply to --column fibre: w_n follows from the section after gravity");
    }
    let path = a.section.as_ref().context("--column fibre needs --section FILE.ron")?;
    let sec = outputs::read_section(path)?;
    let h = positive(a.height_m.context("--column fibre needs --height-m H")?, "--height-m")?;
    let m = positive(a.mass_kg.context("--column fibre needs --mass-kg M")?, "--mass-kg")?;
    let p = match a.axial_load_kn {
        Some(p) if p.is_finite() && p >= 0.0 => p * 1e3,
        Some(p) => bail!("--axial-load-kn must be >= 0 (compression), got {p}"),
        None => m * STANDARD_GRAVITY_M_S2,
    };
    let fs = sec.fibre_section(FIBRE_LAYERS)?;
    let opts = ColumnOptions { p_delta: !a.no_p_delta, ..Default::default() };
    let r = simulate_fibre_column(&fs, h, m, p, a.zeta, motion, a.tail.min(10.0), opts)
        .with_context(|| format!("fibre column of {}", path.display()))?;
    crate::output::print_json(&rockfrag_study::outputs::fibre_json(&r, p, !a.no_p_delta))?;
    Ok(ExitCode::SUCCESS)
}
