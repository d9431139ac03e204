//! Site-based stochastic simulation of ground motions from an earthquake scenario.
//!
//! Two published models whose parameters are predicted from the moment magnitude M,
//! the rupture distance R_rup, V_s30 and the style of faulting, with correlated
//! residuals:
//!
//! * [`SynthModel::FarField`]: Rezaeian and Der Kiureghian (2010), a modulated,
//!   filtered white noise with a gamma-shaped modulating function and a filter
//!   frequency that changes linearly in time ([`far_field`]);
//! * [`SynthModel::NearFault`]: Dabaghi and Der Kiureghian (2017, 2018), the same kind
//!   of residual noise with a piecewise power-exponential modulating function plus, for
//!   pulse-like motions, a modified Mavroeidis-Papageorgiou velocity pulse; the pulse
//!   occurs with Shahi and Baker's (2014) probability ([`near_fault`]).
//!
//! Each model refuses a scenario outside its range of validity ([`Scenario::validate`]).
//! Every motion is high-pass filtered by the critically damped oscillator of
//! Rezaeian and Der Kiureghian (2010) ([`noise::critically_damped_highpass`]), so its
//! velocity and displacement return to rest: once for the far field (RDK's filter,
//! 0.2 Hz), twice for the near-fault residual. DK 2017 used an acausal fourth-order
//! Butterworth filter at f_c; the causal filter is rockfrag's choice because it returns
//! the motion to rest exactly without padding. One pass has the gain r^2 / (1 + r^2) at
//! r = f / f_c, against at least 1 / (1 + r^-4) for the Butterworth: the two differ by
//! less than 8 % above 3.4 f_c and by 12-14 % at 2.5 f_c (the test
//! `highpass_gain_against_butterworth`). Two passes roll off as r^4 below f_c, as the
//! Butterworth does, at the price of more attenuation just above it (gain 0.74 at
//! 2.5 f_c, 0.92 at 5 f_c; at M 7, f_c = 0.098 Hz, so 0.85 at 3 s).
//!
//! Randomness: one Xoshiro256++ stream per motion, seeded from (seed, index) by
//! SplitMix64 ([`motion_seed`]); a motion depends on its seed and index only, never on
//! how many motions are simulated at once or on how many threads.

pub mod calibrate;
pub mod far_field;
pub mod near_fault;
mod near_fault_tables;
pub mod scenarios;
pub use scenarios::{PlannedMotion, ScenarioCount, parse_scenarios_csv, plan};
mod fft;
pub mod noise;

use crate::error::{MotionError, Result};
use crate::record::Record;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{Rng, RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use statrs::distribution::{Beta, ContinuousCDF, Gamma, Normal};
use std::f64::consts::PI;

/// Which stochastic model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SynthModel {
    /// Rezaeian and Der Kiureghian (2010), far field, no pulse.
    FarField,
    /// Dabaghi and Der Kiureghian (2017, 2018), near fault, pulse-like or not.
    NearFault,
}

/// Style of faulting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Fault {
    /// Strike-slip (F = 0).
    StrikeSlip,
    /// Reverse or reverse-oblique (F = 1).
    Reverse,
}

/// Whether a near-fault motion has a velocity pulse.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PulseChoice {
    /// Drawn with the Shahi-Baker probability of the scenario (never for far field).
    Auto,
    /// Always pulse-like (near fault only).
    Yes,
    /// Never pulse-like.
    No,
}

impl SynthModel {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            SynthModel::FarField => "far-field",
            SynthModel::NearFault => "near-fault",
        }
    }
    /// Parses the command-line name.
    pub fn parse(s: &str) -> Option<SynthModel> {
        match s {
            "far-field" => Some(SynthModel::FarField),
            "near-fault" => Some(SynthModel::NearFault),
            _ => None,
        }
    }
}

impl Fault {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Fault::StrikeSlip => "strike-slip",
            Fault::Reverse => "reverse",
        }
    }
    /// Parses the command-line name.
    pub fn parse(s: &str) -> Option<Fault> {
        match s {
            "strike-slip" => Some(Fault::StrikeSlip),
            "reverse" => Some(Fault::Reverse),
            _ => None,
        }
    }
}

