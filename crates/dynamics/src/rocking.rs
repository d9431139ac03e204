//! The 2-DOF flexible rocking bridge, Eqs. (1)-(4) of the study.
//!
//! # Model and conventions
//! A deck point mass m on a massless, axially rigid, laterally flexible column (circular
//! frequency w_n, damping zeta_n) of effective height H_e on a rigid footing of
//! half-width b that may uplift and rock on a rigid base without sliding. DOFs: u, the
//! column drift relative to the footing, and theta, the footing rotation. theta > 0 tips
//! toward +x about the corner at +b; s = sgn(theta) is the active pivot. In the footing
//! frame the mass sits at (u - s b, H_e) from the active pivot.
//!
//! # Derivation of Eqs. (1) and (2) (Lagrange)
//! With r = u - s b and the rotation taken clockwise, the mass position relative to the
//! moving pivot, its kinetic and potential energy per unit mass are
//!
//! ```text
//! X = u_g + s b + r cos(theta) + H_e sin(theta),   Y = -r sin(theta) + H_e cos(theta)
//! |v_rel|^2 = u'^2 + theta'^2 (H_e^2 + r^2) + 2 H_e u' theta'
//! T/m = |v_rel|^2 / 2 + u_g' (u' cos(theta) + theta' (H_e cos(theta) - r sin(theta))) + u_g'^2 / 2
//! V/m = g Y + w_n^2 u^2 / 2,   dissipative force on u: -2 zeta w_n u'
//! ```
//!
//! Lagrange's equation for theta gives
//!
//! ```text
//! theta'' (H_e^2 + r^2) + H_e u'' + 2 r u' theta' - g (H_e sin(theta) + r cos(theta))
//!     = -u_g'' (H_e cos(theta) - r sin(theta))
//! ```
//!
//! which is Eq. (1) term by term (H_e^2 + r^2 = H_e^2 + b^2 - 2 s b u + u^2;
//! 2 r u' theta' = -2 theta' u' (s b - u); r cos = -s b cos + u cos; -r sin = s b sin - u sin).
//! The equation for u gives
//!
//! ```text
//! u'' + H_e theta'' - theta'^2 r - g sin(theta) + w_n^2 u + 2 zeta w_n u' = -u_g'' cos(theta)
//! ```
//!
//! which is Eq. (2) (-theta'^2 r = theta'^2 (s b - u)). The mass matrix
//! [[H_e^2 + r^2, H_e], [H_e, 1]] has determinant r^2, so with f1, f2 the remaining terms,
//! theta'' = (f1 - H_e f2) / r^2 and u'' = f2 - H_e theta''.
//!
//! # Phases and events
//! * Full contact, Eq. (4): the exact Nigam-Jennings step of the linear SDOF.
//! * Uplift, Eq. (3) with H_e as lever arm: F_s(zeta) > 0 with
//!   F_s(zeta) = s H_e (w_n^2 u + 2 zeta w_n u') - g (b - s u). At theta = 0, theta'' of
//!   the rocking equations is F_s(zeta_n sin(alpha)) / r^2 (the ground acceleration
//!   cancels), so lift-off toward s needs both F_s(zeta_n) > 0 and
//!   F_s(zeta_n sin(alpha)) > 0; the instant is located by Illinois root finding on the
//!   exact contact solution.
//! * Rocking, Eqs. (1)-(2) with damping zeta_n sin(alpha) (section 2.1, item 4): classic
//!   RK4 substeps with cubic Hermite dense output; events (impact, overturning, velocity
//!   zeros for peaks) are located on the interpolant and the step is redone to the event.
//! * Impact at theta = 0: [`impact`], below.
//! * Re-contact: an impact leaving |theta'+| < 1e-4 f_r alpha (or landing flat), or a
//!   return to theta = 0 slower than that (a graze), puts the bridge back in full contact,
//!   where Eq. (3) is checked at once (an immediate lift-off is possible).
//! * Overturning: the centre of mass of deck and footing over the pivot,
//!   H_e sin|theta| - (b - s u) cos(theta) + mu ((h_f / 2) sin|theta| - b cos(theta)) >= 0.
//! * End: overturning, the end of motion plus a free-vibration tail, or full contact for
//!   1.5 T_n after the motion ended.
//!
//! # Footing inertia
//! The paper neglects the footing (4 % of the deck's mass in its sample calculation). A
//! [`Footing`] makes it a rigid body of mass m_f, rotary inertia I_f about its centroid
//! and height h_f (centroid at h_f / 2 above the interface), everything per unit deck mass
//! (mu = m_f / m). The column's lower half is lumped into it (the sampling crate's
//! footing: a 2b x 2b x h_f concrete block plus half the column); the upper half rides
//! with the deck, whose mass the paper's omega_n already defines, so m is unchanged.
//! Relative to the pivot s the centroid is at (-s b, h_f / 2) in the footing frame, so
//! Lagrange's equation for theta gains, per unit deck mass,
//!
//! ```text
//! j_c theta'' + mu g (s b cos(theta) - (h_f/2) sin(theta)) + mu u_g'' (s b sin(theta) + (h_f/2) cos(theta))
//! ```
//!
//! on its left side, with j_c = I_f / m + mu (b^2 + h_f^2 / 4) the inertia about the
//! corner; the mass matrix becomes [[H_e^2 + r^2 + j_c, H_e], [H_e, 1]] with determinant
//! r^2 + j_c. Eq. (3) becomes F_s - mu (g b + s u_g'' h_f / 2) > 0: the footing's weight
//! resists uplift and its own inertia force pushes it. The massless footing (`None`)
//! gives the paper's equations exactly.
//!
//! # The impact
//! The paper conserves angular momentum at impact (Zhang et al. 2019) but a 2-DOF jump
//! needs a second condition, which the paper leaves open. [`ImpactRule::Contact`] writes
//! the impact as what it is. At theta = 0 take q = (y, theta, u): y the height of the
//! base centre (the no-sliding friction holds the footing horizontally, so x is not a
//! coordinate; friction impulses are whatever that takes). With the deck at
//! base + R(theta) (u, H_e) and the footing's centroid at base + R(theta) (0, h_f / 2),
//! the kinetic energy per unit deck mass at theta = 0 is
//!
//! ```text
//! T = [(u' + H_e theta')^2 + (y' - u theta')^2] / 2 + mu [(h_f/2)^2 theta'^2 + y'^2] / 2 + I_f theta'^2 / 2
//! M = [[1 + mu, -u, 0], [-u, H_e^2 + u^2 + j_0, H_e], [0, H_e, 1]],   j_0 = I_f / m + mu h_f^2 / 4
//! ```
//!
//! Corner c (+1 or -1) has vertical velocity g_c' = y' - c b theta', W_c = (1, -c b, 0).
//! The column is axially rigid (an axial impulse passes to the deck) but laterally an
//! elastic spring, which carries finite force only: no lateral impulse reaches the deck,
//! and since the corner impulses do not act on u, the momentum conjugate to u, the deck's
//! horizontal momentum u' + H_e theta', is continuous. The impact is the linear
//! complementarity problem
//!
//! ```text
//! M (v+ - v-) = W_s^T P_s + W_-s^T P_-s,   P_c >= 0,   g_c'+ >= 0,   P_c g_c'+ = 0
//! ```
//!
//! (Newton restitution 0 where a corner pushes). Before it the bridge turns about s:
//! y'- = s b theta'-, s theta'- < 0. Its solution is one of two modes:
//!
//! * **Corner** (P_s = 0): rocking continues about -s. The momentum along the directions
//!   that keep corner -s on the ground is conserved: the angular momentum about -s,
//!   (H_e^2 + (u + s b)^2 + j_0 + mu b^2) theta'+ + H_e u'+ =
//!   (H_e^2 + u^2 - b^2 + j_0 - mu b^2) theta'- + H_e u'-, and u'+ + H_e theta'+ =
//!   u'- + H_e theta'-. Together: theta'+ / theta'- = (u^2 - b^2 + j_0 - mu b^2) /
//!   ((u + s b)^2 + j_0 + mu b^2). It is admissible (the old corner rises, s theta'+ < 0,
//!   and P_-s = w [b (1 + mu)(1 + rho) + s u (rho - 1)] > 0 with w = -s theta'-, |u| < b)
//!   exactly when u^2 + j_0 > (1 + mu) b^2.
//! * **Flat** (both corners): theta'+ = 0, y'+ = 0, u'+ = u'- + H_e theta'-: the deck keeps
//!   its horizontal velocity and loses its vertical one, (u - s b) theta'-. The impulses
//!   are P_-s + P_s = w ((1 + mu) b - s u) and P_-s - P_s = w (u^2 + j_0 - s b u) / b;
//!   P_-s >= 0 always and P_s >= 0 exactly when u^2 + j_0 <= (1 + mu) b^2.
//!
//! The two conditions are complementary, so the solution is unique (the other two
//! modes, old corner only or no contact, leave corner -s moving into the ground).
//! **The massless footing always lands flat**: with mu = j_0 = 0 a corner landing needs
//! u^2 > b^2, a deck past the corner. Physically, the massless footing carries no
//! momentum, so balance of the impulses on it puts the resultant of P_s and P_-s on the
//! line of the axial impulse through the deck, between the corners: a landing on -s alone
//! would need theta'+ / theta'- = (u - s b) / (u + s b) < 0, the old corner moving into
//! the ground. A realistic footing also lands flat (j_0 is about mu (b^2 + h_f^2) / 3
//! against (1 + mu) b^2); only a footing with an inertia like the deck's lands on a
//! corner. Then Eq. (3) decides whether the bridge lifts off again at once.
//!
//! **Energy.** With v+^T W^T P = sum_c P_c g_c'+ = 0 (complementarity),
//! T+ - T- = -(v+ - v-)^T M (v+ - v-) / 2 <= 0: the contact impact never raises the kinetic
//! energy. The flat landing of the massless model loses exactly (u - s b)^2 theta'^2 / 2
//! per unit mass.
//!
//! **Rigid-body limit.** [`ColumnModel::Rigid`] makes deck, column and footing one body
//! (u = 0; q = (y, theta), M = diag(1 + mu, H_e^2 + j_0)), so a lateral impulse does pass
//! to the deck. The same complementarity problem gives Housner's landing on the new
//! corner, theta'+ / theta'- = (I_O - 2 m_tot b^2) / I_O with I_O = H_e^2 + b^2 + j_0 +
//! mu b^2 the inertia of deck and footing about a corner and m_tot = 1 + mu, when that is
//! positive (cos(2 alpha) for the deck mass alone), and flat otherwise. Every rule gives
//! this impact for the rigid column.
//!
//! **Limit of the assumption.** "No lateral impulse through the column" holds when the
//! impact lasts much less than the column's period: concrete-on-concrete contact lasts
//! milliseconds against T_n = 0.3-1.2 s here, so the column spring's force changes little
//! during it. For a stiff column (T_n approaching the contact duration, a squat pier) the
//! spring transmits part of the deck's horizontal momentum during the impact, and the
//! outcome moves toward the rigid-body landing; `ColumnModel::Rigid` is that limit.
//!
//! [`ImpactRule::Rigid`] (u'+ = 0) and [`ImpactRule::Udot`] (u'+ = u'-), each with the
//! angular momentum about -s conserved, are the two assumptions the paper's description
//! allows; they are kept for the sensitivity study. `udot` can gain energy at an impact,
//! and its long chattering sequences are chaotic: they are not reproducible to 1 % under a
//! change of the record's sampling, unlike `contact` and `rigid`.
//!
//! # Chatter
//! A sequence of corner landings whose flights shrink geometrically (flight times
//! tau_k with ratio rho < 1) accumulates infinitely many impacts in the finite time
//! tau_k rho / (1 - rho) after impact k (a Zeno sequence; e.g. Housner's block near rest,
//! rho = cos(2 alpha)). After the last three ratios lie in (0, 1) and the remaining time
//! of the geometric sequence through the largest of them is below `zeno_periods` T_n
//! (default 1e-3 T_n, far below anything the record or the column resolves), the
//! sequence is ended at its accumulation point: the footing is in full contact with the
//! deck's horizontal velocity the last impact left, and Eq. (3) is checked at once. Each
//! such end is counted (`truncated_sequences`). The criterion involves neither the
//! record's sampling interval nor an event count; a hard limit of 10 000 events in one
//! record interval remains only as an error for non-physical input. A flight shorter
//! than the integration step is located inside the step (no zero-length flights).
//! Because the massless footing lands flat, `contact` has no such sequences: each
//! uplift starts from rest and lasts as long as the column shear keeps Eq. (3) satisfied.

