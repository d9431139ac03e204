//! The results of the held-out validation (`crate::validation` runs it): the per-set,
//! per-bridge and per-probability figures, the targets of issue 39, each set's verdict
//! and the CSV tables. Kept apart from the runner so that the study's results hold
//! them without importing the pipeline.

use crate::config::Validation;
use rockfrag_learn::ReliabilityBin;

/// Mean |surrogate - direct| a passing model set keeps on every held-out bridge.
pub const MEAN_TOLERANCE: f64 = 0.03;
/// Largest |surrogate - direct| over the stripes a passing model set keeps.
pub const MAX_TOLERANCE: f64 = 0.10;
/// Records a stripe needs to count.
pub const MIN_STRIPE_RECORDS: usize = 20;
/// Cases a reliability bin needs to count.
pub const MIN_BIN_CASES: usize = 30;
/// Largest |observed - predicted| of a counted reliability bin.
pub const BIN_TOLERANCE: f64 = 0.05;
/// The quantities of the verdict ([`crate::assess::QUANTITIES`] indices): P_O, P_C, as-built DS4.
pub const VERDICT_QUANTITIES: [usize; 3] = [crate::assess::Q_P_O, crate::assess::Q_P_C, crate::assess::Q_DS4];

/// The targets of a passing model set (issue 39).
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct Targets {
    /// [`MEAN_TOLERANCE`].
    pub mean_abs: f64,
    /// [`MAX_TOLERANCE`].
    pub max_abs: f64,
    /// [`BIN_TOLERANCE`].
    pub bin_gap: f64,
    /// [`MIN_STRIPE_RECORDS`].
    pub stripe_records: usize,
    /// [`MIN_BIN_CASES`].
    pub bin_cases: usize,
}

/// The targets of this module's constants.
pub const TARGETS: Targets = Targets {
    mean_abs: MEAN_TOLERANCE,
    max_abs: MAX_TOLERANCE,
    bin_gap: BIN_TOLERANCE,
    stripe_records: MIN_STRIPE_RECORDS,
    bin_cases: MIN_BIN_CASES,
};

/// One probability of one model set on the held-out cloud.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CloudRow {
    /// Model set label.
    pub set: String,
    /// `p_u`, `p_o_given_u`, `p_o`, `p_c`, `p_i`, `asbuilt_ds1` ... `asbuilt_ds4`.
    pub quantity: String,
    /// Cases (P(O|U): the uplifted ones).
    pub n: usize,
    /// Cases at which the set's models are undefined (a log of zero), left out.
    pub undefined: usize,
    /// Brier score.
    pub brier: f64,
    /// Mean observed - predicted.
    pub mean_gap: f64,
    /// Largest |observed - predicted| over bins of at least [`MIN_BIN_CASES`].
    pub worst_gap: Option<f64>,
    /// The reliability diagram.
    pub bins: Vec<ReliabilityBin>,
}

/// One quantity of one model set on one bridge's stripes.
#[derive(Debug, Clone, serde::Serialize)]
pub struct QuantityError {
    /// [`crate::assess::QUANTITIES`] name.
    pub quantity: String,
    /// Mean |surrogate - direct| over the counted stripes (None: no stripe counted).
    pub mean_abs: Option<f64>,
    /// Largest.
    pub max_abs: Option<f64>,
    /// (alpha, level) stripes counted.
    pub stripes: usize,
    /// Counted stripes whose |difference| exceeds twice the binomial standard error of
    /// the direct fraction were the surrogate right, 2 sqrt(p (1 - p) / n) with p the
    /// surrogate's value (kept within [0.5/n, 1 - 0.5/n]) and n the stripe's records:
    /// the differences that sampling of the stripe's records does not explain (a
    /// damage-state value is a convolution in [0, 1] whose variance is at most
    /// p (1 - p), so the bound is conservative there).
    pub beyond_noise: usize,
}

/// One model set on one held-out bridge.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BridgeSetCheck {
    /// Model set label.
    pub set: String,
    /// Per quantity.
    pub quantities: Vec<QuantityError>,
    /// The set's decision for this bridge (Fig. 21 secondary IMs).
    #[serde(serialize_with = "rockfrag_fragility::named_range::serialize")]
    pub admissible: Option<(f64, f64)>,
    /// Within tolerance on P_O, P_C and DS4, each checked on at least one stripe.
    pub passes: bool,
}

/// One held-out bridge (b).
#[derive(Debug, Clone, serde::Serialize)]
pub struct BridgeCheck {
    /// Index in the held-out population.
    pub id: usize,
    /// w_n, rad/s.
    pub omega_n_rad_s: f64,
    /// H_e, m.
    pub he_m: f64,
    /// Damping ratio.
    pub zeta: f64,
    /// The direct decision.
    #[serde(serialize_with = "rockfrag_fragility::named_range::serialize")]
    pub direct_admissible: Option<(f64, f64)>,
    /// Every model set.
    pub sets: Vec<BridgeSetCheck>,
}

