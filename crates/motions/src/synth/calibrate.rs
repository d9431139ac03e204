//! Opt-in calibration of the far-field model's Arias-intensity median to an NGA-West2
//! ground-motion model (`rockfrag synth --calibrate bssa14`).
//!
//! The published far-field model (RDK 2010 with its NGA-West2 refit) under-predicts
//! the NGA-West2 medians at large magnitude (about a factor 2 in PGV at M 7.5, 30 km:
//! `tests/integration/synth.rs`). Every step after the modulating function is linear in
//! its amplitude, which is sqrt(I_a): multiplying I_a by c^2 multiplies the whole motion,
//! and so every IM's median, by c. The calibration therefore simulates a pilot of
//! [`PILOT_MOTIONS`] motions of the scenario (its own seed stream, never one of the set's),
//! takes the lognormal medians (exp of the mean of ln) of PGV and of Sa(5 %) at
//! [`PERIODS_S`], and sets ln c = mean over those four IMs of (ln GMM median - ln pilot
//! median): afterwards the geometric mean of the four median ratios is 1 on the pilot,
//! and within about exp(+-0.1) on another set of the scenario (the pilot's sampling
//! error: a standard error of about 0.05 in ln c). The factor c^2 applied to
//! I_a is recorded with each motion (`arias_calibration` in `motions.csv`); the default
//! stays the published model. The near-fault model is not calibrated (its pulse is not
//! scaled by I_a).

use super::{Fault, Scenario, SynthModel, SynthOptions, motion_seed, simulate};
use crate::error::{MotionError, Result};
use crate::gmm::{Gmm, GmmScenario, Im, Mechanism};
use crate::{ResponseSpectrum, STANDARD_GRAVITY_M_S2, SpectrumGrid, im_column};

/// Motions of the pilot.
pub const PILOT_MOTIONS: usize = 200;
/// Periods of the spectral ordinates the calibration matches (with PGV), s.
pub const PERIODS_S: [f64; 3] = [0.2, 1.0, 3.0];

/// A calibration of one scenario.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Calibration {
    /// The model calibrated to.
    pub gmm: Gmm,
    /// Factor on the motion's amplitude, c (I_a is multiplied by c^2).
    pub amplitude_factor: f64,
    /// ln(GMM median / pilot lognormal median) of PGV and Sa at [`PERIODS_S`], before calibration.
    pub ln_ratios: [f64; 4],
}

impl Calibration {
    /// The factor on I_a, c^2.
    pub fn arias_factor(&self) -> f64 {
        self.amplitude_factor * self.amplitude_factor
    }
}

/// The ground-motion model's scenario of a far-field scenario: a vertical fault
/// (R_JB = R_x = R_rup, dip 90) with the scenario's Z_tor and style of faulting.
pub fn gmm_scenario(s: &Scenario) -> GmmScenario {
    GmmScenario {
        ztor_km: s.ztor_km,
        mechanism: match s.fault {
            Fault::StrikeSlip => Mechanism::StrikeSlip,
            Fault::Reverse => Mechanism::Reverse,
        },
        ..GmmScenario::vertical_strike_slip(s.magnitude, s.rrup_km, s.vs30_m_s)
    }
}

/// Calibrates far-field scenario `s` to `gmm` (module docs); `seed` is the set's seed,
/// from which the pilot's own stream is derived.
pub fn calibrate(s: &Scenario, gmm: Gmm, seed: u64, opts: &SynthOptions) -> Result<Calibration> {
    if s.model != SynthModel::FarField {
        return Err(MotionError::Scenario(format!(
            "{}: calibration applies to the far-field model only (the near-fault pulse is not scaled by I_a)",
            s.label()
        )));
    }
    let gs = gmm_scenario(s);
    let mut target = [0.0; 4];
    target[0] = gmm.predict(&gs, Im::Pgv)?.median.ln();
    for (k, t) in PERIODS_S.iter().enumerate() {
        target[k + 1] = gmm.predict(&gs, Im::Sa(*t))?.median.ln();
    }
    let pilot_seed = motion_seed(seed ^ 0xCA11_B8A7_E5EE_D000, 0);
    let grid = SpectrumGrid::new(PERIODS_S.to_vec(), 0.05)?;
    let mut ln: [Vec<f64>; 4] = Default::default();
    for i in 0..PILOT_MOTIONS {
        let m = simulate(s, "pilot", pilot_seed, i as u64, opts)?;
        ln[0].push(im_column(&m.record, "pgv_m_s", &crate::ImOptions::default())?.ln());
        for (k, a) in ResponseSpectrum::compute(&m.record, &grid).psa_m_s2.iter().enumerate() {
            ln[k + 1].push((a / STANDARD_GRAVITY_M_S2).ln());
        }
    }
    let mut ln_ratios = [0.0; 4];
    for k in 0..4 {
        ln_ratios[k] = target[k] - ln[k].iter().sum::<f64>() / ln[k].len() as f64;
    }
    let amplitude_factor = (ln_ratios.iter().sum::<f64>() / 4.0).exp();
    if !(amplitude_factor.is_finite() && amplitude_factor > 0.0) {
        return Err(MotionError::Scenario(format!("{}: the calibration factor is {amplitude_factor}", s.label())));
    }
    Ok(Calibration { gmm, amplitude_factor, ln_ratios })
}
