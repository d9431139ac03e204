//! One bridge's fragility from the study's surrogates over its M samples: the as-built
//! DS1-DS4 curves and the rocking DS1-DS4 curves at each alpha of the sweep, their mean
//! over the samples and a 5-95 % band, a lognormal fitted to each mean curve, and the
//! bridge's decision (admissible alphas and the cost-optimal one) on its own hazard.
//!
//! **Each sample as the surrogates read it** (`rockfrag_fragility::SampleCase`): the
//! sample's H_e fixed and its footing resized with alpha (b = H_e tan alpha, f_r =
//! sqrt(g cos alpha / H_e), the population's concrete block 2b x 2b x h_f with the
//! lower half of the column, as `rockfrag assess` rocks a bridge); w_n of the rocking
//! and as-built column as the study's cases have it (the secant stiffness of the SDOF
//! column calibrated to the fibre pushover, issue 44): by default the cracked (Caltrans
//! I_eff) column's w_n times [`HYSTERETIC_OVER_CRACKED`], the median ratio of the two
//! over the study's 320 bridges (10-90 %: 1.034-1.139), or with
//! [`ColumnRoute::Calibrated`] the calibration itself per sample (a fibre pushover
//! each: about 100 times slower); the secondary IMs at the Fig. 21 values the paper's
//! route holds them at (w_p 20 rad/s, w_v = 5 f_r, CAV_2 3 m/s), as `rockfrag assess`'s
//! "Fig. 21 fixed" surrogate does.
//!
//! **Damage states**, as `rockfrag assess` exports them: as built, DS_k = column drift
//! past the k-th capacity (Eq. (15) convolved with the capacities); rocking, DS1 =
//! column DS1, impact damage or overturning (the larger of P_C and P_I: drift and
//! rotation of one rocking response taken as comonotone, the lower bound of the union),
//! DS2-DS4 = column DS_k or overturning (Eq. (5) with the k-th capacity).
//!
//! **The decision** is `rockfrag_fragility::decide` on the sample-mean curves: the
//! study's criteria at the PGV stripes 0.1-2 m/s (the study's data range) with its
//! tolerance, rates on the bridge's PGV hazard from the rated ruptures
//! (`rockfrag_site::hazard::hazard_curve`; without ruptures, the study's example curve).

use crate::error::Result;
use rockfrag_fragility::decision::{DecisionRule, DesignDecision};
use rockfrag_fragility::{Capacities, CurvePoint, HazardCurve, Method, ModelSet, SampleCase, SampleFooting};
use rockfrag_motions::STANDARD_GRAVITY_M_S2 as G;
use rockfrag_sampling::{Assumptions, GivenSample};

/// w_n of the calibrated hysteretic SDOF column over that of the cracked (Caltrans
/// I_eff) column, median over the default study's 320 bridges (module docs; a test
/// recomputes it on population bridges).
pub const HYSTERETIC_OVER_CRACKED: f64 = 1.068;

/// How each sample's w_n is found (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum ColumnRoute {
    /// The cracked column's w_n times [`HYSTERETIC_OVER_CRACKED`].
    Scaled,
    /// The SDOF column calibrated to the sample's fibre pushover.
    Calibrated,
}

/// The PGV levels of the curves, m/s: 24 from 0.02 to 5 m/s, log-spaced.
pub fn curve_levels() -> Vec<f64> {
    rockfrag_fragility::pgv_levels(0.02, 5.0, 24).expect("fixed levels")
}

/// The decision's PGV stripes, m/s (module docs).
pub fn decision_levels() -> Vec<f64> {
    rockfrag_fragility::pgv_levels(0.1, 2.0, 10).expect("fixed levels")
}

/// A sample's case at the first alpha (module docs).
pub fn sample_case(s: &GivenSample, omega_n_rad_s: f64, a: &Assumptions) -> SampleCase {
    let alpha = std::f64::consts::PI / 15.0;
    let fr = (G * alpha.cos() / s.he_m).sqrt();
    SampleCase {
        alpha_rad: alpha,
        fr_rad_s: fr,
        omega_n_rad_s,
        zeta: s.sample.zeta,
        omega_p_rad_s: 20.0,
        omega_v_rad_s: 5.0 * fr,
        cav2_m_s: 3.0,
        footing: Some(SampleFooting::block(
            a.concrete_unit_weight_kn_m3,
            a.footing_height_m,
            s.column_area_m2,
            s.sample.h_m,
            s.mass_kg,
        )),
    }
}

