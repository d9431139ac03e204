//! The as-built bridge: the same deck mass on a fixed-base nonlinear column.
//!
//! Mass-normalised equation u'' + 2 zeta w_n u' + q(u) = -u_g'', where the restoring
//! force per unit mass q follows a hysteresis rule with initial stiffness w_n^2, yield
//! displacement u_y (yield force w_n^2 u_y) and post-yield stiffness ratio b_h. Viscous
//! damping 2 zeta w_n is proportional to the initial stiffness.
//!
//! Integration: Newmark's average-acceleration method (gamma = 1/2, beta = 1/4) with
//! Newton iterations on the residual, safeguarded by bisection (the residual is monotone
//! in u because every tangent is >= 0). Substeps: h <= T_n / 100 and h <= dt, so the
//! period error of the method, (w h)^2 / 12, stays below 0.04 % and peaks converge to
//! well under 1 %.

use crate::error::{DynamicsError, Result, invalid};
use crate::ground::GroundMotion;

/// Hysteresis rule of the column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Hysteresis {
    /// Bilinear with kinematic hardening: the rule of OpenSees' `Steel01` without
    /// isotropic hardening (a1 = a2 = a3 = a4 = 0), so results can be checked against it.
    #[default]
    Bilinear,
    /// Stiffness-degrading rule for reinforced-concrete columns: the modified Clough model
    /// (Clough and Johnston 1966; Mahin and Bertero 1976). Bilinear backbone (trilinear
    /// with an uncracked branch, [`Cracking`], origin-oriented before the first yield);
    /// unloading with the effective stiffness w_n^2; reloading aims at the peak point of
    /// the backbone reached so far in the loading direction.
    Degrading,
}

impl std::str::FromStr for Hysteresis {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "bilinear" => Ok(Hysteresis::Bilinear),
            "degrading" => Ok(Hysteresis::Degrading),
            _ => Err(format!("unknown hysteresis {s:?} (bilinear or degrading)")),
        }
    }
}

/// A validated fixed-base nonlinear column.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FixedBaseColumn {
    /// Initial circular frequency w_n, rad/s.
    pub omega_n_rad_s: f64,
    /// Viscous damping ratio.
    pub zeta: f64,
    /// Effective height H_e, m (for the drift ratio).
    pub he_m: f64,
    /// Yield displacement u_y, m.
    pub uy_m: f64,
    /// Post-yield stiffness ratio b_h in [0, 1].
    pub post_yield_ratio: f64,
    /// Hysteresis rule.
    pub hysteresis: Hysteresis,
    /// P-Delta: the geometric stiffness per unit mass P / (m h), 1/s^2, subtracted from
    /// every tangent (0: none; g / h for an axial load equal to the deck weight).
    #[serde(default)]
    pub p_delta_1_s2: f64,
    /// Strength loss past the peak of the backbone (the degrading rule only; None: the
    /// bilinear backbone of `uy_m` and `post_yield_ratio` throughout).
    #[serde(default)]
    pub softening: Option<Softening>,
    /// The uncracked branch of the backbone (the degrading rule only; None: the
    /// backbone starts at w_n^2 from the origin).
    #[serde(default)]
    pub cracking: Option<Cracking>,
}

/// The uncracked branch of a backbone calibrated to a pushover (issue 44): stiffness
/// w_0^2 (above w_n^2) from the origin to the cracking drift `u_crack_m`, then a straight
/// line to the yield point (u_y, w_n^2 u_y). Until the column first yields it is
/// origin-oriented on that trilinear backbone (elastic at w_0^2 below the cracking drift,
/// then along the secant to the largest drift reached: cracks open and close, the steel
/// is elastic, nothing is dissipated but by the viscous damping); from the first yield
/// on, the modified-Clough rule with the effective stiffness w_n^2 (unloading).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cracking {
    /// Uncracked circular frequency w_0, rad/s (> w_n).
    pub omega_0_rad_s: f64,
    /// Cracking drift u_c, m (0 < u_c, and w_0^2 u_c below w_n^2 u_y).
    pub u_crack_m: f64,
}

