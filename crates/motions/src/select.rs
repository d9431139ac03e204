//! Selection and scaling of ground motions to a target: a distribution of one IM, or a
//! response spectrum with its variability.
//!
//! **One IM** ([`select_to_im`]): the n target values are drawn stratified from the
//! target distribution (one uniform draw in each of n equal-probability strata, seeded:
//! a sample of the target, not its fixed quantiles), then assigned greedily, most
//! constrained first: each target value takes the available record (fewer than
//! `max_uses` uses) whose unscaled IM is closest to it after the least scaling (factor
//! nearest 1 within the bounds), exactly when the bounds allow. The set is then tested
//! against the target with the Kolmogorov-Smirnov statistic; a set that fails at the
//! 5 % level is an error naming the constraint that binds.
//!
//! **A spectrum** ([`select_to_spectrum`]): Jayaram, Lin and Baker (2011): n spectra
//! are simulated from the target's multivariate normal ln Sa (mean and standard deviation
//! per period, the Baker and Jayaram 2008 correlation between periods), the best of 20
//! simulated sets is kept, each simulated spectrum takes its closest record (scale
//! factor fitted in log space within the bounds), and a greedy pass replaces one
//! record at a time by the one that most reduces the squared error of the set's mean
//! and standard deviation of ln Sa, until no replacement helps.
//!
//! IMs scale with the amplitude factor s as s^e: e = 1 for peak, spectral and cumulative
//! amplitude measures, 2 for Arias and velocity intensity, 0 for frequencies and ratios
//! ([`scale_exponent`]).

// Matrix and per-period loops read clearer with indices.
#![allow(clippy::needless_range_loop)]

use crate::error::{MotionError, Result};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use statrs::distribution::{ContinuousCDF, Normal};

/// Scaling exponent of an IM column of `rockfrag ims` (None for the record's
/// sampling columns, which a scale factor does not define).
pub fn scale_exponent(column: &str) -> Option<f64> {
    match column {
        "pga_g" | "pgv_m_s" | "pgd_m" | "cav_m_s" | "cad_m" | "sa_0p2_g" | "sa_1p0_g" | "psv_0p2_m_s"
        | "psv_1p0_m_s" => Some(1.0),
        "arias_m_s" | "iv_m2_s" => Some(2.0),
        "omega_p_rad_s" | "omega_v_rad_s" | "pga_over_pgv_1_s" | "pgv_over_pgd_1_s" => Some(0.0),
        _ => None,
    }
}

/// Target distribution of one IM.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ImTarget {
    /// Lognormal with this median and logarithmic standard deviation.
    Lognormal {
        /// Median.
        median: f64,
        /// Dispersion (standard deviation of ln IM).
        dispersion: f64,
    },
    /// Given quantiles (probability, value), increasing in both; interpolated linearly
    /// in (Phi^-1(p), ln value) and extrapolated from the end segments.
    Quantiles(Vec<(f64, f64)>),
}

impl ImTarget {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<()> {
        match self {
            ImTarget::Lognormal { median, dispersion } => {
                if !(median.is_finite() && *median > 0.0 && dispersion.is_finite() && *dispersion > 0.0) {
                    return Err(sel(format!(
                        "a lognormal target needs a positive median and dispersion, got {median} and {dispersion}"
                    )));
                }
            }
            ImTarget::Quantiles(q) => {
                if q.len() < 2 {
                    return Err(sel("a quantile target needs at least two (probability, value) pairs".into()));
                }
                for w in q.windows(2) {
                    if !(w[1].0 > w[0].0 && w[1].1 > w[0].1) {
                        return Err(sel(format!("target quantiles must increase: {:?} then {:?}", w[0], w[1])));
                    }
                }
                if let Some(b) = q.iter().find(|(p, v)| !(*p > 0.0 && *p < 1.0 && v.is_finite() && *v > 0.0)) {
                    return Err(sel(format!("target quantile {b:?}: need 0 < p < 1 and a positive value")));
                }
            }
        }
        Ok(())
    }

