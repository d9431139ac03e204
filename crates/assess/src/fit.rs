//! From analyses to fragility curves and a decision.
//!
//! **Capacities by convolution.** Each analysed record contributes, for each limit state,
//! the probability that the lognormal capacity lies below its observed demand,
//! Phi(ln(D / C_m) / beta_C) (the capacities of the study, `Capacities::default()`:
//! column drift 0.7 / 1.5 / 2.5 / 5 %, impact theta/alpha 0.25, beta 0.35), never a
//! sampled capacity: the stripe's expected count is the sum over its records, and the
//! curves are fitted to these counts (`rockfrag_learn::fit_stripe_fragility`).
//! Overturning counts as damage in every rocking state and collapse in every as-built
//! state, as the paper's Eq. (5)-(7) condition them:
//! - P_U: uplift (rocking or overturned); P_O: overturned (0 or 1, no capacity);
//! - P_C (Eq. (5)): overturned, else P(C_DS1 < drift), and the column's DS2-DS4 alike;
//! - P_I (Eq. (6)): overturned, else rocking and P(C_I < theta/alpha); full contact 0;
//! - rocking "any damage" (the export's LS1): overturned, else
//!   1 - (1 - P(C_DS1 < drift)) (1 - P(C_I < theta/alpha)) (independent capacities);
//! - as-built DS_k: collapsed, else P(C_DSk < drift).
//!
//! **Curves.** A mode whose stripes give a finite estimate is the fitted lognormal. One
//! that never occurs is 0; one that always occurs is 1; one whose stripes separate (no
//! finite estimate) is read from the observed fractions, linear in ln IM between levels
//! and flat beyond them. The decision uses the curves, the CSV marks the unfitted.

use crate::Result;
use rockfrag_fragility::Capacities;
use rockfrag_learn::{StripeFragility, fit_stripe_fragility};
use statrs::distribution::{ContinuousCDF, Normal};

/// Rocking modes per (record, level, alpha).
pub const ROCKING_MODES: [&str; 8] = ["p_u", "p_o", "p_c", "p_c_ds2", "p_c_ds3", "p_c_ds4", "p_i", "p_any"];
/// As-built modes per (record, level).
pub const ASBUILT_MODES: [&str; 5] = ["asbuilt_ds1", "asbuilt_ds2", "asbuilt_ds3", "asbuilt_ds4", "asbuilt_collapsed"];

fn exceed(d: f64, median: f64, beta: f64) -> f64 {
    if d <= 0.0 {
        return 0.0;
    }
    if beta == 0.0 {
        return if d >= median { 1.0 } else { 0.0 };
    }
    Normal::standard().cdf((d / median).ln() / beta)
}

/// The rocking probabilities of one analysis (module docs), in [`ROCKING_MODES`] order.
pub fn rocking_values(o: &super::run::RockingOutcome, caps: &Capacities) -> [f64; 8] {
    use rockfrag_dynamics::ResponseClass as C;
    let over = o.class == C::Overturned;
    if over {
        return [1.0; 8];
    }
    let col: [f64; 4] = std::array::from_fn(|k| exceed(o.drift_ratio, caps.column[k].median, caps.column[k].beta));
    let imp = if o.class == C::Rocking { exceed(o.theta_ratio, caps.impact.median, caps.impact.beta) } else { 0.0 };
    let up = if o.class == C::FullContact { 0.0 } else { 1.0 };
    [up, 0.0, col[0], col[1], col[2], col[3], imp, 1.0 - (1.0 - col[0]) * (1.0 - imp)]
}

/// The as-built probabilities of one analysis, in [`ASBUILT_MODES`] order.
pub fn asbuilt_values(o: &super::run::AsBuiltOutcome, caps: &Capacities) -> [f64; 5] {
    if o.collapsed {
        return [1.0; 5];
    }
    let d: [f64; 4] = std::array::from_fn(|k| exceed(o.drift_ratio, caps.column[k].median, caps.column[k].beta));
    [d[0], d[1], d[2], d[3], 0.0]
}

/// A fitted (or read) curve of one mode.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DirectCurve {
    /// The lognormal fit, when the stripes give one.
    pub fit: Option<StripeFragility>,
    /// Why there is no fit (`never`, `always`, or the fit's error).
    pub note: String,
    /// The observed fractions per level (the curve when there is no fit).
    pub fractions: Vec<f64>,
}