/// The descending branch of a backbone calibrated to a pushover: hardening
/// (`post_yield_ratio`) from u_y to `u_peak_m`, then a straight line to
/// (`u_residual_m`, `residual_ratio` times the peak force), then flat.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Softening {
    /// Displacement at the peak force, m (>= u_y).
    pub u_peak_m: f64,
    /// Displacement where the residual strength is reached, m (> u_peak_m).
    pub u_residual_m: f64,
    /// Residual force over the peak force, in [0, 1].
    pub residual_ratio: f64,
}

impl FixedBaseColumn {
    /// The column with P-Delta: geometric stiffness per unit mass `p_over_mh_1_s2`
    /// (P / (m h), 1/s^2; >= 0 and below w_n^2).
    pub fn with_p_delta(mut self, p_over_mh_1_s2: f64) -> Result<FixedBaseColumn> {
        if !(p_over_mh_1_s2.is_finite() && p_over_mh_1_s2 >= 0.0 && p_over_mh_1_s2 < self.omega_n_rad_s.powi(2)) {
            return Err(invalid("p_delta_1_s2", p_over_mh_1_s2, "must lie in [0, w_n^2): the column buckles"));
        }
        self.p_delta_1_s2 = p_over_mh_1_s2;
        Ok(self)
    }

    /// The column checked as its constructors check it (a column read from a file or
    /// built field by field): `new`, then P-Delta, softening and the uncracked branch.
    pub fn validated(&self) -> Result<FixedBaseColumn> {
        let c = FixedBaseColumn::new(
            self.omega_n_rad_s,
            self.zeta,
            self.he_m,
            self.uy_m,
            self.post_yield_ratio,
            self.hysteresis,
        )?
        .with_p_delta(self.p_delta_1_s2)?;
        let c = match self.softening {
            Some(s) => c.with_softening(s)?,
            None => c,
        };
        match self.cracking {
            Some(k) => c.with_cracking(k),
            None => Ok(c),
        }
    }

    /// The column with the uncracked branch `c` (degrading rule only; [`Cracking`]).
    pub fn with_cracking(mut self, c: Cracking) -> Result<FixedBaseColumn> {
        if self.hysteresis != Hysteresis::Degrading {
            return Err(invalid("cracking", c.u_crack_m, "an uncracked branch needs the degrading rule"));
        }
        if !(c.omega_0_rad_s.is_finite() && c.omega_0_rad_s > self.omega_n_rad_s) {
            return Err(invalid("omega_0_rad_s", c.omega_0_rad_s, "the uncracked column is stiffer than w_n"));
        }
        let qy = self.omega_n_rad_s.powi(2) * self.uy_m;
        if !(c.u_crack_m.is_finite() && c.u_crack_m > 0.0 && c.omega_0_rad_s.powi(2) * c.u_crack_m < qy) {
            return Err(invalid("u_crack_m", c.u_crack_m, "the cracking force must lie below the yield force"));
        }
        self.cracking = Some(c);
        Ok(self)
    }

    /// The column with the descending branch `s` (degrading rule only).
    pub fn with_softening(mut self, s: Softening) -> Result<FixedBaseColumn> {
        if self.hysteresis != Hysteresis::Degrading {
            return Err(invalid("softening", s.u_peak_m, "strength loss needs the degrading rule"));
        }
        if !(s.u_peak_m.is_finite() && s.u_peak_m >= self.uy_m) {
            return Err(invalid("u_peak_m", s.u_peak_m, "the peak lies at or beyond the yield displacement"));
        }
        if !(s.u_residual_m.is_finite() && s.u_residual_m > s.u_peak_m) {
            return Err(invalid("u_residual_m", s.u_residual_m, "the residual lies beyond the peak"));
        }
        if !(s.residual_ratio.is_finite() && (0.0..=1.0).contains(&s.residual_ratio)) {
            return Err(invalid("residual_ratio", s.residual_ratio, "must lie in [0, 1]"));
        }
        self.softening = Some(s);
        Ok(self)
    }
    /// Checks every parameter.
    pub fn new(
        omega_n_rad_s: f64,
        zeta: f64,
        he_m: f64,
        uy_m: f64,
        post_yield_ratio: f64,
        hysteresis: Hysteresis,
    ) -> Result<FixedBaseColumn> {
        if !(omega_n_rad_s.is_finite() && omega_n_rad_s > 0.0) {
            return Err(invalid("omega_n_rad_s", omega_n_rad_s, "must be positive"));
        }
        if !(zeta.is_finite() && (0.0..1.0).contains(&zeta)) {
            return Err(invalid("zeta", zeta, "the damping ratio must lie in [0, 1)"));
        }
        if !(he_m.is_finite() && he_m > 0.0) {
            return Err(invalid("he_m", he_m, "must be positive"));
        }
        if !(uy_m.is_finite() && uy_m > 0.0) {
            return Err(invalid("uy_m", uy_m, "the yield displacement must be positive"));
        }
        if !(post_yield_ratio.is_finite() && (0.0..=1.0).contains(&post_yield_ratio)) {
            return Err(invalid("post_yield_ratio", post_yield_ratio, "must lie in [0, 1]"));
        }
        Ok(FixedBaseColumn {
            omega_n_rad_s,
            zeta,
            he_m,
            uy_m,
            post_yield_ratio,
            hysteresis,
            p_delta_1_s2: 0.0,
            softening: None,
            cracking: None,
        })
    }
}

