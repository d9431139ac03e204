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

use crate::bridge::{BridgeSample, column_section, deck_weight_n_m, tributary_length_m};
use crate::config::PopulationConfig;
use crate::draw::{Given, redraw_within_strata, sample_at};
use crate::error::{Result, SamplingError, invalid};
use crate::lhs::latin_hypercube;
use rand::SeedableRng;
use rockfrag_motions::STANDARD_GRAVITY_M_S2 as G;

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
