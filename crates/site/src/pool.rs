//! The pool a site's stripes are selected from: recorded motions (the FEMA P695 set by
//! default, its near-field pulse records marked pulse-like as FEMA P695 Table A-4C
//! classifies them) and motions simulated for the rupture and the site with the
//! near-fault model of Dabaghi and Der Kiureghian (2018), pulse-like and not.
//!
//! - **The site scenario**: `site_motions` motions at the site's R_rup (held to the
//!   model's 30 km: beyond it the model is not defined, and the site scenario of a
//!   farther site is simulated at 30 km and its PGV shifted to the site's distance by
//!   the ground-motion model where the targets use it), half pulse-like and half not.
//!   They give the targets what no published model gives (`target::ScenarioSpread`)
//!   and the scaled records of the scaling-bias study.
//! - **Stripe batches**: for each stripe, `per_stripe` motions at the distance along
//!   the rupture where the ground-motion model's median PGV equals the stripe's level
//!   (the site's distance if its median is already above the level, 1 km if even there
//!   it is below), with the site's V_s30, magnitude, mechanism and directivity geometry,
//!   a share of them pulse-like equal to the stripe's pulse probability. Motions at a
//!   smaller distance from the same rupture are how the pool reaches the high levels a
//!   near site's hazard puts weight on without scaling by more than the caps; the
//!   selection then matches the site's own spectral shape. Batches are repeated (at
//!   most `rounds` times) for a stripe whose candidates within the caps are fewer than
//!   twice what it needs of either kind, or whose selection misses its target (a KS
//!   p-value below `stripes::MATCH_P` at a period).
//!
//! Every motion has its own seeded stream (`synth::simulate` with an index that
//! encodes its batch), and IMs are computed in parallel and collected in order, so the
//! pool does not depend on the thread count.

use crate::error::{Result, invalid, motions};
use crate::hazard::SiteHazard;
use rayon::prelude::*;
use rockfrag_motions::gmm::Mechanism;
use rockfrag_motions::synth::{self, Fault, PulseChoice, Scenario, SynthModel, SynthOptions};
use rockfrag_motions::{ImOptions, IntensityMeasures, Record, ResponseSpectrum, SpectrumGrid};
use serde::Serialize;

/// Where a pool motion comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Origin {
    /// A recorded motion.
    Recorded,
    /// Simulated at the site's distance (the site scenario).
    Site,
    /// Simulated for the stripe of this index.
    Stripe(usize),
}

impl Origin {
    /// Index of the origin in `[recorded, site, batch]` counts.
    pub fn slot(self) -> usize {
        match self {
            Origin::Recorded => 0,
            Origin::Site => 1,
            Origin::Stripe(_) => 2,
        }
    }
}

/// A recorded motion offered to the pool.
#[derive(Debug, Clone)]
pub struct Recorded {
    /// The record.
    pub record: Record,
    /// Its IMs.
    pub ims: IntensityMeasures,
    /// Classified pulse-like (FEMA P695's near-field pulse set).
    pub pulse_like: bool,
}

/// One motion of the pool.
#[derive(Debug, Clone)]
pub struct PoolMotion {
    /// The record.
    pub record: Record,
    /// Its unscaled IMs.
    pub ims: IntensityMeasures,
    /// ln Sa (g) at the target periods, unscaled.
    pub ln_sa: Vec<f64>,
    /// Pulse-like.
    pub pulse_like: bool,
    /// The simulated pulse's period T_p, s.
    pub pulse_period_s: Option<f64>,
    /// Where it comes from.
    pub origin: Origin,
    /// R_rup of its simulation, km.
    pub rrup_km: Option<f64>,
}

/// How the pool is built.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PoolOptions {
    /// Motions of the site scenario (half pulse-like).
    pub site_motions: usize,
    /// Motions of one stripe batch.
    pub per_stripe: usize,
    /// Most batches per stripe.
    pub rounds: usize,
    /// Seed of the simulations.
    pub seed: u64,
}

impl Default for PoolOptions {
    fn default() -> Self {
        PoolOptions { site_motions: 120, per_stripe: 80, rounds: 4, seed: 7 }
    }
}

/// Closest distance the stripe batches simulate at, km.
pub const NEAREST_KM: f64 = 1.0;

/// The near-fault model's scenario at R_rup `rrup_km` for the site.
pub fn scenario_at(h: &SiteHazard, rrup_km: f64, pulse: bool) -> Result<Scenario> {
    let fault = match h.scenario.mechanism {
        Mechanism::StrikeSlip => Fault::StrikeSlip,
        Mechanism::Reverse => Fault::Reverse,
        m => invalid!(
            "the rupture's mechanism ({m:?}, from its rake): the near-fault simulation model covers strike-slip and reverse ruptures only"
        ),
    };
    let s = Scenario {
        ztor_km: h.scenario.ztor_km.clamp(0.0, 30.0),
        s_or_d_km: h.directivity.s_or_d_km.min(500.0),
        theta_or_phi_deg: h.directivity.theta_or_phi_deg.clamp(0.0, 90.0),
        pulse: if pulse { PulseChoice::Yes } else { PulseChoice::No },
        ..Scenario::new(SynthModel::NearFault, h.magnitude, rrup_km, h.site.vs30_m_s, fault)
    };
    s.validate().map_err(motions(format!("the site's simulated pool ({})", s.label())))?;
    Ok(s)
}