impl PulseChoice {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            PulseChoice::Auto => "auto",
            PulseChoice::Yes => "yes",
            PulseChoice::No => "no",
        }
    }
    /// Parses the command-line name.
    pub fn parse(s: &str) -> Option<PulseChoice> {
        match s {
            "auto" => Some(PulseChoice::Auto),
            "yes" => Some(PulseChoice::Yes),
            "no" => Some(PulseChoice::No),
            _ => None,
        }
    }
}

/// An earthquake scenario at a site.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Scenario {
    /// The model.
    pub model: SynthModel,
    /// Moment magnitude M.
    pub magnitude: f64,
    /// Closest distance to the rupture, km.
    pub rrup_km: f64,
    /// Time-averaged shear-wave velocity of the top 30 m, m/s.
    pub vs30_m_s: f64,
    /// Style of faulting.
    pub fault: Fault,
    /// Pulse choice (near fault).
    pub pulse: PulseChoice,
    /// Depth to the top of the rupture, km (near fault; default 0).
    pub ztor_km: f64,
    /// Directivity length s (strike-slip) or d (reverse), km (near fault; default 0).
    pub s_or_d_km: f64,
    /// Directivity angle theta or phi, degrees (near fault; default 0).
    pub theta_or_phi_deg: f64,
}

impl Scenario {
    /// A scenario with the near-fault geometry defaults (Z_tor = 0, s = 0, theta = 0)
    /// and `PulseChoice::Auto`.
    pub fn new(model: SynthModel, magnitude: f64, rrup_km: f64, vs30_m_s: f64, fault: Fault) -> Scenario {
        Scenario {
            model,
            magnitude,
            rrup_km,
            vs30_m_s,
            fault,
            pulse: PulseChoice::Auto,
            ztor_km: 0.0,
            s_or_d_km: 0.0,
            theta_or_phi_deg: 0.0,
        }
    }

    /// The model's range of validity.
    pub fn validity(model: SynthModel) -> [(&'static str, f64, f64); 3] {
        match model {
            SynthModel::FarField => [
                ("magnitude", far_field::MAGNITUDE_RANGE.0, far_field::MAGNITUDE_RANGE.1),
                ("rrup_km", far_field::RRUP_RANGE_KM.0, far_field::RRUP_RANGE_KM.1),
                ("vs30_m_s", far_field::VS30_RANGE_M_S.0, far_field::VS30_RANGE_M_S.1),
            ],
            SynthModel::NearFault => [
                ("magnitude", near_fault::MAGNITUDE_RANGE.0, near_fault::MAGNITUDE_RANGE.1),
                ("rrup_km", near_fault::RRUP_RANGE_KM.0, near_fault::RRUP_RANGE_KM.1),
                ("vs30_m_s", near_fault::VS30_RANGE_M_S.0, near_fault::VS30_RANGE_M_S.1),
            ],
        }
    }

    /// Refuses a scenario outside its model's range of validity, or with an unphysical
    /// value, naming the value and the range.
    pub fn validate(&self) -> Result<()> {
        let vals = [self.magnitude, self.rrup_km, self.vs30_m_s];
        for ((name, lo, hi), v) in Scenario::validity(self.model).into_iter().zip(vals) {
            if !(v.is_finite() && v >= lo && v <= hi) {
                return Err(MotionError::Scenario(format!(
                    "{name} = {v} is outside the {} model's range of validity [{lo}, {hi}]",
                    self.model.name()
                )));
            }
        }
        let geo = [("ztor_km", self.ztor_km, 0.0, 30.0), ("s_or_d_km", self.s_or_d_km, 0.0, 500.0)];
        for (name, v, lo, hi) in geo.into_iter().chain([("theta_or_phi_deg", self.theta_or_phi_deg, 0.0, 90.0)]) {
            if !(v.is_finite() && v >= lo && v <= hi) {
                return Err(MotionError::Scenario(format!("{name} = {v} must be in [{lo}, {hi}]")));
            }
        }
        if self.model == SynthModel::FarField && self.pulse == PulseChoice::Yes {
            return Err(MotionError::Scenario(
                "the far-field model has no velocity pulse: use --pulse no or auto, or the near-fault model".into(),
            ));
        }
        Ok(())
    }

    /// Probability that a motion of this scenario is pulse-like.
    pub fn pulse_probability(&self) -> f64 {
        match (self.model, self.pulse) {
            (SynthModel::FarField, _) | (_, PulseChoice::No) => 0.0,
            (_, PulseChoice::Yes) => 1.0,
            (SynthModel::NearFault, PulseChoice::Auto) => near_fault::pulse_probability(self),
        }
    }

    /// A short label, e.g. `near-fault M7.00 R10.0km Vs400 strike-slip`.
    pub fn label(&self) -> String {
        format!(
            "{} M{:.2} R{:.1}km Vs{:.0} {}",
            self.model.name(),
            self.magnitude,
            self.rrup_km,
            self.vs30_m_s,
            self.fault.name()
        )
    }
}

/// Parameters of the velocity pulse (DK 2017).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PulseParameters {
    /// Pulse amplitude V_p, m/s.
    pub vp_m_s: f64,
    /// Pulse period T_p, s.
    pub tp_s: f64,
    /// Oscillation parameter gamma (number of half cycles, 2-3.2).
    pub gamma: f64,
    /// Phase nu (the phase angle is nu pi), 0-2.
    pub nu_phase: f64,
    /// Time of the pulse's envelope peak t_max,p, s.
    pub t_max_s: f64,
}

