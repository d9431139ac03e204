//! The rocking bridge, its footing, options and response (the types of the module; the
//! physics is in the parent module's docs).

use crate::error::{Result, invalid};
use crate::fixed_base::FixedBaseColumn;
use rockfrag_motions::STANDARD_GRAVITY_M_S2 as G;

/// How the 2-DOF jump at impact is closed (module docs, "The impact").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImpactRule {
    /// Unilateral contact at both footing corners, solved from the mechanics (module
    /// docs): the deck receives only an axial impulse, each corner may push but not pull
    /// and stays on the ground (Newton restitution 0) where it pushes. The bridge lands on
    /// the new corner or flat; the massless footing of the paper always lands flat. The
    /// default.
    #[default]
    Contact,
    /// u'+ = 0: the system rotates rigidly about the new pivot at the instant of impact
    /// (Housner 1963), with the angular momentum about the new pivot conserved. The
    /// post-impact motion is the one of least kinetic energy with that angular momentum,
    /// so an impact never gains energy. An assumption, kept for the sensitivity study.
    Rigid,
    /// u'+ = u'-: the column keeps its velocity, angular momentum about the new pivot
    /// conserved. Kinetic energy can rise at an impact when the column vibrates against
    /// the rotation; such impacts are counted. An assumption, kept for the sensitivity
    /// study.
    Udot,
}

impl ImpactRule {
    /// Every rule, the default first.
    pub const ALL: [ImpactRule; 3] = [ImpactRule::Contact, ImpactRule::Rigid, ImpactRule::Udot];

    /// `contact`, `rigid` or `udot`.
    pub fn as_str(&self) -> &'static str {
        match self {
            ImpactRule::Contact => "contact",
            ImpactRule::Rigid => "rigid",
            ImpactRule::Udot => "udot",
        }
    }
}

impl std::str::FromStr for ImpactRule {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "contact" => Ok(ImpactRule::Contact),
            "rigid" => Ok(ImpactRule::Rigid),
            "udot" => Ok(ImpactRule::Udot),
            _ => Err(format!("unknown impact rule {s:?} (contact, rigid or udot)")),
        }
    }
}

/// The column model of the rocking phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ColumnModel {
    /// The paper's laterally flexible, axially rigid column (u is a degree of freedom).
    #[default]
    Flexible,
    /// A rigid column: deck, column and footing are one rigid body (u = 0 throughout), so
    /// an impact passes a lateral impulse to the deck. Housner's rocking block.
    Rigid,
}

impl std::str::FromStr for ColumnModel {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "flexible" => Ok(ColumnModel::Flexible),
            "rigid" => Ok(ColumnModel::Rigid),
            _ => Err(format!("unknown column model {s:?} (flexible or rigid)")),
        }
    }
}

/// The footing as a rigid body of its own (module docs, "Footing inertia"). All values
/// per unit deck mass m, so that the analysis stays independent of the deck mass.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Footing {
    /// m_f / m: footing mass (with the lumped lower half of the column) over the deck
    /// mass.
    pub mass_ratio: f64,
    /// I_f / m, m^2: rotary inertia of the footing about its own centroid over the deck
    /// mass.
    pub inertia_ratio_m2: f64,
    /// Footing height h_f, m; the centroid is at h_f / 2 above the rocking interface.
    pub height_m: f64,
}

impl Footing {
    /// Checks m_f >= 0, I_f >= 0 and h_f > 0, all finite.
    pub fn new(mass_ratio: f64, inertia_ratio_m2: f64, height_m: f64) -> Result<Footing> {
        if !(mass_ratio.is_finite() && mass_ratio >= 0.0) {
            return Err(invalid("footing mass_ratio", mass_ratio, "the footing mass must be finite and non-negative"));
        }
        if !(inertia_ratio_m2.is_finite() && inertia_ratio_m2 >= 0.0) {
            return Err(invalid(
                "footing inertia_ratio_m2",
                inertia_ratio_m2,
                "the footing rotary inertia must be finite and non-negative",
            ));
        }
        if !(height_m.is_finite() && height_m > 0.0) {
            return Err(invalid("footing height_m", height_m, "the footing height must be positive"));
        }
        Ok(Footing { mass_ratio, inertia_ratio_m2, height_m })
    }

