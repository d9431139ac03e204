//! A site's stripes: the pool built until every stripe can be filled within the scale
//! caps, the targets, and the selection of each stripe (module `pool` for the pool,
//! `target` for the targets).
//!
//! Each stripe takes `n` records: round(n p) pulse-like ones, p the stripe's pulse
//! probability given PGV, and the rest non-pulse, each part selected from its kind of
//! candidate by the greedy of Jayaram, Lin and Baker (2011) to the whole conditional
//! spectrum (`select_to_spectrum_at_scales`), every record scaled so that its PGV is
//! the stripe's level and kept only if that factor is within the caps. A record may
//! serve several stripes (at different factors), never twice in one. The match is
//! reported per period: the mean and standard deviation of the selected ln Sa against
//! the target's, and the Kolmogorov-Smirnov distance of the selected ln Sa from the
//! target normal with its p-value (Stephens' approximation, `select::ks_p_value`).

use crate::error::{Result, invalid, motions};
use crate::hazard::SiteHazard;
use crate::pool::{self, Origin, PoolMotion, PoolOptions, Recorded};
use crate::target::{self, LnNormal, OnPgv, ScenarioSpread, StripeTarget};
use rockfrag_motions::select::{SelectOptions, ks_distance, ks_p_value, select_to_spectrum_at_scales};
use rockfrag_motions::synth::{Scenario, motion_seed, near_fault};
use rockfrag_motions::{ImOptions, STANDARD_GRAVITY_M_S2, cav_above_threshold};
use serde::Serialize;

/// How a site's stripes are made.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StripeOptions {
    /// Records per stripe.
    pub n: usize,
    /// Smallest scale factor.
    pub scale_min: f64,
    /// Largest scale factor.
    pub scale_max: f64,
    /// The pool.
    pub pool: PoolOptions,
    /// Seed of the selections (one stream per stripe).
    pub seed: u64,
}

impl Default for StripeOptions {
    fn default() -> Self {
        StripeOptions { n: 40, scale_min: 0.5, scale_max: 2.0, pool: PoolOptions::default(), seed: 1 }
    }
}

impl StripeOptions {
    /// Refuses N = 0 and caps that are not a range of positive factors.
    pub fn validate(&self) -> Result<()> {
        if self.n == 0 {
            invalid!("--per-stripe 0: a stripe needs at least one record");
        }
        if !(self.scale_min.is_finite() && self.scale_min > 0.0 && self.scale_max.is_finite())
            || self.scale_max < self.scale_min
        {
            invalid!("scale caps [{}, {}]: need 0 < min <= max", self.scale_min, self.scale_max);
        }
        if self.pool.per_stripe == 0 || self.pool.site_motions < 10 {
            invalid!(
                "the simulated pool: {} motions per stripe batch and {} at the site; need at least 1 and 10",
                self.pool.per_stripe,
                self.pool.site_motions
            );
        }
        Ok(())
    }
}

/// The smallest KS p-value over the periods below which a stripe's selection gets
/// another batch of simulated candidates (while batches remain).
pub const MATCH_P: f64 = 0.05;

/// How one stripe's selection matches its target.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StripeMatch {
    /// Mean of the selected ln Sa per period.
    pub mean_ln_sa: Vec<f64>,
    /// Standard deviation of the selected ln Sa per period.
    pub sd_ln_sa: Vec<f64>,
    /// KS distance of the selected ln Sa from the target normal, per period.
    pub ks_distance: Vec<f64>,
    /// Its p-value.
    pub ks_p_value: Vec<f64>,
    /// Share of pulse-like records.
    pub pulse_share: f64,
    /// Smallest, median and largest scale factor.
    pub scale_factors: [f64; 3],
    /// Records from the recorded set, the site scenario and the stripe batches.
    pub by_origin: [usize; 3],
    /// KS distance and p-value of the selected CAV_2 from its conditional target.
    pub cav2_ks: Option<(f64, f64)>,
    /// The same for omega_v.
    pub omega_v_ks: Option<(f64, f64)>,
    /// Median pulse period of the selected pulse-like records with a known one, s.
    pub pulse_period_median_s: Option<f64>,
}

impl StripeMatch {
    /// The smallest KS p-value of ln Sa over the periods.
    pub fn worst_ks_p(&self) -> f64 {
        self.ks_p_value.iter().copied().fold(1.0, f64::min)
    }
}

/// One stripe's records.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StripeSelection {
    /// Stripe index.
    pub level: usize,
    /// Its PGV, m/s.
    pub level_m_s: f64,
    /// (pool index, scale factor) of each record.
    pub picks: Vec<(usize, f64)>,
    /// Pulse-like records wanted.
    pub pulse_wanted: usize,
    /// Pulse-like and non-pulse candidates within the caps.
    pub candidates: [usize; 2],
    /// What limited the selection (empty: nothing).
    pub binding: Vec<String>,
    /// The match.
    pub matched: StripeMatch,
}