use crate::error::{DynamicsError, Result, invalid};
use crate::ground::GroundMotion;
use rockfrag_motions::{NjCoefficients, STANDARD_GRAVITY_M_S2 as G, hermite_interior_peak};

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

/// Footing terms per unit deck mass: mu = m_f / m, j0 = footing inertia about the centre
/// of its base, j_c = about a corner (j0 + mu b^2), and h_f / 2.
#[derive(Debug, Clone, Copy)]
struct FootingTerms {
    mu: f64,
    j0: f64,
    jc: f64,
    hf2: f64,
}

impl FootingTerms {
    fn of(bridge: &RockingBridge) -> FootingTerms {
        match bridge.footing {
            None => FootingTerms { mu: 0.0, j0: 0.0, jc: 0.0, hf2: 0.0 },
            Some(f) => {
                let hf2 = 0.5 * f.height_m;
                let j0 = f.inertia_ratio_m2 + f.mass_ratio * hf2 * hf2;
                FootingTerms { mu: f.mass_ratio, j0, jc: j0 + f.mass_ratio * bridge.b_m * bridge.b_m, hf2 }
            }
        }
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
        Ok(RockingBridge { omega_n_rad_s, zeta_n, he_m, b_m, footing: None })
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
    /// Time history (empty unless requested).
    pub history: Vec<HistoryPoint>,
}

/// State [theta, u, theta', u'].
type State = [f64; 4];

/// sin and cos of a rocking angle: Taylor polynomials for |x| <= 0.5 (sin to x^11,
/// cos to x^12, evaluated by Estrin's scheme to shorten the dependent chain), and the
/// library's sin_cos beyond. The first omitted terms, x^13 / 13! and x^14 / 14!, are below
/// 2e-14 and 7e-16: far below the RK4 step's truncation error (about 1e-6 relative per
/// step at w_c h = 0.3). About three times faster than the library call in the rocking
/// phase, where |theta| rarely exceeds alpha < 0.4.
#[inline(always)]
fn sin_cos_small(x: f64) -> (f64, f64) {
    if x.abs() > 0.5 {
        return x.sin_cos();
    }
    // Taylor coefficients (-1)^k / (2k+1)! and (-1)^k / (2k)!, folded at compile time.
    const S: [f64; 5] = [-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362_880.0, -1.0 / 39_916_800.0];
    const C: [f64; 6] = [-1.0 / 2.0, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40_320.0, -1.0 / 3_628_800.0, 1.0 / 479_001_600.0];
    let x2 = x * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    // Estrin: pairs in x^2, then x^4, then x^8.
    let ps = (S[0] + S[1] * x2) + x4 * (S[2] + S[3] * x2) + x8 * S[4];
    let pc = (C[0] + C[1] * x2) + x4 * (C[2] + C[3] * x2) + x8 * (C[4] + C[5] * x2);
    (x + x * x2 * ps, 1.0 + x2 * pc)
}

struct Model {
    he: f64,
    b: f64,
    w2: f64,
    c_rock: f64,
    ft: FootingTerms,
    rigid: bool,
}

impl Model {
    /// Derivative of the rocking state for pivot `s` under ground acceleration `ag`:
    /// Eqs. (1)-(2) with the footing terms of the module docs.
    #[inline(always)]
    fn deriv(&self, y: &State, s: f64, ag: f64) -> State {
        let [th, u, thd, ud] = *y;
        let r = u - s * self.b;
        let (sn, cs) = sin_cos_small(th);
        let mut f1 = -2.0 * r * ud * thd + G * (self.he * sn + r * cs) - ag * (self.he * cs - r * sn);
        let ft = &self.ft;
        if ft.mu > 0.0 {
            let sb = s * self.b;
            f1 -= ft.mu * (G * (sb * cs - ft.hf2 * sn) + ag * (sb * sn + ft.hf2 * cs));
        }
        if self.rigid {
            // u = u' = 0: one rigid body rocking about the corner.
            return [thd, 0.0, f1 / (self.he * self.he + r * r + ft.jc), 0.0];
        }
        let f2 = thd * thd * r + G * sn - self.w2 * u - self.c_rock * ud - ag * cs;
        let thdd = (f1 - self.he * f2) / (r * r + ft.jc);
        let udd = f2 - self.he * thdd;
        [thd, ud, thdd, udd]
    }