/// The sampled physical parameters of one motion.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ModelParameters {
    /// Arias intensity of the (residual) noise, m/s.
    pub arias_m_s: f64,
    /// Significant duration D_5-95, s.
    pub d5_95_s: f64,
    /// Time at which the filter frequency equals f_mid, s from the start: 45 % of I_a
    /// (far field), 30 % of I_a, i.e. D_0-30 (near fault).
    pub t_mid_s: f64,
    /// Time from the start to 5 % of I_a, D_0-5 (near fault), s.
    pub d0_5_s: Option<f64>,
    /// Filter frequency at t_mid, Hz.
    pub f_mid_hz: f64,
    /// Rate of change of the filter frequency, Hz/s.
    pub f_slope_hz_s: f64,
    /// Filter damping ratio.
    pub zeta_f: f64,
    /// The velocity pulse, for a pulse-like motion.
    pub pulse: Option<PulseParameters>,
}

/// Simulation options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SynthOptions {
    /// Time step of the simulated record, s (default 0.005).
    pub dt_s: f64,
}

impl Default for SynthOptions {
    fn default() -> Self {
        SynthOptions { dt_s: 0.005 }
    }
}

/// One simulated motion.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatedMotion {
    /// The record (acceleration in m/s^2).
    pub record: Record,
    /// The scenario.
    pub scenario: Scenario,
    /// Its sampled model parameters.
    pub params: ModelParameters,
    /// Corner frequency of the high-pass filter applied, Hz.
    pub corner_hz: f64,
    /// Factor applied to the model's I_a by a calibration (1: the published model;
    /// [`calibrate`]).
    pub arias_calibration: f64,
}

impl SimulatedMotion {
    /// The motion calibrated by `c`: the record multiplied by its amplitude factor and
    /// the sampled I_a by its square (every later step of the model is linear).
    pub fn calibrated(mut self, c: &calibrate::Calibration) -> Result<SimulatedMotion> {
        self.record = self.record.scaled(c.amplitude_factor)?;
        self.params.arias_m_s *= c.arias_factor();
        self.arias_calibration *= c.arias_factor();
        Ok(self)
    }
}