/// A model set's verdict.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SetVerdict {
    /// Label.
    pub set: String,
    /// Largest mean |difference| over bridges, P_O, P_C, DS4.
    pub worst_mean: [Option<f64>; 3],
    /// Largest |difference| over bridges, P_O, P_C, DS4.
    pub worst_max: [Option<f64>; 3],
    /// Counted stripes over all bridges, P_O, P_C, DS4.
    pub stripes: [usize; 3],
    /// Of those, the stripes beyond sampling noise ([`QuantityError::beyond_noise`]).
    pub beyond_noise: [usize; 3],
    /// Bridges within tolerance.
    pub bridges_passing: usize,
    /// Largest gap of a counted reliability bin over its probabilities.
    pub worst_bin_gap: Option<f64>,
    /// Bridges whose set decision is within one alpha step of the direct one.
    pub decisions_within_step: usize,
    /// Passes every target.
    pub passes: bool,
}

/// Which route the study's answer comes from.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Trusted {
    /// `surrogate` or `direct simulation`.
    pub route: String,
    /// The model set, for the surrogate route.
    pub set: Option<String>,
    /// Why.
    pub why: String,
}

/// The validation's results.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ValidationResults {
    /// The configuration.
    pub config: Validation,
    /// Cases of the held-out cloud.
    pub cloud_cases: usize,
    /// Failed analyses there.
    pub cloud_failed: usize,
    /// (a) per set and probability.
    pub cloud: Vec<CloudRow>,
    /// (b) per bridge.
    pub bridges: Vec<BridgeCheck>,
    /// Per set.
    pub verdicts: Vec<SetVerdict>,
    /// The route of the study's answer.
    pub trusted: Trusted,
    /// The targets.
    pub targets: Targets,
    /// Wall time, s.
    pub seconds: f64,
}

/// Twice the binomial standard error of a fraction of `n` records whose probability is
/// `p`, p kept within [0.5/n, 1 - 0.5/n] ([`QuantityError::beyond_noise`]).
pub fn noise_bound(p: f64, n: usize) -> f64 {
    let n = n.max(1) as f64;
    let p = p.clamp(0.5 / n, 1.0 - 0.5 / n);
    2.0 * (p * (1.0 - p) / n).sqrt()
}

/// A model set's verdict from the cloud and the bridges.
pub fn verdict(name: &str, cloud: &[CloudRow], bridges: &[BridgeCheck], step: f64) -> SetVerdict {
    let per: Vec<&BridgeSetCheck> = bridges.iter().filter_map(|b| b.sets.iter().find(|s| s.set == name)).collect();
    let worst = |f: &dyn Fn(&QuantityError) -> Option<f64>, q: usize| {
        per.iter().filter_map(|s| f(&s.quantities[q])).reduce(f64::max)
    };
    let worst_mean = VERDICT_QUANTITIES.map(|q| worst(&|e| e.mean_abs, q));
    let worst_max = VERDICT_QUANTITIES.map(|q| worst(&|e| e.max_abs, q));
    let stripes = VERDICT_QUANTITIES.map(|q| per.iter().map(|s| s.quantities[q].stripes).sum());
    let beyond_noise = VERDICT_QUANTITIES.map(|q| per.iter().map(|s| s.quantities[q].beyond_noise).sum());
    let bridges_passing = per.iter().filter(|s| s.passes).count();
    let worst_bin_gap = cloud.iter().filter(|r| r.set == name).filter_map(|r| r.worst_gap).reduce(f64::max);
    let near = |a: Option<(f64, f64)>, b: Option<(f64, f64)>| match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => (a.0 - b.0).abs() <= step * (1.0 + 1e-9) && (a.1 - b.1).abs() <= step * (1.0 + 1e-9),
        _ => false,
    };
    let decisions_within_step = bridges
        .iter()
        .filter(|b| b.sets.iter().find(|s| s.set == name).is_some_and(|s| near(s.admissible, b.direct_admissible)))
        .count();
    // Nothing counted checks nothing: a set passes only on counted stripes and bins.
    let passes =
        !bridges.is_empty() && bridges_passing == bridges.len() && worst_bin_gap.is_some_and(|g| g <= BIN_TOLERANCE);
    SetVerdict {
        set: name.to_string(),
        worst_mean,
        worst_max,
        stripes,
        beyond_noise,
        bridges_passing,
        worst_bin_gap,
        decisions_within_step,
        passes,
    }
}

/// The cloud's probabilities: names of the cloud's quantities, in order.
pub const CLOUD_QUANTITIES: [&str; 9] =
    ["p_u", "p_o_given_u", "p_o", "p_c", "p_i", "asbuilt_ds1", "asbuilt_ds2", "asbuilt_ds3", "asbuilt_ds4"];