/// Result of a fixed-base analysis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FixedBaseResponse {
    /// Peak |u|, m.
    pub u_max_m: f64,
    /// u_max / H_e.
    pub drift_ratio: f64,
    /// u_max / u_y.
    pub ductility: f64,
    /// Residual drift: the displacement at rest after elastic unloading from the final
    /// state, u_end - q_end / w_n^2, m (signed).
    pub residual_m: f64,
    /// The drift passed 15 % (possible with P-Delta and strength loss): the analysis
    /// stopped there.
    #[serde(default)]
    pub collapsed: bool,
}

/// Committed state of a hysteresis rule (per unit mass).
#[derive(Debug, Clone, Copy)]
pub(crate) struct HystState {
    u: f64,
    pub(crate) q: f64,
    /// Largest and smallest displacement reached on the backbone (degrading rule).
    umax: f64,
    umin: f64,
    /// Zero-force points where the last reloading toward + and - started.
    uzp: f64,
    uzn: f64,
    /// Largest |u| reached before the column first yields (the uncracked branch only).
    upk: f64,
}

impl HystState {
    /// A placeholder for columns without hysteresis (never read).
    pub(crate) const UNUSED: HystState =
        HystState { u: 0.0, q: 0.0, umax: 0.0, umin: 0.0, uzp: 0.0, uzn: 0.0, upk: 0.0 };
}

#[derive(Debug, Clone, Copy)]
pub(crate) struct Hyst {
    k0: f64,
    qy: f64,
    uy: f64,
    bk: f64,
    rule: Hysteresis,
    /// (u_peak, q_peak, u_res, q_res, descending slope) of the softening branch.
    soft: Option<(f64, f64, f64, f64, f64)>,
    /// (w_0^2, u_c, slope from the cracking point to the yield point) of the uncracked
    /// branch.
    crack: Option<(f64, f64, f64)>,
}

impl Hyst {
    pub(crate) fn new(col: &FixedBaseColumn) -> Hyst {
        let k0 = col.omega_n_rad_s * col.omega_n_rad_s;
        let (qy, bk) = (k0 * col.uy_m, col.post_yield_ratio * k0);
        let soft = col.softening.map(|s| {
            let qp = qy + bk * (s.u_peak_m - col.uy_m);
            let qr = s.residual_ratio * qp;
            (s.u_peak_m, qp, s.u_residual_m, qr, (qr - qp) / (s.u_residual_m - s.u_peak_m))
        });
        let crack = col.cracking.filter(|_| col.hysteresis == Hysteresis::Degrading).map(|c| {
            let kc = c.omega_0_rad_s * c.omega_0_rad_s;
            (kc, c.u_crack_m, (qy - kc * c.u_crack_m) / (col.uy_m - c.u_crack_m))
        });
        Hyst { k0, qy, uy: col.uy_m, bk, rule: col.hysteresis, soft, crack }
    }

    /// Tangent of the backbone at `u`.
    fn backbone_tangent(&self, u: f64) -> f64 {
        let a = u.abs();
        match self.soft {
            Some((up, _, ur, _, ks)) if a > up => {
                if a < ur {
                    ks
                } else {
                    0.0
                }
            }
            _ if a > self.uy => self.bk,
            _ => match self.crack {
                Some((_, uc, k1)) if a > uc => k1,
                Some((kc, _, _)) => kc,
                None => self.k0,
            },
        }
    }