/// Seed of motion `index` under `seed` (SplitMix64 finaliser, applied twice).
pub fn motion_seed(seed: u64, index: u64) -> u64 {
    fn mix(mut z: u64) -> u64 {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    mix(mix(seed) ^ index)
}

/// Simulates motion `index` of `scenario` under `seed`, named `name`.
pub fn simulate(
    scenario: &Scenario,
    name: &str,
    seed: u64,
    index: u64,
    opts: &SynthOptions,
) -> Result<SimulatedMotion> {
    scenario.validate()?;
    if !(opts.dt_s.is_finite() && opts.dt_s > 0.0 && opts.dt_s <= 0.02) {
        return Err(MotionError::InvalidParameter {
            name: "dt_s",
            value: opts.dt_s,
            reason: "the simulation step must be in (0, 0.02] s to resolve the filter frequencies",
        });
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(motion_seed(seed, index));
    let pulse_like = rng.random::<f64>() < scenario.pulse_probability();
    // Draw until the modulating function of the parameters exists (a few draws in a
    // thousand are redrawn: see `far_field_modulation` and `near_fault::sample`).
    for _ in 0..1000 {
        let params = match scenario.model {
            SynthModel::FarField => far_field::sample(scenario, &mut rng)?,
            SynthModel::NearFault => near_fault::sample(scenario, pulse_like, &mut rng)?,
        };
        let built = match scenario.model {
            SynthModel::FarField => far_field_motion(&params, opts.dt_s, &mut rng),
            SynthModel::NearFault => near_fault_motion(scenario, &params, opts.dt_s, &mut rng),
        };
        if let Some((accel, corner_hz)) = built {
            let mut record = Record::new(name, opts.dt_s, accel)?;
            record.header.event = scenario.label();
            record.header.station = "synthetic".into();
            return Ok(SimulatedMotion { record, scenario: *scenario, params, corner_hz, arias_calibration: 1.0 });
        }
    }
    Err(MotionError::Scenario(format!(
        "{}: no admissible parameter set in 1000 draws (the scenario is at the edge of the model)",
        scenario.label()
    )))
}

/// Far-field motion: gamma modulating function q(t) = a t^(a2 - 1) exp(-a3 t) whose
/// energy reaches 5 %, 45 % and 95 % at the sampled times (RDK 2010, Eq. (6)); None if
/// the parameters need a2 < 1 (q unbounded at the onset), which the caller redraws.
fn far_field_motion(p: &ModelParameters, dt: f64, rng: &mut impl Rng) -> Option<(Vec<f64>, f64)> {
    let (k, lambda) = gamma_shape_for(p.t_mid_s, p.d5_95_s)?;
    if k < 1.0 {
        return None;
    }
    let t_end = gamma_quantile(k, 0.9999) / lambda + 1.5 / far_field::CORNER_HZ;
    let n = (t_end / dt).ceil() as usize + 1;
    // Arias = pi / (2 g) * integral of q^2 = pi / (2 g) a^2 Gamma(k) / lambda^k.
    let ln_a = 0.5
        * ((2.0 * crate::STANDARD_GRAVITY_M_S2 * p.arias_m_s / PI).ln() + k * lambda.ln()
            - statrs::function::gamma::ln_gamma(k));
    let q: Vec<f64> = (0..n)
        .map(|i| {
            if i == 0 {
                0.0
            } else {
                let t = i as f64 * dt;
                (ln_a + 0.5 * (k - 1.0) * t.ln() - 0.5 * lambda * t).exp()
            }
        })
        .collect();
    let omega: Vec<f64> = (0..n)
        .map(|i| 2.0 * PI * (p.f_mid_hz + p.f_slope_hz_s * (i as f64 * dt - p.t_mid_s)).max(MIN_FILTER_HZ))
        .collect();
    let w: Vec<f64> = (0..n).map(|_| StandardNormal.sample(rng)).collect();
    let x = noise::modulated_filtered_noise(&q, &omega, p.zeta_f, &w, dt);
    Some((noise::critically_damped_highpass(&x, dt, far_field::CORNER_HZ), far_field::CORNER_HZ))
}

/// Lowest filter frequency, Hz: a linearly decreasing frequency is held here rather
/// than let it reach zero (the floor of DK 2017's simulation procedure, used for both
/// models).
pub const MIN_FILTER_HZ: f64 = 0.3;

/// Shape k = 2 a2 - 1 and rate lambda = 2 a3 of the gamma distribution of q^2 whose
/// 45 % quantile is `t_mid` and whose 5-95 % range is `d595` (bisection in ln k on the
/// ratio t_mid / D_5-95, which increases with k).
pub fn gamma_shape_for(t_mid: f64, d595: f64) -> Option<(f64, f64)> {
    if !(t_mid > 0.0 && d595 > 0.0) {
        return None;
    }
    let ratio = |k: f64| {
        let (a, b, c) = (gamma_quantile(k, 0.05), gamma_quantile(k, 0.45), gamma_quantile(k, 0.95));
        (b / (c - a), c - a)
    };
    let target = t_mid / d595;
    let (mut lo, mut hi) = (0.05f64.ln(), 2000f64.ln());
    if ratio(lo.exp()).0 > target || ratio(hi.exp()).0 < target {
        return None;
    }
    for _ in 0..48 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid.exp()).0 < target { lo = mid } else { hi = mid }
    }
    let k = (0.5 * (lo + hi)).exp();
    let spread = ratio(k).1;
    (spread.is_finite() && spread > 0.0).then(|| (k, spread / d595))
}

