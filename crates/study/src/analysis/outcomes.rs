//! Fragility straight from the outcomes (Fig. 22): each damage state's outcomes (demand
//! above a capacity drawn for the case from the state's lognormal capacity; overturning
//! fails every rocking state) fitted by a probit GLM in ln PGV with the bridge
//! parameters as covariates (Shinozuka et al. 2000; Baker 2015), evaluated at the
//! Fig. 21 bridge, against the PSDM route, with a likelihood-ratio statistic.

use super::curves::{Curves, band_of};
use super::learning::Learned;
use crate::Result;
use crate::table::{CaseStatus, Table};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rockfrag_dynamics::ResponseClass;
use rockfrag_fragility::{Capacities, CurvePoint, Method, SampleCase, fragility_curves};
use rockfrag_learn::{Link, fit_fragility};
use serde::Serialize;

type Col = fn(&CurvePoint) -> f64;

/// The outcome fit of one damage state.
#[derive(Debug, Clone, Serialize)]
pub struct OutcomeFit {
    /// Median PGV at the Fig. 21 bridge and its standard error, m/s.
    #[serde(serialize_with = "super::named::estimate")]
    pub median_m_s: (f64, f64),
    /// Dispersion and its standard error.
    #[serde(serialize_with = "super::named::estimate")]
    pub beta: (f64, f64),
    /// Log-likelihood of the fit.
    pub log_likelihood: f64,
    /// The likelihood-ratio statistic 2 (l_MLE - l_PSDM).
    pub lr_statistic: f64,
    /// (PGV, P, 5 %, 95 %) of the fitted curve with its 90 % Wald band.
    pub curve: Vec<(f64, f64, f64, f64)>,
    /// The probit itself (coefficients: intercept, ln PGV, then [`covariates`] in order).
    pub model: rockfrag_learn::FragilityFit,
}

/// One damage state.
#[derive(Debug, Clone, Serialize)]
pub struct OutcomeState {
    /// Name (`as-built DS1`, `rocking overturning P_O`, ...).
    pub name: String,
    /// Failures among the cases.
    pub failures: usize,
    /// Cases.
    pub cases: usize,
    /// The fit, or why it failed.
    pub fit: std::result::Result<OutcomeFit, String>,
    /// Log-likelihood of the outcomes under the PSDM probabilities.
    pub log_likelihood_psdm: f64,
    /// (PGV, P) of the PSDM route at the Fig. 21 bridge.
    pub psdm: Vec<(f64, f64)>,
    /// (PGV, 5 %, 95 %) bootstrap band of the PSDM route.
    pub psdm_band: Vec<(f64, f64, f64)>,
    /// (PGV, share failed) in 12 log-spaced PGV bins of at least 3 cases.
    pub bins: Vec<(f64, f64)>,
}

/// The outcome-fragility section.
#[derive(Debug, Clone, Serialize)]
pub struct OutcomeFragility {
    /// Covariates of the probit.
    pub covariates: Vec<&'static str>,
    /// Every damage state.
    pub states: Vec<OutcomeState>,
}

/// The probit's covariates of a bridge: ln tan(alpha), ln w_n, ln H_e, ln zeta.
pub fn covariates(c: &SampleCase) -> [f64; 4] {
    [c.alpha_rad.tan().ln(), c.omega_n_rad_s.ln(), c.he_m().ln(), c.zeta.ln()]
}