    fn z_ln(&self) -> Vec<(f64, f64)> {
        match self {
            ImTarget::Lognormal { median, dispersion } => vec![(0.0, median.ln()), (1.0, median.ln() + dispersion)],
            ImTarget::Quantiles(q) => q.iter().map(|(p, v)| (Normal::standard().inverse_cdf(*p), v.ln())).collect(),
        }
    }

    /// Value at probability `p`.
    pub fn quantile(&self, p: f64) -> f64 {
        let z = Normal::standard().inverse_cdf(p);
        let pts = self.z_ln();
        let k = pts.partition_point(|(zz, _)| *zz < z).clamp(1, pts.len() - 1);
        let ((z0, l0), (z1, l1)) = (pts[k - 1], pts[k]);
        (l0 + (l1 - l0) * (z - z0) / (z1 - z0)).exp()
    }

    /// Cumulative probability at `x`.
    pub fn cdf(&self, x: f64) -> f64 {
        if x <= 0.0 {
            return 0.0;
        }
        let l = x.ln();
        let pts = self.z_ln();
        let k = pts.partition_point(|(_, ll)| *ll < l).clamp(1, pts.len() - 1);
        let ((z0, l0), (z1, l1)) = (pts[k - 1], pts[k]);
        Normal::standard().cdf(z0 + (z1 - z0) * (l - l0) / (l1 - l0))
    }
}

/// Constraints and seed of a selection.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SelectOptions {
    /// Number of motions to select.
    pub n: usize,
    /// Lowest scale factor.
    pub scale_min: f64,
    /// Highest scale factor.
    pub scale_max: f64,
    /// Most uses of one record (1: distinct records).
    pub max_uses: usize,
    /// Seed.
    pub seed: u64,
}

impl Default for SelectOptions {
    fn default() -> Self {
        SelectOptions { n: 1, scale_min: 1.0, scale_max: 1.0, max_uses: 1, seed: 1 }
    }
}

impl SelectOptions {
    fn validate(&self, pool: usize) -> Result<()> {
        if self.n == 0 {
            return Err(sel("n must be at least 1".into()));
        }
        if pool == 0 {
            return Err(sel("the pool is empty".into()));
        }
        if !(self.scale_min.is_finite()
            && self.scale_min > 0.0
            && self.scale_max.is_finite()
            && self.scale_max >= self.scale_min)
        {
            return Err(sel(format!(
                "scale bounds [{}, {}] are not a range of positive factors",
                self.scale_min, self.scale_max
            )));
        }
        if self.max_uses == 0 {
            return Err(sel("max uses must be at least 1".into()));
        }
        if pool.saturating_mul(self.max_uses) < self.n {
            return Err(sel(format!(
                "max uses binds: {pool} records used at most {} times give at most {} motions, not {}",
                self.max_uses,
                pool * self.max_uses,
                self.n
            )));
        }
        Ok(())
    }
}

/// One selected motion.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pick {
    /// Index of the record in the pool.
    pub candidate: usize,
    /// Its scale factor.
    pub scale_factor: f64,
    /// The target IM of the scaled record (IM selections).
    pub im_scaled: f64,
}

/// An IM selection and its goodness of fit.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImSelection {
    /// The motions, in increasing target value.
    pub picks: Vec<Pick>,
    /// Kolmogorov-Smirnov distance of the scaled IMs from the target.
    pub ks_distance: f64,
    /// Its p-value (asymptotic Kolmogorov distribution with Stephens' correction).
    pub ks_p_value: f64,
    /// Target values the constraints did not let the selection meet exactly.
    pub missed: usize,
}

fn sel(m: String) -> MotionError {
    MotionError::Selection(m)
}

/// Kolmogorov-Smirnov distance of a sample from a continuous CDF.
pub fn ks_distance(values: &[f64], cdf: impl Fn(f64) -> f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    v.iter().enumerate().fold(0.0f64, |d, (i, x)| {
        let f = cdf(*x);
        d.max((i as f64 + 1.0) / n - f).max(f - i as f64 / n)
    })
}