impl DirectCurve {
    /// Fits `events` of `trials` at `levels` (module docs).
    pub fn fit(levels: &[f64], trials: &[f64], events: &[f64]) -> DirectCurve {
        let fractions: Vec<f64> =
            trials.iter().zip(events).map(|(n, z)| if *n > 0.0 { (z / n).clamp(0.0, 1.0) } else { 0.0 }).collect();
        let (nt, zt): (f64, f64) = (trials.iter().sum(), events.iter().sum());
        if zt <= 1e-12 * nt.max(1.0) {
            return DirectCurve { fit: None, note: "never".into(), fractions };
        }
        if zt >= nt * (1.0 - 1e-12) {
            return DirectCurve { fit: None, note: "always".into(), fractions };
        }
        match fit_stripe_fragility(levels, trials, events) {
            Ok(f) => DirectCurve { fit: Some(f), note: String::new(), fractions },
            Err(e) => DirectCurve { fit: None, note: e.to_string(), fractions },
        }
    }

    /// The probability at `x` (module docs).
    pub fn probability(&self, levels: &[f64], x: f64) -> f64 {
        if let Some(f) = &self.fit {
            return f.probability(x);
        }
        match self.note.as_str() {
            "never" => 0.0,
            "always" => 1.0,
            _ => interpolate(levels, &self.fractions, x),
        }
    }
}

fn interpolate(levels: &[f64], y: &[f64], x: f64) -> f64 {
    if x <= levels[0] {
        return y[0];
    }
    for i in 1..levels.len() {
        if x <= levels[i] {
            let t = (x.ln() - levels[i - 1].ln()) / (levels[i].ln() - levels[i - 1].ln());
            return y[i - 1] + t * (y[i] - y[i - 1]);
        }
    }
    y[y.len() - 1]
}

/// Per-record values of one system at every level: `values[record][level]` (None: out
/// of the caps).
pub type Values<const K: usize> = Vec<Vec<Option<[f64; K]>>>;

/// Stripe sums with record weights (1 each, or bootstrap counts): (trials, events per
/// mode) per level.
pub fn stripe_sums<const K: usize>(v: &Values<K>, weights: &[f64], levels: usize) -> (Vec<f64>, Vec<[f64; K]>) {
    let mut n = vec![0.0; levels];
    let mut z = vec![[0.0; K]; levels];
    for (r, per_level) in v.iter().enumerate() {
        let w = weights[r];
        if w == 0.0 {
            continue;
        }
        for (l, x) in per_level.iter().enumerate() {
            if let Some(x) = x {
                n[l] += w;
                for k in 0..K {
                    z[l][k] += w * x[k];
                }
            }
        }
    }
    (n, z)
}

/// The curves of every mode of one system from weighted stripe sums.
pub fn curves_of<const K: usize>(v: &Values<K>, weights: &[f64], levels: &[f64]) -> Vec<DirectCurve> {
    let (n, z) = stripe_sums(v, weights, levels.len());
    (0..K)
        .map(|k| {
            let ev: Vec<f64> = z.iter().map(|zz| zz[k]).collect();
            DirectCurve::fit(levels, &n, &ev)
        })
        .collect()
}

/// The curves of one resample: as-built modes, and rocking modes per alpha.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CurveSet {
    /// As-built, [`ASBUILT_MODES`].
    pub asbuilt: Vec<DirectCurve>,
    /// Rocking per alpha, [`ROCKING_MODES`].
    pub rocking: Vec<Vec<DirectCurve>>,
}

impl CurveSet {
    /// Fits every curve with record `weights`.
    pub fn fit(asb: &Values<5>, rock: &[Values<8>], weights: &[f64], levels: &[f64]) -> CurveSet {
        CurveSet {
            asbuilt: curves_of(asb, weights, levels),
            rocking: rock.iter().map(|v| curves_of(v, weights, levels)).collect(),
        }
    }

    /// The decision's curve points at alpha index `a` and the IMs `xs`: P_U, P_O, P_C, P_I
    /// and as-built DS1-DS4 from the curves (conditional terms are not fitted: their
    /// fields hold P_O / P_U and 0).
    pub fn points(&self, a: usize, levels: &[f64], xs: &[f64]) -> Vec<rockfrag_fragility::CurvePoint> {
        let r = &self.rocking[a];
        xs.iter()
            .map(|&x| {
                let p = |c: &DirectCurve| c.probability(levels, x);
                let (pu, po) = (p(&r[0]), p(&r[1]));
                let mut ds: [f64; 4] = std::array::from_fn(|k| p(&self.asbuilt[k]));
                for k in 1..4 {
                    ds[k] = ds[k].min(ds[k - 1]);
                }
                rockfrag_fragility::CurvePoint {
                    pgv_m_s: x,
                    p_uplift: pu.max(po),
                    p_overturn_given_uplift: if pu > 0.0 { (po / pu).min(1.0) } else { 0.0 },
                    p_cd_fc: 0.0,
                    p_cd_r: 0.0,
                    p_id_r: 0.0,
                    p_column: p(&r[2]).max(po),
                    p_impact: p(&r[6]).max(po),
                    p_overturn: po,
                    asbuilt: ds,
                }
            })
            .collect()
    }