    #[inline(always)]
    fn rk4(&self, y: &State, s: f64, h: f64, ag0: f64, ag1: f64, k1: &State) -> State {
        let agm = 0.5 * (ag0 + ag1);
        let add = |a: &State, k: &State, f: f64| [a[0] + f * k[0], a[1] + f * k[1], a[2] + f * k[2], a[3] + f * k[3]];
        let k2 = self.deriv(&add(y, k1, 0.5 * h), s, agm);
        let k3 = self.deriv(&add(y, &k2, 0.5 * h), s, agm);
        let k4 = self.deriv(&add(y, &k3, h), s, ag1);
        let mut out = *y;
        for i in 0..4 {
            out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        out
    }

    /// Overturning function: >= 0 once the centre of mass of deck and footing is over the
    /// active pivot.
    #[inline]
    fn overturn_fn(&self, th: f64, u: f64, s: f64) -> f64 {
        let (sn, cs) = sin_cos_small(s * th);
        let deck = self.he * sn - (self.b - s * u) * cs;
        if self.ft.mu > 0.0 { deck + self.ft.mu * (self.ft.hf2 * sn - self.b * cs) } else { deck }
    }

    /// Kinetic energy per unit deck mass relative to the ground, J/kg.
    fn kinetic(&self, u: f64, ud: f64, thd: f64, s: f64) -> f64 {
        kinetic(self.he, self.b, self.ft.jc, u, ud, thd, s)
    }

    /// s theta'' (r^2 + j_c) at theta = theta' = 0 toward pivot s, with the column
    /// damping coefficient `c` (1/s): Eq. (3) with the footing's weight and inertia.
    /// Uplift toward s when positive.
    #[inline]
    fn lift(&self, u: f64, ud: f64, s: f64, ag: f64, c: f64) -> f64 {
        let ft = &self.ft;
        let footing = ft.mu * (G * self.b + s * ag * ft.hf2);
        if self.rigid {
            -s * ag * self.he - G * self.b - footing
        } else {
            s * self.he * (self.w2 * u + c * ud) - G * (self.b - s * u) - footing
        }
    }
}

fn hermite(y0: f64, d0: f64, y1: f64, d1: f64, h: f64, x: f64) -> f64 {
    let x2 = x * x;
    let x3 = x2 * x;
    (2.0 * x3 - 3.0 * x2 + 1.0) * y0 + (x3 - 2.0 * x2 + x) * h * d0 + (-2.0 * x3 + 3.0 * x2) * y1 + (x3 - x2) * h * d1
}

/// Illinois (modified regula falsi) root of `f` on [a, b] with f(a) and f(b) of opposite
/// signs; returns the bracket end where `f` has the sign of f(b).
fn illinois(mut f: impl FnMut(f64) -> f64, mut a: f64, mut b: f64, mut fa: f64, mut fb: f64, tol: f64) -> f64 {
    let mut side = 0i8;
    for _ in 0..100 {
        if (b - a).abs() <= tol {
            break;
        }
        let c = if fb != fa { (a * fb - b * fa) / (fb - fa) } else { 0.5 * (a + b) };
        let c = if c <= a.min(b) || c >= a.max(b) { 0.5 * (a + b) } else { c };
        let fc = f(c);
        if fc == 0.0 {
            return c;
        }
        if (fc > 0.0) == (fb > 0.0) {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    b
}

/// Events in one record interval past which the analysis is refused as non-physical
/// (never reached by a decaying sequence, which the accumulation-point criterion ends).
const EVENT_LIMIT: usize = 10_000;

/// The accumulation-point test of a sequence of corner landings (module docs,
/// "Chatter"): the last three flight-time ratios lie in (0, 1) and the remaining flights
/// of the geometric sequence through the largest of them, tau_k rho / (1 - rho), sum to
/// less than `window_s`.
fn zeno_accumulates(flights: &[f64; 4], n: usize, window_s: f64) -> bool {
    if n < 4 {
        return false;
    }
    let mut rho: f64 = 0.0;
    for i in 1..4 {
        if flights[i - 1] <= 0.0 {
            return false;
        }
        let r = flights[i] / flights[i - 1];
        if !(r > 0.0 && r < 1.0) {
            return false;
        }
        rho = rho.max(r);
    }
    flights[3] * rho / (1.0 - rho) < window_s
}

/// Initial state of a rocking analysis (default: at rest in full contact).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct InitialState {
    /// Footing rotation theta, rad (non-zero starts in the rocking phase about sgn(theta)).
    pub theta_rad: f64,
    /// theta', rad/s.
    pub theta_dot_rad_s: f64,
    /// Column drift u, m.
    pub u_m: f64,
    /// u', m/s.
    pub u_dot_m_s: f64,
}

/// How an impact ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Landing {
    /// On the new corner: rocking continues about -s.
    Corner,
    /// On both corners: full contact (lift-off may follow at once if Eq. (3) holds).
    Flat,
}

/// The state just after an impact at theta = 0.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Impact {
    /// u'+, m/s.
    pub u_dot_m_s: f64,
    /// theta'+, rad/s (0 for a flat landing).
    pub theta_dot_rad_s: f64,
    /// Corner or flat.
    pub landing: Landing,
    /// Vertical impulse at the new corner -s per unit deck mass, m/s (>= 0; `contact`
    /// only, 0 under the other rules).
    pub impulse_new_m_s: f64,
    /// Vertical impulse at the old corner s per unit deck mass, m/s (>= 0; `contact`
    /// only).
    pub impulse_old_m_s: f64,
}

/// The impact at theta = 0 of a bridge rocking on pivot `s` (the old pivot, +1 or -1)
/// with column drift u, u'- and theta'- (s theta'- < 0: returning), under `rule` and
/// `column` (module docs, "The impact").
///
/// - `Contact`, flexible column: lands on the new corner iff u^2 + j_0 > (1 + mu) b^2,
///   with theta'+ / theta'- = (u^2 - b^2 + j_0 - mu b^2) / ((u + s b)^2 + j_0 + mu b^2)
///   and u'+ + H_e theta'+ = u'- + H_e theta'-; otherwise flat, theta'+ = 0 and
///   u'+ = u'- + H_e theta'-. The massless footing (mu = j_0 = 0) always lands flat.
/// - Rigid column (every rule): Housner's impact of the rigid body, theta'+ / theta'- =
///   (I_O - 2 m_tot b^2) / I_O when positive (cos(2 alpha) without a footing), else flat.
/// - `Rigid` / `Udot`, flexible column: u'+ = 0 or u'+ = u'-, and the angular momentum
///   about the new pivot conserved:
///   (H_e^2 + (u + s b)^2 + j_c) theta'+ + H_e u'+ = (H_e^2 + u^2 - b^2 + j_0 - mu b^2) theta'- + H_e u'-.
pub fn impact(
    bridge: &RockingBridge,
    rule: ImpactRule,
    column: ColumnModel,
    u: f64,
    u_dot: f64,
    theta_dot: f64,
    s: f64,
) -> Impact {
    let (he, b) = (bridge.he_m, bridge.b_m);
    let ft = FootingTerms::of(bridge);
    let (mu, j0) = (ft.mu, ft.j0);
    let mb2 = (1.0 + mu) * b * b;
    // w = -s theta'- > 0 for a returning footing.
    let w = -s * theta_dot;
    let corner = |ratio: f64, ud_plus: f64, impulse: f64| Impact {
        u_dot_m_s: ud_plus,
        theta_dot_rad_s: ratio * theta_dot,
        landing: Landing::Corner,
        impulse_new_m_s: impulse,
        impulse_old_m_s: 0.0,
    };
    if column == ColumnModel::Rigid {
        // Generalised coordinates (y, theta): M = diag(1 + mu, H_e^2 + j_0).
        let io = he * he + j0 + mb2;
        let num = he * he + j0 - mb2;
        if num > 0.0 {
            let ratio = num / io;
            return corner(ratio, 0.0, (1.0 + mu) * b * w * (1.0 + ratio));
        }
        let sum = (1.0 + mu) * b * w;
        let diff = (he * he + j0) * w / b;
        return Impact {
            u_dot_m_s: 0.0,
            theta_dot_rad_s: 0.0,
            landing: Landing::Flat,
            impulse_new_m_s: 0.5 * (sum + diff),
            impulse_old_m_s: 0.5 * (sum - diff),
        };
    }
    match rule {
        ImpactRule::Contact => {
            let num = u * u + j0 - mb2;
            if num > 0.0 {
                let ratio = num / ((u + s * b).powi(2) + j0 + mu * b * b);
                let ud_plus = u_dot + he * theta_dot * (1.0 - ratio);
                corner(ratio, ud_plus, w * (b * (1.0 + mu) * (1.0 + ratio) + s * u * (ratio - 1.0)))
            } else {
                let sum = w * (b * (1.0 + mu) - s * u);
                let diff = w * (u * u + j0 - s * b * u) / b;
                Impact {
                    u_dot_m_s: u_dot + he * theta_dot,
                    theta_dot_rad_s: 0.0,
                    landing: Landing::Flat,
                    impulse_new_m_s: 0.5 * (sum + diff),
                    impulse_old_m_s: 0.5 * (sum - diff),
                }
            }
        }
        ImpactRule::Rigid | ImpactRule::Udot => {
            let l = (he * he + u * u - b * b + j0 - mu * b * b) * theta_dot + he * u_dot;
            let ud_plus = if rule == ImpactRule::Rigid { 0.0 } else { u_dot };
            let thd_plus = (l - he * ud_plus) / (he * he + (u + s * b).powi(2) + j0 + mu * b * b);
            // A post-impact rotation of the wrong sign is no rocking about -s: full contact.
            let landing = if thd_plus * s < 0.0 { Landing::Corner } else { Landing::Flat };
            Impact {
                u_dot_m_s: ud_plus,
                theta_dot_rad_s: if landing == Landing::Corner { thd_plus } else { 0.0 },
                landing,
                impulse_new_m_s: 0.0,
                impulse_old_m_s: 0.0,
            }
        }
    }
}

/// Velocities (u'+, theta'+) just after an impact under `rule` on the flexible column:
/// [`impact`] without the landing and impulses. In the rigid limit (u = u' = 0, massless
/// footing) `rigid` and `udot` give theta'+ / theta'- = cos(2 alpha) and `contact` lands
/// flat.
pub fn impact_velocities(
    bridge: &RockingBridge,
    rule: ImpactRule,
    u: f64,
    u_dot: f64,
    theta_dot: f64,
    s: f64,
) -> (f64, f64) {
    let i = impact(bridge, rule, ColumnModel::Flexible, u, u_dot, theta_dot, s);
    (i.u_dot_m_s, i.theta_dot_rad_s)
}

/// Kinetic energy per unit deck mass relative to the ground (J/kg) of the rocking state on
/// pivot `s`: (u'^2 + theta'^2 (H_e^2 + (u - s b)^2 + j_c) + 2 H_e u' theta') / 2, with
/// j_c the footing's rotary inertia about the corner per unit deck mass (0 massless).
/// In full contact (theta' = 0) it is u'^2 / 2.
pub fn kinetic_energy(bridge: &RockingBridge, u: f64, u_dot: f64, theta_dot: f64, s: f64) -> f64 {
    kinetic(bridge.he_m, bridge.b_m, FootingTerms::of(bridge).jc, u, u_dot, theta_dot, s)
}

/// (u'^2 + theta'^2 (H_e^2 + (u - s b)^2 + j_c) + 2 H_e u' theta') / 2.
#[inline]
fn kinetic(he: f64, b: f64, jc: f64, u: f64, ud: f64, thd: f64, s: f64) -> f64 {
    let r = u - s * b;
    0.5 * (ud * ud + thd * thd * (he * he + r * r + jc) + 2.0 * he * ud * thd)
}

/// Total mechanical energy per unit deck mass (J/kg): kinetic energy relative to the
/// ground, gravity g Y with Y = H_e cos(theta) - (u - s b) sin(theta) the height of the
/// deck, mu g Y_f with Y_f = s b sin(theta) + (h_f / 2) cos(theta) the height of the
/// footing's centroid, and the column strain energy w_n^2 u^2 / 2. Conserved by undamped
/// free rocking between impacts.
pub fn mechanical_energy(bridge: &RockingBridge, p: &HistoryPoint) -> f64 {
    let ft = FootingTerms::of(bridge);
    let s = if p.pivot != 0 { p.pivot as f64 } else { 1.0 };
    let r = p.u_m - s * bridge.b_m;
    let (sn, cs) = p.theta_rad.sin_cos();
    let y = bridge.he_m * cs - r * sn;
    let yf = s * bridge.b_m * sn + ft.hf2 * cs;
    kinetic_energy(bridge, p.u_m, p.u_dot_m_s, p.theta_dot_rad_s, s)
        + G * (y + ft.mu * yf)
        + 0.5 * bridge.omega_n_rad_s.powi(2) * p.u_m * p.u_m
}

/// Runs the rocking analysis of `bridge` under `motion` from rest.
///
/// ```
/// use rockfrag_dynamics::{simulate_rocking, GroundMotion, PulseShape, RockingBridge, RockingOptions, ResponseClass};
/// // Fig. 3 testbed of the study: R = 6 m, alpha = pi/9, w_n = 12.8 rad/s, 5 % damping.
/// let bridge = RockingBridge::from_alpha_r(12.8, 0.05, std::f64::consts::PI / 9.0, 6.0).unwrap();
/// let pulse = GroundMotion::pulse(PulseShape::Cosine, 0.1 * 9.80665, 4.0).unwrap();
/// let r = simulate_rocking(&bridge, &pulse, &RockingOptions::default()).unwrap();
/// assert_eq!(r.class, ResponseClass::FullContact);
/// ```
pub fn simulate_rocking(
    bridge: &RockingBridge,
    motion: &GroundMotion,
    opts: &RockingOptions,
) -> Result<RockingResponse> {
    simulate_rocking_from(bridge, motion, opts, &InitialState::default())
}

/// Runs the rocking analysis from `init` (free rocking tests start from theta_0 != 0).
pub fn simulate_rocking_from(
    bridge: &RockingBridge,
    motion: &GroundMotion,
    opts: &RockingOptions,
    init: &InitialState,
) -> Result<RockingResponse> {
    opts.validate()?;
    for (name, v) in [
        ("theta_rad", init.theta_rad),
        ("theta_dot_rad_s", init.theta_dot_rad_s),
        ("u_m", init.u_m),
        ("u_dot_m_s", init.u_dot_m_s),
    ] {
        if !v.is_finite() {
            return Err(invalid(name, v, "the initial state must be finite"));
        }
    }
    let run = Run::new(bridge, motion, opts);
    let mut sim = Sim::start(&run, init);
    let acc = motion.accel_m_s2();
    let ag_at = |k: usize| if k <= run.n_motion { acc[k] } else { 0.0 };
    'intervals: for k in 0..run.n_motion + run.n_tail {
        let iv =
            Interval { t0: k as f64 * run.dt, t1: (k + 1) as f64 * run.dt, a0: ag_at(k), a1: ag_at(k + 1), dt: run.dt };
        let mut events = 0usize;
        while sim.t < iv.t1 - 1e-12 * run.dt {
            if events > EVENT_LIMIT {
                return Err(DynamicsError::EventChatter { time_s: sim.t, limit: EVENT_LIMIT });
            }
            let flow = if sim.pivot == 0.0 {
                sim.contact_step(&run, &iv, &mut events)
            } else {
                sim.rocking_step(&run, &iv, &mut events)
            };
            if flow == Flow::End {
                break 'intervals;
            }
        }
        if sim.t >= iv.t1 - 1e-12 * run.dt {
            sim.t = iv.t1;
        }
        if opts.record_history {
            sim.push(&run);
        }
        sim.res.end_time_s = sim.t;
    }
    Ok(sim.finish(&run))
}