/// P(D_n > d) under the null, by the Kolmogorov distribution of
/// (sqrt(n) + 0.12 + 0.11 / sqrt(n)) d (Stephens 1970).
pub fn ks_p_value(d: f64, n: usize) -> f64 {
    let sn = (n as f64).sqrt();
    let lam = (sn + 0.12 + 0.11 / sn) * d;
    if lam < 0.2 {
        return 1.0;
    }
    let mut s = 0.0;
    for k in 1..=100 {
        let t = 2.0 * (if k % 2 == 1 { 1.0 } else { -1.0 }) * (-2.0 * (k as f64 * lam).powi(2)).exp();
        s += t;
        if t.abs() < 1e-12 {
            break;
        }
    }
    s.clamp(0.0, 1.0)
}

/// Selects `opts.n` motions from candidates with unscaled IM values `ims` (positive),
/// IM scaling exponent `exponent`, to match `target`. See the module docs.
pub fn select_to_im(ims: &[f64], exponent: f64, target: &ImTarget, opts: &SelectOptions) -> Result<ImSelection> {
    opts.validate(ims.len())?;
    target.validate()?;
    if let Some((i, v)) = ims.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v > 0.0)) {
        return Err(sel(format!("candidate {i} has IM {v}: every pool IM must be positive and finite")));
    }
    let n = opts.n;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(opts.seed);
    let targets: Vec<f64> = (0..n).map(|j| target.quantile((j as f64 + rng.random::<f64>()) / n as f64)).collect();
    let mut order: Vec<usize> = (0..ims.len()).collect();
    order.sort_by(|&a, &b| ims[a].total_cmp(&ims[b]).then(a.cmp(&b)));
    let ln_sorted: Vec<f64> = order.iter().map(|&i| ims[i].ln()).collect();
    let (lmin, lmax) = (opts.scale_min.ln(), opts.scale_max.ln());
    let l_pref = 0f64.clamp(lmin, lmax);
    // Reach of a target: candidates whose scaled IM can equal it.
    let reach = |lt: f64| -> (usize, usize) {
        let lo = lt - exponent * lmax;
        let hi = lt - exponent * lmin;
        (ln_sorted.partition_point(|x| *x < lo - 1e-12), ln_sorted.partition_point(|x| *x <= hi + 1e-12))
    };
    let mut by_difficulty: Vec<usize> = (0..n).collect();
    let counts: Vec<usize> = targets
        .iter()
        .map(|t| {
            let (a, b) = reach(t.ln());
            b - a
        })
        .collect();
    by_difficulty.sort_by_key(|&j| (counts[j], j));
    let mut uses = vec![0usize; ims.len()];
    let mut picks = vec![None; n];
    let (mut miss_scale, mut miss_uses) = (0usize, 0usize);
    let mut worst_gap = 0.0f64;
    for &j in &by_difficulty {
        let lt = targets[j].ln();
        let (ra, rb) = reach(lt);
        let want = lt - exponent * l_pref;
        let pos = ln_sorted.partition_point(|x| *x < want);
        // Nearest available candidate to `want`, scanning outwards.
        let (mut lo, mut hi) = (pos as isize - 1, pos);
        let mut best: Option<usize> = None;
        while lo >= 0 || hi < ln_sorted.len() {
            let dl = if lo >= 0 { want - ln_sorted[lo as usize] } else { f64::INFINITY };
            let dh = if hi < ln_sorted.len() { ln_sorted[hi] - want } else { f64::INFINITY };
            let k = if dl <= dh {
                let k = lo as usize;
                lo -= 1;
                k
            } else {
                let k = hi;
                hi += 1;
                k
            };
            if uses[order[k]] < opts.max_uses {
                best = Some(k);
                break;
            }
        }
        let k = best.expect("the pool holds at least n uses");
        let c = order[k];
        let ls = if exponent > 0.0 { ((lt - ln_sorted[k]) / exponent).clamp(lmin, lmax) } else { l_pref };
        let in_reach = k >= ra && k < rb;
        if !in_reach {
            if ra == rb {
                miss_scale += 1
            } else {
                miss_uses += 1
            }
            worst_gap = worst_gap.max((ln_sorted[k] + exponent * ls - lt).abs());
        }
        uses[c] += 1;
        let s = ls.exp();
        picks[j] = Some(Pick { candidate: c, scale_factor: s, im_scaled: ims[c] * s.powf(exponent) });
    }
    let picks: Vec<Pick> = picks.into_iter().map(|p| p.expect("every target assigned")).collect();
    let vals: Vec<f64> = picks.iter().map(|p| p.im_scaled).collect();
    let d = ks_distance(&vals, |x| target.cdf(x));
    let p = ks_p_value(d, n);
    let missed = miss_scale + miss_uses;
    if p < 0.05 {
        let mut why = Vec::new();
        if miss_scale > 0 {
            why.push(format!(
                "scale bounds [{}, {}] bind: {miss_scale} target values have no record within reach",
                opts.scale_min, opts.scale_max
            ));
        }
        if miss_uses > 0 {
            why.push(format!(
                "max uses {} binds: for {miss_uses} target values every record within reach is used up",
                opts.max_uses
            ));
        }
        if why.is_empty() {
            why.push("the pool is too sparse around the target".into());
        }
        return Err(sel(format!(
            "the pool of {} records cannot meet the target within the constraints: {}; closest set: KS distance {d:.4} (p = {p:.2e}) for n = {n}, largest miss {:.0} % in IM",
            ims.len(),
            why.join("; "),
            (worst_gap.exp() - 1.0) * 100.0
        )));
    }
    Ok(ImSelection { picks, ks_distance: d, ks_p_value: p, missed })
}