/// A site's stripes, ready to analyse.
#[derive(Debug, Clone)]
pub struct SiteStripes {
    /// The target periods, s.
    pub periods_s: Vec<f64>,
    /// What the site scenario says.
    pub spread: ScenarioSpread,
    /// The site scenario's R_rup, km.
    pub site_scenario_km: f64,
    /// The pool.
    pub pool: Vec<PoolMotion>,
    /// The targets per stripe.
    pub targets: Vec<StripeTarget>,
    /// The selections per stripe.
    pub selections: Vec<StripeSelection>,
    /// Simulation batches per stripe.
    pub batches: Vec<usize>,
}

/// The site scenario's spread (`target::ScenarioSpread`) from its motions.
pub fn scenario_spread(h: &SiteHazard, site: &[PoolMotion], r_sim_km: f64) -> Result<ScenarioSpread> {
    let shift = (h.pgv_median_m_s / h.pgv_at(r_sim_km)?.median).ln();
    let ln_pgv = |pulse: bool| -> Vec<f64> {
        site.iter().filter(|m| m.pulse_like == pulse).map(|m| m.ims.pgv_m_s.ln() + shift).collect()
    };
    let (Some(p), Some(n)) = (LnNormal::of(&ln_pgv(true)), LnNormal::of(&ln_pgv(false))) else {
        invalid!("the site scenario has fewer than 3 pulse-like or non-pulse motions; simulate more");
    };
    let geo = Scenario { rrup_km: h.distances.rrup_km, ..pool::scenario_at(h, r_sim_km, true)? };
    let x: Vec<f64> = site.iter().map(|m| m.ims.pgv_m_s.ln()).collect();
    let fit = |f: &dyn Fn(&PoolMotion) -> f64| -> Option<OnPgv> {
        let (xs, ys): (Vec<f64>, Vec<f64>) =
            site.iter().zip(&x).filter(|(m, _)| f(m) > 0.0).map(|(m, x)| (*x, f(m).ln())).unzip();
        OnPgv::fit(&xs, &ys)
    };
    let (np, nn) = (ln_pgv(true).len() as f64, ln_pgv(false).len() as f64);
    let pooled = (((np - 1.0) * p.sd * p.sd + (nn - 1.0) * n.sd * n.sd) / (np + nn - 2.0)).sqrt();
    Ok(ScenarioSpread {
        pulse_probability: near_fault::pulse_probability(&geo),
        ln_pgv_pulse: p,
        ln_pgv_no_pulse: n,
        pooled_sd_ln_pgv: pooled,
        cav2: fit(&|m| m.ims.cav2_m_s),
        omega_v: fit(&|m| m.ims.omega_v_rad_s),
    })
}

fn wanted(n: usize, p: f64) -> (usize, usize) {
    let np = ((n as f64) * p).round() as usize;
    (np.min(n), n - np.min(n))
}

fn candidates(pool: &[PoolMotion], level: f64, o: &StripeOptions, pulse: bool) -> Vec<usize> {
    (0..pool.len())
        .filter(|&i| pool[i].pulse_like == pulse)
        .filter(|&i| (o.scale_min..=o.scale_max).contains(&(level / pool[i].ims.pgv_m_s)))
        .collect()
}

