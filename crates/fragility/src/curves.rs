//! Fragility curves of the rocking bridge by total probability (Eqs. (5)-(7)) and of the
//! as-built bridge, and the slenderness design of section 5.

use crate::capacity::Capacities;
use crate::error::{FragilityError, Result};
use crate::models::ModelSet;
use crate::montecarlo::{CommonNormals, exceedance_closed, exceedance_mc};
use crate::predictors::Scenario;
use rayon::prelude::*;
use rockfrag_motions::STANDARD_GRAVITY_M_S2 as G;

/// The bridge and ground-motion parameters held fixed along a curve (Fig. 21 defaults).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SampleCase {
    /// Slenderness alpha, rad.
    pub alpha_rad: f64,
    /// Frequency parameter f_r, rad/s (R = g / f_r^2, H_e = R cos(alpha)).
    pub fr_rad_s: f64,
    /// Column frequency omega_n, rad/s.
    pub omega_n_rad_s: f64,
    /// Damping ratio zeta_n.
    pub zeta: f64,
    /// omega_p, rad/s.
    pub omega_p_rad_s: f64,
    /// omega_v, rad/s.
    pub omega_v_rad_s: f64,
    /// CAV_2, m/s.
    pub cav2_m_s: f64,
    /// The footing per unit deck mass, as alpha resizes it (None: not described; a
    /// model with a footing predictor then names the missing quantity).
    #[serde(default)]
    pub footing: Option<SampleFooting>,
}

/// The footing of a [`SampleCase`] per unit deck mass m, as a function of the footing
/// half-width b = R sin(alpha): m_f / m = `block_per_m2` b^2 + `fixed_mass_ratio` (a
/// square block 2b x 2b x h_f of unit weight gamma has gamma 4 h_f / (g m) per m^2 of b^2,
/// the lower half of the column is fixed), and I_f / m = `inertia_ratio_m2` when given,
/// else the block's (m_f / m) ((2b)^2 + h_f^2) / 12.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampleFooting {
    /// The block's mass over m per m^2 of b^2, 1/m^2.
    pub block_per_m2: f64,
    /// The mass that does not grow with b (the lower half of the column) over m.
    pub fixed_mass_ratio: f64,
    /// Footing height h_f, m.
    pub height_m: f64,
    /// A given rotary inertia about the centroid over m, m^2 (None: the block's).
    #[serde(default)]
    pub inertia_ratio_m2: Option<f64>,
}

impl SampleFooting {
    /// The concrete block of unit weight `unit_weight_kn_m3` and height `height_m` with
    /// the lower half of a column of area `column_area_m2` and clear height
    /// `column_height_m`, under a deck of `deck_mass_kg` (the population's footing).
    pub fn block(
        unit_weight_kn_m3: f64,
        height_m: f64,
        column_area_m2: f64,
        column_height_m: f64,
        deck_mass_kg: f64,
    ) -> SampleFooting {
        let rho = unit_weight_kn_m3 * 1e3 / G;
        SampleFooting {
            block_per_m2: rho * 4.0 * height_m / deck_mass_kg,
            fixed_mass_ratio: rho * 0.5 * column_area_m2 * column_height_m / deck_mass_kg,
            height_m,
            inertia_ratio_m2: None,
        }
    }

    /// No footing (the paper's massless one): no mass, no inertia.
    pub const MASSLESS: SampleFooting =
        SampleFooting { block_per_m2: 0.0, fixed_mass_ratio: 0.0, height_m: 1.0, inertia_ratio_m2: Some(0.0) };

    /// The Fig. 21 bridge's block (`rockfrag assess --bridge fig21`): 1 m of concrete at
    /// 23.6 kN/m^3 with half of its 1.5 m circular column of clear height 7.0276 m,
    /// under its 160.16 t deck (the deck that gives w_n = 10 rad/s with the hysteretic
    /// column's secant stiffness).
    pub fn fig21() -> SampleFooting {
        SampleFooting::block(23.6, 1.0, std::f64::consts::PI * 1.5 * 1.5 / 4.0, 7.027562949368738, 160155.1640744616)
    }

    /// (m_f / m, I_f / (m R^2)) at half-width `b_m` and size `r_m`.
    pub fn ratios(&self, b_m: f64, r_m: f64) -> (f64, f64) {
        let mass = self.block_per_m2 * b_m * b_m + self.fixed_mass_ratio;
        let inertia = self.inertia_ratio_m2.unwrap_or(mass * (4.0 * b_m * b_m + self.height_m * self.height_m) / 12.0);
        (mass, inertia / (r_m * r_m))
    }
}