/// `validation.csv`: per held-out bridge, model set and quantity, the stripes' mean and
/// largest |surrogate - direct|.
pub fn validation_csv(v: &ValidationResults) -> String {
    use crate::format::num;
    let mut s = String::from("bridge,omega_n_rad_s,he_m,zeta,model_set,quantity,stripes,mean_abs,max_abs\n");
    for b in &v.bridges {
        for set in &b.sets {
            for q in &set.quantities {
                let o = |x: Option<f64>| x.map(num).unwrap_or_default();
                s.push_str(&format!(
                    "{},{},{},{},\"{}\",{},{},{},{}\n",
                    b.id,
                    num(b.omega_n_rad_s),
                    num(b.he_m),
                    num(b.zeta),
                    set.set,
                    q.quantity,
                    q.stripes,
                    o(q.mean_abs),
                    o(q.max_abs)
                ));
            }
        }
    }
    s
}

/// `validation_reliability.csv`: every reliability bin of every set and probability.
pub fn reliability_csv(v: &ValidationResults) -> String {
    use crate::format::num;
    let mut s = String::from("model_set,quantity,bin_from,bin_to,n,predicted,observed\n");
    for r in &v.cloud {
        for b in &r.bins {
            s.push_str(&format!(
                "\"{}\",{},{},{},{},{},{}\n",
                r.set,
                r.quantity,
                num(b.from),
                num(b.to),
                b.n,
                num(b.predicted),
                num(b.observed)
            ));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(name: &str, mean: Option<f64>, max: Option<f64>, stripes: usize) -> QuantityError {
        QuantityError { quantity: name.into(), mean_abs: mean, max_abs: max, stripes, beyond_noise: 0 }
    }

    fn bridge(id: usize, within: bool, counted: bool, admissible: Option<(f64, f64)>) -> BridgeCheck {
        let (m, x, n) = match (counted, within) {
            (false, _) => (None, None, 0),
            (true, true) => (Some(0.01), Some(0.05), 4),
            (true, false) => (Some(0.05), Some(0.2), 4),
        };
        let quantities = crate::assess::QUANTITIES.iter().map(|name| q(name, m, x, n)).collect();
        BridgeCheck {
            id,
            omega_n_rad_s: 10.0,
            he_m: 7.0,
            zeta: 0.05,
            direct_admissible: Some((0.2, 0.39)),
            sets: vec![BridgeSetCheck { set: "s".into(), quantities, admissible, passes: counted && within }],
        }
    }

    fn cloud(gap: Option<f64>) -> Vec<CloudRow> {
        vec![CloudRow {
            set: "s".into(),
            quantity: "p_o".into(),
            n: 100,
            undefined: 0,
            brier: 0.05,
            mean_gap: 0.0,
            worst_gap: gap,
            bins: vec![],
        }]
    }

    /// Twice the binomial standard error, by hand: 2 sqrt(0.25 / 100) = 0.1; a zero
    /// prediction on 50 records is held at p = 0.01: 2 sqrt(0.0099 / 50) = 0.028142.
    #[test]
    fn the_noise_bound_is_twice_the_binomial_standard_error() {
        assert!((noise_bound(0.5, 100) - 0.1).abs() < 1e-15);
        assert!((noise_bound(0.0, 50) - 2.0 * (0.0099f64 / 50.0).sqrt()).abs() < 1e-15);
        assert!((noise_bound(1.0, 50) - noise_bound(0.0, 50)).abs() < 1e-15);
    }

    /// A set passes only when every bridge was checked and within, and the cloud has a
    /// counted bin within the tolerance; nothing counted is not a pass.
    #[test]
    fn a_set_passes_only_on_what_was_checked() {
        let step = 0.041;
        let ok = vec![bridge(0, true, true, Some((0.22, 0.39))), bridge(1, true, true, Some((0.26, 0.39)))];
        let v = verdict("s", &cloud(Some(0.02)), &ok, step);
        assert!(v.passes);
        assert_eq!(v.bridges_passing, 2);
        // Bridge 1's lower end is 0.06 from the direct 0.2: more than one step.
        assert_eq!(v.decisions_within_step, 1);
        assert_eq!(v.worst_max, [Some(0.05); 3]);
        assert_eq!(v.stripes, [8; 3]);
        assert!(!verdict("s", &cloud(Some(0.06)), &ok, step).passes, "a reliability bin off by 0.06");
        assert!(!verdict("s", &cloud(None), &ok, step).passes, "no counted reliability bin");
        let unchecked = vec![bridge(0, true, false, None)];
        assert!(!verdict("s", &cloud(Some(0.02)), &unchecked, step).passes, "no counted stripe");
        let off = vec![bridge(0, true, true, None), bridge(1, false, true, None)];
        let v = verdict("s", &cloud(Some(0.02)), &off, step);
        assert!(!v.passes);
        assert_eq!(v.bridges_passing, 1);
        assert_eq!(v.worst_mean, [Some(0.05); 3]);
        assert!(!verdict("s", &cloud(Some(0.02)), &[], step).passes);
    }
}