/// Target spectrum: mean and standard deviation of ln Sa (Sa in g) at periods.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpectrumTarget {
    /// Periods, s (increasing).
    pub periods_s: Vec<f64>,
    /// Mean of ln Sa.
    pub mean_ln_sa_g: Vec<f64>,
    /// Standard deviation of ln Sa.
    pub sd_ln_sa: Vec<f64>,
    /// The conditioning period T* of a conditional spectrum
    /// ([`conditional_spectrum`](crate::gmm::conditional_spectrum)), s: spectra are then
    /// simulated with the conditional covariance sigma_i sigma_j (rho_ij - rho_i* rho_j*)
    /// instead of sigma_i sigma_j rho_ij (Jayaram, Lin and Baker 2011).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub conditioning_period_s: Option<f64>,
}

/// A spectrum selection and its goodness of fit.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpectrumSelection {
    /// The motions.
    pub picks: Vec<Pick>,
    /// Mean of ln Sa of the scaled set minus the target's, per period.
    pub mean_error: Vec<f64>,
    /// Standard deviation of ln Sa of the set minus the target's, per period.
    pub sd_error: Vec<f64>,
}

/// Correlation of epsilons of ln Sa at two periods (Baker and Jayaram 2008).
pub fn baker_jayaram_2008(t1: f64, t2: f64) -> f64 {
    use std::f64::consts::PI;
    let (tmin, tmax) = (t1.min(t2), t1.max(t2));
    let c1 = 1.0 - (PI / 2.0 - 0.366 * (tmax / tmin.max(0.109)).ln()).cos();
    let c2 = if tmax < 0.2 {
        1.0 - 0.105 * (1.0 - 1.0 / (1.0 + (100.0 * tmax - 5.0).exp())) * (tmax - tmin) / (tmax - 0.0099)
    } else {
        0.0
    };
    let c3 = if tmax < 0.109 { c2 } else { c1 };
    let c4 = c1 + 0.5 * (c3.sqrt() - c3) * (1.0 + (PI * tmin / 0.109).cos());
    if tmax <= 0.109 {
        c2
    } else if tmin > 0.109 {
        c1
    } else if tmax < 0.2 {
        c2.min(c4)
    } else {
        c4
    }
}