/// Fits every damage state's outcomes; `seed` draws the capacities.
pub fn outcome_fragility(
    t: &Table,
    learned: &Learned,
    caps: &Capacities,
    curves: &Curves,
    seed: u64,
) -> Result<OutcomeFragility> {
    let pgvs = &curves.pgvs;
    let class = t.class("class")?;
    let status = t.status()?;
    let (pgv, drift, theta, asb) =
        (t.f("pgv_m_s")?, t.f("drift_ratio")?, t.f("theta_ratio")?, t.f("asbuilt_drift_ratio")?);
    let (alpha, wn, he, zeta, fr) =
        (t.f("alpha_rad")?, t.f("omega_n_rad_s")?, t.f("he_m")?, t.f("zeta")?, t.f("fr_rad_s")?);
    let (wp, wv, cav2) = (t.f("omega_p_rad_s")?, t.f("omega_v_rad_s")?, t.f("cav2_m_s")?);
    let ok: Vec<usize> = (0..pgv.len()).filter(|&i| status[i] == CaseStatus::Ok && pgv[i] > 0.0).collect();
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed);
    // One capacity draw per case and state (z-scores), in a fixed order.
    let z: Vec<[f64; 6]> = (0..pgv.len()).map(|_| std::array::from_fn(|_| StandardNormal.sample(&mut rng))).collect();
    let cap = |m: f64, b: f64, zz: f64| m * (b * zz).exp();
    let ds = [caps.column[0], caps.column[1], caps.column[2], caps.column[3]];
    let (asb, z, drift, theta) = (&asb, &z, &drift, &theta);
    let ov = move |i: usize| class[i] == Some(ResponseClass::Overturned);
    type Outcome<'a> = Box<dyn Fn(usize) -> f64 + 'a>;
    let states: Vec<(&str, Outcome, Col)> = vec![
        ("as-built DS1", Box::new(move |i| (asb[i] > cap(ds[0].median, ds[0].beta, z[i][0])) as u8 as f64), |p| {
            p.asbuilt[0]
        }),
        ("as-built DS2", Box::new(move |i| (asb[i] > cap(ds[1].median, ds[1].beta, z[i][1])) as u8 as f64), |p| {
            p.asbuilt[1]
        }),
        ("as-built DS3", Box::new(move |i| (asb[i] > cap(ds[2].median, ds[2].beta, z[i][2])) as u8 as f64), |p| {
            p.asbuilt[2]
        }),
        ("as-built DS4", Box::new(move |i| (asb[i] > cap(ds[3].median, ds[3].beta, z[i][3])) as u8 as f64), |p| {
            p.asbuilt[3]
        }),
        ("rocking overturning P_O", Box::new(move |i| ov(i) as u8 as f64), |p| p.p_overturn),
        (
            "rocking impact damage P_I",
            Box::new(move |i| {
                (ov(i)
                    || (class[i] == Some(ResponseClass::Rocking)
                        && theta[i] > cap(caps.impact.median, caps.impact.beta, z[i][4]))) as u8 as f64
            }),
            |p| p.p_impact,
        ),
        (
            "rocking column damage P_C (DS1)",
            Box::new(move |i| (ov(i) || drift[i] > cap(ds[0].median, ds[0].beta, z[i][5])) as u8 as f64),
            |p| p.p_column,
        ),
    ];
    let covariates = vec!["ln tan(alpha)", "ln omega_n", "ln H_e", "ln zeta_n"];
    let covs: Vec<Vec<f64>> = vec![
        ok.iter().map(|&i| alpha[i].tan().ln()).collect(),
        ok.iter().map(|&i| wn[i].ln()).collect(),
        ok.iter().map(|&i| he[i].ln()).collect(),
        ok.iter().map(|&i| zeta[i].ln()).collect(),
    ];
    let base = SampleCase::default();
    let zs = self::covariates(&base);
    let psdm = fragility_curves(&learned.paper_form, caps, &base, pgvs, Method::ClosedForm)?;
    let psdm_reps = curves.replicates(&base)?;
    // PSDM probabilities of every case at its own parameters and PGV (no footing).
    let case_pts: Vec<CurvePoint> = ok
        .iter()
        .map(|&i| {
            let sc = SampleCase {
                alpha_rad: alpha[i],
                fr_rad_s: fr[i],
                omega_n_rad_s: wn[i],
                zeta: zeta[i],
                omega_p_rad_s: wp[i],
                omega_v_rad_s: wv[i],
                cav2_m_s: if cav2[i] > 0.0 { cav2[i] } else { 1e-6 },
                footing: None,
            };
            fragility_curves(&learned.paper_form, caps, &sc, &[pgv[i]], Method::ClosedForm).map(|v| v[0])
        })
        .collect::<std::result::Result<_, _>>()?;
    let mut out = Vec::new();
    for (name, outcome, col) in &states {
        let y: Vec<f64> = ok.iter().map(|&i| outcome(i)).collect();
        let im: Vec<f64> = ok.iter().map(|&i| pgv[i]).collect();
        let fails = y.iter().filter(|v| **v == 1.0).count();
        let fit = fit_fragility(&im, &y, &covs, Link::Probit);
        let l_psdm: f64 = y
            .iter()
            .zip(&case_pts)
            .map(|(yy, p)| {
                let q = col(p).clamp(1e-12, 1.0 - 1e-12);
                if *yy == 1.0 { q.ln() } else { (1.0 - q).ln() }
            })
            .sum();
        let fit = match fit {
            Ok(f) => {
                let (m, b, sm, sb) = f.median_beta_at(&zs);
                // 90 % Wald band of the probit: Phi(eta +- 1.645 sqrt(x' Sigma x)).
                let p = f.coefficients.len();
                let nd = statrs::distribution::Normal::standard();
                use statrs::distribution::ContinuousCDF;
                let curve = pgvs
                    .iter()
                    .map(|&v| {
                        let mut xv = vec![1.0, v.ln()];
                        xv.extend_from_slice(&zs);
                        let eta: f64 = xv.iter().zip(&f.coefficients).map(|(a, b)| a * b).sum();
                        let var: f64 =
                            (0..p).map(|i| (0..p).map(|j| xv[i] * f.covariance[i * p + j] * xv[j]).sum::<f64>()).sum();
                        let h = 1.645 * var.max(0.0).sqrt();
                        (v, f.probability(v, &zs), nd.cdf(eta - h), nd.cdf(eta + h))
                    })
                    .collect();
                Ok(OutcomeFit {
                    median_m_s: (m, sm),
                    beta: (b, sb),
                    log_likelihood: f.log_likelihood,
                    lr_statistic: 2.0 * (f.log_likelihood - l_psdm),
                    curve,
                    model: f.clone(),
                })
            }
            Err(e) => Err(e.to_string()),
        };
        // Empirical share of failures in 12 log-spaced PGV bins (all bridges).
        let (lo, hi) = (pgvs[0].ln(), pgvs[pgvs.len() - 1].ln());
        let nb = 12;
        let mut bins = Vec::new();
        for bi in 0..nb {
            let (a, b) = (lo + (hi - lo) * bi as f64 / nb as f64, lo + (hi - lo) * (bi + 1) as f64 / nb as f64);
            let inb: Vec<usize> = (0..im.len()).filter(|&j| im[j].ln() >= a && im[j].ln() < b).collect();
            if inb.len() >= 3 {
                let share = inb.iter().filter(|&&j| y[j] == 1.0).count() as f64 / inb.len() as f64;
                bins.push((((a + b) / 2.0).exp(), share));
            }
        }
        out.push(OutcomeState {
            name: name.to_string(),
            failures: fails,
            cases: y.len(),
            fit,
            log_likelihood_psdm: l_psdm,
            psdm: psdm.iter().map(|p| (p.pgv_m_s, col(p))).collect(),
            psdm_band: band_of(&psdm_reps, *col),
            bins,
        });
    }
    Ok(OutcomeFragility { covariates, states: out })
}
