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
//! * Impact at theta = 0: the pivot switches s -> -s with u continuous and the angular
//!   momentum of the mass about the new pivot conserved,
//!   (H_e^2 + (u + s b)^2) theta'+ + H_e u'+ = (H_e^2 + u^2 - b^2) theta'- + H_e u'-.
//!   [`ImpactRule`] closes the jump.
//! * Re-contact: an impact leaving |theta'+| < 1e-4 f_r alpha (or a rotation about the new
//!   pivot of the wrong sign), or a return to theta = 0 slower than that (a graze), puts
//!   the bridge back in full contact.
//! * Overturning: H_e sin|theta| - (b - s u) cos(theta) >= 0.
//! * End: overturning, the end of motion plus a free-vibration tail, or full contact for
//!   1.5 T_n after the motion ended.

use crate::error::{DynamicsError, Result, invalid};
use crate::ground::GroundMotion;
use rockfrag_motions::{NjCoefficients, STANDARD_GRAVITY_M_S2 as G, hermite_interior_peak};

/// How the 2-DOF jump at impact is closed. The paper conserves the angular momentum of
/// the mass about the new pivot (Zhang et al. 2019) but does not say what fixes the
/// second velocity; with a massless footing no impulse reaches the mass, so any energy
/// loss is a modelling assumption.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImpactRule {
    /// u'+ = 0: the system rotates rigidly about the new pivot at the instant of impact
    /// (Housner 1963). The post-impact motion is the one of least kinetic energy with the
    /// conserved angular momentum, so an impact never gains energy. The default.
    #[default]
    Rigid,
    /// u'+ = u'-: the column keeps its velocity. Kinetic energy can rise at an impact when
    /// the column vibrates against the rotation; such impacts are counted.
    Udot,
}

impl std::str::FromStr for ImpactRule {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "rigid" => Ok(ImpactRule::Rigid),
            "udot" => Ok(ImpactRule::Udot),
            _ => Err(format!("unknown impact rule {s:?} (rigid or udot)")),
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
        Ok(RockingBridge { omega_n_rad_s, zeta_n, he_m, b_m })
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
    /// Impact rule.
    pub impact_rule: ImpactRule,
    /// RK4 substep size in the rocking phase as w_c h, with w_c = w_n / sin(alpha) the
    /// column frequency while rocking (and at least f_r); default 0.1 (RK4 phase error
    /// below 1e-7 per step).
    pub omega_h: f64,
    /// Free-vibration tail after the motion, s (default 30).
    pub tail_s: f64,
    /// Stop once in full contact this many T_n after the motion ended (default 1.5).
    pub settle_periods: f64,
    /// Re-contact threshold on |theta'| as a multiple of f_r alpha (default 1e-4).
    pub recontact_factor: f64,
    /// Keep the full time history (default false).
    pub record_history: bool,
}