impl SpectrumTarget {
    /// Reads a target file `period_s,mean_ln_sa_g,sd_ln_sa` (columns in any order,
    /// others ignored) and checks it; errors name the file and line.
    pub fn read_csv(path: &std::path::Path) -> Result<SpectrumTarget> {
        let name = path.display().to_string();
        let bad = |m: String| MotionError::File(m);
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| bad(format!("reading {name}: {e}")))?;
        let h = rdr.headers().map_err(|e| bad(format!("{name}: {e}")))?.clone();
        let col = |n: &str| h.iter().position(|x| x == n).ok_or_else(|| bad(format!("{name}: no column {n}")));
        let (cp, cm, cs) = (col("period_s")?, col("mean_ln_sa_g")?, col("sd_ln_sa")?);
        let mut t =
            SpectrumTarget { periods_s: vec![], mean_ln_sa_g: vec![], sd_ln_sa: vec![], conditioning_period_s: None };
        for (i, row) in rdr.records().enumerate() {
            let row = row.map_err(|e| bad(format!("{name}: line {}: {e}", i + 2)))?;
            let get = |c: usize| -> Result<f64> {
                let v = row.get(c).unwrap_or("");
                v.parse::<f64>().map_err(|e| bad(format!("{name}: line {}: {v:?} is not a number: {e}", i + 2)))
            };
            t.periods_s.push(get(cp)?);
            t.mean_ln_sa_g.push(get(cm)?);
            t.sd_ln_sa.push(get(cs)?);
        }
        t.validate().map_err(|e| bad(format!("{name}: {e}")))?;
        Ok(t)
    }

    /// Correlation of ln Sa at periods i and j (Baker and Jayaram 2008), conditional on
    /// ln Sa(T*) for a conditional spectrum: (rho_ij - rho_i* rho_j*) /
    /// sqrt((1 - rho_i*^2)(1 - rho_j*^2)), so that times the conditional deviations it
    /// gives the conditional covariance.
    pub fn correlation(&self, i: usize, j: usize) -> f64 {
        let (ti, tj) = (self.periods_s[i], self.periods_s[j]);
        let rho = baker_jayaram_2008(ti, tj);
        match self.conditioning_period_s {
            None => rho,
            Some(ts) => {
                let (ri, rj) = (baker_jayaram_2008(ti, ts), baker_jayaram_2008(tj, ts));
                let d = ((1.0 - ri * ri) * (1.0 - rj * rj)).sqrt();
                if d < 1e-12 { if i == j { 1.0 } else { 0.0 } } else { (rho - ri * rj) / d }
            }
        }
    }

    /// Index of the conditioning period T* among the periods (None without one, or if
    /// T* is not among them).
    pub fn conditioning_index(&self) -> Option<usize> {
        let ts = self.conditioning_period_s?;
        self.periods_s.iter().position(|t| (t - ts).abs() <= 1e-9 * ts)
    }

    /// Checks the target.
    pub fn validate(&self) -> Result<()> {
        let n = self.periods_s.len();
        if n == 0 || self.mean_ln_sa_g.len() != n || self.sd_ln_sa.len() != n {
            return Err(sel("a spectrum target needs periods, means and standard deviations of one length".into()));
        }
        for i in 0..n {
            let (t, m, s) = (self.periods_s[i], self.mean_ln_sa_g[i], self.sd_ln_sa[i]);
            if !(t.is_finite() && t > 0.0 && m.is_finite() && s.is_finite() && s >= 0.0) {
                return Err(sel(format!("spectrum target row {}: period {t}, mean {m}, sd {s}", i + 1)));
            }
            if i > 0 && t <= self.periods_s[i - 1] {
                return Err(sel(format!("spectrum target periods must increase (row {})", i + 1)));
            }
        }
        if let Some(ts) = self.conditioning_period_s
            && self.conditioning_index().is_none()
        {
            return Err(sel(format!("conditioning period {ts} s: need one of the target's periods")));
        }
        Ok(())
    }
}

/// Selects `opts.n` motions whose scaled spectra match `target` in mean and standard
/// deviation of ln Sa; `ln_sa[c][k]` is ln Sa (g) of candidate c at target period k,
/// unscaled. See the module docs.
pub fn select_to_spectrum(
    ln_sa: &[Vec<f64>],
    target: &SpectrumTarget,
    opts: &SelectOptions,
) -> Result<SpectrumSelection> {
    let np = check_inputs(ln_sa, target, opts)?;
    let cov: Vec<Vec<f64>> = (0..np)
        .map(|i| (0..np).map(|j| target.correlation(i, j) * target.sd_ln_sa[i] * target.sd_ln_sa[j]).collect())
        .collect();
    let (lmin, lmax) = (opts.scale_min.ln(), opts.scale_max.ln());
    // A conditional spectrum scales each record to Sa(T*) (Baker 2011; Jayaram, Lin and
    // Baker 2011); any other target to the least-squares fit over all periods.
    let k_star = target.conditioning_index();
    let fit_scale = |c: usize, goal: &[f64]| -> f64 {
        let m = match k_star {
            Some(k) => goal[k] - ln_sa[c][k],
            None => (0..np).map(|k| goal[k] - ln_sa[c][k]).sum::<f64>() / np as f64,
        };
        m.clamp(lmin, lmax)
    };
    greedy_spectrum(ln_sa, target, &cov, &fit_scale, opts)
}