impl Default for SampleCase {
    /// Fig. 21: f_r 1.1 rad/s, w_n 10 rad/s, zeta 4.5 %, w_p 20 rad/s, w_v = 5 f_r,
    /// CAV_2 = 3 m/s, alpha = pi/15, and the Fig. 21 bridge's footing block
    /// ([`SampleFooting::fig21`]).
    fn default() -> Self {
        SampleCase {
            alpha_rad: std::f64::consts::PI / 15.0,
            fr_rad_s: 1.1,
            omega_n_rad_s: 10.0,
            zeta: 0.045,
            omega_p_rad_s: 20.0,
            omega_v_rad_s: 5.5,
            cav2_m_s: 3.0,
            footing: Some(SampleFooting::fig21()),
        }
    }
}

impl SampleCase {
    /// Checks every parameter.
    pub fn validate(&self) -> Result<()> {
        let pos = |v: f64, what: &'static str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(FragilityError::Invalid { what, value: v, reason: "must be positive" })
            }
        };
        if !(self.alpha_rad.is_finite() && self.alpha_rad > 0.0 && self.alpha_rad < std::f64::consts::FRAC_PI_2) {
            return Err(FragilityError::Invalid {
                what: "alpha_rad",
                value: self.alpha_rad,
                reason: "must lie in (0, pi/2)",
            });
        }
        pos(self.fr_rad_s, "fr_rad_s")?;
        pos(self.omega_n_rad_s, "omega_n_rad_s")?;
        pos(self.zeta, "zeta")?;
        pos(self.omega_p_rad_s, "omega_p_rad_s")?;
        pos(self.omega_v_rad_s, "omega_v_rad_s")?;
        pos(self.cav2_m_s, "cav2_m_s")?;
        if let Some(f) = &self.footing {
            let nonneg = |v: f64, what: &'static str| {
                if v.is_finite() && v >= 0.0 {
                    Ok(())
                } else {
                    Err(FragilityError::Invalid { what, value: v, reason: "must be finite and not negative" })
                }
            };
            nonneg(f.block_per_m2, "footing.block_per_m2")?;
            nonneg(f.fixed_mass_ratio, "footing.fixed_mass_ratio")?;
            pos(f.height_m, "footing.height_m")?;
            if let Some(i) = f.inertia_ratio_m2 {
                nonneg(i, "footing.inertia_ratio_m2")?;
            }
        }
        Ok(())
    }

    /// Effective height H_e = (g / f_r^2) cos(alpha), m.
    pub fn he_m(&self) -> f64 {
        G / (self.fr_rad_s * self.fr_rad_s) * self.alpha_rad.cos()
    }

    /// The scenario at `pgv_m_s`.
    pub fn scenario(&self, pgv_m_s: f64) -> Scenario {
        let footing = self.footing_ratios();
        Scenario {
            pgv_m_s: Some(pgv_m_s),
            omega_p_rad_s: Some(self.omega_p_rad_s),
            omega_v_rad_s: Some(self.omega_v_rad_s),
            cav2_m_s: Some(self.cav2_m_s),
            alpha_rad: Some(self.alpha_rad),
            fr_rad_s: Some(self.fr_rad_s),
            omega_n_rad_s: Some(self.omega_n_rad_s),
            zeta: Some(self.zeta),
            he_m: Some(self.he_m()),
            footing_mass_ratio: footing.map(|r| r.0),
            footing_inertia_ratio: footing.map(|r| r.1),
            ..Scenario::default()
        }
    }

    /// (m_f / m, I_f / (m R^2)) of the footing at this alpha (b = R sin(alpha)).
    pub fn footing_ratios(&self) -> Option<(f64, f64)> {
        let r = G / (self.fr_rad_s * self.fr_rad_s);
        self.footing.map(|f| f.ratios(r * self.alpha_rad.sin(), r))
    }
}

/// How conditional damage probabilities are computed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Method {
    /// The paper's Monte Carlo with `samples` draws per level (default 10^6) and a seed.
    MonteCarlo {
        /// Samples per level.
        samples: usize,
        /// Seed.
        seed: u64,
        /// Share the standard-normal variates across levels and designs
        /// ([`crate::CommonNormals`], the default); `false` draws independent per-level
        /// streams.
        common: bool,
    },
    /// Phi((mu_D - ln C_m) / sqrt(s_D^2 + beta_C^2)).
    ClosedForm,
}