    /// A uniform rectangular block of width 2b and height h_f with mass ratio m_f / m:
    /// I_f = m_f ((2b)^2 + h_f^2) / 12.
    pub fn block(mass_ratio: f64, b_m: f64, height_m: f64) -> Result<Footing> {
        let f = Footing::new(mass_ratio, 0.0, height_m)?;
        if !(b_m.is_finite() && b_m > 0.0) {
            return Err(invalid("b_m", b_m, "must be positive"));
        }
        Ok(Footing { inertia_ratio_m2: mass_ratio * (4.0 * b_m * b_m + height_m * height_m) / 12.0, ..f })
    }
}

/// A validated rocking bridge. Build with [`RockingBridge::from_he_b`] or
/// [`RockingBridge::from_alpha_r`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RockingBridge {
    /// Fixed-base column circular frequency w_n, rad/s.
    pub omega_n_rad_s: f64,
    /// Column viscous damping ratio zeta_n (full contact).
    pub zeta_n: f64,
    /// Effective height H_e = H + H_d / 2, m.
    pub he_m: f64,
    /// Footing half-width b, m.
    pub b_m: f64,
    /// The footing as a rigid body; `None` is the paper's massless footing.
    #[serde(default)]
    pub footing: Option<Footing>,
    /// The column's lateral force law (module docs, "The hysteretic column"): `None` is
    /// the paper's linear column w_n^2 u; a [`FixedBaseColumn`] makes the column the
    /// as-built SDOF column (its hysteresis, strength loss and P-Delta) at every
    /// amplitude, in full contact and while rocking. Set with
    /// [`RockingBridge::with_column`].
    #[serde(default)]
    pub column_law: Option<FixedBaseColumn>,
}

impl RockingBridge {
    /// From the effective height and footing half-width.
    pub fn from_he_b(omega_n_rad_s: f64, zeta_n: f64, he_m: f64, b_m: f64) -> Result<RockingBridge> {
        if !(omega_n_rad_s.is_finite() && omega_n_rad_s > 0.0) {
            return Err(invalid("omega_n_rad_s", omega_n_rad_s, "must be positive"));
        }
        if !(zeta_n.is_finite() && (0.0..1.0).contains(&zeta_n)) {
            return Err(invalid("zeta_n", zeta_n, "the damping ratio must lie in [0, 1)"));
        }
        if !(he_m.is_finite() && he_m > 0.0) {
            return Err(invalid("he_m", he_m, "must be positive"));
        }
        if !(b_m.is_finite() && b_m > 0.0) {
            return Err(invalid("b_m", b_m, "must be positive"));
        }
        Ok(RockingBridge { omega_n_rad_s, zeta_n, he_m, b_m, footing: None, column_law: None })
    }

    /// From the slenderness alpha (rad, in (0, pi/2)) and size R = sqrt(H_e^2 + b^2) (m).
    pub fn from_alpha_r(omega_n_rad_s: f64, zeta_n: f64, alpha_rad: f64, r_m: f64) -> Result<RockingBridge> {
        if !(alpha_rad.is_finite() && alpha_rad > 0.0 && alpha_rad < std::f64::consts::FRAC_PI_2) {
            return Err(invalid("alpha_rad", alpha_rad, "the slenderness must lie in (0, pi/2)"));
        }
        if !(r_m.is_finite() && r_m > 0.0) {
            return Err(invalid("r_m", r_m, "must be positive"));
        }
        Self::from_he_b(omega_n_rad_s, zeta_n, r_m * alpha_rad.cos(), r_m * alpha_rad.sin())
    }

    /// With a footing of its own (module docs, "Footing inertia"); its centroid must lie
    /// below the deck (h_f / 2 < H_e).
    pub fn with_footing(self, footing: Footing) -> Result<RockingBridge> {
        let f = Footing::new(footing.mass_ratio, footing.inertia_ratio_m2, footing.height_m)?;
        if f.height_m >= 2.0 * self.he_m {
            return Err(invalid(
                "footing height_m",
                f.height_m,
                "the footing centroid must lie below the deck (h_f < 2 H_e)",
            ));
        }
        Ok(RockingBridge { footing: Some(f), ..self })
    }