/// Selects `opts.n` motions to `target` when each candidate's scale factor is fixed
/// beforehand (`ln_scale[c]`, e.g. the factor that brings its PGV to a stripe's level)
/// and the covariance of ln Sa given the conditioning IM is `cov` (periods x periods):
/// the Jayaram, Lin and Baker (2011) greedy of [`select_to_spectrum`] with the scale
/// taken as given. The caller keeps only candidates whose factor is inside its caps.
pub fn select_to_spectrum_at_scales(
    ln_sa: &[Vec<f64>],
    ln_scale: &[f64],
    target: &SpectrumTarget,
    cov: &[Vec<f64>],
    opts: &SelectOptions,
) -> Result<SpectrumSelection> {
    let np = check_inputs(ln_sa, target, opts)?;
    if ln_scale.len() != ln_sa.len() || ln_scale.iter().any(|v| !v.is_finite()) {
        return Err(sel(format!("{} scale factors for {} candidates, or one not finite", ln_scale.len(), ln_sa.len())));
    }
    if cov.len() != np || cov.iter().any(|r| r.len() != np || r.iter().any(|v| !v.is_finite())) {
        return Err(sel(format!("the covariance of ln Sa must be {np} x {np} and finite")));
    }
    greedy_spectrum(ln_sa, target, cov, &|c, _| ln_scale[c], opts)
}

/// The options, the target and every candidate's spectrum checked; the number of periods.
fn check_inputs(ln_sa: &[Vec<f64>], target: &SpectrumTarget, opts: &SelectOptions) -> Result<usize> {
    opts.validate(ln_sa.len())?;
    target.validate()?;
    let np = target.periods_s.len();
    if let Some((c, _)) = ln_sa.iter().enumerate().find(|(_, r)| r.len() != np || r.iter().any(|v| !v.is_finite())) {
        return Err(sel(format!("candidate {c} has no finite spectrum at every target period")));
    }
    Ok(np)
}