/// Quantile of the unit-rate gamma distribution of shape `k` at `p`: Wilson-Hilferty
/// start, then Newton steps on the regularised lower incomplete gamma function
/// (statrs) to 1e-12 relative, bracketed by bisection.
///
/// Written here rather than calling `statrs::distribution::Gamma::inverse_cdf`, which
/// agrees to 1e-12 but bisects: this is 2.4 times faster (0.49 against 1.17 us per
/// quantile, statrs 0.19.1, release build), and the far-field modulation fit evaluates
/// three quantiles per bisection step of every simulated motion.
pub fn gamma_quantile(k: f64, p: f64) -> f64 {
    use statrs::function::gamma::{gamma_lr, ln_gamma};
    let z = Normal::standard().inverse_cdf(p);
    let c = 1.0 / (9.0 * k);
    let mut x = (k * (1.0 - c + z * c.sqrt()).powi(3)).max(1e-8 * k.max(1e-3));
    if k < 1.0 {
        // Small shapes: the lower tail P(k, x) ~ x^k / Gamma(k + 1).
        x = x.min((p * (ln_gamma(k + 1.0)).exp()).powf(1.0 / k).max(1e-300));
    }
    let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
    let lg = ln_gamma(k);
    for _ in 0..100 {
        let f = gamma_lr(k, x) - p;
        if f < 0.0 {
            lo = x
        } else {
            hi = x
        }
        let pdf = ((k - 1.0) * x.ln() - x - lg).exp();
        let mut nx = x - f / pdf;
        if !(nx > lo && nx < hi && nx.is_finite()) {
            nx = if hi.is_finite() { 0.5 * (lo + hi) } else { 2.0 * x.max(lo) + 1.0 };
        }
        if (nx - x).abs() <= 1e-12 * x {
            return nx;
        }
        x = nx;
    }
    x
}

/// Near-fault modulating function q(t) = a (t / t_max)^alpha for t <= t_max and
/// a exp(-beta (t - t_max)) after (DK 2017, Eq. (5)), with t0 = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerExpModulation {
    /// Exponent alpha of the build-up.
    pub alpha: f64,
    /// Decay rate beta, 1/s.
    pub beta: f64,
    /// Time of the peak, s.
    pub t_max_s: f64,
}

impl PowerExpModulation {
    /// Time at which the energy of q reaches the fraction `p` (closed form).
    pub fn time_at(&self, p: f64) -> f64 {
        let (a, b, tm) = (self.alpha, self.beta, self.t_max_s);
        let e1 = tm / (2.0 * a + 1.0);
        let f1 = e1 / (e1 + 1.0 / (2.0 * b));
        if p <= f1 {
            tm * (p / f1).powf(1.0 / (2.0 * a + 1.0))
        } else {
            tm - (1.0 - (p - f1) / (1.0 - f1)).ln() / (2.0 * b)
        }
    }

    /// Integral of (q / a)^2 over all time.
    pub fn energy_per_amplitude2(&self) -> f64 {
        self.t_max_s / (2.0 * self.alpha + 1.0) + 1.0 / (2.0 * self.beta)
    }