/// The pool, the targets and every stripe's records (module docs); errors before any
/// analysis when a stripe cannot be filled, naming it and the closest count reached.
pub fn make_stripes(
    h: &SiteHazard,
    tn_s: f64,
    levels_m_s: &[f64],
    recorded: &[Recorded],
    o: &StripeOptions,
) -> Result<SiteStripes> {
    o.validate()?;
    // A level beyond anything the rupture can give within the caps is refused before any
    // simulation: the median PGV at the nearest distance times exp(3.5 sigma).
    let near = h.pgv_at(pool::NEAREST_KM)?;
    let most = near.median * (3.5 * near.ln_std).exp();
    for (l, &x) in levels_m_s.iter().enumerate() {
        if x / o.scale_max > most {
            let k = recorded.iter().filter(|r| (o.scale_min..=o.scale_max).contains(&(x / r.ims.pgv_m_s))).count();
            invalid!(
                "stripe {l} (PGV {x:.3} m/s) cannot be filled: records scaled by at most {} need a PGV of {:.3} m/s, above the {:.3} m/s the rupture gives at {} km at 3.5 sigma ({}); {k} recorded motions are within the caps, so the closest achievable count is {k}. Widen the caps or move the level",
                o.scale_max,
                x / o.scale_max,
                most,
                pool::NEAREST_KM,
                h.gmm.to_uppercase()
            );
        }
    }
    let periods = target::target_periods(tn_s)?;
    let r_sim = pool::site_scenario_km(h);
    let plan = pool::plan_batch(h, r_sim, o.pool.site_motions, o.pool.site_motions / 2, 0, Origin::Site)?;
    let site = pool::simulate_plan(&plan, &periods, o.pool.seed)?;
    let spread = scenario_spread(h, &site, r_sim)?;
    let targets: Vec<StripeTarget> =
        levels_m_s.iter().map(|&x| target::stripe_target(h, &periods, &spread, x)).collect::<Result<_>>()?;
    let mut pool = pool::recorded_pool(recorded, &periods)?;
    pool.extend(site);
    let mut batches = vec![0usize; levels_m_s.len()];
    let mut selections: Vec<Option<StripeSelection>> = vec![None; levels_m_s.len()];
    for round in 0..=o.pool.rounds {
        // Select every stripe the pool can fill; the last round only selects.
        for (l, t) in targets.iter().enumerate() {
            selections[l] = select_stripe(&pool, t, l, o).ok();
        }
        if round == o.pool.rounds {
            break;
        }
        let mut plan = Vec::new();
        for (l, t) in targets.iter().enumerate() {
            let (wp, wn) = wanted(o.n, t.pulse_probability);
            let cp = candidates(&pool, t.level_m_s, o, true).len();
            let cn = candidates(&pool, t.level_m_s, o, false).len();
            let short = cp + cn < 2 * o.n;
            let poor = selections[l].as_ref().is_none_or(|s| s.matched.worst_ks_p() < MATCH_P);
            if !short && !poor && cp >= wp && cn >= wn {
                continue;
            }
            let per = o.pool.per_stripe;
            let mut n_pulse = ((per as f64) * t.pulse_probability).ceil() as usize;
            if cp < 2 * wp {
                n_pulse = n_pulse.max(per / 2);
            }
            if cn < 2 * wn {
                n_pulse = n_pulse.min(per / 2);
            }
            let first = ((round as u64 + 1) << 32) | ((l as u64) << 20);
            let r = pool::distance_for(h, t.level_m_s)?;
            plan.extend(pool::plan_batch(h, r, per, n_pulse.min(per), first, Origin::Stripe(l))?);
            batches[l] += 1;
        }
        if plan.is_empty() {
            break;
        }
        pool.extend(pool::simulate_plan(&plan, &periods, o.pool.seed)?);
    }
    // A stripe the pool still cannot fill: the error names it and the closest count.
    let selections = targets
        .iter()
        .enumerate()
        .zip(selections)
        .map(|((l, t), s)| match s {
            Some(s) => Ok(s),
            None => select_stripe(&pool, t, l, o),
        })
        .collect::<Result<Vec<_>>>()?;
    let mut selections = selections;
    for (s, b) in selections.iter_mut().zip(&batches) {
        let bad = s.matched.ks_p_value.iter().filter(|p| **p < MATCH_P).count();
        if bad > 0 {
            s.binding.push(format!(
                "the pool's spectral shapes: KS p below {MATCH_P} at {bad} of {} periods after {b} simulated batches",
                s.matched.ks_p_value.len()
            ));
        }
    }
    Ok(SiteStripes { periods_s: periods, spread, site_scenario_km: r_sim, pool, targets, selections, batches })
}