/// The greedy of Jayaram, Lin and Baker (2011): 20 sets simulated from the target's
/// mean and `cov`, each simulated spectrum matched by the closest candidate, then one
/// motion at a time replaced while the mean and standard deviation error falls.
fn greedy_spectrum(
    ln_sa: &[Vec<f64>],
    target: &SpectrumTarget,
    cov: &[Vec<f64>],
    fit_scale: &dyn Fn(usize, &[f64]) -> f64,
    opts: &SelectOptions,
) -> Result<SpectrumSelection> {
    let np = target.periods_s.len();
    let n = opts.n;
    let l = cholesky_dyn(cov);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(opts.seed);
    // Of 20 simulated sets, the one whose mean and sd are closest to the target.
    let mut best_set: Option<(f64, Vec<Vec<f64>>)> = None;
    for _ in 0..20 {
        let set: Vec<Vec<f64>> = (0..n)
            .map(|_| {
                let z: Vec<f64> = (0..np).map(|_| StandardNormal.sample(&mut rng)).collect();
                (0..np).map(|i| target.mean_ln_sa_g[i] + (0..=i).map(|j| l[i][j] * z[j]).sum::<f64>()).collect()
            })
            .collect();
        let e = set_error(&set.iter().collect::<Vec<_>>(), target);
        if best_set.as_ref().is_none_or(|b| e < b.0) {
            best_set = Some((e, set));
        }
    }
    let sims = best_set.expect("20 sets").1;
    let mut uses = vec![0usize; ln_sa.len()];
    let mut chosen: Vec<(usize, f64)> = Vec::with_capacity(n);
    for s in &sims {
        let mut best: Option<(f64, usize, f64)> = None;
        for c in 0..ln_sa.len() {
            if uses[c] >= opts.max_uses {
                continue;
            }
            let ls = fit_scale(c, s);
            let e: f64 = (0..np).map(|k| (ln_sa[c][k] + ls - s[k]).powi(2)).sum();
            if best.is_none_or(|b| e < b.0) {
                best = Some((e, c, ls));
            }
        }
        let (_, c, ls) = best.expect("the pool holds at least n uses");
        uses[c] += 1;
        chosen.push((c, ls));
    }
    // Greedy improvement: replace one motion at a time (JLB 2011, section 3).
    let spectrum_of = |c: usize, ls: f64| -> Vec<f64> { ln_sa[c].iter().map(|v| v + ls).collect() };
    let mut sum = vec![0.0; np];
    let mut sum2 = vec![0.0; np];
    for &(c, ls) in &chosen {
        for k in 0..np {
            let v = ln_sa[c][k] + ls;
            sum[k] += v;
            sum2[k] += v * v;
        }
    }
    let err_of = |sum: &[f64], sum2: &[f64]| -> f64 {
        let nf = n as f64;
        (0..np)
            .map(|k| {
                let m = sum[k] / nf;
                let var = if n > 1 { ((sum2[k] - nf * m * m) / (nf - 1.0)).max(0.0) } else { 0.0 };
                (m - target.mean_ln_sa_g[k]).powi(2) + (var.sqrt() - target.sd_ln_sa[k]).powi(2)
            })
            .sum()
    };
    let mut current = err_of(&sum, &sum2);
    for _pass in 0..20 {
        let mut improved = false;
        for i in 0..n {
            let (oc, ols) = chosen[i];
            let old = spectrum_of(oc, ols);
            let (mut s1, mut s2) = (sum.clone(), sum2.clone());
            for k in 0..np {
                s1[k] -= old[k];
                s2[k] -= old[k] * old[k];
            }
            let mut best: Option<(f64, usize, f64)> = None;
            for c in 0..ln_sa.len() {
                if c != oc && uses[c] >= opts.max_uses {
                    continue;
                }
                let ls = fit_scale(c, &target.mean_ln_sa_g);
                let (mut t1, mut t2) = (s1.clone(), s2.clone());
                for k in 0..np {
                    let v = ln_sa[c][k] + ls;
                    t1[k] += v;
                    t2[k] += v * v;
                }
                let e = err_of(&t1, &t2);
                if best.is_none_or(|b| e < b.0) {
                    best = Some((e, c, ls));
                }
            }
            if let Some((e, c, ls)) = best
                && e < current - 1e-12
            {
                uses[oc] -= 1;
                uses[c] += 1;
                chosen[i] = (c, ls);
                let new = spectrum_of(c, ls);
                for k in 0..np {
                    sum[k] = s1[k] + new[k];
                    sum2[k] = s2[k] + new[k] * new[k];
                }
                current = e;
                improved = true;
            }
        }
        if !improved {
            break;
        }
    }
    let nf = n as f64;
    let mean_error: Vec<f64> = (0..np).map(|k| sum[k] / nf - target.mean_ln_sa_g[k]).collect();
    let sd_error: Vec<f64> = (0..np)
        .map(|k| {
            let m = sum[k] / nf;
            let var = if n > 1 { ((sum2[k] - nf * m * m) / (nf - 1.0)).max(0.0) } else { 0.0 };
            var.sqrt() - target.sd_ln_sa[k]
        })
        .collect();
    let picks =
        chosen.iter().map(|&(c, ls)| Pick { candidate: c, scale_factor: ls.exp(), im_scaled: f64::NAN }).collect();
    Ok(SpectrumSelection { picks, mean_error, sd_error })
}