/// What the analysis does after a phase step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Flow {
    /// Go on.
    Continue,
    /// The analysis is over (overturned, or settled in full contact after the motion).
    End,
}

/// One record interval [t0, t1] with the ground acceleration linear across it.
#[derive(Debug, Clone, Copy)]
struct Interval {
    t0: f64,
    t1: f64,
    a0: f64,
    a1: f64,
    dt: f64,
}

impl Interval {
    /// The ground acceleration at time `tt`, m/s^2 (held at the ends outside).
    #[inline(always)]
    fn ag(&self, tt: f64) -> f64 {
        self.a0 + (self.a1 - self.a0) * ((tt - self.t0) / self.dt).clamp(0.0, 1.0)
    }
}

/// The constants of one analysis: the bridge's equations of motion, the record's
/// sampling, the step sizes and the thresholds of the events.
struct Run<'a> {
    bridge: &'a RockingBridge,
    opts: &'a RockingOptions,
    model: Model,
    alpha: f64,
    w: f64,
    zeta: f64,
    rigid: bool,
    /// Below this |theta'| an impact is a graze (re-contact without a jump), rad/s.
    recontact: f64,
    dt: f64,
    n_motion: usize,
    n_tail: usize,
    t_motion_end: f64,
    /// Full contact this long after the motion ends ends the analysis, s.
    settle: f64,
    zeno_window_s: f64,
    /// The RK4 step while rocking, s.
    h_rk: f64,
    nj_full: NjCoefficients,
    /// Damping coefficients of the full-contact and rocking phases, 1/s.
    c_full: f64,
    c_rock: f64,
    /// g b (1 + mu), the restoring side of the bound [`Run::may_lift`].
    restoring: f64,
}