    pub(crate) fn initial(&self) -> HystState {
        HystState { u: 0.0, q: 0.0, umax: self.uy, umin: -self.uy, uzp: 0.0, uzn: 0.0, upk: 0.0 }
    }

    fn backbone(&self, u: f64) -> f64 {
        let a = u.abs();
        if let Some((up, qp, ur, qr, ks)) = self.soft
            && a > up
        {
            return u.signum() * if a < ur { qp + ks * (a - up) } else { qr };
        }
        if a > self.uy {
            return u.signum() * (self.qy + self.bk * (a - self.uy));
        }
        match self.crack {
            Some((kc, uc, k1)) if a > uc => u.signum() * (kc * uc + k1 * (a - uc)),
            Some((kc, _, _)) => kc * u,
            None => self.k0 * u,
        }
    }

    /// Trial force and tangent at displacement `u` from the committed state `c`.
    pub(crate) fn trial(&self, c: &HystState, u: f64) -> (f64, f64, HystState) {
        let du = u - c.u;
        let mut n = *c;
        n.u = u;
        match self.rule {
            Hysteresis::Bilinear => {
                // Steel01 (kinematic): elastic predictor clamped between the bounding lines
                // q = b k0 u -/+ (1 - b) q_y.
                let qt = c.q + self.k0 * du;
                let hi = self.bk * u + (self.qy - self.bk * self.uy);
                let lo = self.bk * u - (self.qy - self.bk * self.uy);
                let (q, k) = if qt > hi {
                    (hi, self.bk)
                } else if qt < lo {
                    (lo, self.bk)
                } else {
                    (qt, self.k0)
                };
                n.q = q;
                (q, k, n)
            }
            Hysteresis::Degrading => {
                // Before the first yield, with an uncracked branch: origin-oriented on the
                // trilinear backbone (the secant to the largest drift reached, w_0^2 until
                // the cracking drift), from the first yield on the modified-Clough rule.
                if let Some((_, uc, _)) = self.crack
                    && c.umax <= self.uy
                    && c.umin >= -self.uy
                {
                    let a = u.abs();
                    let pk = c.upk.max(uc);
                    if a <= pk {
                        let ks = self.backbone(pk) / pk;
                        n.q = ks * u;
                        return (n.q, ks, n);
                    }
                    n.upk = a.min(self.uy);
                    n.q = self.backbone(u);
                    if u > self.uy {
                        n.umax = u;
                    } else if u < -self.uy {
                        n.umin = u;
                    }
                    return (n.q, self.backbone_tangent(u), n);
                }
                let qa = c.q + self.k0 * du;
                if du >= 0.0 {
                    let uzp = if c.q < 0.0 { c.u - c.q / self.k0 } else { c.uzp };
                    let target = self.backbone(c.umax);
                    // Where the previous peak is no farther than an elastic reload from the
                    // zero-force point (or behind it), reloading is elastic up to the
                    // backbone: the degraded line may never be stiffer than k0.
                    let direct = (c.umax - uzp) * self.k0 <= target;
                    let (g, kg) = if u >= c.umax || direct {
                        (self.backbone(u), self.backbone_tangent(u))
                    } else {
                        let slope = target / (c.umax - uzp);
                        let line = slope * (u - uzp);
                        // The reload line never crosses the positive backbone.
                        let bb = self.backbone(u);
                        if u <= 0.0 || line < bb { (line, slope) } else { (bb, self.backbone_tangent(u)) }
                    };
                    let (q, k) = if qa <= g { (qa, self.k0) } else { (g, kg) };
                    n.q = q;
                    n.uzp = uzp;
                    // The peak moves only along the backbone.
                    if u > c.umax && q >= self.backbone(u) * (1.0 - 1e-12) {
                        n.umax = u;
                    }
                    (q, k, n)
                } else {
                    let uzn = if c.q > 0.0 { c.u - c.q / self.k0 } else { c.uzn };
                    let target = self.backbone(c.umin);
                    let direct = (uzn - c.umin) * self.k0 <= -target;
                    let (g, kg) = if u <= c.umin || direct {
                        (self.backbone(u), self.backbone_tangent(u))
                    } else {
                        let slope = target / (c.umin - uzn);
                        let line = slope * (u - uzn);
                        let bb = self.backbone(u);
                        if u >= 0.0 || line > bb { (line, slope) } else { (bb, self.backbone_tangent(u)) }
                    };
                    let (q, k) = if qa >= g { (qa, self.k0) } else { (g, kg) };
                    n.q = q;
                    n.uzn = uzn;
                    if u < c.umin && q <= self.backbone(u) * (1.0 - 1e-12) {
                        n.umin = u;
                    }
                    (q, k, n)
                }
            }
        }
    }
}