/// `case` at `alpha_rad` with H_e held (module docs).
pub fn at_alpha(case: &SampleCase, alpha_rad: f64) -> SampleCase {
    let he = case.he_m();
    let fr = (G * alpha_rad.cos() / he).sqrt();
    SampleCase { alpha_rad, fr_rad_s: fr, omega_v_rad_s: 5.0 * fr, ..*case }
}

/// P(DS1..DS4) of each system at one level: index 0 as built, 1.. rocking at each alpha.
pub type States = [f64; 4];

/// The curves of one sample at `levels`: per system (as built, then each alpha), per
/// level, the four state probabilities (module docs).
pub fn sample_curves(
    models: &ModelSet,
    caps: &Capacities,
    case: &SampleCase,
    alphas: &[f64],
    levels: &[f64],
) -> Result<Vec<Vec<States>>> {
    let mut out = Vec::with_capacity(alphas.len() + 1);
    let mut asbuilt = Vec::new();
    for (k, &a) in alphas.iter().enumerate() {
        let c = at_alpha(case, a);
        // P_C with the k-th column capacity in DS1's place: "column DS_k or overturning".
        let mut by_ds: Vec<Vec<CurvePoint>> = Vec::with_capacity(4);
        for d in 0..4 {
            let mut cd = caps.clone();
            cd.column[0] = caps.column[d];
            by_ds.push(rockfrag_fragility::fragility_curves(models, &cd, &c, levels, Method::ClosedForm)?);
        }
        if k == 0 {
            asbuilt = by_ds[0].iter().map(|p| p.asbuilt).collect();
        }
        out.push(
            (0..levels.len())
                .map(|i| {
                    let p1 = &by_ds[0][i];
                    [p1.p_column.max(p1.p_impact), by_ds[1][i].p_column, by_ds[2][i].p_column, by_ds[3][i].p_column]
                })
                .collect(),
        );
    }
    out.insert(0, asbuilt);
    Ok(out)
}

/// The mean over samples and the 5 % and 95 % quantiles, per system, level and state.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Band {
    /// Mean over the samples.
    pub mean: Vec<Vec<States>>,
    /// 5 % over the samples.
    pub p05: Vec<Vec<States>>,
    /// 95 % over the samples.
    pub p95: Vec<Vec<States>>,
}

/// The band of the samples' curves (each `[system][level]`).
pub fn band(curves: &[Vec<Vec<States>>]) -> Band {
    let (ns, nl) = (curves[0].len(), curves[0][0].len());
    let mut b = Band {
        mean: vec![vec![[0.0; 4]; nl]; ns],
        p05: vec![vec![[0.0; 4]; nl]; ns],
        p95: vec![vec![[0.0; 4]; nl]; ns],
    };
    for s in 0..ns {
        for l in 0..nl {
            for d in 0..4 {
                let x: Vec<f64> = curves.iter().map(|c| c[s][l][d]).collect();
                let q = rockfrag_sampling::quantiles_5_50_95(&x);
                b.mean[s][l][d] = x.iter().sum::<f64>() / x.len() as f64;
                b.p05[s][l][d] = q[0];
                b.p95[s][l][d] = q[2];
            }
        }
    }
    b
}