impl<'a> Run<'a> {
    fn new(bridge: &'a RockingBridge, motion: &GroundMotion, opts: &'a RockingOptions) -> Run<'a> {
        let alpha = bridge.alpha_rad();
        let (he, b) = (bridge.he_m, bridge.b_m);
        let w = bridge.omega_n_rad_s;
        let zeta = bridge.zeta_n;
        let zeta_r = zeta * alpha.sin();
        let rigid = opts.column == ColumnModel::Rigid;
        let model = Model { he, b, w2: w * w, c_rock: 2.0 * zeta_r * w, ft: FootingTerms::of(bridge), rigid };
        let fr = bridge.fr_rad_s();
        let dt = motion.dt_s();
        let n_motion = motion.accel_m_s2().len() - 1;
        let w_c = if rigid { fr } else { (w / alpha.sin()).max(fr) };
        let nsub = ((dt * w_c / opts.omega_h).ceil() as usize).max(1);
        let restoring = G * b * (1.0 + model.ft.mu);
        Run {
            bridge,
            opts,
            alpha,
            w,
            zeta,
            rigid,
            recontact: opts.recontact_factor * fr * alpha,
            dt,
            n_motion,
            n_tail: (opts.tail_s / dt).ceil() as usize,
            t_motion_end: n_motion as f64 * dt,
            settle: opts.settle_periods * bridge.tn_s(),
            zeno_window_s: opts.zeno_periods * bridge.tn_s(),
            h_rk: dt / nsub as f64,
            nj_full: NjCoefficients::new(w, zeta, dt),
            // Eq. (3) for both damping values (full contact and rocking).
            c_full: 2.0 * zeta * w,
            c_rock: 2.0 * zeta_r * w,
            restoring,
            model,
        }
    }

    /// Eq. (3) toward pivot `s`: lift needs it positive for both damping values.
    #[inline(always)]
    fn lift(&self, u: f64, ud: f64, s: f64, ag: f64) -> f64 {
        self.model.lift(u, ud, s, ag, self.c_full).min(self.model.lift(u, ud, s, ag, self.c_rock))
    }

    /// A bound of Eq. (3) over both pivots and damping values: [`Run::lift`] > 0 for
    /// some s needs H_e (w^2 |u| + c |u'|) + g |u| + (H_e [rigid] + mu h_f / 2) |a| >
    /// g b (1 + mu), so most contact steps skip the four evaluations.
    #[inline(always)]
    fn may_lift(&self, u: f64, ud: f64, ag: f64) -> bool {
        let m = &self.model;
        let c_max = self.c_full.max(self.c_rock);
        let column =
            if self.rigid { m.he * ag.abs() } else { m.he * (m.w2 * u.abs() + c_max * ud.abs()) + G * u.abs() };
        column + m.ft.mu * m.ft.hf2 * ag.abs() > self.restoring
    }
}

