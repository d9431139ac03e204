//! `rockfrag pushover` and `rockfrag simulate --fixed-base --column fibre`: the as-built
//! column as a fibre beam-column with P-Delta (rockfrag_dynamics::column).
use crate::dynamics_cmd::SimulateArgs;
use crate::output::{json_num, num};
use anyhow::{Context, Result, bail};
use rockfrag_dynamics::{ColumnOptions, GroundMotion, STANDARD_GRAVITY_M_S2, pushover, simulate_fibre_column};
use rockfrag_sampling::{ColumnSection, FIBRE_LAYERS};
use serde_json::json;
use std::path::{Path, PathBuf};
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
pub fn read_section(path: &Path) -> Result<ColumnSection> {
    Ok(rockfrag_study::outputs::read_section(path)?)
}

fn positive(x: f64, what: &str) -> Result<f64> {
    if x.is_finite() && x > 0.0 { Ok(x) } else { bail!("{what} must be positive, got {x}") }
}

pub fn pushover_cmd(a: PushoverArgs) -> Result<ExitCode> {
    let sec = read_section(&a.section)?;
    positive(a.height_m, "--height-m")?;
    if !(a.axial_load_kn.is_finite() && a.axial_load_kn >= 0.0) {
        bail!("--axial-load-kn must be >= 0 (compression), got {}", a.axial_load_kn);
    }
    let fs = sec.fibre_section(a.layers)?;
    if a.fibres {
        use rockfrag_dynamics::section::FibreMaterial;
        let rows: Vec<_> = fs
            .fibres()
            .iter()
            .map(|f| {
                let (kind, params): (&str, Vec<f64>) = match &f.material {
                    FibreMaterial::Steel(m) => ("Steel02", m.parameters().to_vec()),
                    FibreMaterial::Concrete(m) => ("Concrete04", m.parameters().to_vec()),
                };
                json!({"y_m": f.y_m, "area_m2": f.area_m2, "material": kind, "parameters": params})
            })
            .collect();
        crate::output::print_json(&json!({"squash_load_kn": fs.squash_load_n() / 1e3, "fibres": rows}))?;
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
    let mut out = std::io::stdout().lock();
    use std::io::Write;
    if a.csv {
        writeln!(out, "drift_ratio,base_shear_kn,base_moment_knm,base_curvature_1_m,axial_displacement_m")?;
        for p in &pts {
            writeln!(
                out,
                "{},{},{},{},{}",
                num(p.drift_ratio),
                num(p.base_shear_n / 1e3),
                num(p.base_moment_nm / 1e3),
                num(p.base_curvature_1_m),
                num(p.axial_displacement_m)
            )?;
        }
    } else {
        let rows: Vec<_> = pts
            .iter()
            .map(|p| {
                json!({"drift_ratio": json_num(p.drift_ratio), "base_shear_kn": json_num(p.base_shear_n / 1e3),
                       "base_moment_knm": json_num(p.base_moment_nm / 1e3),
                       "base_curvature_1_m": json_num(p.base_curvature_1_m),
                       "axial_displacement_m": json_num(p.axial_displacement_m)})
            })
            .collect();
        drop(out);
        crate::output::print_json(&json!({ "points": rows }))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// `simulate --fixed-base --column fibre`.
pub fn simulate_fibre(a: &SimulateArgs, motion: &GroundMotion) -> Result<ExitCode> {
    if a.omega_n.is_some() {
        bail!("--omega-n does not apply to --column fibre: w_n follows from the section after gravity");
    }
    let path = a.section.as_ref().context("--column fibre needs --section FILE.ron")?;
    let sec = read_section(path)?;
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
