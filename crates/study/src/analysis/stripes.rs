//! The report's section of a multiple-stripe study: per-stripe counts of the response
//! classes and of the cases out of the scale-factor caps, and the maximum-likelihood
//! fragility functions of uplift and overturning fitted across the stripes (Baker 2015:
//! binomial likelihood of the counts at each level, probit on ln IM; `rockfrag_learn::
//! fit_fragility`, the MLE code of the fragility issue).

use crate::Result;
use crate::config::Stripes;
use crate::table::{CaseStatus, Table};
use rockfrag_dynamics::ResponseClass;
use rockfrag_learn::{Link, fit_fragility};
use serde::Serialize;

/// Damage states of one analysed case at the median capacities of
/// `rockfrag_fragility::Capacities::default()` (Table 2 of the study): rocking column
/// damage (drift >= DS1, or overturned), rocking impact damage (theta/alpha >= 0.25, or
/// overturned), as-built DS1-DS4.
fn damage(
    class: Option<ResponseClass>,
    drift: f64,
    theta: f64,
    asbuilt: f64,
    caps: &rockfrag_fragility::Capacities,
) -> [bool; 6] {
    let over = class == Some(ResponseClass::Overturned);
    let mut d = [false; 6];
    d[0] = over || drift >= caps.column[0].median;
    d[1] = over || (class == Some(ResponseClass::Rocking) && theta >= caps.impact.median);
    for k in 0..4 {
        d[2 + k] = asbuilt >= caps.column[k].median;
    }
    d
}

/// Counts per stripe and the fragilities fitted across the stripes.
pub fn stripe_results(st: &Stripes, t: &Table) -> Result<StripeResults> {
    let stripe = t.f("stripe")?;
    let status = t.status()?;
    let class = t.class("class")?;
    let (drift, theta, asb) = (t.f("drift_ratio")?, t.f("theta_ratio")?, t.f("asbuilt_drift_ratio")?);
    let caps = rockfrag_fragility::Capacities::default();
    const DS: [&str; 6] = [
        "rocking column damage",
        "rocking impact damage",
        "as-built DS1",
        "as-built DS2",
        "as-built DS3",
        "as-built DS4",
    ];
    let nl = st.levels.len();
    // (analysed, out of range, failed, full contact, rocking, overturned) per stripe.
    let mut c = vec![[0usize; 6]; nl];
    let mut dcount = vec![[0usize; 6]; nl];
    // The MLE data across stripes: each analysed case is a Bernoulli trial at its
    // stripe's level, for uplift, overturning and each damage state.
    let mut im = Vec::new();
    let mut ys: Vec<Vec<f64>> = vec![Vec::new(); 2 + DS.len()];
    for i in 0..stripe.len() {
        let Some(k) = (stripe[i].is_finite()).then_some(stripe[i] as usize).filter(|k| *k < nl) else { continue };
        if status[i] == CaseStatus::Ok {
            c[k][0] += 1;
            match class[i] {
                Some(ResponseClass::FullContact) => c[k][3] += 1,
                Some(ResponseClass::Rocking) => c[k][4] += 1,
                Some(ResponseClass::Overturned) => c[k][5] += 1,
                None => {}
            }
            im.push(st.levels[k]);
            ys[0].push(if class[i] == Some(ResponseClass::FullContact) { 0.0 } else { 1.0 });
            ys[1].push(if class[i] == Some(ResponseClass::Overturned) { 1.0 } else { 0.0 });
            for (j, hit) in damage(class[i], drift[i], theta[i], asb[i], &caps).iter().enumerate() {
                dcount[k][j] += usize::from(*hit);
                ys[2 + j].push(if *hit { 1.0 } else { 0.0 });
            }
        } else if status[i] == CaseStatus::OutOfRange {
            c[k][1] += 1;
        } else {
            c[k][2] += 1;
        }
    }
    let fits = ["uplift", "overturning"]
        .iter()
        .chain(DS.iter())
        .zip(&ys)
        .map(|(name, y)| StripeFit {
            name: name.to_string(),
            fit: fit_fragility(&im, y, &[], Link::Probit)
                .map(|f| StripeFitValues {
                    median: (f.median, f.se_median),
                    beta: (f.beta, f.se_beta),
                    cases: f.n,
                    events: f.failures,
                })
                .map_err(|e| e.to_string()),
            cases: im.len(),
            events: y.iter().filter(|v| **v > 0.5).count(),
        })
        .collect();
    let observed = c
        .iter()
        .map(|row| {
            let n = row[0].max(1) as f64;
            ((row[4] + row[5]) as f64 / n, row[5] as f64 / n)
        })
        .collect();
    Ok(StripeResults {
        observed,
        out_of_range: c.iter().map(|r| r[1]).sum(),
        im: st.im.as_str().to_string(),
        unit: st.im.unit().to_string(),
        scale_caps: (st.scale_min, st.scale_max),
        levels: st.levels.clone(),
        counts: c,
        damage_states: DS.to_vec(),
        damage_counts: dcount,
        fits,
    })
}