/// The state of an analysis as it runs, and the response gathered so far.
struct Sim {
    res: RockingResponse,
    impact_speeds: Vec<f64>,
    /// [theta, u, theta', u'].
    y: State,
    /// 0: full contact; otherwise the active pivot's sign.
    pivot: f64,
    t: f64,
    contact_since: f64,
    /// Derivative at the current state, valid while rocking continues without events.
    cached: Option<State>,
    /// Set when full contact resumes inside an interval: check uplift at once.
    just_recontacted: bool,
    /// Chatter: start of the current flight and the last flight times of a sequence of
    /// corner landings (module docs, "Chatter").
    flight_start: f64,
    flights: [f64; 4],
    n_flights: usize,
}

impl Sim {
    /// The state at t = 0 from `init` (the rigid column has no drift).
    fn start(run: &Run, init: &InitialState) -> Sim {
        let mut res = RockingResponse {
            class: ResponseClass::FullContact,
            u_max_m: 0.0,
            drift_ratio: 0.0,
            theta_max_rad: 0.0,
            theta_ratio: 0.0,
            impacts: 0,
            impacts_1pct: 0,
            max_impact_speed_rad_s: 0.0,
            uplift_time_s: None,
            overturn_time_s: None,
            energy_gain_impacts: 0,
            end_time_s: 0.0,
            truncated_sequences: 0,
            landings_flat: 0,
            landings_corner: 0,
            coarse_sampling: run.dt > run.bridge.tn_s() / 10.0,
            history: Vec::new(),
        };
        let (u0, ud0) = if run.rigid { (0.0, 0.0) } else { (init.u_m, init.u_dot_m_s) };
        let y: State = [init.theta_rad, u0, init.theta_dot_rad_s, ud0];
        let pivot: f64 = if init.theta_rad != 0.0 { init.theta_rad.signum() } else { 0.0 };
        if pivot != 0.0 {
            res.class = ResponseClass::Rocking;
            res.uplift_time_s = Some(0.0);
            res.theta_max_rad = init.theta_rad.abs();
        }
        res.u_max_m = y[1].abs();
        let mut sim = Sim {
            res,
            impact_speeds: Vec::new(),
            y,
            pivot,
            t: 0.0,
            contact_since: 0.0,
            cached: None,
            just_recontacted: pivot == 0.0,
            flight_start: 0.0,
            flights: [0.0; 4],
            n_flights: 0,
        };
        sim.push(run);
        sim
    }

