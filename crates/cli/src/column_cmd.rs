//! `rockfrag pushover`: the as-built column as a fibre beam-column with P-Delta
//! (rockfrag_dynamics::column).
use anyhow::{Context, Result};
use rockfrag_dynamics::{ColumnOptions, pushover};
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
    #[arg(long, allow_hyphen_values = true, value_parser = crate::output::positive)]
    height_m: f64,
    /// Axial load, kN (compression), applied before the lateral load.
    #[arg(long, allow_hyphen_values = true, value_parser = crate::output::non_negative)]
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
    /// Plastic-hinge integration at the base with this hinge length, m (Scott and
    /// Fenves 2006, OpenSees' HingeRadau with lp_J = 0: a softening branch that does not
    /// depend on the mesh); `auto`: Priestley et al. (1996) Eq. (5.31) for the height.
    /// Without it: Gauss-Lobatto with 5 points over the height, OpenSees' default.
    #[arg(long)]
    hinge_length_m: Option<String>,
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

pub fn pushover_cmd(a: PushoverArgs) -> Result<ExitCode> {
    let sec = outputs::read_section(&a.section)?;
    let fs = sec.fibre_section(a.layers)?;
    if a.fibres {
        crate::output::print_json(&outputs::fibres_json(&fs))?;
        return Ok(ExitCode::SUCCESS);
    }
    let hinge = match a.hinge_length_m.as_deref() {
        None => None,
        Some("auto") => Some(sec.plastic_hinge_length_m(a.height_m)),
        Some(v) => Some(v.parse::<f64>().with_context(|| format!("--hinge-length-m {v:?}: a length in m or `auto`"))?),
    };
    let opts = match hinge {
        Some(lp) => ColumnOptions { p_delta: !a.no_p_delta, ..ColumnOptions::hinge(lp) },
        None => ColumnOptions { p_delta: !a.no_p_delta, ..Default::default() },
    };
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