/// One level of the fragility curves. Rocking column damage is at the slight state
/// (DS1), as in section 5.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CurvePoint {
    /// PGV, m/s.
    pub pgv_m_s: f64,
    /// P(U), Eq. (10).
    pub p_uplift: f64,
    /// P(O|U), Eq. (11).
    pub p_overturn_given_uplift: f64,
    /// P(CD|FC), Eq. (12) with the DS1 capacity.
    pub p_cd_fc: f64,
    /// P(CD|R), Eq. (13) with the DS1 capacity.
    pub p_cd_r: f64,
    /// P(ID|R), Eq. (14) with the impact capacity.
    pub p_id_r: f64,
    /// P_C, Eq. (5).
    pub p_column: f64,
    /// P_I, Eq. (6).
    pub p_impact: f64,
    /// P_O, Eq. (7).
    pub p_overturn: f64,
    /// As-built P(DS_k), k = 1..4, from Eq. (15).
    pub asbuilt: [f64; 4],
}

impl CurvePoint {
    /// CSV column names.
    pub const COLUMNS: [&'static str; 13] = [
        "pgv_m_s",
        "p_uplift",
        "p_overturn_given_uplift",
        "p_cd_fc",
        "p_cd_r",
        "p_id_r",
        "p_column",
        "p_impact",
        "p_overturn",
        "asbuilt_ds1",
        "asbuilt_ds2",
        "asbuilt_ds3",
        "asbuilt_ds4",
    ];

    /// Values in column order.
    pub fn values(&self) -> [f64; 13] {
        [
            self.pgv_m_s,
            self.p_uplift,
            self.p_overturn_given_uplift,
            self.p_cd_fc,
            self.p_cd_r,
            self.p_id_r,
            self.p_column,
            self.p_impact,
            self.p_overturn,
            self.asbuilt[0],
            self.asbuilt[1],
            self.asbuilt[2],
            self.asbuilt[3],
        ]
    }
}

/// Total probability, Eqs. (5)-(7): returns (P_C, P_I, P_O).
pub fn total_probability(p_u: f64, p_o_u: f64, p_cd_fc: f64, p_cd_r: f64, p_id_r: f64) -> (f64, f64, f64) {
    let p_c = (1.0 - p_u) * p_cd_fc + p_u * (1.0 - p_o_u) * p_cd_r + p_u * p_o_u;
    let p_i = p_u * (1.0 - p_o_u) * p_id_r + p_u * p_o_u;
    (p_c, p_i, p_u * p_o_u)
}

/// Parses `FROM:TO:N` into N log-spaced PGV levels (m/s).
pub fn pgv_levels(from: f64, to: f64, n: usize) -> Result<Vec<f64>> {
    if !(from.is_finite() && from > 0.0) {
        return Err(FragilityError::Invalid { what: "pgv_m_s", value: from, reason: "PGV levels must be positive" });
    }
    if !(to.is_finite() && to >= from) {
        return Err(FragilityError::Invalid {
            what: "pgv_m_s",
            value: to,
            reason: "the last level must be >= the first",
        });
    }
    if n == 0 {
        return Err(FragilityError::Invalid { what: "pgv levels", value: 0.0, reason: "need at least one level" });
    }
    if n == 1 {
        return Ok(vec![from]);
    }
    Ok((0..n).map(|i| (from.ln() + (to.ln() - from.ln()) * i as f64 / (n - 1) as f64).exp()).collect())
}

/// Capacity slots of the common variates: 0 DS1 (full contact), 1 DS1 (rocking),
/// 2 impact, 3-6 as-built DS1-DS4.
const SLOTS: usize = 7;

/// The common variates a Monte Carlo `method` needs (None otherwise).
pub fn common_normals(method: Method) -> Option<CommonNormals> {
    match method {
        Method::MonteCarlo { samples, seed, common: true } if samples > 0 => {
            Some(CommonNormals::new(samples, seed, SLOTS))
        }
        _ => None,
    }
}

/// The curves at each PGV of `pgvs` for the sample case.
pub fn fragility_curves(
    models: &ModelSet,
    caps: &Capacities,
    case: &SampleCase,
    pgvs: &[f64],
    method: Method,
) -> Result<Vec<CurvePoint>> {
    let cache = common_normals(method);
    fragility_curves_with(models, caps, case, pgvs, method, cache.as_ref())
}