    /// With the hysteretic column `col` (module docs, "The hysteretic column"): the
    /// column's initial stiffness and damping become the bridge's w_n and zeta_n, so that
    /// in full contact the rocking bridge is exactly `col` on a fixed base. `col`'s
    /// height must be the bridge's H_e (the drift and the P-Delta lever arm are one).
    pub fn with_column(self, col: FixedBaseColumn) -> Result<RockingBridge> {
        let c = col.validated()?;
        if (c.he_m - self.he_m).abs() > 1e-9 * self.he_m {
            return Err(invalid(
                "column he_m",
                c.he_m,
                "the hysteretic column's height must be the bridge's effective height H_e",
            ));
        }
        Ok(RockingBridge { omega_n_rad_s: c.omega_n_rad_s, zeta_n: c.zeta, column_law: Some(c), ..self })
    }

    /// Slenderness alpha = atan(b / H_e), rad.
    pub fn alpha_rad(&self) -> f64 {
        (self.b_m / self.he_m).atan()
    }

    /// Size R = sqrt(H_e^2 + b^2), m.
    pub fn r_m(&self) -> f64 {
        self.he_m.hypot(self.b_m)
    }

    /// Frequency parameter f_r = sqrt(g / R), rad/s.
    pub fn fr_rad_s(&self) -> f64 {
        (G / self.r_m()).sqrt()
    }

    /// Fixed-base period T_n = 2 pi / w_n, s.
    pub fn tn_s(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega_n_rad_s
    }

    /// Quasi-static uplift acceleration of the flexible bridge, g b w_n^2 / (H_e w_n^2 + g)
    /// (m/s^2): F_s = 0 with u = -a / w_n^2 at rest.
    pub fn quasi_static_uplift_m_s2(&self) -> f64 {
        let w2 = self.omega_n_rad_s * self.omega_n_rad_s;
        G * self.b_m * w2 / (self.he_m * w2 + G)
    }
}

/// Solver options. Validate once with [`RockingOptions::validate`]; the kernels never
/// re-check them.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct RockingOptions {
    /// Impact rule (default `contact`).
    pub impact_rule: ImpactRule,
    /// Column model (default the paper's flexible column).
    pub column: ColumnModel,
    /// RK4 substep size in the rocking phase as w_c h, with w_c = w_n / sin(alpha) the
    /// column frequency while rocking (and at least f_r); default 0.3: on the benchmark
    /// cases (BENCHMARKS.md) the peaks are within 5e-5 of those at w_c h = 0.0125 and the
    /// impacts and classes identical, for `contact` and `rigid`.
    pub omega_h: f64,
    /// Free-vibration tail after the motion, s (default 30).
    pub tail_s: f64,
    /// Stop once in full contact this many T_n after the motion ended (default 1.5).
    pub settle_periods: f64,
    /// Re-contact threshold on |theta'| as a multiple of f_r alpha (default 1e-4).
    pub recontact_factor: f64,
    /// Accumulation-point criterion of chatter (module docs, "Chatter"): a decaying
    /// sequence of corner landings whose remaining flights sum to less than this many
    /// T_n is ended at its accumulation point (default 1e-3).
    pub zeno_periods: f64,
    /// Keep the full time history (default false).
    pub record_history: bool,
}

impl Default for RockingOptions {
    fn default() -> Self {
        RockingOptions {
            impact_rule: ImpactRule::Contact,
            column: ColumnModel::Flexible,
            omega_h: 0.3,
            tail_s: 30.0,
            settle_periods: 1.5,
            recontact_factor: 1e-4,
            zeno_periods: 1e-3,
            record_history: false,
        }
    }
}