impl Default for RockingOptions {
    fn default() -> Self {
        RockingOptions {
            impact_rule: ImpactRule::Rigid,
            omega_h: 0.1,
            tail_s: 30.0,
            settle_periods: 1.5,
            recontact_factor: 1e-4,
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
    /// Record intervals in which chattering micro-uplifts (more than 64 events) were
    /// ended by holding the footing in contact until the next sample.
    pub chatter_intervals: usize,
    /// Time history (empty unless requested).
    pub history: Vec<HistoryPoint>,
}

/// State [theta, u, theta', u'].
type State = [f64; 4];

struct Model {
    he: f64,
    b: f64,
    w2: f64,
    c_rock: f64,
}

impl Model {
    /// Derivative of the rocking state for pivot `s` under ground acceleration `ag`.
    #[inline]
    fn deriv(&self, y: &State, s: f64, ag: f64) -> State {
        let [th, u, thd, ud] = *y;
        let r = u - s * self.b;
        let (sn, cs) = th.sin_cos();
        let f1 = -2.0 * r * ud * thd + G * (self.he * sn + r * cs) - ag * (self.he * cs - r * sn);
        let f2 = thd * thd * r + G * sn - self.w2 * u - self.c_rock * ud - ag * cs;
        let thdd = (f1 - self.he * f2) / (r * r);
        let udd = f2 - self.he * thdd;
        [thd, ud, thdd, udd]
    }

    #[inline]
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

    /// Overturning function: >= 0 once the mass is over the active pivot.
    #[inline]
    fn overturn_fn(&self, th: f64, u: f64, s: f64) -> f64 {
        self.he * (s * th).sin() - (self.b - s * u) * th.cos()
    }

    /// Kinetic energy per unit mass relative to the ground, J/kg.
    fn kinetic(&self, u: f64, ud: f64, thd: f64, s: f64) -> f64 {
        let r = u - s * self.b;
        0.5 * (ud * ud + thd * thd * (self.he * self.he + r * r) + 2.0 * self.he * ud * thd)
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

const EVENT_LIMIT: usize = 400;
/// Events in one record interval after which the footing is held in contact (chatter).
const CHATTER_EVENTS: usize = 64;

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

/// Velocities just after an impact at theta = 0 on pivot `s` (the old pivot, +1 or -1):
/// returns (u'+, theta'+) from u, u'-, theta'- under `rule`, with the angular momentum of
/// the mass about the new pivot conserved:
/// (H_e^2 + (u + s b)^2) theta'+ + H_e u'+ = (H_e^2 + u^2 - b^2) theta'- + H_e u'-.
/// In the rigid limit (u = u' = 0) both rules give theta'+ / theta'- = cos(2 alpha).
pub fn impact_velocities(
    bridge: &RockingBridge,
    rule: ImpactRule,
    u: f64,
    u_dot: f64,
    theta_dot: f64,
    s: f64,
) -> (f64, f64) {
    let (he, b) = (bridge.he_m, bridge.b_m);
    let l = (he * he + u * u - b * b) * theta_dot + he * u_dot;
    let ud_plus = match rule {
        ImpactRule::Rigid => 0.0,
        ImpactRule::Udot => u_dot,
    };
    (ud_plus, (l - he * ud_plus) / (he * he + (u + s * b).powi(2)))
}

/// Kinetic energy per unit mass relative to the ground (J/kg) of the rocking state on
/// pivot `s`: (u'^2 + theta'^2 (H_e^2 + (u - s b)^2) + 2 H_e u' theta') / 2.
pub fn kinetic_energy(bridge: &RockingBridge, u: f64, u_dot: f64, theta_dot: f64, s: f64) -> f64 {
    let r = u - s * bridge.b_m;
    0.5 * (u_dot * u_dot
        + theta_dot * theta_dot * (bridge.he_m.powi(2) + r * r)
        + 2.0 * bridge.he_m * u_dot * theta_dot)
}

/// Total mechanical energy per unit mass (J/kg): kinetic energy relative to the ground,
/// gravity g Y with Y = H_e cos(theta) - (u - s b) sin(theta) the height of the mass, and
/// the column strain energy w_n^2 u^2 / 2. Conserved by undamped free rocking between
/// impacts.
pub fn mechanical_energy(bridge: &RockingBridge, p: &HistoryPoint) -> f64 {
    let s = if p.pivot != 0 { p.pivot as f64 } else { 1.0 };
    let r = p.u_m - s * bridge.b_m;
    let y = bridge.he_m * p.theta_rad.cos() - r * p.theta_rad.sin();
    kinetic_energy(bridge, p.u_m, p.u_dot_m_s, p.theta_dot_rad_s, s)
        + G * y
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
    let alpha = bridge.alpha_rad();
    let (he, b) = (bridge.he_m, bridge.b_m);
    let w = bridge.omega_n_rad_s;
    let zeta = bridge.zeta_n;
    let zeta_r = zeta * alpha.sin();
    let model = Model { he, b, w2: w * w, c_rock: 2.0 * zeta_r * w };
    let fr = bridge.fr_rad_s();
    let recontact = opts.recontact_factor * fr * alpha;
    let dt = motion.dt_s();
    let acc = motion.accel_m_s2();
    let n_motion = acc.len() - 1;
    let n_tail = (opts.tail_s / dt).ceil() as usize;
    let t_motion_end = n_motion as f64 * dt;
    let settle = opts.settle_periods * bridge.tn_s();
    let w_c = (w / alpha.sin()).max(fr);
    let nsub = ((dt * w_c / opts.omega_h).ceil() as usize).max(1);
    let h_rk = dt / nsub as f64;
    let nj_full = NjCoefficients::new(w, zeta, dt);
    let ag_at = |k: usize| if k <= n_motion { acc[k] } else { 0.0 };

    // F_s(zeta) for both damping values; lift toward s needs both positive.
    let lift_fn = |u: f64, ud: f64, s: f64| {
        let base = -G * (b - s * u);
        let f_n = s * he * (model.w2 * u + 2.0 * zeta * w * ud) + base;
        let f_r = s * he * (model.w2 * u + 2.0 * zeta_r * w * ud) + base;
        f_n.min(f_r)
    };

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
        chatter_intervals: 0,
        history: Vec::new(),
    };
    let mut impact_speeds: Vec<f64> = Vec::new();
    let mut y: State = [init.theta_rad, init.u_m, init.theta_dot_rad_s, init.u_dot_m_s];
    // 0: full contact; otherwise the active pivot sign.
    let mut pivot: f64 = if init.theta_rad != 0.0 { init.theta_rad.signum() } else { 0.0 };
    if pivot != 0.0 {
        res.class = ResponseClass::Rocking;
        res.uplift_time_s = Some(0.0);
        res.theta_max_rad = init.theta_rad.abs();
    }
    res.u_max_m = init.u_m.abs();
    let mut t = 0.0;
    let mut contact_since = 0.0f64;
    // Derivative at the current state, valid while rocking continues without events.
    let mut cached: Option<State> = None;
    // Set when full contact resumes inside an interval: check uplift at once.
    let mut just_recontacted = pivot == 0.0;
    let push = |res: &mut RockingResponse, t: f64, y: &State, pivot: f64| {
        if opts.record_history {
            res.history.push(HistoryPoint {
                t_s: t,
                u_m: y[1],
                theta_rad: y[0],
                u_dot_m_s: y[3],
                theta_dot_rad_s: y[2],
                pivot: pivot as i8,
            });
        }
    };
    push(&mut res, 0.0, &y, pivot);

    'intervals: for k in 0..n_motion + n_tail {
        let t0k = k as f64 * dt;
        let t1k = (k + 1) as f64 * dt;
        let (a0k, a1k) = (ag_at(k), ag_at(k + 1));
        let ag_lin = |tt: f64| a0k + (a1k - a0k) * ((tt - t0k) / dt).clamp(0.0, 1.0);
        let mut events = 0usize;
        while t < t1k - 1e-12 * dt {
            if events > EVENT_LIMIT {
                return Err(DynamicsError::EventChatter { time_s: t, limit: EVENT_LIMIT });
            }
            if events >= CHATTER_EVENTS && pivot != 0.0 {
                // Chatter: micro-uplifts driven by the column vibration, each shorter than
                // the step. Their speeds are near the re-contact threshold and their energy
                // negligible, so the footing is held in full contact for the rest of the
                // record interval (uplift is checked again from the next sample).
                pivot = 0.0;
                y[0] = 0.0;
                y[2] = 0.0;
                cached = None;
                contact_since = t;
                just_recontacted = false;
                res.chatter_intervals += 1;
                push(&mut res, t, &y, pivot);
                events = EVENT_LIMIT;
            }
            if pivot == 0.0 {
                // Full contact: exact step to the end of the interval.
                let tau = t1k - t;
                let full = (tau - dt).abs() <= 1e-12 * dt;
                let ag_t = ag_lin(t);
                let step = |tau: f64| -> (f64, f64) {
                    if (tau - dt).abs() <= 1e-12 * dt && full {
                        nj_full.step(y[1], y[3], ag_t, a1k)
                    } else {
                        NjCoefficients::new(w, zeta, tau).step(y[1], y[3], ag_t, ag_lin(t + tau))
                    }
                };
                // Immediate lift (after a re-contact inside an interval).
                let mut lifted = None;
                let chattering = events >= EVENT_LIMIT;
                if just_recontacted && !chattering {
                    just_recontacted = false;
                    for s in [1.0, -1.0] {
                        if lift_fn(y[1], y[3], s) > 0.0 {
                            lifted = Some((0.0, s, y[1], y[3]));
                        }
                    }
                }
                let (u1, v1) = step(tau);
                if lifted.is_none() && !chattering {
                    for s in [1.0, -1.0] {
                        let g1 = lift_fn(u1, v1, s);
                        if g1 > 0.0 {
                            let g0 = lift_fn(y[1], y[3], s);
                            let tl = illinois(
                                |x| {
                                    let (uu, vv) = step(x);
                                    lift_fn(uu, vv, s)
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
                res.u_max_m = res.u_max_m.max(ue.abs());
                if tend > 0.0 && y[3] * ve < 0.0 {
                    res.u_max_m = res.u_max_m.max(hermite_interior_peak(y[1], y[3], ue, ve, tend));
                }
                y[1] = ue;
                y[3] = ve;
                t += tend;
                if let Some((_, s, _, _)) = lifted {
                    events += 1;
                    pivot = s;
                    y[0] = 0.0;
                    y[2] = 0.0;
                    if res.uplift_time_s.is_none() {
                        res.uplift_time_s = Some(t);
                        res.class = ResponseClass::Rocking;
                    }
                    push(&mut res, t, &y, pivot);
                } else if t >= t_motion_end - 1e-9 * dt && t - contact_since.max(t_motion_end) >= settle - 1e-12 {
                    push(&mut res, t, &y, pivot);
                    res.end_time_s = t;
                    break 'intervals;
                }
            } else {
                // Rocking: one RK4 substep (or to the interval end), events on the interpolant.
                let s = pivot;
                let h = h_rk.min(t1k - t);
                let (ag0, ag1) = (ag_lin(t), ag_lin(t + h));
                let d0 = match cached.take() {
                    Some(d) => d,
                    None => model.deriv(&y, s, ag0),
                };
                let y1 = model.rk4(&y, s, h, ag0, ag1, &d0);
                let d1 = model.deriv(&y1, s, ag1);
                let interp = |x: f64, i: usize| hermite(y[i], d0[i], y1[i], d1[i], h, x);
                // Impact: s theta from > 0 to <= 0. Overturn: O from < 0 to >= 0.
                let imp0 = s * y[0];
                let imp1 = s * y1[0];
                // O >= 0 needs tan|theta| >= (b - s u) / H_e: skip the trigonometry while
                // |theta| < alpha / 2 and s u < b / 2 (then tan|theta| < tan(alpha) / 2).
                let near = s * y1[0] > 0.5 * alpha || s * y1[1] > 0.5 * b;
                let (ov0, ov1) = if near {
                    (model.overturn_fn(y[0], y[1], s), model.overturn_fn(y1[0], y1[1], s))
                } else {
                    (-1.0, -1.0)
                };
                let mut event: Option<(f64, u8)> = None;
                if imp0 > 0.0 && imp1 <= 0.0 {
                    let x = illinois(|x| s * interp(x, 0), 0.0, 1.0, imp0, imp1, 1e-14);
                    event = Some((x, 1));
                } else if imp0 <= 0.0 && imp1 < 0.0 {
                    // Started at theta = 0 but fell back (a graze right after lift-off).
                    event = Some((0.0, 1));
                }
                if ov0 < 0.0 && ov1 >= 0.0 {
                    let x = illinois(|x| model.overturn_fn(interp(x, 0), interp(x, 1), s), 0.0, 1.0, ov0, ov1, 1e-14);
                    if event.is_none_or(|(xe, _)| x < xe) {
                        event = Some((x, 2));
                    }
                }
                let (ye, he_step) = match event {
                    Some((x, _)) if x * h < h => {
                        let hx = x * h;
                        if hx > 0.0 { (model.rk4(&y, s, hx, ag0, ag_lin(t + hx), &d0), hx) } else { (y, 0.0) }
                    }
                    _ => (y1, h),
                };
                // Peaks on the (possibly shortened) step.
                if he_step > 0.0 {
                    res.u_max_m = res.u_max_m.max(ye[1].abs());
                    res.theta_max_rad = res.theta_max_rad.max(ye[0].abs());
                    if y[3] * ye[3] < 0.0 {
                        res.u_max_m = res.u_max_m.max(hermite_interior_peak(y[1], y[3], ye[1], ye[3], he_step));
                    }
                    if y[2] * ye[2] < 0.0 {
                        res.theta_max_rad =
                            res.theta_max_rad.max(hermite_interior_peak(y[0], y[2], ye[0], ye[2], he_step));
                    }
                }
                if event.is_none() {
                    cached = Some(d1);
                }
                y = ye;
                t += he_step;
                match event {
                    Some((_, 2)) => {
                        res.class = ResponseClass::Overturned;
                        res.overturn_time_s = Some(t);
                        push(&mut res, t, &y, pivot);
                        res.end_time_s = t;
                        break 'intervals;
                    }
                    Some((_, 1)) => {
                        events += 1;
                        y[0] = 0.0;
                        // The state just before the jump, then (below) the state after it.
                        push(&mut res, t, &y, pivot);
                        let speed = y[2].abs();
                        if speed < recontact {
                            // Graze: back in full contact, the column keeps its motion.
                            pivot = 0.0;
                            y[2] = 0.0;
                            contact_since = t;
                            just_recontacted = true;
                        } else {
                            let u = y[1];
                            let ke_before = model.kinetic(u, y[3], y[2], s);
                            let (ud_plus, thd_plus) = impact_velocities(bridge, opts.impact_rule, u, y[3], y[2], s);
                            res.impacts += 1;
                            impact_speeds.push(speed);
                            let ns = -s;
                            let ke_after = model.kinetic(u, ud_plus, thd_plus, ns);
                            if ke_after > ke_before * (1.0 + 1e-12) {
                                res.energy_gain_impacts += 1;
                            }
                            y[3] = ud_plus;
                            if thd_plus.abs() < recontact || thd_plus * ns <= 0.0 {
                                pivot = 0.0;
                                y[2] = 0.0;
                                contact_since = t;
                                just_recontacted = true;
                            } else {
                                pivot = ns;
                                y[2] = thd_plus;
                            }
                        }
                        push(&mut res, t, &y, pivot);
                    }
                    _ => {}
                }
            }
        }
        if t >= t1k - 1e-12 * dt {
            t = t1k;
        }
        if opts.record_history {
            push(&mut res, t, &y, pivot);
        }
        res.end_time_s = t;
    }
    res.drift_ratio = res.u_max_m / he;
    res.theta_ratio = res.theta_max_rad / alpha;
    res.max_impact_speed_rad_s = impact_speeds.iter().cloned().fold(0.0, f64::max);
    res.impacts_1pct = impact_speeds.iter().filter(|&&v| v >= 0.01 * res.max_impact_speed_rad_s).count();
    Ok(res)
}