    /// Records the state in the history (when asked for).
    fn push(&mut self, run: &Run) {
        if run.opts.record_history {
            let y = &self.y;
            self.res.history.push(HistoryPoint {
                t_s: self.t,
                u_m: y[1],
                theta_rad: y[0],
                u_dot_m_s: y[3],
                theta_dot_rad_s: y[2],
                pivot: self.pivot as i8,
            });
        }
    }

    /// Back in full contact at the current time (the column keeps its motion).
    fn enter_contact(&mut self) {
        self.pivot = 0.0;
        self.y[2] = 0.0;
        self.contact_since = self.t;
    }

    /// Full contact, Eq. (4): the exact step to the end of the interval (the rigid
    /// column does not move), or to the uplift of Eq. (3) found inside it.
    fn contact_step(&mut self, run: &Run, iv: &Interval, events: &mut usize) -> Flow {
        let (t, dt) = (self.t, run.dt);
        let (u0, v0) = (self.y[1], self.y[3]);
        let tau = iv.t1 - t;
        let full = (tau - dt).abs() <= 1e-12 * dt;
        let ag_t = iv.ag(t);
        let step = |tau: f64| -> (f64, f64) {
            if run.rigid {
                (0.0, 0.0)
            } else if (tau - dt).abs() <= 1e-12 * dt && full {
                run.nj_full.step(u0, v0, ag_t, iv.a1)
            } else {
                NjCoefficients::new(run.w, run.zeta, tau).step(u0, v0, ag_t, iv.ag(t + tau))
            }
        };
        // Immediate lift (after a re-contact inside an interval).
        let mut lifted = None;
        if self.just_recontacted {
            self.just_recontacted = false;
            for s in [1.0, -1.0] {
                if run.lift(u0, v0, s, ag_t) > 0.0 {
                    lifted = Some((0.0, s, u0, v0));
                }
            }
        }
        let (u1, v1) = step(tau);
        let ag1 = iv.ag(t + tau);
        if lifted.is_none() && run.may_lift(u1, v1, ag1) {
            for s in [1.0, -1.0] {
                let g1 = run.lift(u1, v1, s, ag1);
                if g1 > 0.0 {
                    let g0 = run.lift(u0, v0, s, ag_t);
                    let tl = illinois(
                        |x| {
                            let (uu, vv) = step(x);
                            run.lift(uu, vv, s, iv.ag(t + x))
                        },
                        0.0,
                        tau,
                        g0,
                        g1,
                        1e-13 * dt.max(tau),
                    );
                    let (uu, vv) = step(tl);
                    lifted = Some((tl, s, uu, vv));
                }
            }
        }
        let (tend, ue, ve) = match lifted {
            Some((tl, _, uu, vv)) => (tl, uu, vv),
            None => (tau, u1, v1),
        };
        let res = &mut self.res;
        res.u_max_m = res.u_max_m.max(ue.abs());
        if tend > 0.0 && v0 * ve < 0.0 {
            res.u_max_m = res.u_max_m.max(hermite_interior_peak(u0, v0, ue, ve, tend));
        }
        self.y[1] = ue;
        self.y[3] = ve;
        self.t += tend;
        if let Some((_, s, _, _)) = lifted {
            *events += 1;
            self.pivot = s;
            self.y[0] = 0.0;
            self.y[2] = 0.0;
            self.flight_start = self.t;
            self.n_flights = 0;
            if self.res.uplift_time_s.is_none() {
                self.res.uplift_time_s = Some(self.t);
                self.res.class = ResponseClass::Rocking;
            }
            self.push(run);
        } else if self.t >= run.t_motion_end - 1e-9 * dt
            && self.t - self.contact_since.max(run.t_motion_end) >= run.settle - 1e-12
        {
            self.push(run);
            self.res.end_time_s = self.t;
            return Flow::End;
        }
        Flow::Continue
    }

    /// Rocking, Eqs. (1)-(2): one RK4 substep (or to the interval end), with the impact
    /// and overturning events located on its Hermite interpolant.
    fn rocking_step(&mut self, run: &Run, iv: &Interval, events: &mut usize) -> Flow {
        let (s, y, t) = (self.pivot, self.y, self.t);
        let model = &run.model;
        let mut h = run.h_rk.min(iv.t1 - t);
        let ag0 = iv.ag(t);
        let d0 = match self.cached.take() {
            Some(d) => d,
            None => model.deriv(&y, s, ag0),
        };
        let (mut y1, mut d1);
        loop {
            let ag1 = iv.ag(t + h);
            y1 = model.rk4(&y, s, h, ag0, ag1, &d0);
            d1 = model.deriv(&y1, s, ag1);
            // A lift-off from rest (s theta'' > 0) whose flight is shorter than the step:
            // shorten the step until theta has left 0, so that the flight is resolved
            // instead of being taken for a graze at zero time.
            let short_flight = y[0] == 0.0 && y[2] == 0.0 && s * d0[2] > 0.0 && s * y1[0] < 0.0;
            if !short_flight || h <= 1e-9 * run.h_rk {
                break;
            }
            h *= 0.5;
        }
        let event = locate_event(run, s, &y, &d0, &y1, &d1, h);
        let (ye, he_step) = match event {
            Some((x, _)) if x * h < h => {
                let hx = x * h;
                if hx > 0.0 { (model.rk4(&y, s, hx, ag0, iv.ag(t + hx), &d0), hx) } else { (y, 0.0) }
            }
            _ => (y1, h),
        };
        self.track_peaks(&ye, he_step);
        if event.is_none() {
            self.cached = Some(d1);
        }
        self.y = ye;
        self.t += he_step;
        match event {
            Some((_, Event::Overturn)) => {
                self.res.class = ResponseClass::Overturned;
                self.res.overturn_time_s = Some(self.t);
                self.push(run);
                self.res.end_time_s = self.t;
                Flow::End
            }
            Some((_, Event::Impact)) => {
                *events += 1;
                self.land(run, s);
                Flow::Continue
            }
            None => Flow::Continue,
        }
    }