impl RockingOptions {
    /// Checks every tolerance.
    pub fn validate(&self) -> Result<()> {
        if !(self.omega_h.is_finite() && self.omega_h > 0.0 && self.omega_h <= 1.0) {
            return Err(invalid("omega_h", self.omega_h, "the RK4 step as w h must lie in (0, 1]"));
        }
        if !(self.tail_s.is_finite() && self.tail_s >= 0.0) {
            return Err(invalid("tail_s", self.tail_s, "must be non-negative"));
        }
        if !(self.settle_periods.is_finite() && self.settle_periods >= 0.0) {
            return Err(invalid("settle_periods", self.settle_periods, "must be non-negative"));
        }
        if !(self.recontact_factor.is_finite() && self.recontact_factor > 0.0) {
            return Err(invalid("recontact_factor", self.recontact_factor, "must be positive"));
        }
        if !(self.zeno_periods.is_finite() && self.zeno_periods > 0.0 && self.zeno_periods < 1.0) {
            return Err(invalid(
                "zeno_periods",
                self.zeno_periods,
                "the accumulation-point window must lie in (0, 1) T_n",
            ));
        }
        Ok(())
    }
}

/// Response class of the study (Fig. 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ResponseClass {
    /// Never uplifted.
    FullContact,
    /// Uplifted and did not overturn (stabilised rocking).
    Rocking,
    /// Overturned.
    Overturned,
}

impl ResponseClass {
    /// `full_contact`, `rocking` or `overturned`.
    pub fn as_str(&self) -> &'static str {
        match self {
            ResponseClass::FullContact => "full_contact",
            ResponseClass::Rocking => "rocking",
            ResponseClass::Overturned => "overturned",
        }
    }
}

/// One point of the time history.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HistoryPoint {
    /// Time, s.
    pub t_s: f64,
    /// Column drift u, m.
    pub u_m: f64,
    /// Footing rotation theta, rad.
    pub theta_rad: f64,
    /// u', m/s.
    pub u_dot_m_s: f64,
    /// theta', rad/s.
    pub theta_dot_rad_s: f64,
    /// 0 in full contact, +1 / -1 rocking about the corner at +b / -b.
    pub pivot: i8,
}

/// Result of a rocking analysis.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RockingResponse {
    /// Response class.
    pub class: ResponseClass,
    /// Peak |u| (located between steps), m.
    pub u_max_m: f64,
    /// u_max / H_e.
    pub drift_ratio: f64,
    /// Peak |theta|, rad.
    pub theta_max_rad: f64,
    /// theta_max / alpha.
    pub theta_ratio: f64,
    /// Number of impacts.
    pub impacts: usize,
    /// Impacts whose pre-impact |theta'| is at least 1 % of the largest.
    pub impacts_1pct: usize,
    /// Largest pre-impact |theta'|, rad/s (0 without impacts).
    pub max_impact_speed_rad_s: f64,
    /// Time of first uplift, s.
    pub uplift_time_s: Option<f64>,
    /// Time of overturning, s.
    pub overturn_time_s: Option<f64>,
    /// Impacts after which the kinetic energy is higher than before.
    pub energy_gain_impacts: usize,
    /// Time at which the analysis stopped, s.
    pub end_time_s: f64,
    /// Decaying impact sequences ended at their accumulation point (module docs,
    /// "Chatter").
    pub truncated_sequences: usize,
    /// Impacts after which the footing is in full contact at once: flat landings, and
    /// corner landings too slow to rock on (below the re-contact speed) or ending a
    /// decaying sequence at its accumulation point.
    pub landings_flat: usize,
    /// Impacts that landed on the new corner (rocking continues about it).
    pub landings_corner: usize,
    /// The record is sampled too coarsely for the column, dt > T_n / 10: the linear
    /// interpolation between samples misses content the column responds to. A warning,
    /// not an error.
    pub coarse_sampling: bool,
    /// The hysteretic column passed the collapse drift (`crate::COLLAPSE_DRIFT`, 15 %;
    /// possible with strength loss and P-Delta): the analysis stopped there, and the
    /// peak drift is at least the collapse drift.
    #[serde(default)]
    pub column_collapsed: bool,
    /// Time history (empty unless requested).
    pub history: Vec<HistoryPoint>,
}