fn set_error(set: &[&Vec<f64>], target: &SpectrumTarget) -> f64 {
    let np = target.periods_s.len();
    let n = set.len() as f64;
    (0..np)
        .map(|k| {
            let m = set.iter().map(|s| s[k]).sum::<f64>() / n;
            let v = if set.len() > 1 { set.iter().map(|s| (s[k] - m).powi(2)).sum::<f64>() / (n - 1.0) } else { 0.0 };
            (m - target.mean_ln_sa_g[k]).powi(2) + (v.sqrt() - target.sd_ln_sa[k]).powi(2)
        })
        .sum()
}

/// Lower Cholesky factor of a symmetric matrix, with a growing diagonal shift if it is
/// not numerically positive definite (shared by the selection and the simulation).
pub(crate) fn cholesky_dyn(a: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = a.len();
    let mut shift = 0.0;
    loop {
        let mut l = vec![vec![0.0; n]; n];
        let mut ok = true;
        'outer: for i in 0..n {
            for j in 0..=i {
                let dot: f64 = l[i][..j].iter().zip(&l[j][..j]).map(|(x, y)| x * y).sum();
                let s = a[i][j] + if i == j { shift } else { 0.0 } - dot;
                if i == j {
                    if s <= 0.0 {
                        ok = false;
                        break 'outer;
                    }
                    l[i][i] = s.sqrt();
                } else {
                    l[i][j] = s / l[j][j];
                }
            }
        }
        if ok {
            return l;
        }
        let scale = a.iter().enumerate().map(|(i, r)| r[i]).fold(0.0f64, f64::max).max(1e-12);
        shift = if shift == 0.0 { 1e-10 * scale } else { shift * 10.0 };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ks_p_value_against_the_exact_distribution() {
        // d = scipy 1.17.1 `kstwo.isf(p, n)` (the exact distribution of D_n, Simard and
        // L'Ecuyer 2011): Stephens' approximation gives p back within 0.5 % at the 5 %
        // level and within 4 % at 1 % and 20 % (measured 3.8 % at n = 10, p = 0.01).
        let cases = [
            (10, 0.2, 0.32256790169857125),
            (10, 0.05, 0.40924608477750496),
            (10, 0.01, 0.48893165941109124),
            (40, 0.05, 0.2101151737229868),
            (100, 0.2, 0.10560543793000805),
            (100, 0.05, 0.13402791648569568),
            (100, 0.01, 0.16080868092855588),
            (456, 0.05, 0.06322137353900381),
        ];
        for (n, p, d) in cases {
            let got = ks_p_value(d, n);
            let tol = if p == 0.05 { 5e-3 } else { 4e-2 };
            assert!((got / p - 1.0).abs() < tol, "n {n}, d {d}: p {got} against {p}");
        }
    }

    #[test]
    fn baker_jayaram_against_pygmm() {
        assert!((baker_jayaram_2008(1.0, 1.0) - 1.0).abs() < 1e-12);
        // pygmm 0.8.0 `baker_jayaram_2008.calc_correls([t1], t2)` (Kottke's independent
        // implementation): every branch of the model (both periods above 0.109 s, one
        // below, both below 0.109 s, T_max < 0.2 s) and the symmetry.
        for (t1, t2, want) in [
            (0.2, 1.0, 0.44442506635664636),
            (0.05, 5.0, 0.07432459692116153),
            (0.1, 0.15, 0.8843515529048606),
            (0.05, 0.08, 0.957195313844641),
            (0.3, 2.0, 0.36011707023436257),
            (0.09, 0.5, 0.48666540906065825),
            (0.15, 0.12, 0.9184202214102595),
        ] {
            for (a, b) in [(t1, t2), (t2, t1)] {
                let r = baker_jayaram_2008(a, b);
                assert!((r - want).abs() < 1e-12, "rho({a}, {b}) = {r}, pygmm {want}");
            }
        }
    }

    #[test]
    fn quantile_target_round_trips() {
        let t = ImTarget::Quantiles(vec![(0.05, 0.1), (0.5, 0.3), (0.95, 1.2)]);
        for p in [0.01, 0.05, 0.3, 0.5, 0.8, 0.99] {
            assert!((t.cdf(t.quantile(p)) - p).abs() < 1e-9);
        }
        assert!((t.quantile(0.5) - 0.3).abs() < 1e-12);
    }
}
