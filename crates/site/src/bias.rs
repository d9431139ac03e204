//! How much scaling moves the answer (Luco and Bazzurro 2007's question): at three
//! stripes, the site scenario's own motions scaled to the level against simulated
//! motions of the same model and rupture whose unscaled PGV lies within 10 % of it.
//!
//! - **Scaled**: the site scenario's simulated motions (its R_rup, the site's V_s30),
//!   round(n p_0) pulse-like and the rest not (p_0 the site's Shahi-Baker probability),
//!   each multiplied by level / its PGV, whatever the factor.
//! - **Unscaled**: the pool's simulated motions with |PGV / level - 1| <= 0.1 (from the
//!   stripe batches, nearer the fault for the higher levels), round(n p) pulse-like with
//!   p the stripe's pulse probability given PGV, the closest in PGV first, analysed as
//!   they are.
//! - The ratio of the mean P_O (rocking, at the sweep's alpha closest to pi/12 and at
//!   the one where the two groups together overturn closest to half the time, where a
//!   ratio is best resolved) and of the mean as-built DS4
//!   probability, scaled over unscaled, with a 5-95 % percentile interval from 1000
//!   bootstrap replicates resampling each group independently (one seeded stream per
//!   replicate). No ratio where the unscaled mean is below 0.02 ([`MIN_MEAN`]).
//! - The three stripes: the highest of those with at least 10 unscaled motions and the
//!   qualifying stripes two and four below it (where the factors are largest and
//!   overturning and collapse happen at all).

use crate::pool::{Origin, PoolMotion};
use serde::Serialize;

/// Unscaled motions a bias stripe needs at least.
pub const MIN_UNSCALED: usize = 10;

/// The smallest unscaled mean probability a ratio is given for: below it, the events
/// are too rare in groups of 40 for a ratio to mean anything.
pub const MIN_MEAN: f64 = 0.02;

/// Half-width of the unscaled band, relative.
pub const BAND: f64 = 0.1;

/// One bias group at one stripe: pool indices and factors.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BiasGroups {
    /// Stripe index.
    pub level: usize,
    /// Its PGV, m/s.
    pub level_m_s: f64,
    /// The scaled group: (pool index, factor).
    pub scaled: Vec<(usize, f64)>,
    /// The unscaled group: (pool index, 1).
    pub unscaled: Vec<(usize, f64)>,
}

fn take_mix(mut cand: Vec<usize>, pool: &[PoolMotion], n: usize, p: f64) -> Vec<usize> {
    let np = ((n.min(cand.len()) as f64) * p).round() as usize;
    let (pl, nl): (Vec<usize>, Vec<usize>) = cand.drain(..).partition(|&i| pool[i].pulse_like);
    let kp = np.min(pl.len());
    let kn = (n - kp).min(nl.len());
    let mut out: Vec<usize> = pl[..kp].to_vec();
    out.extend_from_slice(&nl[..kn]);
    out
}

/// The groups at the bias stripes (module docs); `p0` the site's pulse probability,
/// `p_level` each stripe's given PGV.
pub fn bias_groups(pool: &[PoolMotion], levels_m_s: &[f64], p0: f64, p_level: &[f64], n: usize) -> Vec<BiasGroups> {
    let site: Vec<usize> = (0..pool.len()).filter(|&i| pool[i].origin == Origin::Site).collect();
    let scaled_idx = take_mix(site, pool, n, p0);
    let mut ok = Vec::new();
    for (l, &x) in levels_m_s.iter().enumerate() {
        let mut near: Vec<usize> = (0..pool.len())
            .filter(|&i| pool[i].origin != Origin::Recorded && (pool[i].ims.pgv_m_s / x - 1.0).abs() <= BAND)
            .collect();
        near.sort_by(|&a, &b| (pool[a].ims.pgv_m_s / x - 1.0).abs().total_cmp(&(pool[b].ims.pgv_m_s / x - 1.0).abs()));
        let un = take_mix(near, pool, n, p_level[l]);
        if un.len() >= MIN_UNSCALED {
            ok.push(BiasGroups {
                level: l,
                level_m_s: x,
                scaled: scaled_idx.iter().map(|&i| (i, x / pool[i].ims.pgv_m_s)).collect(),
                unscaled: un.iter().map(|&i| (i, 1.0)).collect(),
            });
        }
    }
    // The highest qualifying stripe and the ones two and four below it: where the
    // factors are largest and the events happen.
    let k = ok.len();
    [k.checked_sub(5), k.checked_sub(3), k.checked_sub(1)].into_iter().flatten().map(|i| ok[i].clone()).collect()
}

/// A ratio of means with its bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ratio {
    /// Mean of the scaled group.
    pub scaled: f64,
    /// Mean of the unscaled group.
    pub unscaled: f64,
    /// scaled / unscaled (None when the unscaled mean is below [`MIN_MEAN`]).
    pub ratio: Option<f64>,
    /// 5 % and 95 % bootstrap percentiles of the ratio (None when more than 5 % of the
    /// replicates have no ratio).
    pub band: Option<(f64, f64)>,
}

/// The ratio of the means of `a` over `b`, with `reps` bootstrap replicates (module
/// docs).
pub fn ratio(a: &[f64], b: &[f64], reps: usize, seed: u64) -> Ratio {
    let mean = |v: &[f64]| if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 };
    let (ma, mb) = (mean(a), mean(b));
    let r = (mb >= MIN_MEAN).then(|| ma / mb);
    let mut rs = Vec::with_capacity(reps);
    let draw = |v: &[f64], k: u64, seed: u64| -> f64 {
        let idx = rockfrag_learn::bootstrap::resample(v.len(), k, seed);
        idx.iter().map(|&i| v[i]).sum::<f64>() / v.len().max(1) as f64
    };
    for k in 0..reps as u64 {
        // One stream per replicate and group (`learn::bootstrap::resample`).
        let (x, y) = (draw(a, k, seed), draw(b, k, seed ^ 0x5bd1_e995));
        if y >= MIN_MEAN {
            rs.push(x / y);
        }
    }
    let band = if r.is_some() && reps > 0 && rs.len() as f64 >= 0.95 * reps as f64 {
        rs.sort_by(f64::total_cmp);
        let q = |p: f64| rockfrag_learn::bootstrap::quantile_sorted(&rs, p);
        Some((q(0.05), q(0.95)))
    } else {
        None
    };
    Ratio { scaled: ma, unscaled: mb, ratio: r, band }
}

/// One row of the scaling-bias table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BiasRow {
    /// Stripe index.
    pub level: usize,
    /// Its PGV, m/s.
    pub level_m_s: f64,
    /// Slenderness of the P_O ratio, rad.
    pub alpha_rad: f64,
    /// Motions in the scaled and unscaled groups.
    pub counts: [usize; 2],
    /// Smallest and largest factor of the scaled group.
    pub scale_range: [f64; 2],
    /// P_O, scaled over unscaled, at `alpha_rad`.
    pub p_o: Ratio,
    /// The sweep's alpha at which the two groups together overturn closest to half the
    /// time (the most informative one at this stripe), rad.
    pub alpha_mid_rad: f64,
    /// P_O, scaled over unscaled, at `alpha_mid_rad`.
    pub p_o_mid: Ratio,
    /// As-built DS4, scaled over unscaled.
    pub asbuilt_ds4: Ratio,
}