/// [`fragility_curves`] with precomputed common variates (reuse them across designs).
pub fn fragility_curves_with(
    models: &ModelSet,
    caps: &Capacities,
    case: &SampleCase,
    pgvs: &[f64],
    method: Method,
    cache: Option<&CommonNormals>,
) -> Result<Vec<CurvePoint>> {
    case.validate()?;
    if let Method::MonteCarlo { samples: 0, .. } = method {
        return Err(FragilityError::Invalid { what: "samples", value: 0.0, reason: "Monte Carlo needs N >= 1" });
    }
    if let Some(&bad) = pgvs.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        return Err(FragilityError::Invalid { what: "pgv_m_s", value: bad, reason: "PGV levels must be positive" });
    }
    let level_key = |case: &SampleCase, i: usize| {
        // Stream ids differ per level and per alpha, so sweeps never reuse numbers.
        (case.alpha_rad.to_bits() ^ case.fr_rad_s.to_bits().rotate_left(17)).wrapping_mul(31).wrapping_add(i as u64)
            << 3
    };
    pgvs.par_iter()
        .enumerate()
        .map(|(i, &pgv)| {
            let sc = case.scenario(pgv);
            let m = Moments::of(models, &sc)?;
            let ds1 = caps.column[0];
            let (fc, rk, th, ab) = (m.fc, m.rk, m.th, m.ab);
            let (p_cd_fc, p_cd_r, p_id_r, asbuilt) = match method {
                Method::ClosedForm => m.closed_form(caps),
                Method::MonteCarlo { samples, .. } if cache.is_some_and(|c| c.len() == samples) => {
                    let c = cache.expect("checked");
                    let a = c.exceedance(ab.0, ab.1, &caps.column, 3);
                    (
                        c.exceedance(fc.0, fc.1, &[ds1], 0)[0],
                        c.exceedance(rk.0, rk.1, &[ds1], 1)[0],
                        c.exceedance(th.0, th.1, &[caps.impact], 2)[0],
                        [a[0], a[1], a[2], a[3]],
                    )
                }
                Method::MonteCarlo { samples, seed, .. } => {
                    let key = level_key(case, i);
                    let a = exceedance_mc(ab.0, ab.1, &caps.column, samples, seed, key + 3);
                    (
                        exceedance_mc(fc.0, fc.1, &[ds1], samples, seed, key)[0],
                        exceedance_mc(rk.0, rk.1, &[ds1], samples, seed, key + 1)[0],
                        exceedance_mc(th.0, th.1, &[caps.impact], samples, seed, key + 2)[0],
                        [a[0], a[1], a[2], a[3]],
                    )
                }
            };
            Ok(m.point(pgv, p_cd_fc, p_cd_r, p_id_r, asbuilt))
        })
        .collect()
}

/// The class probabilities and demand moments of the models at one scenario.
struct Moments {
    p_u: f64,
    p_o: f64,
    fc: (f64, f64),
    rk: (f64, f64),
    th: (f64, f64),
    ab: (f64, f64),
}

impl Moments {
    fn of(models: &ModelSet, sc: &Scenario) -> Result<Moments> {
        Ok(Moments {
            p_u: models.p_uplift.probability(sc, "p_uplift")?,
            p_o: models.p_overturn_given_uplift.probability(sc, "p_overturn_given_uplift")?,
            fc: models.drift_full_contact.ln_moments(sc, "drift_full_contact")?,
            rk: models.drift_rocking.ln_moments(sc, "drift_rocking")?,
            th: models.theta_rocking.ln_moments(sc, "theta_rocking")?,
            ab: models.drift_asbuilt.ln_moments(sc, "drift_asbuilt")?,
        })
    }

    /// (P(CD|FC), P(CD|R), P(ID|R), as-built DS1-DS4) in closed form.
    fn closed_form(&self, caps: &Capacities) -> (f64, f64, f64, [f64; 4]) {
        let ds1 = caps.column[0];
        (
            exceedance_closed(self.fc.0, self.fc.1, &ds1),
            exceedance_closed(self.rk.0, self.rk.1, &ds1),
            exceedance_closed(self.th.0, self.th.1, &caps.impact),
            [0, 1, 2, 3].map(|k| exceedance_closed(self.ab.0, self.ab.1, &caps.column[k])),
        )
    }