    /// The peaks of u and theta on a step of length `h` from the current state to `ye`
    /// (the step's end and, where a velocity changes sign, the interpolant's interior
    /// peak).
    fn track_peaks(&mut self, ye: &State, h: f64) {
        if h > 0.0 {
            let (y, res) = (&self.y, &mut self.res);
            res.u_max_m = res.u_max_m.max(ye[1].abs());
            res.theta_max_rad = res.theta_max_rad.max(ye[0].abs());
            if y[3] * ye[3] < 0.0 {
                res.u_max_m = res.u_max_m.max(hermite_interior_peak(y[1], y[3], ye[1], ye[3], h));
            }
            if y[2] * ye[2] < 0.0 {
                res.theta_max_rad = res.theta_max_rad.max(hermite_interior_peak(y[0], y[2], ye[0], ye[2], h));
            }
        }
    }

    /// The footing lands on pivot `s`'s far corner at theta = 0: a graze back to full
    /// contact, or the impact of the rule (flat, or rocking on about the new corner;
    /// a decaying sequence of corner landings ends at its accumulation point).
    fn land(&mut self, run: &Run, s: f64) {
        self.y[0] = 0.0;
        // The state just before the jump, then (below) the state after it.
        self.push(run);
        let speed = self.y[2].abs();
        if speed < run.recontact {
            // Graze: back in full contact, the column keeps its motion.
            self.enter_contact();
            self.just_recontacted = true;
        } else {
            let (u, ud, thd) = (self.y[1], self.y[3], self.y[2]);
            let ke_before = run.model.kinetic(u, ud, thd, s);
            let imp = impact(run.bridge, run.opts.impact_rule, run.opts.column, u, ud, thd, s);
            self.res.impacts += 1;
            self.impact_speeds.push(speed);
            let ns = -s;
            let (ud_plus, thd_plus) = (imp.u_dot_m_s, imp.theta_dot_rad_s);
            let ke_after = run.model.kinetic(u, ud_plus, thd_plus, ns);
            if ke_after > ke_before * (1.0 + 1e-12) {
                self.res.energy_gain_impacts += 1;
            }
            self.y[3] = ud_plus;
            // The flight that just ended and the ratio test of a decaying sequence of
            // corner landings.
            let flight = self.t - self.flight_start;
            self.flight_start = self.t;
            let (mut truncated, mut rocks_on) = (false, false);
            if imp.landing == Landing::Corner && thd_plus.abs() >= run.recontact {
                self.flights.rotate_left(1);
                self.flights[3] = flight;
                self.n_flights += 1;
                // The remaining flights sum to less than the window: the footing is in
                // contact from their accumulation point on.
                truncated = zeno_accumulates(&self.flights, self.n_flights, run.zeno_window_s);
                rocks_on = !truncated;
            }
            if rocks_on {
                self.res.landings_corner += 1;
                self.pivot = ns;
                self.y[2] = thd_plus;
            } else {
                // Flat, too slow to rock on (below the re-contact speed), or the end of a
                // decaying sequence: full contact at once.
                self.res.landings_flat += 1;
                self.res.truncated_sequences += usize::from(truncated);
                self.n_flights = 0;
                self.enter_contact();
                self.just_recontacted = true;
            }
        }
        self.push(run);
    }

    /// The response: the peaks as ratios and the impact statistics.
    fn finish(mut self, run: &Run) -> RockingResponse {
        let res = &mut self.res;
        res.drift_ratio = res.u_max_m / run.model.he;
        res.theta_ratio = res.theta_max_rad / run.alpha;
        res.max_impact_speed_rad_s = self.impact_speeds.iter().cloned().fold(0.0, f64::max);
        res.impacts_1pct = self.impact_speeds.iter().filter(|&&v| v >= 0.01 * res.max_impact_speed_rad_s).count();
        self.res
    }
}

/// An event of the rocking phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Event {
    /// s theta reaches 0: the footing lands.
    Impact,
    /// The overturning function reaches 0.
    Overturn,
}

/// The first event on the RK4 step of length `h` from `y` (derivative `d0`) to `y1`
/// (`d1`) about pivot `s`, as a fraction of the step: impact (s theta from > 0 to <= 0,
/// or a flight shorter than the step) or overturning (O from < 0 to >= 0), each located
/// by Illinois on the Hermite interpolant.
fn locate_event(run: &Run, s: f64, y: &State, d0: &State, y1: &State, d1: &State, h: f64) -> Option<(f64, Event)> {
    let interp = |x: f64, i: usize| hermite(y[i], d0[i], y1[i], d1[i], h, x);
    let imp0 = s * y[0];
    let imp1 = s * y1[0];
    // O >= 0 needs tan|theta| >= (b - s u) / H_e: skip the trigonometry while |theta| <
    // alpha / 2 and s u < b / 2 (then tan|theta| < tan(alpha) / 2; the footing's
    // centroid, below the deck, needs a larger rotation still).
    let near = s * y1[0] > 0.5 * run.alpha || s * y1[1] > 0.5 * run.model.b;
    let (ov0, ov1) = if near {
        (run.model.overturn_fn(y[0], y[1], s), run.model.overturn_fn(y1[0], y1[1], s))
    } else {
        (-1.0, -1.0)
    };
    let mut event: Option<(f64, Event)> = None;
    if imp0 > 0.0 && imp1 <= 0.0 {
        let x = illinois(|x| s * interp(x, 0), 0.0, 1.0, imp0, imp1, 1e-14);
        event = Some((x, Event::Impact));
    } else if imp0 == 0.0 && s * d0[0] > 0.0 && imp1 < 0.0 {
        // A flight shorter than the step, from theta = 0 after a corner landing: the root
        // of s theta(x) / x, whose limit at x = 0 is s theta'(0) h > 0, excludes the start.
        let g = |x: f64| if x > 0.0 { s * interp(x, 0) / x } else { s * d0[0] * h };
        let x = illinois(g, 0.0, 1.0, g(0.0), imp1, 1e-14);
        event = Some((x, Event::Impact));
    } else if imp0 <= 0.0 && imp1 < 0.0 {
        // Started at theta = 0 at rest but fell back (a graze right after lift-off).
        event = Some((0.0, Event::Impact));
    }
    if ov0 < 0.0 && ov1 >= 0.0 {
        let x = illinois(|x| run.model.overturn_fn(interp(x, 0), interp(x, 1), s), 0.0, 1.0, ov0, ov1, 1e-14);
        if event.is_none_or(|(xe, _)| x < xe) {
            event = Some((x, Event::Overturn));
        }
    }
    event
}

#[cfg(test)]
mod tests {
    #[test]
    fn sin_cos_small_is_the_library_sin_cos() {
        for i in -2000..=2000 {
            let x = i as f64 * 0.6 / 2000.0;
            let (s, c) = super::sin_cos_small(x);
            assert!((s - x.sin()).abs() <= 1e-13 * x.sin().abs(), "{x}: {s} {}", x.sin());
            assert!((c - x.cos()).abs() <= 1e-15, "{x}");
        }
    }
}