    /// The function that reaches 5 %, 30 % and 95 % of its energy at `d05`, `d030` and
    /// `d05 + d595` (least squares in the three times, Nelder-Mead from several starts
    /// in log parameters, as DK's back-calculation). None if the match is worse than
    /// 2 % of D_5-95.
    pub fn fit(d05: f64, d030: f64, d595: f64) -> Option<PowerExpModulation> {
        let d095 = d05 + d595;
        let make = |x: &[f64]| PowerExpModulation { alpha: x[0].exp(), beta: x[1].exp(), t_max_s: x[2].exp() };
        let err = |x: &[f64]| {
            let m = make(x);
            let e = [m.time_at(0.05) - d05, m.time_at(0.30) - d030, m.time_at(0.95) - d095];
            let v = e.iter().map(|v| v * v).sum::<f64>();
            if v.is_finite() { v } else { f64::INFINITY }
        };
        let mut best: Option<(f64, Vec<f64>)> = None;
        for (a0, b0) in [(1.0, 0.2), (2.0, 0.2), (5.0, 0.2), (1.0, 1.0), (2.0, 1.0), (5.0, 1.0)] {
            let x0 = [f64::ln(a0), f64::ln(b0), d030.max(1e-3).ln()];
            let (x, fx) = nelder_mead(&err, &x0, 0.3, 1e-14, 800);
            if best.as_ref().is_none_or(|b| fx < b.0) {
                best = Some((fx, x));
            }
        }
        let (fx, x) = best?;
        (fx.sqrt() <= 0.02 * d595).then(|| make(&x))
    }
}

fn near_fault_motion(s: &Scenario, p: &ModelParameters, dt: f64, rng: &mut impl Rng) -> Option<(Vec<f64>, f64)> {
    let m = PowerExpModulation::fit(p.d0_5_s?, p.t_mid_s, p.d5_95_s)?;
    let fc = near_fault::corner_hz(s.magnitude);
    let mut t_end = m.time_at(0.9999);
    if let Some(pp) = p.pulse {
        t_end = t_end.max(pp.t_max_s + 0.5 * pp.gamma * pp.tp_s);
    }
    t_end += 1.5 / fc;
    let n = (t_end / dt).ceil() as usize + 1;
    let (t01, t30, t99) = (m.time_at(0.01), m.time_at(0.30), m.time_at(0.99));
    let q: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            if t <= m.t_max_s { (t / m.t_max_s).powf(m.alpha) } else { (-m.beta * (t - m.t_max_s)).exp() }
        })
        .collect();
    let omega: Vec<f64> = (0..n)
        .map(|i| {
            let t = (i as f64 * dt).clamp(t01, t99);
            2.0 * PI * (p.f_mid_hz + p.f_slope_hz_s * (t - t30)).max(MIN_FILTER_HZ)
        })
        .collect();
    let w: Vec<f64> = (0..n).map(|_| StandardNormal.sample(rng)).collect();
    let x = noise::modulated_filtered_noise(&q, &omega, p.zeta_f, &w, dt);
    // Fourth order (the critically damped filter twice): DK's fourth-order Butterworth
    // rolls off as (f / f_c)^4 below the corner, and so does this; one pass (f / f_c)^2
    // leaves long-period swings in the residual that outgrow the pulse (the pulse
    // period read off the velocity was within 20 % of T_p for 77 % of pulse-like
    // motions with one pass, 91 % with two: tests/integration/synth.rs).
    let mut a = noise::critically_damped_highpass(&noise::critically_damped_highpass(&x, dt, fc), dt, fc);
    // The residual is scaled to its sampled Arias intensity (DK 2017, section 4).
    let ia = arias_m_s(&a, dt);
    if ia.is_nan() || ia <= 0.0 {
        return None;
    }
    let f = (p.arias_m_s / ia).sqrt();
    a.iter_mut().for_each(|v| *v *= f);
    if let Some(pp) = p.pulse {
        for (i, v) in a.iter_mut().enumerate() {
            *v += near_fault::pulse_velocity_acceleration(&pp, i as f64 * dt).1;
        }
    }
    Some((a, fc))
}

/// Arias intensity pi / (2 g) integral of a^2 dt (trapezoidal), m/s.
pub fn arias_m_s(accel_m_s2: &[f64], dt_s: f64) -> f64 {
    let mut s = 0.0;
    for w in accel_m_s2.windows(2) {
        s += 0.5 * (w[0] * w[0] + w[1] * w[1]);
    }
    PI / (2.0 * crate::STANDARD_GRAVITY_M_S2) * s * dt_s
}