    fn point(&self, pgv: f64, p_cd_fc: f64, p_cd_r: f64, p_id_r: f64, asbuilt: [f64; 4]) -> CurvePoint {
        let (p_column, p_impact, p_overturn) = total_probability(self.p_u, self.p_o, p_cd_fc, p_cd_r, p_id_r);
        CurvePoint {
            pgv_m_s: pgv,
            p_uplift: self.p_u,
            p_overturn_given_uplift: self.p_o,
            p_cd_fc,
            p_cd_r,
            p_id_r,
            p_column,
            p_impact,
            p_overturn,
            asbuilt,
        }
    }
}

/// The curve point of `models` at any scenario (every IM and bridge parameter its
/// models read, e.g. a scaled record's own IMs), in closed form; `pgv_m_s` of the point
/// is the scenario's PGV (0 when it has none).
pub fn scenario_point(models: &ModelSet, caps: &Capacities, sc: &Scenario) -> Result<CurvePoint> {
    let m = Moments::of(models, sc)?;
    let (a, b, c, d) = m.closed_form(caps);
    Ok(m.point(sc.pgv_m_s.unwrap_or(0.0), a, b, c, d))
}

/// Smallest and largest admissible alpha (rad), if any.
pub type AdmissibleRange = Option<(f64, f64)>;

/// The serde form of an [`AdmissibleRange`] with named ends, `{"from_rad": lo, "to_rad":
/// hi}` or null, for `#[serde(with = "rockfrag_fragility::named_range")]`: the report's
/// templates read the ends by name.
pub mod named_range {
    use super::AdmissibleRange;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// The two ends of a range of alpha, rad.
    #[derive(Serialize, Deserialize)]
    struct Ends {
        from_rad: f64,
        to_rad: f64,
    }

    /// Serialises `r` as `{"from_rad", "to_rad"}` or null.
    pub fn serialize<S: Serializer>(r: &AdmissibleRange, s: S) -> Result<S::Ok, S::Error> {
        r.map(|(from_rad, to_rad)| Ends { from_rad, to_rad }).serialize(s)
    }

    /// Serialises a range that exists as `{"from_rad", "to_rad"}`.
    pub fn serialize_pair<S: Serializer>(r: &(f64, f64), s: S) -> Result<S::Ok, S::Error> {
        Ends { from_rad: r.0, to_rad: r.1 }.serialize(s)
    }

    /// Reads what [`serialize`] writes.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<AdmissibleRange, D::Error> {
        Ok(Option::<Ends>::deserialize(d)?.map(|e| (e.from_rad, e.to_rad)))
    }
}

/// One alpha of the design sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DesignPoint {
    /// Slenderness, rad.
    pub alpha_rad: f64,
    /// Largest P_O - P(DS4 as built) over the PGV range (<= 0: overturning never more likely).
    pub max_overturn_excess: f64,
    /// Largest P_C - P(DS1 as built) over the range (<= 0: column damage never more likely).
    pub max_column_excess: f64,
    /// Both conditions hold.
    pub admissible: bool,
}

/// The slenderness range of the study's sweep (section 5 and Fig. 21): pi/30 to pi/8, rad.
pub const DESIGN_ALPHA_RANGE_RAD: (f64, f64) = (std::f64::consts::PI / 30.0, std::f64::consts::PI / 8.0);

/// Number of slenderness values of the default sweep (pi/30 to pi/8 in 45 equal steps).
pub const DESIGN_ALPHA_COUNT: usize = 46;

/// `n` evenly spaced slenderness values from `lo` to `hi`, rad (`lo` alone when `n` = 1).
pub fn alpha_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| if n == 1 { lo } else { lo + (hi - lo) * i as f64 / (n - 1) as f64 }).collect()
}

/// Makes the medians of lognormal states (median, beta), fitted one state at a time,
/// increase, as a fragility model needs: where a higher state's median is at or below
/// a lower one's (curves with different betas cross), the lower state takes the higher
/// one's median less 1e-6 (the conservative side: the lower state comes earlier), from
/// the top down. Returns each change as (state index, old median, new median).
pub fn increasing_medians(states: &mut [(f64, f64)]) -> Vec<(usize, f64, f64)> {
    let mut changed = Vec::new();
    for k in (0..states.len().saturating_sub(1)).rev() {
        if states[k].0 >= states[k + 1].0 {
            let new = states[k + 1].0 * (1.0 - 1e-6);
            changed.push((k, states[k].0, new));
            states[k].0 = new;
        }
    }
    changed
}