/// A lognormal (median, beta) fitted to a curve `p` at `levels` by least squares on
/// the probabilities (Gauss-Newton from the probit regression of the points within
/// 0.01-0.99), and the largest |fit - curve|. A curve that stays below 0.01 everywhere
/// gets the median 10 times the top level and beta 0.6 (its error says how close).
pub fn fit_lognormal(levels: &[f64], p: &[f64]) -> (f64, f64, f64) {
    use statrs::distribution::{Continuous, ContinuousCDF, Normal};
    let n = Normal::standard();
    let x: Vec<f64> = levels.iter().map(|l| l.ln()).collect();
    let pts: Vec<(f64, f64)> =
        x.iter().zip(p).filter(|(_, p)| **p > 0.01 && **p < 0.99).map(|(x, p)| (*x, n.inverse_cdf(*p))).collect();
    let (mut mu, mut beta) = if pts.len() >= 2 {
        let k = pts.len() as f64;
        let (mx, mz) = (pts.iter().map(|q| q.0).sum::<f64>() / k, pts.iter().map(|q| q.1).sum::<f64>() / k);
        let sxz: f64 = pts.iter().map(|q| (q.0 - mx) * (q.1 - mz)).sum();
        let sxx: f64 = pts.iter().map(|q| (q.0 - mx).powi(2)).sum();
        let slope = (sxz / sxx).max(1e-3);
        (mx - mz / slope, 1.0 / slope)
    } else if p.iter().all(|v| *v <= 0.01) {
        (x[x.len() - 1] + 10f64.ln(), 0.6)
    } else {
        let i = p.iter().position(|v| *v >= 0.5).unwrap_or(p.len() - 1);
        (x[i], 0.3)
    };
    let err = |mu: f64, beta: f64| x.iter().zip(p).map(|(x, p)| (n.cdf((x - mu) / beta) - p).abs()).fold(0.0, f64::max);
    // Gauss-Newton on sum (Phi((x - mu)/beta) - p)^2, halving steps that do not improve.
    let sse = |mu: f64, beta: f64| x.iter().zip(p).map(|(x, p)| (n.cdf((x - mu) / beta) - p).powi(2)).sum::<f64>();
    for _ in 0..50 {
        let (mut a11, mut a12, mut a22, mut g1, mut g2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (xi, pi) in x.iter().zip(p) {
            let z = (xi - mu) / beta;
            let r = n.cdf(z) - pi;
            let (jm, jb) = (-n.pdf(z) / beta, -n.pdf(z) * z / beta);
            a11 += jm * jm;
            a12 += jm * jb;
            a22 += jb * jb;
            g1 += jm * r;
            g2 += jb * r;
        }
        let det = a11 * a22 - a12 * a12;
        if det.abs() < 1e-300 {
            break;
        }
        let (dm, db) = (-(a22 * g1 - a12 * g2) / det, -(a11 * g2 - a12 * g1) / det);
        let s0 = sse(mu, beta);
        let mut t = 1.0;
        while t > 1e-4 && !(beta + t * db > 0.02 && sse(mu + t * dm, beta + t * db) < s0) {
            t *= 0.5;
        }
        if t <= 1e-4 {
            break;
        }
        mu += t * dm;
        beta += t * db;
        if (t * dm).abs() < 1e-10 && (t * db).abs() < 1e-10 {
            break;
        }
    }
    (mu.exp(), beta, err(mu, beta))
}

/// The decision of `models` on the sample-mean curves of `cases` (module docs).
pub fn decide(
    models: &ModelSet,
    caps: &Capacities,
    cases: &[SampleCase],
    alphas: &[f64],
    hazard: &HazardCurve,
    tolerance: f64,
) -> Result<DesignDecision> {
    let levels = decision_levels();
    let rule = DecisionRule { tolerance, ..DecisionRule::within((levels[0], levels[levels.len() - 1])) };
    let mean_curve = |c: &SampleCase, pgvs: &[f64]| -> rockfrag_fragility::Result<Vec<CurvePoint>> {
        let mut acc: Option<Vec<CurvePoint>> = None;
        for s in cases {
            let pts = rockfrag_fragility::fragility_curves(
                models,
                caps,
                &at_alpha(s, c.alpha_rad),
                pgvs,
                Method::ClosedForm,
            )?;
            acc = Some(match acc {
                None => pts,
                Some(mut a) => {
                    for (x, y) in a.iter_mut().zip(&pts) {
                        add(x, y);
                    }
                    a
                }
            });
        }
        let k = cases.len() as f64;
        Ok(acc.unwrap_or_default().into_iter().map(|p| scale(p, 1.0 / k)).collect())
    };
    Ok(rockfrag_fragility::decide(&mean_curve, &cases[0], alphas, &levels, hazard, &rule)?)
}

fn add(x: &mut CurvePoint, y: &CurvePoint) {
    x.p_uplift += y.p_uplift;
    x.p_overturn_given_uplift += y.p_overturn_given_uplift;
    x.p_cd_fc += y.p_cd_fc;
    x.p_cd_r += y.p_cd_r;
    x.p_id_r += y.p_id_r;
    x.p_column += y.p_column;
    x.p_impact += y.p_impact;
    x.p_overturn += y.p_overturn;
    for k in 0..4 {
        x.asbuilt[k] += y.asbuilt[k];
    }
}

fn scale(p: CurvePoint, f: f64) -> CurvePoint {
    CurvePoint {
        pgv_m_s: p.pgv_m_s,
        p_uplift: p.p_uplift * f,
        p_overturn_given_uplift: p.p_overturn_given_uplift * f,
        p_cd_fc: p.p_cd_fc * f,
        p_cd_r: p.p_cd_r * f,
        p_id_r: p.p_id_r * f,
        p_column: p.p_column * f,
        p_impact: p.p_impact * f,
        p_overturn: p.p_overturn * f,
        asbuilt: p.asbuilt.map(|a| a * f),
    }
}