/// Time between the fractions `p_lo` and `p_hi` of the Arias intensity (D_5-95 for
/// 0.05 and 0.95), linear between samples of the cumulative energy, s.
pub fn significant_duration_s(accel_m_s2: &[f64], dt_s: f64, p_lo: f64, p_hi: f64) -> f64 {
    let mut cum = Vec::with_capacity(accel_m_s2.len());
    let mut s = 0.0;
    cum.push(0.0);
    for w in accel_m_s2.windows(2) {
        s += 0.5 * (w[0] * w[0] + w[1] * w[1]) * dt_s;
        cum.push(s);
    }
    if s <= 0.0 {
        return 0.0;
    }
    let time_at = |p: f64| {
        let target = p * s;
        let k = cum.partition_point(|c| *c < target).max(1);
        let (c0, c1) = (cum[k - 1], cum[k]);
        let f = if c1 > c0 { (target - c0) / (c1 - c0) } else { 0.0 };
        ((k - 1) as f64 + f) * dt_s
    };
    time_at(p_hi) - time_at(p_lo)
}

/// The pulse period read off a velocity trace, s: twice the width of the half cycle
/// that holds the peak velocity (between the zero crossings around it) as the start,
/// refined by a least-squares fit of the modified Mavroeidis-Papageorgiou pulse
/// (period, peak time, phase, gamma; amplitude linear) to the velocity within two
/// periods of the peak. None for a trace without a peak.
pub fn pulse_period_from_velocity(velocity_m_s: &[f64], dt_s: f64) -> Option<f64> {
    let (kmax, vmax) =
        velocity_m_s.iter().enumerate().fold((0, 0.0f64), |b, (i, v)| if v.abs() > b.1 { (i, v.abs()) } else { b });
    if vmax <= 0.0 {
        return None;
    }
    let s = velocity_m_s[kmax].signum();
    let cross = |range: &mut dyn Iterator<Item = usize>| -> Option<f64> {
        for i in range {
            let (a, b) = (velocity_m_s[i] * s, velocity_m_s[i + 1] * s);
            if a > 0.0 && b <= 0.0 || a <= 0.0 && b > 0.0 {
                return Some((i as f64 + a / (a - b)) * dt_s);
            }
        }
        None
    };
    let n = velocity_m_s.len();
    let ta = cross(&mut (0..kmax).rev()).unwrap_or(0.0);
    let tb = cross(&mut (kmax..n - 1)).unwrap_or((n - 1) as f64 * dt_s);
    let t0 = (2.0 * (tb - ta)).max(4.0 * dt_s);
    let tpk = kmax as f64 * dt_s;
    let lo = ((tpk - 2.0 * t0) / dt_s).max(0.0) as usize;
    let hi = (((tpk + 2.0 * t0) / dt_s) as usize).min(n - 1);
    let yy = velocity_m_s.iter().take(hi + 1).skip(lo).fold(0.0, |s, v| s + v * v);
    // The pulse evaluated on its support only (elsewhere it adds nothing to the sums).
    let sse = |x: &[f64]| {
        let tp = x[0].exp();
        let gamma = 1.5 + x[3].exp();
        let p = PulseParameters { vp_m_s: 1.0, tp_s: tp, gamma, nu_phase: x[2], t_max_s: x[1] };
        let (mut sy, mut ff) = (0.0, 0.0);
        for (i, f) in near_fault::pulse_velocity_samples(&p, dt_s, lo..=hi) {
            sy += f * velocity_m_s[i];
            ff += f * f;
        }
        if ff <= 0.0 { yy } else { yy - sy * sy / ff }
    };
    let nu0 = if s > 0.0 { 0.0 } else { 1.0 };
    let (x, _) = nelder_mead(&sse, &[t0.ln(), tpk, nu0, 1.0f64.ln()], 0.2, 1e-12, 1500);
    let tp = x[0].exp();
    (tp.is_finite() && tp > 0.0).then_some(tp)
}

/// Transformations from a standard normal value to the model parameters' marginals.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FromNormal;