/// A fragility fitted across the stripes.
#[derive(Debug, Clone, Serialize)]
pub struct StripeFitValues {
    /// Median IM and its standard error.
    #[serde(serialize_with = "super::named::estimate")]
    pub median: (f64, f64),
    /// Dispersion and its standard error.
    #[serde(serialize_with = "super::named::estimate")]
    pub beta: (f64, f64),
    /// Cases and events of the fit.
    pub cases: usize,
    /// Events.
    pub events: usize,
}

/// One fragility across the stripes, or why it was not fitted.
#[derive(Debug, Clone, Serialize)]
pub struct StripeFit {
    /// `uplift`, `overturning` or a damage state.
    pub name: String,
    /// The fit.
    pub fit: std::result::Result<StripeFitValues, String>,
    /// Analysed cases.
    pub cases: usize,
    /// Events among them.
    pub events: usize,
}

/// The multiple-stripe section.
#[derive(Debug, Clone, Serialize)]
pub struct StripeResults {
    /// IM of the stripes and its unit.
    pub im: String,
    /// Unit of the IM.
    pub unit: String,
    /// Scale caps.
    #[serde(serialize_with = "super::named::caps")]
    pub scale_caps: (f64, f64),
    /// Levels.
    pub levels: Vec<f64>,
    /// (analysed, out of range, failed, full contact, rocking, overturned) per stripe.
    #[serde(serialize_with = "super::named::stripe_counts")]
    pub counts: Vec<[usize; 6]>,
    /// Observed P(U) and P(O) per stripe (of the analysed cases).
    #[serde(serialize_with = "super::named::observed_shares")]
    pub observed: Vec<(f64, f64)>,
    /// Cases out of the caps in all.
    pub out_of_range: usize,
    /// Damage-state names.
    pub damage_states: Vec<&'static str>,
    /// Damage-state counts per stripe at the median capacities.
    pub damage_counts: Vec<[usize; 6]>,
    /// Fragilities across the stripes.
    pub fits: Vec<StripeFit>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counts and damage states of a hand-made three-stripe table, counted by hand:
    /// stripe 0 holds a full-contact, a damaging rocking and an out-of-range case,
    /// stripe 1 an overturned and a failed case, stripe 2 a rocking case whose as-built
    /// column passes DS4 (medians 0.7 / 1.5 / 2.5 / 5 % drift, theta/alpha 0.25).
    #[test]
    fn stripe_counts_and_damage_states_by_hand() {
        let text = "stripe,status,class,drift_ratio,theta_ratio,asbuilt_drift_ratio\n\
                    0,ok,full_contact,0.001,0,0.001\n\
                    0,ok,rocking,0.02,0.3,0.016\n\
                    0,out_of_range: scale 9,,,,\n\
                    1,ok,overturned,0.2,1.0,0.0\n\
                    1,failed: x,,,,\n\
                    2,ok,rocking,0.003,0.1,0.06\n";
        let t = Table::from_reader(text.as_bytes(), "t").unwrap();
        let st = Stripes::parse("pgv:0.1:1.0:3").unwrap();
        let r = stripe_results(&st, &t).unwrap();
        assert_eq!(r.counts, vec![[2, 1, 0, 1, 1, 0], [1, 0, 1, 0, 0, 1], [1, 0, 0, 0, 1, 0]]);
        assert_eq!(r.out_of_range, 1);
        assert_eq!(r.damage_counts, vec![[1, 1, 1, 1, 0, 0], [1, 1, 0, 0, 0, 0], [0, 0, 1, 1, 1, 1]]);
        assert_eq!(r.observed, vec![(0.5, 0.0), (1.0, 1.0), (1.0, 0.0)]);
        // Levels evenly spaced in ln PGV from 0.1 to 1 m/s.
        for (a, b) in r.levels.iter().zip([0.1, 0.1f64.sqrt(), 1.0]) {
            assert!((a - b).abs() < 1e-12, "{a} {b}");
        }
        // Four analysed cases at three levels: every fit is attempted and named.
        assert_eq!(r.fits.len(), 8);
        assert!(r.fits.iter().all(|f| f.cases == 4));
        assert_eq!(r.fits[1].events, 1);
    }
}