/// R_rup of the site scenario: the site's, held to the near-fault model's range.
pub fn site_scenario_km(h: &SiteHazard) -> f64 {
    h.distances.rrup_km.clamp(NEAREST_KM, synth::near_fault::RRUP_RANGE_KM.1)
}

/// The distance where the model's median PGV equals `level_m_s` (bisection in ln R
/// between 1 km and the site scenario's distance).
pub fn distance_for(h: &SiteHazard, level_m_s: f64) -> Result<f64> {
    let far = site_scenario_km(h);
    let med = |r: f64| -> Result<f64> { Ok(h.pgv_at(r)?.median) };
    if med(far)? >= level_m_s {
        return Ok(far);
    }
    if med(NEAREST_KM)? <= level_m_s {
        return Ok(NEAREST_KM);
    }
    let (mut lo, mut hi) = (NEAREST_KM.ln(), far.ln());
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if med(mid.exp())? > level_m_s { lo = mid } else { hi = mid }
    }
    Ok((0.5 * (lo + hi)).exp())
}

/// One planned simulation.
#[derive(Debug, Clone, Copy)]
pub struct Planned {
    /// Its scenario.
    pub scenario: Scenario,
    /// Its stream index.
    pub index: u64,
    /// Its origin.
    pub origin: Origin,
}

/// `n` simulations at `rrup_km`, `n_pulse` of them pulse-like, indices from `first`.
pub fn plan_batch(
    h: &SiteHazard,
    rrup_km: f64,
    n: usize,
    n_pulse: usize,
    first: u64,
    origin: Origin,
) -> Result<Vec<Planned>> {
    let (sp, sn) = (scenario_at(h, rrup_km, true)?, scenario_at(h, rrup_km, false)?);
    Ok((0..n)
        .map(|k| Planned { scenario: if k < n_pulse { sp } else { sn }, index: first + k as u64, origin })
        .collect())
}

/// The motions of `plan`, simulated, with their IMs and ln Sa at `periods_s`.
pub fn simulate_plan(plan: &[Planned], periods_s: &[f64], seed: u64) -> Result<Vec<PoolMotion>> {
    let grid = SpectrumGrid::new(periods_s.to_vec(), 0.05).map_err(motions("the target periods"))?;
    plan.par_iter()
        .map(|p| -> Result<PoolMotion> {
            let name = format!("sim-{:06}-R{:.1}km-{}", p.index, p.scenario.rrup_km, p.scenario.pulse.name());
            let m = synth::simulate(&p.scenario, &name, seed, p.index, &SynthOptions::default())
                .map_err(motions(format!("simulating {name}")))?;
            let mut pm = measure(m.record, None, &grid)?;
            pm.pulse_like = m.params.pulse.is_some();
            pm.pulse_period_s = m.params.pulse.map(|q| q.tp_s);
            pm.origin = p.origin;
            pm.rrup_km = Some(p.scenario.rrup_km);
            Ok(pm)
        })
        .collect()
}

/// A motion measured: its IMs (computed unless given) and ln Sa on `grid`.
pub fn measure(record: Record, ims: Option<IntensityMeasures>, grid: &SpectrumGrid) -> Result<PoolMotion> {
    let ims = match ims {
        Some(i) => i,
        None => IntensityMeasures::compute(&record, &ImOptions::default())
            .map_err(motions(format!("IMs of {}", record.name)))?,
    };
    let sa = ResponseSpectrum::compute(&record, grid).psa_g();
    if let Some(v) = sa.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        invalid!("{}: Sa {v} g at a target period; no scale factor brings it to a stripe", record.name);
    }
    if !(ims.pgv_m_s.is_finite() && ims.pgv_m_s > 0.0) {
        invalid!("{}: PGV {} m/s; no scale factor brings it to a stripe", record.name, ims.pgv_m_s);
    }
    Ok(PoolMotion {
        record,
        ims,
        ln_sa: sa.iter().map(|v| v.ln()).collect(),
        pulse_like: false,
        pulse_period_s: None,
        origin: Origin::Recorded,
        rrup_km: None,
    })
}

/// The recorded motions measured at `periods_s`.
pub fn recorded_pool(rec: &[Recorded], periods_s: &[f64]) -> Result<Vec<PoolMotion>> {
    let grid = SpectrumGrid::new(periods_s.to_vec(), 0.05).map_err(motions("the target periods"))?;
    rec.par_iter()
        .map(|r| -> Result<PoolMotion> {
            let mut m = measure(r.record.clone(), Some(r.ims.clone()), &grid)?;
            m.pulse_like = r.pulse_like;
            Ok(m)
        })
        .collect()
}