/// The selection of one stripe (module docs).
pub fn select_stripe(pool: &[PoolMotion], t: &StripeTarget, l: usize, o: &StripeOptions) -> Result<StripeSelection> {
    let (wp0, _) = wanted(o.n, t.pulse_probability);
    let cp = candidates(pool, t.level_m_s, o, true);
    let cn = candidates(pool, t.level_m_s, o, false);
    if cp.len() + cn.len() < o.n {
        invalid!(
            "stripe {l} (PGV {:.3} m/s) cannot be filled: within scale factors [{}, {}] the pool has {} records ({} pulse-like, {} non-pulse) for the {} the stripe needs; the closest achievable count is {}. Widen the caps, lower --per-stripe or move the level",
            t.level_m_s,
            o.scale_min,
            o.scale_max,
            cp.len() + cn.len(),
            cp.len(),
            cn.len(),
            o.n,
            cp.len() + cn.len()
        );
    }
    // The pulse share is a target: a kind the pool is short of is filled with the other,
    // and the shortfall named.
    let mut binding = Vec::new();
    let wp = wp0.min(cp.len()).max(o.n.saturating_sub(cn.len()));
    let wn = o.n - wp;
    let mut picks = Vec::with_capacity(o.n);
    if wp != wp0 {
        binding.push(format!(
            "{} pulse-like records instead of {wp0} (pulse probability {:.2}): {} pulse-like and {} non-pulse candidates within the caps",
            wp,
            t.pulse_probability,
            cp.len(),
            cn.len()
        ));
    }
    for (kind, cand, want) in [("pulse-like", &cp, wp), ("non-pulse", &cn, wn)] {
        if want == 0 {
            continue;
        }
        if cand.len() < 2 * want {
            binding.push(format!("{kind}: {} candidates within the caps for {want} records", cand.len()));
        }
        if cand.len() == want {
            binding.push(format!("{kind}: every candidate taken"));
        }
        let ln_sa: Vec<Vec<f64>> = cand.iter().map(|&i| pool[i].ln_sa.clone()).collect();
        let ln_scale: Vec<f64> = cand.iter().map(|&i| (t.level_m_s / pool[i].ims.pgv_m_s).ln()).collect();
        let so = SelectOptions {
            n: want,
            scale_min: o.scale_min,
            scale_max: o.scale_max,
            max_uses: 1,
            seed: motion_seed(o.seed, (l as u64) * 2 + u64::from(kind == "pulse-like")),
        };
        let s = select_to_spectrum_at_scales(&ln_sa, &ln_scale, &t.spectrum, &t.cov, &so)
            .map_err(motions(format!("stripe {l} ({kind})")))?;
        picks.extend(s.picks.iter().map(|p| (cand[p.candidate], p.scale_factor)));
    }
    let matched = match_of(pool, t, &picks);
    Ok(StripeSelection {
        level: l,
        level_m_s: t.level_m_s,
        picks,
        pulse_wanted: wp0,
        candidates: [cp.len(), cn.len()],
        binding,
        matched,
    })
}

fn ks(values: &[f64], d: Option<LnNormal>) -> Option<(f64, f64)> {
    let d = d?;
    let values: Vec<f64> = values.iter().copied().filter(|v| *v > 0.0).collect();
    if values.len() < 3 {
        return None;
    }
    let ks = ks_distance(&values, |x| d.cdf(x));
    Some((ks, ks_p_value(ks, values.len())))
}

/// The match of `picks` to `t` (`StripeMatch`).
pub fn match_of(pool: &[PoolMotion], t: &StripeTarget, picks: &[(usize, f64)]) -> StripeMatch {
    let np = t.spectrum.periods_s.len();
    let n = picks.len() as f64;
    let col = |k: usize| -> Vec<f64> { picks.iter().map(|&(i, s)| pool[i].ln_sa[k] + s.ln()).collect() };
    let (mut mean, mut sd, mut d, mut p) = (vec![], vec![], vec![], vec![]);
    for k in 0..np {
        let v = col(k);
        let m = v.iter().sum::<f64>() / n;
        let s = if v.len() > 1 { (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt() } else { 0.0 };
        let tgt = LnNormal { mean: t.spectrum.mean_ln_sa_g[k], sd: t.spectrum.sd_ln_sa[k] };
        let ex: Vec<f64> = v.iter().map(|x| x.exp()).collect();
        let (dk, pk) = ks(&ex, Some(tgt)).expect("a target");
        mean.push(m);
        sd.push(s);
        d.push(dk);
        p.push(pk);
    }
    let mut sc: Vec<f64> = picks.iter().map(|p| p.1).collect();
    sc.sort_by(f64::total_cmp);
    let mut by = [0usize; 3];
    for &(i, _) in picks {
        by[pool[i].origin.slot()] += 1;
    }
    let thr = ImOptions::default().threshold_g * STANDARD_GRAVITY_M_S2;
    let cav: Vec<f64> = picks
        .iter()
        .map(|&(i, s)| {
            let r = &pool[i].record;
            cav_above_threshold(r.accel_m_s2(), r.dt_s(), thr / s).0 * s
        })
        .collect();
    let wv: Vec<f64> = picks.iter().map(|&(i, _)| pool[i].ims.omega_v_rad_s).collect();
    let mut tp: Vec<f64> = picks.iter().filter_map(|&(i, _)| pool[i].pulse_period_s).collect();
    tp.sort_by(f64::total_cmp);
    StripeMatch {
        mean_ln_sa: mean,
        sd_ln_sa: sd,
        ks_distance: d,
        ks_p_value: p,
        pulse_share: picks.iter().filter(|&&(i, _)| pool[i].pulse_like).count() as f64 / n.max(1.0),
        scale_factors: if sc.is_empty() { [1.0; 3] } else { [sc[0], sc[sc.len() / 2], sc[sc.len() - 1]] },
        by_origin: by,
        cav2_ks: ks(&cav, t.cav2),
        omega_v_ks: ks(&wv, t.omega_v),
        pulse_period_median_s: (!tp.is_empty()).then(|| tp[tp.len() / 2]),
    }
}
