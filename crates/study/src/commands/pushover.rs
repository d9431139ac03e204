//! `rockfrag pushover`: the as-built column as a fibre beam-column with P-Delta
//! (`rockfrag_dynamics::column`), displacement-controlled.

use super::Printed;
use crate::{Context, Result, outputs};
use rockfrag_dynamics::{ColumnOptions, pushover};
use std::path::PathBuf;

/// The options of one pushover (the flags of `rockfrag pushover`).
#[derive(Debug, Clone)]
#[cfg_attr(feature = "clap", derive(clap::Args))]
pub struct PushoverRequest {
    /// The section: a RON `ColumnSection` file (shape, width_m, depth_m, cover_m,
    /// rho_long, bar_diameter_m, hoop_diameter_m, hoop_spacing_m, fc_pa, fy_pa, fyh_pa,
    /// es_pa, hardening_ratio, eps_su).
    #[cfg_attr(feature = "clap", arg(long))]
    pub section: PathBuf,
    /// Column height h, m (the load at the top).
    #[cfg_attr(feature = "clap", arg(long, allow_hyphen_values = true, value_parser = super::positive))]
    pub height_m: f64,
    /// Axial load, kN (compression), applied before the lateral load.
    #[cfg_attr(feature = "clap", arg(long, allow_hyphen_values = true, value_parser = super::non_negative))]
    pub axial_load_kn: f64,
    /// Largest drift ratio of the displacement-controlled pushover.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 0.06, allow_hyphen_values = true))]
    pub drift_to: f64,
    /// Steps to the largest drift.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = 60))]
    pub steps: usize,
    /// Without P-Delta.
    #[cfg_attr(feature = "clap", arg(long))]
    pub no_p_delta: bool,
    /// Plastic-hinge integration at the base with this hinge length, m (Scott and
    /// Fenves 2006, OpenSees' HingeRadau with lp_J = 0: a softening branch that does not
    /// depend on the mesh); `auto`: Priestley et al. (1996) Eq. (5.31) for the height.
    /// Without it: Gauss-Lobatto with 5 points over the height, OpenSees' default.
    #[cfg_attr(feature = "clap", arg(long))]
    pub hinge_length_m: Option<String>,
    /// Fibre strips across the section.
    #[cfg_attr(feature = "clap", arg(long, default_value_t = rockfrag_sampling::FIBRE_LAYERS))]
    pub layers: usize,
    /// Print the fibres of the section (height, area, material and its parameters) as
    /// JSON and stop: the layout to rebuild the same section in OpenSees.
    #[cfg_attr(feature = "clap", arg(long))]
    pub fibres: bool,
    /// Print CSV (drift_ratio, base_shear_kn, base_moment_knm, base_curvature_1_m,
    /// axial_displacement_m); without it, JSON.
    #[cfg_attr(feature = "clap", arg(long))]
    pub csv: bool,
}

impl PushoverRequest {
    /// Runs the pushover: JSON (or CSV) of its points, with a warning where the column
    /// could not follow the imposed displacement to the end.
    pub fn run(&self) -> Result<Printed> {
        let sec = outputs::read_section(&self.section)?;
        let fs = sec.fibre_section(self.layers)?;
        if self.fibres {
            return Printed::json(&outputs::fibres_json(&fs));
        }
        let hinge = match self.hinge_length_m.as_deref() {
            None => None,
            Some("auto") => Some(sec.plastic_hinge_length_m(self.height_m)),
            Some(v) => {
                Some(v.parse::<f64>().with_context(|| format!("--hinge-length-m {v:?}: a length in m or `auto`"))?)
            }
        };
        let opts = match hinge {
            Some(lp) => ColumnOptions { p_delta: !self.no_p_delta, ..ColumnOptions::hinge(lp) },
            None => ColumnOptions { p_delta: !self.no_p_delta, ..Default::default() },
        };
        let pts = pushover(&fs, self.height_m, self.axial_load_kn * 1e3, self.drift_to, self.steps, opts)
            .with_context(|| format!("pushover of {}", self.section.display()))?;
        let mut out = if self.csv {
            Printed::text(outputs::pushover_csv(&pts)?)
        } else {
            Printed::json(&outputs::pushover_json(&pts))?
        };
        if pts.len() < self.steps + 1 {
            out.warn(format!(
                "the pushover stopped at drift {} (the column cannot follow the imposed displacement further)",
                pts.last().map(|p| p.drift_ratio).unwrap_or(0.0)
            ));
        }
        Ok(out)
    }
}
