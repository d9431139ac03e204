//! Samples of one bridge of which some parameters are known (an inventory row) and the
//! rest are drawn from the population's distributions (Table 1), for `rockfrag
//! portfolio fragility` (issue 40).
//!
//! The mapping from what is known to the population's parameters:
//! - `spans` (2 or 3) is the number of spans; unknown, it is drawn with the population's
//!   three-span share;
//! - `deck_length_m` fixes the main span: L1 = L / 2 for two spans, L1 = L / (1 + 2
//!   L2/L1) for three (the approach spans L2 drawn); unknown, L1 is drawn;
//! - `deck_width_m`, `h_m` (clear column height) and `column` (shape, transverse width,
//!   longitudinal depth) are used as given, else drawn;
//! - f'c, f_y, rho_long, zeta and the footing ratio are always drawn.
//!
//! The M samples of a bridge are a Latin hypercube of M points over the population's
//! twelve dimensions ([`crate::LHS_DIMENSIONS`]) from the bridge's own seed, so two
//! bridges never share numbers and a bridge's samples do not depend on the others. A
//! sample whose column cannot carry its deck (no axial equilibrium) is redrawn from a
//! stream of its own, up to 200 times (its column drawn afresh after 50 when the column
//! is not given), as the population does.

use crate::bridge::{BridgeSample, column_section, deck_weight_n_m, pick, redraw_within_strata, tributary_length_m};
use crate::config::PopulationConfig;
use crate::error::{Result, SamplingError, invalid};
use crate::lhs::latin_hypercube;
use crate::section::Shape;
use rand::SeedableRng;
use rockfrag_motions::STANDARD_GRAVITY_M_S2 as G;

/// A known column: shape, transverse width and longitudinal depth, m.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GivenColumn {
    /// Shape.
    pub shape: Shape,
    /// Transverse width b_c, m.
    pub width_m: f64,
    /// Longitudinal depth, m (the width for a circular column).
    pub depth_m: f64,
}

/// What is known of a bridge; `None` is drawn from the population.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Given {
    /// Number of spans, 2 or 3.
    pub spans: Option<u8>,
    /// Total deck length, m.
    pub deck_length_m: Option<f64>,
    /// Deck width B_d, m.
    pub deck_width_m: Option<f64>,
    /// Clear column height H, m.
    pub h_m: Option<f64>,
    /// The column.
    pub column: Option<GivenColumn>,
}

/// One sample of a bridge: its inputs and what the surrogates and the cost models read.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GivenSample {
    /// The sampled inputs (`bridge_id` is the sample's index).
    pub sample: BridgeSample,
    /// Effective height H_e = H + H_d / 2, m.
    pub he_m: f64,
    /// Participating deck mass, kg.
    pub mass_kg: f64,
    /// The column's gross area, m^2.
    pub column_area_m2: f64,
    /// Lateral stiffness of the cracked column (Caltrans SDC 2.0 I_eff), N/m.
    pub k_cracked_n_m: f64,
}

impl Given {
    /// Checks the known values (the field and value named).
    pub fn validate(&self) -> Result<()> {
        if let Some(s) = self.spans
            && s != 2
            && s != 3
        {
            return Err(invalid("spans", format!("{s}: the population has two- and three-span bridges")));
        }
        let pos = |v: Option<f64>, what: &str| match v {
            Some(x) if !(x.is_finite() && x > 0.0) => Err(invalid(what, format!("{x} must be positive"))),
            _ => Ok(()),
        };
        pos(self.deck_length_m, "deck_length_m")?;
        pos(self.deck_width_m, "deck_width_m")?;
        pos(self.h_m, "h_m")?;
        if let Some(c) = self.column {
            pos(Some(c.width_m), "column width_m")?;
            pos(Some(c.depth_m), "column depth_m")?;
        }
        Ok(())
    }
}