/// The Newmark substeps of a record interval `dt_s` for a column of circular frequency
/// `omega_n_rad_s`: h <= T_n / 100 (module docs).
pub(crate) fn sdof_substeps(omega_n_rad_s: f64, dt_s: f64) -> usize {
    let tn = 2.0 * std::f64::consts::PI / omega_n_rad_s;
    ((dt_s / (tn / 100.0)).ceil() as usize).max(1)
}

/// The state of the SDOF column between Newmark steps: drift u (m), velocity v (m/s),
/// relative acceleration a (m/s^2) and the committed hysteresis.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NewmarkState {
    pub(crate) u: f64,
    pub(crate) v: f64,
    pub(crate) a: f64,
    pub(crate) st: HystState,
}

/// The SDOF column's equation of motion: its hysteresis, the P-Delta geometric stiffness
/// per unit mass and the damping coefficient 2 zeta w_n (1/s, initial stiffness
/// proportional). Shared by [`simulate_fixed_base`] and the rocking bridge's hysteretic
/// column (`crate::rocking`), so that the two integrate full contact alike.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sdof {
    pub(crate) hy: Hyst,
    pub(crate) kpd: f64,
    pub(crate) c: f64,
}

impl Sdof {
    pub(crate) fn new(col: &FixedBaseColumn) -> Sdof {
        Sdof { hy: Hyst::new(col), kpd: col.p_delta_1_s2, c: 2.0 * col.zeta * col.omega_n_rad_s }
    }

    /// The lateral force per unit mass at drift `u` from the committed state `st`: the
    /// hysteresis minus P-Delta, q(u) - (P / (m h)) u, m/s^2.
    #[inline(always)]
    pub(crate) fn force(&self, st: &HystState, u: f64) -> f64 {
        self.hy.trial(st, u).0 - self.kpd * u
    }

    /// The force of a state whose hysteresis is committed at its own drift.
    #[inline(always)]
    pub(crate) fn force_at(&self, s: &NewmarkState) -> f64 {
        s.st.q - self.kpd * s.u
    }

    /// One step of Newmark's average-acceleration method (module docs) of length `h` to
    /// the ground acceleration `ag` at its end, the hysteresis committed at the new drift;
    /// None when Newton and bisection do not converge.
    pub(crate) fn step(&self, s: &NewmarkState, h: f64, ag: f64) -> Option<NewmarkState> {
        let (hy, kpd, c) = (&self.hy, self.kpd, self.c);
        let (u, v, a, st) = (s.u, s.v, s.a, s.st);
        let (a1, a2) = (4.0 / (h * h), 2.0 / h);
        // Residual R(x) = a(x) + c v(x) + q(x) + ag, monotone increasing in x.
        let resid = |x: f64| {
            let an = a1 * (x - u) - 4.0 / h * v - a;
            let vn = a2 * (x - u) - v;
            let (q, kt, ns) = hy.trial(&st, x);
            (an + c * vn + q - kpd * x + ag, a1 + c * a2 + kt - kpd, ns)
        };
        let scale = hy.qy.max(ag.abs()).max(1e-12);
        let mut x = u + h * v;
        let mut ok = false;
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        // Newton first; once the root is bracketed and Newton has had 8 tries (it can
        // cycle between the branches of a piecewise-linear rule), bisection. The
        // residual is monotone in x, so the bracket always closes on the solution.
        let mut accepted: Option<HystState> = None;
        for it in 0..200 {
            let (r, kt, ns) = resid(x);
            if r.abs() <= 1e-11 * scale {
                ok = true;
                accepted = Some(ns);
                break;
            }
            if r > 0.0 {
                hi = hi.min(x);
            } else {
                lo = lo.max(x);
            }
            let bracketed = lo.is_finite() && hi.is_finite();
            if bracketed && hi - lo <= 1e-14 * (1.0 + x.abs()) {
                x = 0.5 * (lo + hi);
                ok = true;
                break;
            }
            let newton = x - r / kt;
            if (newton - x).abs() <= 1e-15 * (1.0 + x.abs()) {
                // Stagnation at round-off: the residual is as small as it gets.
                ok = true;
                break;
            }
            x = if bracketed && (it >= 8 || !(newton > lo && newton < hi)) { 0.5 * (lo + hi) } else { newton };
        }
        if !ok {
            return None;
        }
        let an = a1 * (x - u) - 4.0 / h * v - a;
        let vn = a2 * (x - u) - v;
        let st = match accepted {
            Some(ns) => ns,
            None => hy.trial(&st, x).2,
        };
        Some(NewmarkState { u: x, v: vn, a: an, st })
    }
}