impl FromNormal {
    pub(crate) fn phi(&self, nu: f64) -> f64 {
        Normal::standard().cdf(nu).clamp(1e-12, 1.0 - 1e-12)
    }
    pub(crate) fn beta(&self, nu: f64, a: f64, b: f64) -> f64 {
        Beta::new(a, b).map(|d| d.inverse_cdf(self.phi(nu))).unwrap_or(f64::NAN)
    }
    pub(crate) fn gamma(&self, nu: f64, shape: f64, rate: f64) -> f64 {
        Gamma::new(shape, rate).map(|d| d.inverse_cdf(self.phi(nu))).unwrap_or(f64::NAN)
    }
    /// Inverse of the two-sided exponential CDF with density c e^{b x} on [lb, 0] and
    /// c e^{-a x} on [0, inf) (RDK 2010 and DK 2017, the marginal of f').
    pub(crate) fn double_exponential(&self, nu: f64, a: f64, b: f64, c: f64, lb: f64) -> f64 {
        let p = self.phi(nu);
        let f0 = c / b * (1.0 - (b * lb).exp());
        if p < f0 { (p * b / c + (b * lb).exp()).ln() / b } else { -((f0 - p) * a / c + 1.0).max(1e-300).ln() / a }
    }
}

/// Correlated standard normal values with correlation matrix `rho` (Cholesky, with a
/// diagonal shift if the published matrix is not numerically positive definite; the
/// rows are not renormalised: the published matrices factor without a shift).
pub(crate) fn correlated_normals<const N: usize>(rho: &[[f64; N]; N], rng: &mut impl Rng) -> [f64; N] {
    let l = crate::select::cholesky_dyn(&rho.iter().map(|r| r.to_vec()).collect::<Vec<_>>());
    let z: [f64; N] = std::array::from_fn(|_| StandardNormal.sample(rng));
    std::array::from_fn(|i| (0..=i).map(|j| l[i][j] * z[j]).sum())
}

/// Nelder-Mead minimisation from `x0` with initial simplex steps `step` (absolute),
/// until the spread of function values is below `ftol` or `max_iter` iterations.
pub(crate) fn nelder_mead(
    f: &dyn Fn(&[f64]) -> f64,
    x0: &[f64],
    step: f64,
    ftol: f64,
    max_iter: usize,
) -> (Vec<f64>, f64) {
    let n = x0.len();
    let mut simplex: Vec<Vec<f64>> = vec![x0.to_vec()];
    for i in 0..n {
        let mut x = x0.to_vec();
        x[i] += step;
        simplex.push(x);
    }
    let mut fv: Vec<f64> = simplex.iter().map(|x| f(x)).collect();
    for _ in 0..max_iter {
        let mut idx: Vec<usize> = (0..=n).collect();
        idx.sort_by(|&a, &b| fv[a].total_cmp(&fv[b]));
        simplex = idx.iter().map(|&i| simplex[i].clone()).collect();
        fv = idx.iter().map(|&i| fv[i]).collect();
        if (fv[n] - fv[0]).abs() <= ftol * (1.0 + fv[0].abs()) {
            break;
        }
        let centroid: Vec<f64> = (0..n).map(|j| simplex[..n].iter().map(|x| x[j]).sum::<f64>() / n as f64).collect();
        let along = |t: f64| -> Vec<f64> { (0..n).map(|j| centroid[j] + t * (simplex[n][j] - centroid[j])).collect() };
        let xr = along(-1.0);
        let fr = f(&xr);
        if fr < fv[0] {
            let xe = along(-2.0);
            let fe = f(&xe);
            if fe < fr { (simplex[n], fv[n]) = (xe, fe) } else { (simplex[n], fv[n]) = (xr, fr) }
        } else if fr < fv[n - 1] {
            (simplex[n], fv[n]) = (xr, fr);
        } else {
            let (xc, fc) = if fr < fv[n] {
                let x = along(-0.5);
                let v = f(&x);
                (x, v)
            } else {
                let x = along(0.5);
                let v = f(&x);
                (x, v)
            };
            if fc < fv[n].min(fr) {
                (simplex[n], fv[n]) = (xc, fc);
            } else {
                for i in 1..=n {
                    simplex[i] = (0..n).map(|j| simplex[0][j] + 0.5 * (simplex[i][j] - simplex[0][j])).collect();
                    fv[i] = f(&simplex[i]);
                }
            }
        }
    }
    let best = (0..=n).min_by(|&a, &b| fv[a].total_cmp(&fv[b])).unwrap_or(0);
    (simplex[best].clone(), fv[best])
}

#[cfg(test)]
mod tests;
