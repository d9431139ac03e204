//! The study's fitted models (the surrogate) beside the direct simulation, per alpha and
//! level, by two routes:
//! - **own IMs**: the models evaluated at every analysed record of the stripe with its
//!   own scaled IMs (CAV_2 and the exceedance time at g tan(alpha)) and this bridge's
//!   parameters at alpha, averaged over the records (the surrogate's prediction of what
//!   the simulation observed);
//! - **Fig. 21 fixed** (PGV stripes only): the paper's route, the models at the level's
//!   PGV with the secondary IMs held at the Fig. 21 values (w_p 20 rad/s, w_v = 5 f_r,
//!   CAV_2 3 m/s) and this bridge's w_n, zeta and f_r(alpha); its decision is the
//!   surrogate's answer for this bridge.

use super::bridge::AssessBridge;
use super::options::AssessOptions;
use super::run::Task;
use crate::Result;
use crate::fit::StripeRow;
use crate::spec::StripeIm;
use rockfrag_fragility::decision::DesignDecision;
use rockfrag_fragility::{
    Capacities, CurvePoint, Method, ModelSet, SampleCase, Scenario, fragility_curves, scenario_point,
};
use rockfrag_motions::{IntensityMeasures, Record, STANDARD_GRAVITY_M_S2 as G};

/// The quantities compared: P_U, P_O, P_C, P_I and as-built DS1 to DS4.
pub const QUANTITIES: [&str; 8] =
    ["p_u", "p_o", "p_c", "p_i", "asbuilt_ds1", "asbuilt_ds2", "asbuilt_ds3", "asbuilt_ds4"];

/// Index of P_O in [`QUANTITIES`].
pub const Q_P_O: usize = 1;
/// Index of P_C in [`QUANTITIES`].
pub const Q_P_C: usize = 2;
/// Index of as-built DS4 in [`QUANTITIES`].
pub const Q_DS4: usize = 7;

/// One (alpha, level).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SurrogateRow {
    /// Slenderness, rad.
    pub alpha_rad: f64,
    /// Stripe index.
    pub level: usize,
    /// The level.
    pub im: f64,
    /// The direct simulation's observed values, [`QUANTITIES`] order.
    pub direct: [f64; 8],
    /// The models at the records' own IMs.
    pub own: [f64; 8],
    /// Records the own-IM route averaged over.
    pub own_records: usize,
    /// Records at which the models are undefined (a predictor's log of zero, e.g. CAV_2
    /// of a record that never exceeds g tan(alpha)), left out of the own-IM average.
    pub own_undefined: usize,
    /// The models at the Fig. 21 fixed secondary IMs (PGV stripes).
    pub fixed: Option<[f64; 8]>,
}

/// The largest difference of one quantity and route.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LargestDifference {
    /// The quantity.
    pub quantity: String,
    /// `own IMs` or `Fig. 21 fixed`.
    pub route: String,
    /// Surrogate - direct.
    pub difference: f64,
    /// Where.
    pub alpha_rad: f64,
    /// The level there.
    pub im: f64,
    /// Direct value there.
    pub direct: f64,
    /// Surrogate value there.
    pub surrogate: f64,
}

/// The comparison.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SurrogateComparison {
    /// Per (alpha, level).
    pub rows: Vec<SurrogateRow>,
    /// Per quantity and route, the largest |difference|, largest first.
    pub largest: Vec<LargestDifference>,
    /// The surrogate's decision for this bridge (Fig. 21 fixed route; PGV stripes).
    pub decision: Option<DesignDecision>,
    /// The direct answer equals the surrogate's (admissible range and paper reading).
    pub same_answer: Option<bool>,
}

fn values(p: &CurvePoint) -> [f64; 8] {
    let a = p.asbuilt;
    [p.p_uplift, p.p_overturn, p.p_column, p.p_impact, a[0], a[1], a[2], a[3]]
}

/// The scenario of a scaled record at alpha for `bridge` (its footing, or none with
/// `massless`).
fn scenario(ims: &IntensityMeasures, bridge: &AssessBridge, alpha: f64, massless: bool) -> Scenario {
    let footing = bridge.sample_footing(massless).ratios(bridge.b_m(alpha), bridge.spec.he_m / alpha.cos());
    Scenario {
        pgv_m_s: Some(ims.pgv_m_s),
        pga_m_s2: Some(ims.pga_g * G),
        pgd_m: Some(ims.pgd_m),
        cav_m_s: Some(ims.cav_m_s),
        cad_m: Some(ims.cad_m),
        arias_m_s: Some(ims.arias_m_s),
        iv_m2_s: Some(ims.iv_m2_s),
        sa_0p2_m_s2: Some(ims.sa_0p2_g * G),
        sa_1p0_m_s2: Some(ims.sa_1p0_g * G),
        psv_0p2_m_s: Some(ims.psv_0p2_m_s),
        psv_1p0_m_s: Some(ims.psv_1p0_m_s),
        omega_p_rad_s: Some(ims.omega_p_rad_s),
        omega_v_rad_s: Some(ims.omega_v_rad_s),
        cav2_m_s: Some(ims.cav2_m_s),
        t_exceed_s: Some(ims.t_exceed_s),
        alpha_rad: Some(alpha),
        fr_rad_s: Some(bridge.fr_rad_s(alpha)),
        omega_n_rad_s: Some(bridge.omega_n_rad_s),
        zeta: Some(bridge.spec.zeta),
        he_m: Some(bridge.spec.he_m),
        footing_mass_ratio: Some(footing.0),
        footing_inertia_ratio: Some(footing.1),
    }
}