/// Drift ratio at which the SDOF column has collapsed (as the fibre column's default).
pub const COLLAPSE_DRIFT: f64 = 0.15;

/// Runs the fixed-base nonlinear analysis of `col` under `motion`, followed by a
/// free-vibration tail of `tail_s` seconds (the residual drift is read at its end).
pub fn simulate_fixed_base(col: &FixedBaseColumn, motion: &GroundMotion, tail_s: f64) -> Result<FixedBaseResponse> {
    if !(tail_s.is_finite() && tail_s >= 0.0) {
        return Err(invalid("tail_s", tail_s, "must be non-negative"));
    }
    let sd = Sdof::new(col);
    let mut collapsed = false;
    let dt = motion.dt_s();
    let acc = motion.accel_m_s2();
    let nsub = sdof_substeps(col.omega_n_rad_s, dt);
    let h = dt / nsub as f64;
    let n_motion = acc.len() - 1;
    let n_tail = (tail_s / dt).ceil() as usize;
    let mut s = NewmarkState { u: 0.0, v: 0.0, a: -acc[0], st: sd.hy.initial() };
    let mut umax = 0.0f64;
    'steps: for k in 0..n_motion + n_tail {
        let (g0, g1) = (if k <= n_motion { acc[k] } else { 0.0 }, if k < n_motion { acc[k + 1] } else { 0.0 });
        for j in 0..nsub {
            let ag = g0 + (g1 - g0) * (j + 1) as f64 / nsub as f64;
            let n = sd
                .step(&s, h, ag)
                .ok_or(DynamicsError::NoConvergence { time_s: k as f64 * dt + (j + 1) as f64 * h })?;
            // Peak between steps from the cubic Hermite of (u, v).
            umax = umax.max(n.u.abs());
            if s.v * n.v < 0.0 {
                umax = umax.max(rockfrag_motions::hermite_interior_peak(s.u, s.v, n.u, n.v, h));
            }
            s = n;
            if umax > COLLAPSE_DRIFT * col.he_m {
                collapsed = true;
                break 'steps;
            }
        }
    }
    let (u, st, hy) = (s.u, s.st, &sd.hy);
    let residual = u - st.q / hy.k0;
    Ok(FixedBaseResponse {
        u_max_m: umax,
        drift_ratio: umax / col.he_m,
        ductility: umax / col.uy_m,
        residual_m: residual,
        collapsed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn col(rule: Hysteresis) -> FixedBaseColumn {
        FixedBaseColumn::new(10.0, 0.05, 8.0, 0.01, 0.1, rule).unwrap()
    }

    /// Elastic P-Delta: the restoring force w_n^2 u - (g/h) u is an elastic oscillator of
    /// w_eff^2 = w_n^2 - g/h with damping 2 zeta w_n, i.e. ratio zeta w_n / w_eff.
    #[test]
    fn elastic_p_delta_is_the_softened_oscillator() {
        let g = 9.80665;
        let m = GroundMotion::pulse(crate::PulseShape::Sine, 2.0, 6.0).unwrap();
        let (w, z, h) = (4.0, 0.05, 8.0);
        let a = FixedBaseColumn::new(w, z, h, 10.0, 0.0, Hysteresis::Bilinear).unwrap().with_p_delta(g / h).unwrap();
        let we = (w * w - g / h).sqrt();
        let b = FixedBaseColumn::new(we, z * w / we, h, 10.0, 0.0, Hysteresis::Bilinear).unwrap();
        let (ra, rb) = (simulate_fixed_base(&a, &m, 5.0).unwrap(), simulate_fixed_base(&b, &m, 5.0).unwrap());
        assert_relative_eq!(ra.u_max_m, rb.u_max_m, max_relative = 2e-3);
        // P-Delta makes the column softer: a larger peak than without it.
        let c = FixedBaseColumn::new(w, z, h, 10.0, 0.0, Hysteresis::Bilinear).unwrap();
        assert!(ra.u_max_m > simulate_fixed_base(&c, &m, 5.0).unwrap().u_max_m);
        assert!(a.with_p_delta(w * w).is_err(), "a geometric stiffness beyond w_n^2 buckles");
    }

    /// The uncracked branch by hand: w_n = 10 (k_e = 100), u_y = 0.01 (q_y = 1), w_0 = 20
    /// (k_c = 400) to u_c = 0.001 (q_c = 0.4), then the line to (0.01, 1) of slope
    /// 0.6 / 0.009. Before the first yield the column is origin-oriented (back through
    /// zero on the secant to its largest drift, no residual); past the yield the
    /// modified-Clough rule unloads at k_e. The checks refuse what is not a trilinear.
    #[test]
    fn uncracked_branch_by_hand() {
        let c = FixedBaseColumn::new(10.0, 0.05, 8.0, 0.01, 0.0, Hysteresis::Degrading)
            .unwrap()
            .with_cracking(Cracking { omega_0_rad_s: 20.0, u_crack_m: 0.001 })
            .unwrap();
        let hy = Hyst::new(&c);
        let k1 = 0.6 / 0.009;
        for (u, q) in [(0.0005, 0.2), (0.001, 0.4), (0.004, 0.4 + k1 * 0.003), (-0.01, -1.0), (0.02, 1.0)] {
            assert_relative_eq!(hy.backbone(u), q, max_relative = 1e-12);
        }
        let mut st = hy.initial();
        let mut go = |u: f64| {
            let (q, k, n) = hy.trial(&st, u);
            st = n;
            (q, k)
        };
        assert_relative_eq!(go(0.0008).0, 0.32, max_relative = 1e-12);
        let (q, k) = go(0.004);
        assert_relative_eq!(q, 0.4 + k1 * 0.003, max_relative = 1e-12);
        assert_relative_eq!(k, k1, max_relative = 1e-12);
        // Unloading and reversing before the yield: the secant to the peak (0.004, q).
        let ks = q / 0.004;
        assert_relative_eq!(go(0.002).0, ks * 0.002, max_relative = 1e-12);
        assert_relative_eq!(go(0.0).0, 0.0, epsilon = 1e-15);
        assert_relative_eq!(go(-0.003).0, -ks * 0.003, max_relative = 1e-12);
        // Past the yield, then unloading at k_e = 100 from the backbone's plateau.
        assert_relative_eq!(go(0.015).0, 1.0, max_relative = 1e-12);
        let (q, k) = go(0.012);
        assert_relative_eq!(q, 1.0 - 100.0 * 0.003, max_relative = 1e-12);
        assert_relative_eq!(k, 100.0, max_relative = 1e-12);
        // What is refused.
        let bad = |w0: f64, uc: f64| c.with_cracking(Cracking { omega_0_rad_s: w0, u_crack_m: uc }).is_err();
        assert!(bad(9.0, 0.001) && bad(20.0, 0.0025) && bad(20.0, -0.001), "w_0 <= w_n or q_c >= q_y or u_c <= 0");
        assert_eq!(c.validated().unwrap(), c);
        let built = FixedBaseColumn { cracking: Some(Cracking { omega_0_rad_s: 20.0, u_crack_m: 0.0025 }), ..c };
        assert!(built.validated().is_err(), "a column built field by field is checked as its constructors check it");
        let bil = FixedBaseColumn::new(10.0, 0.05, 8.0, 0.01, 0.0, Hysteresis::Bilinear).unwrap();
        assert!(bil.with_cracking(Cracking { omega_0_rad_s: 20.0, u_crack_m: 0.001 }).is_err());
    }

    /// The calibrated backbone with strength loss: a slow monotonic push follows it
    /// (force per unit mass by hand at the plateau, on the descending line and at the
    /// residual), and the column collapses when the residual strength cannot hold P-Delta.
    #[test]
    fn softening_backbone_by_hand_and_collapse_under_p_delta() {
        let c = FixedBaseColumn::new(10.0, 0.05, 8.0, 0.01, 0.0, Hysteresis::Degrading)
            .unwrap()
            .with_softening(Softening { u_peak_m: 0.03, u_residual_m: 0.09, residual_ratio: 0.4 })
            .unwrap();
        let hy = Hyst::new(&c);
        // q_y = 100 x 0.01 = 1; plateau to 0.03; the line from (0.03, 1) to (0.09, 0.4).
        for (u, q) in [(0.005, 0.5), (0.02, 1.0), (0.06, 0.7), (0.12, 0.4), (-0.06, -0.7)] {
            assert_relative_eq!(hy.backbone(u), q, max_relative = 1e-12);
        }
        assert_relative_eq!(hy.backbone_tangent(0.06), -10.0, max_relative = 1e-12);
        assert!(c.with_softening(Softening { u_peak_m: 0.005, u_residual_m: 0.09, residual_ratio: 0.4 }).is_err());
        // A long pulse drives the column to 4.4 % drift (0.35 m) without P-Delta; with it the
        // residual 0.4 m/s^2 is spent by g/h u = 1.23 u at u = 0.33 m, so it falls.
        let fall = c.with_p_delta(9.80665 / 8.0).unwrap();
        let m = GroundMotion::pulse(crate::PulseShape::Sine, 1.5, 2.0).unwrap();
        let r = simulate_fixed_base(&fall, &m, 10.0).unwrap();
        assert!(r.collapsed && r.drift_ratio >= COLLAPSE_DRIFT, "{r:?}");
        assert!(!simulate_fixed_base(&c, &m, 10.0).unwrap().collapsed, "without P-Delta it stands");
    }

    #[test]
    fn bilinear_hand_traced_cycle() {
        // k0 = 100, q_y = 1, b = 0.1: load to u = 0.03 -> q = 1 + 10 * 0.02 = 1.2;
        // unload by 0.02 elastically -> q = -0.8; continue to u = -0.01: the lower bound is
        // q = 10 * (-0.01) - 0.9 = -1.0, the elastic trial 1.2 - 100 * 0.04 = -2.8 -> -1.0.
        let hy = Hyst::new(&col(Hysteresis::Bilinear));
        let mut st = hy.initial();
        for (u, q_expected) in [(0.005, 0.5), (0.01, 1.0), (0.03, 1.2), (0.01, -0.8), (-0.01, -1.0), (0.0, 0.0)] {
            let (q, _, ns) = hy.trial(&st, u);
            st = ns;
            assert_relative_eq!(q, q_expected, epsilon = 1e-12);
        }
        // Back at u = 0 from -0.01 elastically: q = -1.0 + 1.0 = 0.0 (the last step above).
    }

    #[test]
    fn clough_reloads_toward_previous_peak() {
        // k0 = 100, q_y = 1, u_y = 0.01, b = 0.1. Load to u = 0.03 (q = 1.2); unload with
        // k0 to q = 0 at u = 0.018; reload toward the negative yield point (-0.01, -1)
        // along the line of slope 1 / 0.028 (q(0) = -0.643), reach it, go on along the
        // backbone to (-0.02, -1.1); unload to zero force at u = -0.009; reload toward the
        // positive peak (0.03, 1.2): at u = 0 the force is 1.2 * 0.009 / 0.039.
        let hy = Hyst::new(&col(Hysteresis::Degrading));
        let mut st = hy.initial();
        let path = [
            (0.01, 1.0),
            (0.03, 1.2),
            (0.018, 0.0),
            (0.0, -0.018 / 0.028),
            (-0.01, -1.0),
            (-0.02, -1.1),
            (-0.009, 0.0),
            (0.0, 1.2 * 0.009 / 0.039),
        ];
        for (u, q_expected) in path {
            let (q, _, ns) = hy.trial(&st, u);
            st = ns;
            assert_relative_eq!(q, q_expected, epsilon = 1e-12);
        }
        let (q, _, _) = hy.trial(&st, 0.03);
        assert_relative_eq!(q, 1.2, epsilon = 1e-12);
    }

    #[test]
    fn validation() {
        assert!(FixedBaseColumn::new(0.0, 0.05, 8.0, 0.01, 0.1, Hysteresis::Bilinear).is_err());
        assert!(FixedBaseColumn::new(10.0, 0.05, 8.0, -0.01, 0.1, Hysteresis::Bilinear).is_err());
        assert!(FixedBaseColumn::new(10.0, 0.05, 8.0, 0.01, 1.5, Hysteresis::Bilinear).is_err());
    }
}