    /// The decision over `alphas` (the study's criteria and readings,
    /// `rockfrag_fragility::decision::decide`) with criteria at `xs` read with `rule` and
    /// rates on `hazard`.
    pub fn decide(
        &self,
        alphas: &[f64],
        levels: &[f64],
        xs: &[f64],
        hazard: &rockfrag_fragility::HazardCurve,
        rule: &rockfrag_fragility::DecisionRule,
    ) -> Result<rockfrag_fragility::decision::DesignDecision> {
        let f = |c: &rockfrag_fragility::SampleCase, pts: &[f64]| -> rockfrag_fragility::Result<_> {
            // `decide` passes the sweep's own values back, so the lookup is exact.
            let a =
                alphas.iter().position(|&x| x == c.alpha_rad).ok_or(rockfrag_fragility::FragilityError::Invalid {
                    what: "alpha_rad",
                    value: c.alpha_rad,
                    reason: "not an alpha of the assessed sweep",
                })?;
            Ok(self.points(a, levels, pts))
        };
        let case = rockfrag_fragility::SampleCase { alpha_rad: alphas[0], ..Default::default() };
        Ok(rockfrag_fragility::decision::decide(&f, &case, alphas, xs, hazard, rule)?)
    }
}

/// The observed fractions at one (rule, alpha, level): a row of `assess.csv`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StripeRow {
    /// Impact rule.
    pub impact_rule: String,
    /// Slenderness, rad.
    pub alpha_rad: f64,
    /// Stripe index.
    pub level: usize,
    /// The level, in the IM's unit.
    pub im: f64,
    /// Records analysed.
    pub analysed: usize,
    /// Records whose scale factor is outside the caps.
    pub out_of_range: usize,
    /// Fraction in full contact.
    pub full_contact: f64,
    /// Fraction rocking (not overturned).
    pub rocking: f64,
    /// Fraction overturned.
    pub overturned: f64,
    /// Mean P_O (the overturned fraction).
    pub p_o: f64,
    /// Mean P_C, Eq. (5) (column DS1 or overturned).
    pub p_c: f64,
    /// Mean P_I, Eq. (6) (impact damage or overturned).
    pub p_i: f64,
    /// Mean as-built P(DS1) ... P(DS4).
    pub asbuilt: [f64; 4],
    /// Fraction of as-built analyses that collapsed.
    pub asbuilt_collapsed: f64,
    /// Mean rocking column P(DS2), P(DS3), P(DS4) (or overturned).
    pub p_c_higher: [f64; 3],
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::{AsBuiltOutcome, RockingOutcome};
    use rockfrag_dynamics::ResponseClass;

    /// Hand calculation: drift 1 % against DS1 (0.7 %, beta 0.35) is Phi(ln(1/0.7)/0.35)
    /// = Phi(1.01908) = 0.84592; theta/alpha 0.25 at its median is 1/2.
    #[test]
    fn convolved_values_by_hand() {
        let caps = Capacities::default();
        let v = rocking_values(
            &RockingOutcome { class: ResponseClass::Rocking, drift_ratio: 0.01, theta_ratio: 0.25 },
            &caps,
        );
        approx::assert_relative_eq!(v[2], 0.845_916, epsilon = 1e-6);
        approx::assert_relative_eq!(v[6], 0.5, epsilon = 1e-12);
        approx::assert_relative_eq!(v[7], 1.0 - (1.0 - 0.845_916) * 0.5, epsilon = 1e-6);
        assert_eq!((v[0], v[1]), (1.0, 0.0));
        let o = rocking_values(
            &RockingOutcome { class: ResponseClass::Overturned, drift_ratio: 0.0, theta_ratio: 1.0 },
            &caps,
        );
        assert_eq!(o, [1.0; 8]);
        let a = asbuilt_values(&AsBuiltOutcome { drift_ratio: 0.05, collapsed: false }, &caps);
        approx::assert_relative_eq!(a[3], 0.5, epsilon = 1e-12);
        assert_eq!(a[4], 0.0);
    }

    #[test]
    fn unfitted_curves_read_the_fractions() {
        let levels = [0.1, 0.2, 0.4];
        let c = DirectCurve::fit(&levels, &[10.0; 3], &[0.0, 10.0, 10.0]);
        assert!(c.fit.is_none() && c.note.contains("separate"), "{}", c.note);
        approx::assert_relative_eq!(c.probability(&levels, (0.1f64 * 0.2).sqrt()), 0.5, epsilon = 1e-12);
        assert_eq!(DirectCurve::fit(&levels, &[10.0; 3], &[0.0; 3]).probability(&levels, 0.3), 0.0);
    }
}