/// The Fig. 21 route's bridge at alpha.
fn fixed_case(bridge: &AssessBridge, alpha: f64, massless: bool) -> SampleCase {
    let fr = bridge.fr_rad_s(alpha);
    SampleCase {
        alpha_rad: alpha,
        fr_rad_s: fr,
        omega_n_rad_s: bridge.omega_n_rad_s,
        zeta: bridge.spec.zeta,
        omega_v_rad_s: 5.0 * fr,
        footing: Some(bridge.sample_footing(massless)),
        ..SampleCase::default()
    }
}

/// The comparison (module docs).
#[allow(
    clippy::too_many_arguments,
    reason = "the models, the bridge, the records and the direct results of one assessment"
)]
pub fn compare(
    models: &ModelSet,
    caps: &Capacities,
    bridge: &AssessBridge,
    records: &[Record],
    ims: &[IntensityMeasures],
    done: &[Task],
    opts: &AssessOptions,
    rows: &[StripeRow],
    direct: &DesignDecision,
) -> Result<SurrogateComparison> {
    let pgv = opts.stripes.im == StripeIm::Pgv;
    let mut out = Vec::new();
    let main_rule = opts.rules[0].as_str();
    for r in rows.iter().filter(|r| r.impact_rule == main_rule) {
        let a = r.alpha_rad;
        let mut sum = [0.0; 8];
        let mut n = 0.0;
        let mut undefined = 0usize;
        for t in done.iter().filter(|t| t.level == r.level && t.result.is_some()) {
            let case = crate::ims::case_ims(&ims[t.record], &records[t.record], t.scale, a);
            let p = match scenario_point(models, caps, &scenario(&case, bridge, a, opts.massless_footing)) {
                Ok(p) => p,
                // A predictor the record leaves undefined (ln CAV_2 of a record that never
                // exceeds g tan(alpha)): the models say nothing there; counted.
                Err(rockfrag_fragility::FragilityError::NonFinitePredictor { .. }) => {
                    undefined += 1;
                    continue;
                }
                Err(e) => return Err(e.into()),
            };
            for (s, v) in sum.iter_mut().zip(values(&p)) {
                *s += v;
            }
            n += 1.0;
        }
        let own = sum.map(|s| s / f64::max(n, 1.0));
        let fixed = if pgv {
            let p = fragility_curves(
                models,
                caps,
                &fixed_case(bridge, a, opts.massless_footing),
                &[r.im],
                Method::ClosedForm,
            )?;
            Some(values(&p[0]))
        } else {
            None
        };
        out.push(SurrogateRow {
            alpha_rad: a,
            level: r.level,
            im: r.im,
            direct: [1.0 - r.full_contact, r.p_o, r.p_c, r.p_i, r.asbuilt[0], r.asbuilt[1], r.asbuilt[2], r.asbuilt[3]],
            own,
            own_records: n as usize,
            own_undefined: undefined,
            fixed,
        });
    }
    let mut largest = Vec::new();
    for (q, name) in QUANTITIES.iter().enumerate() {
        for route in ["own IMs", "Fig. 21 fixed"] {
            let pick = |r: &SurrogateRow| if route == "own IMs" { Some(r.own[q]) } else { r.fixed.map(|f| f[q]) };
            let best = out
                .iter()
                .filter_map(|r| pick(r).map(|s| (r, s)))
                .max_by(|x, y| (x.1 - x.0.direct[q]).abs().total_cmp(&(y.1 - y.0.direct[q]).abs()));
            if let Some((r, s)) = best {
                largest.push(LargestDifference {
                    quantity: name.to_string(),
                    route: route.into(),
                    difference: s - r.direct[q],
                    alpha_rad: r.alpha_rad,
                    im: r.im,
                    direct: r.direct[q],
                    surrogate: s,
                });
            }
        }
    }
    largest.sort_by(|a, b| b.difference.abs().total_cmp(&a.difference.abs()));
    let decision = if pgv {
        let f = |c: &SampleCase, xs: &[f64]| {
            fragility_curves(
                models,
                caps,
                &fixed_case(bridge, c.alpha_rad, opts.massless_footing),
                xs,
                Method::ClosedForm,
            )
        };
        Some(rockfrag_fragility::decision::decide(
            &f,
            &fixed_case(bridge, opts.alphas[0], opts.massless_footing),
            &opts.alphas,
            &opts.criteria_ims(),
            &opts.hazard,
            &opts.rule(),
        )?)
    } else {
        None
    };
    let same_answer =
        decision.as_ref().map(|d| d.admissible == direct.admissible && d.paper_reading == direct.paper_reading);
    Ok(SurrogateComparison { rows: out, largest, decision, same_answer })
}