/// The sample of `cfg`'s distributions at the unit coordinates `u` with the known values
/// of `given` (module docs); with nothing given, the population's own sample (its
/// dimensions: 0 f'c, 1 f_y, 2 rho_long, 3 zeta, 4 L1, 5 L2/L1, 6 B_d, 7 H, 8 the footing
/// ratio, 9 spans, 10 shape, 11 width).
pub(crate) fn sample_at(cfg: &PopulationConfig, given: &Given, index: usize, u: &dyn Fn(usize) -> f64) -> BridgeSample {
    let spans = given.spans.unwrap_or(if u(9) < cfg.three_span_share { 3 } else { 2 });
    let l2 = (spans == 3).then(|| cfg.l2_over_l1.quantile(u(5)));
    let l1 = match given.deck_length_m {
        Some(l) => l / (1.0 + 2.0 * l2.unwrap_or(0.5)),
        None => cfg.l1_m.quantile(u(4)),
    };
    let shapes: Vec<(usize, f64)> = cfg.columns.iter().enumerate().map(|(i, c)| (i, c.share)).collect();
    let (shape, width, depth) = match given.column {
        Some(c) => (c.shape, c.width_m, c.depth_m),
        None => {
            let spec = &cfg.columns[pick(u(10), &shapes)];
            let w = pick(u(11), &spec.widths);
            (spec.shape, w, if spec.shape == Shape::Circular { w } else { spec.depth_m })
        }
    };
    BridgeSample {
        bridge_id: index,
        fc_mpa: cfg.fc_mpa.quantile(u(0)),
        fy_mpa: cfg.fy_mpa.quantile(u(1)),
        rho_long: cfg.rho_long.quantile(u(2)),
        zeta: cfg.zeta.quantile(u(3)),
        spans,
        l1_m: l1,
        l2_over_l1: l2,
        deck_width_m: given.deck_width_m.unwrap_or_else(|| cfg.deck_width_m.quantile(u(6))),
        deck_depth_m: cfg.deck_depth_ratio * l1,
        h_m: given.h_m.unwrap_or_else(|| cfg.h_m.quantile(u(7))),
        shape,
        col_width_m: width,
        col_depth_m: depth,
        footing_ratio: cfg.footing_ratio.quantile(u(8)),
    }
}

/// The properties the surrogates read (a section failure is `SamplingError::Section`).
fn analyse(s: BridgeSample, cfg: &PopulationConfig) -> Result<GivenSample> {
    let a = &cfg.assumptions;
    let he = s.h_m + s.deck_depth_m / 2.0;
    let mass =
        deck_weight_n_m(s.deck_width_m, s.deck_depth_m, a) * tributary_length_m(s.spans, s.l1_m, s.l2_over_l1) / G;
    let section = column_section(&s, a);
    let ei = section
        .cracked_rigidity_nm2(mass * G)
        .map_err(|e| SamplingError::Section { bridge: s.bridge_id, reason: e.to_string() })?;
    Ok(GivenSample {
        he_m: he,
        mass_kg: mass,
        column_area_m2: section.gross_area_m2(),
        k_cracked_n_m: crate::bridge::cantilever_stiffness_n_m(s.h_m, he, ei),
        sample: s,
    })
}

/// `m` samples of the bridge `given` from `cfg`'s distributions, seeded by `seed`
/// (module docs). Errors: `m` = 0, a known value out of range, or a bridge whose column
/// cannot carry its deck in 200 redraws.
pub fn sample_given(cfg: &PopulationConfig, given: &Given, m: usize, seed: u64) -> Result<Vec<GivenSample>> {
    given.validate()?;
    if m == 0 {
        return Err(invalid("samples", "M = 0: a bridge needs at least one sample"));
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let u = latin_hypercube(m, crate::LHS_DIMENSIONS, &mut rng);
    (0..m)
        .map(|i| {
            redraw_within_strata(&u, i, seed, &|v| analyse(sample_at(cfg, given, i, v), cfg))
                .map(|(s, _)| s)
                .map_err(|e| invalid("bridge", format!("sample {i} {e}")))
        })
        .collect()
}
