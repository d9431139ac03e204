//! Uniaxial materials of the fibre section (issue 18): longitudinal steel by the
//! Menegotto-Pinto law with the Filippou, Popov and Bertero (1983) curvature update, as
//! OpenSees' `Steel02` (no isotropic hardening), and concrete by Popovics' (1973) curve
//! with Karsan and Jirsa's (1969) unloading, as OpenSees' `Concrete04` (no tension by
//! default; compression negative). Each material keeps a committed state
//! and a trial state: [`Steel02::trial`] evaluates a strain from the committed state,
//! [`Steel02::commit`] accepts it, so a Newton iteration may try many strains per step.
//!
//! Checked against OpenSees 3.7.1 (openseespy) on cyclic strain histories
//! (`tools/reference/opensees_materials.py`, `tests/data/opensees_steel02.json` and
//! `tests/data/opensees_concrete04.json`).

use crate::{DynamicsError, Result};

/// `Ok` when `ok` holds and `value` is finite, else the parameter named with its value.
fn check(name: &'static str, value: f64, ok: bool, reason: &'static str) -> Result<()> {
    if ok && value.is_finite() { Ok(()) } else { Err(DynamicsError::InvalidParameter { name, value, reason }) }
}

/// The straight piece of a material's law that its committed state lies on: for every
/// strain strictly between `lo` and `hi` on the side `direction` of the committed strain
/// (+1: at or above it, -1: at or below it, 0: either), a trial from the committed state
/// gives the stress `slope_pa * eps + intercept_pa` and the tangent `tangent_pa` (to
/// rounding: the trial evaluates the same line in another arithmetic order), and it
/// changes no history: committing it moves only the committed point along the line. The
/// fibre section sums the fibres on such pieces once and evaluates only the others per
/// trial (issue 32).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearPiece {
    /// Lower end of the strain interval (open).
    pub lo: f64,
    /// Upper end of the strain interval (open).
    pub hi: f64,
    /// The side of the committed strain on which the piece holds (+1, -1 or 0).
    pub direction: f64,
    /// d(stress)/d(strain) of the line, Pa.
    pub slope_pa: f64,
    /// Stress of the line at zero strain, Pa.
    pub intercept_pa: f64,
    /// The tangent a trial reports on the piece, Pa.
    pub tangent_pa: f64,
}

/// Menegotto-Pinto steel (OpenSees `Steel02` with a1 = a3 = 0, a2 = a4 = 1).
///
/// Between reversals the stress follows
/// sigma* = b eps* + (1 - b) eps* / (1 + |eps*|^R)^(1/R), with
/// eps* = (eps - eps_r) / (eps_0 - eps_r) and sigma* = (sigma - sigma_r) / (sigma_0 - sigma_r),
/// where (eps_r, sigma_r) is the last reversal and (eps_0, sigma_0) the intersection of
/// the elastic line through it with the hardening asymptote; the curvature
/// R = R0 (1 - cR1 xi / (cR2 + xi)) falls with xi, the plastic excursion of the previous
/// half-cycle in yield strains (Filippou et al. 1983).
#[derive(Debug, Clone, PartialEq)]
pub struct Steel02 {
    fy_pa: f64,
    e0_pa: f64,
    b: f64,
    r0: f64,
    cr1: f64,
    cr2: f64,
    committed: Steel02State,
    trial: Steel02State,
    /// The trial state's branch constants (and history) are the committed ones, so a
    /// trial on the same branch writes only strain, stress and tangent.
    shares_branch: bool,
}

/// The history variables of [`Steel02`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Steel02State {
    /// 0: virgin, 1: loading towards tension, 2: towards compression.
    branch: u8,
    eps: f64,
    sig: f64,
    tangent_pa: f64,
    eps_max: f64,
    eps_min: f64,
    eps_pl: f64,
    eps_0: f64,
    sig_0: f64,
    eps_r: f64,
    sig_r: f64,
    /// |x| below which |x|^R < 1e-17, so that 1 + |x|^R is exactly 1 in double
    /// precision and the curve is evaluated without powers (bit-identical; 0 until the
    /// first branch is set).
    x_lin: f64,
    /// The branch's constants: R, 1 / R, 1 / (eps_0 - eps_r) and
    /// (sig_0 - sig_r) / (eps_0 - eps_r).
    r: f64,
    inv_r: f64,
    inv_span: f64,
    slope: f64,
}

impl Steel02 {
    /// Yield stress `fy_pa` (Pa), modulus `e0_pa` (Pa), hardening ratio `b` (0 <= b < 1)
    /// and the transition parameters R0, cR1, cR2 (18, 0.925, 0.15 in the study).
    pub fn new(fy_pa: f64, e0_pa: f64, b: f64, r0: f64, cr1: f64, cr2: f64) -> Result<Steel02> {
        check("fy_pa", fy_pa, fy_pa > 0.0, "the yield stress must be positive")?;
        check("e0_pa", e0_pa, e0_pa > 0.0, "the modulus must be positive")?;
        check("b", b, (0.0..1.0).contains(&b), "the hardening ratio must be in [0, 1)")?;
        check("r0", r0, r0 > 0.0, "R0 must be positive")?;
        check("cr1", cr1, (0.0..1.0).contains(&cr1), "cR1 must be in [0, 1)")?;
        check("cr2", cr2, cr2 > 0.0, "cR2 must be positive")?;
        let ey = fy_pa / e0_pa;
        let s = Steel02State {
            branch: 0,
            eps: 0.0,
            sig: 0.0,
            tangent_pa: e0_pa,
            eps_max: ey,
            eps_min: -ey,
            eps_pl: 0.0,
            eps_0: 0.0,
            sig_0: 0.0,
            eps_r: 0.0,
            sig_r: 0.0,
            x_lin: 0.0,
            r: r0,
            inv_r: 1.0 / r0,
            inv_span: 0.0,
            slope: 0.0,
        };
        Ok(Steel02 { fy_pa, e0_pa, b, r0, cr1, cr2, committed: s, trial: s, shares_branch: true })
    }

    /// The study's steel: R0 = 18, cR1 = 0.925, cR2 = 0.15.
    pub fn study(fy_pa: f64, e0_pa: f64, b: f64) -> Result<Steel02> {
        Steel02::new(fy_pa, e0_pa, b, 18.0, 0.925, 0.15)
    }

    /// Initial modulus, Pa.
    pub fn initial_tangent_pa(&self) -> f64 {
        self.e0_pa
    }

    /// The parameters (fy Pa, E0 Pa, b, R0, cR1, cR2), in the order of OpenSees'
    /// `uniaxialMaterial Steel02`.
    pub fn parameters(&self) -> [f64; 6] {
        [self.fy_pa, self.e0_pa, self.b, self.r0, self.cr1, self.cr2]
    }

    /// Stress (Pa) and tangent (Pa) at strain `eps` from the committed state.
    #[inline(always)]
    pub fn trial(&mut self, eps: f64) -> (f64, f64) {
        let c = &self.committed;
        let deps = eps - c.eps;
        let same_branch = c.x_lin != 0.0 && ((c.branch == 1 && deps >= 0.0) || (c.branch == 2 && deps <= 0.0));
        if !same_branch {
            return self.trial_general(eps);
        }
        if !self.shares_branch {
            self.trial = self.committed;
            self.shares_branch = true;
        }
        let (sig, tan) = self.curve(&self.committed, eps);
        (self.trial.eps, self.trial.sig, self.trial.tangent_pa) = (eps, sig, tan);
        (sig, tan)
    }

    /// The Menegotto-Pinto curve of the branch of `t` at strain `eps`: (stress, tangent).
    fn curve(&self, t: &Steel02State, eps: f64) -> (f64, f64) {
        let b = self.b;
        let r = t.r;
        let x = (eps - t.eps_r) * t.inv_span;
        if x.abs() < t.x_lin {
            // 1 + |x|^R is exactly 1: the curve is its elastic line.
            (x * (t.sig_0 - t.sig_r) + t.sig_r, t.slope)
        } else {
            // R is R0 exactly until the first plastic excursion (xi = 0): an integral R0
            // (18 in the study) takes repeated multiplication instead of a power. Past it,
            // |x|^R = exp(R ln|x|) and (1 + y)^(-1/R) = exp(-ln(1 + y) / R): two logarithms
            // and two exponentials cost about half of two `pow` calls (issue 32; both
            // within a few ulps, the peaks of the benchmark records within 1e-12).
            let ax = x.abs();
            let y = if r == 18.0 { ax.powi(18) } else { (r * ax.ln()).exp() };
            let d1 = 1.0 + y;
            // (1 + y)^(-1/R) by its series when y is small (error below y^3 / R < 1e-24).
            let id2 = if y < 1e-8 {
                1.0 / (1.0 + y * t.inv_r + t.inv_r * (t.inv_r - 1.0) * 0.5 * y * y)
            } else {
                (-d1.ln() * t.inv_r).exp()
            };
            let star = b * x + (1.0 - b) * x * id2;
            (star * (t.sig_0 - t.sig_r) + t.sig_r, (b + (1.0 - b) * id2 / d1) * t.slope)
        }
    }

    /// The general trial: branch changes included.
    #[inline(never)]
    fn trial_general(&mut self, eps: f64) -> (f64, f64) {
        self.shares_branch = false;
        let c = self.committed;
        let mut t = c;
        t.eps = eps;
        let (fy, e0, b) = (self.fy_pa, self.e0_pa, self.b);
        let esh = b * e0;
        let ey = fy / e0;
        let deps = eps - c.eps;
        if t.branch == 0 {
            if deps.abs() < 10.0 * f64::EPSILON {
                t.sig = 0.0;
                t.tangent_pa = e0;
                self.trial = t;
                return (t.sig, t.tangent_pa);
            }
            t.eps_max = ey;
            t.eps_min = -ey;
            if deps < 0.0 {
                (t.branch, t.eps_0, t.sig_0, t.eps_pl) = (2, -ey, -fy, -ey);
            } else {
                (t.branch, t.eps_0, t.sig_0, t.eps_pl) = (1, ey, fy, ey);
            }
        }
        if t.branch == 2 && deps > 0.0 {
            // Reversal from compression to tension at the committed point.
            t.branch = 1;
            t.eps_r = c.eps;
            t.sig_r = c.sig;
            t.eps_min = t.eps_min.min(c.eps);
            t.eps_0 = (fy - esh * ey - t.sig_r + e0 * t.eps_r) / (e0 - esh);
            t.sig_0 = fy + esh * (t.eps_0 - ey);
            t.eps_pl = t.eps_max;
        } else if t.branch == 1 && deps < 0.0 {
            t.branch = 2;
            t.eps_r = c.eps;
            t.sig_r = c.sig;
            t.eps_max = t.eps_max.max(c.eps);
            t.eps_0 = (-fy + esh * ey - t.sig_r + e0 * t.eps_r) / (e0 - esh);
            t.sig_0 = -fy + esh * (t.eps_0 + ey);
            t.eps_pl = t.eps_min;
        }
        if t.branch != c.branch || t.eps_0 != c.eps_0 || c.x_lin == 0.0 {
            let xi = ((t.eps_pl - t.eps_0) / ey).abs();
            t.r = self.r0 * (1.0 - self.cr1 * xi / (self.cr2 + xi));
            t.inv_r = 1.0 / t.r;
            t.x_lin = (-39.2 / t.r).exp();
            let span = t.eps_0 - t.eps_r;
            t.inv_span = 1.0 / span;
            t.slope = (t.sig_0 - t.sig_r) / span;
        }
        (t.sig, t.tangent_pa) = self.curve(&t, eps);
        self.trial = t;
        (t.sig, t.tangent_pa)
    }

    /// Accepts the last trial state (on the committed branch only its strain, stress and
    /// tangent are new).
    #[inline]
    pub fn commit(&mut self) {
        if self.shares_branch {
            let t = &self.trial;
            (self.committed.eps, self.committed.sig, self.committed.tangent_pa) = (t.eps, t.sig, t.tangent_pa);
        } else {
            self.committed = self.trial;
            self.shares_branch = true;
        }
    }

    /// Returns to the committed state.
    #[inline]
    pub fn revert(&mut self) {
        if self.shares_branch {
            let c = &self.committed;
            (self.trial.eps, self.trial.sig, self.trial.tangent_pa) = (c.eps, c.sig, c.tangent_pa);
        } else {
            self.trial = self.committed;
            self.shares_branch = true;
        }
    }

    /// Committed strain and stress (Pa).
    pub fn committed(&self) -> (f64, f64) {
        (self.committed.eps, self.committed.sig)
    }

    /// The elastic part of the committed branch, where 1 + |x|^R is 1 in double
    /// precision, in the direction the branch loads (a reversal starts a new branch),
    /// or `None` (virgin steel, or the committed point already on the curve).
    pub fn linear_piece(&self) -> Option<LinearPiece> {
        let c = &self.committed;
        if c.x_lin == 0.0 || c.branch == 0 {
            return None;
        }
        // |x| < x_lin as a strain interval about eps_r, drawn in by 1e-9 of itself so
        // that rounding at its ends never puts a curved point on the line; the branch
        // holds while the strain moves on in its direction (a reversal starts another).
        let half = c.x_lin * (c.eps_0 - c.eps_r).abs() * (1.0 - 1e-9);
        let (lo, hi) = (c.eps_r - half, c.eps_r + half);
        if !(c.eps >= lo && c.eps < hi || c.eps > lo && c.eps <= hi) {
            return None;
        }
        let slope = (c.sig_0 - c.sig_r) * c.inv_span;
        Some(LinearPiece {
            lo,
            hi,
            direction: if c.branch == 1 { 1.0 } else { -1.0 },
            slope_pa: slope,
            intercept_pa: c.sig_r - slope * c.eps_r,
            tangent_pa: c.slope,
        })
    }
}

/// Popovics concrete with Karsan-Jirsa unloading (OpenSees `Concrete04`). Compression
/// is negative: `fc_pa` < 0 at `eps_c0` < 0, crushing (zero stress) past `eps_cu` < `eps_c0`.
///
/// Envelope: sigma = fc eta r / (r - 1 + eta^r), eta = eps / eps_c0,
/// r = E_c / (E_c - E_sec), E_sec = fc / eps_c0. Unloading from the largest compression
/// eps_min runs straight to the plastic strain eps_p = eps_c0 (0.145 eta^2 + 0.13 eta)
/// for eta < 2, else eps_c0 (0.707 (eta - 2) + 0.834), with eta = eps_min / eps_c0 (the
/// slope is E_c when that line would be steeper); reloading follows the same line back
/// to the envelope. Tension, when `fct_pa` > 0: elastic to fct, then
/// fct beta^((eps - eps_t) / (eps_tu - eps_t)) to eps_tu, unloading to the origin.
#[derive(Debug, Clone, PartialEq)]
pub struct Concrete04 {
    fc_pa: f64,
    eps_c0: f64,
    eps_cu: f64,
    ec_pa: f64,
    fct_pa: f64,
    eps_tu: f64,
    beta: f64,
    committed: Concrete04State,
    trial: Concrete04State,
    /// The trial state's history is the committed one (only strain, stress and tangent
    /// differ), so a trial that changes no history writes only those.
    shares_history: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Concrete04State {
    eps_min: f64,
    eps_max: f64,
    eps_end: f64,
    unload_slope_pa: f64,
    ten_slope_pa: f64,
    eps: f64,
    sig: f64,
    tangent_pa: f64,
}

impl Concrete04 {
    /// Compressive strength `fc_pa` (< 0), its strain `eps_c0` (< 0), crushing strain
    /// `eps_cu` (< `eps_c0`) and modulus `ec_pa` (> 0); no tension.
    pub fn new(fc_pa: f64, eps_c0: f64, eps_cu: f64, ec_pa: f64) -> Result<Concrete04> {
        Concrete04::with_tension(fc_pa, eps_c0, eps_cu, ec_pa, 0.0, 0.0, 0.1)
    }

    /// As [`Concrete04::new`], with tensile strength `fct_pa` (>= 0), ultimate tensile
    /// strain `eps_tu` and the exponential softening's `beta` (0 < beta < 1).
    pub fn with_tension(
        fc_pa: f64,
        eps_c0: f64,
        eps_cu: f64,
        ec_pa: f64,
        fct_pa: f64,
        eps_tu: f64,
        beta: f64,
    ) -> Result<Concrete04> {
        check("fc_pa", fc_pa, fc_pa < 0.0, "the compressive strength is negative (compression negative)")?;
        check("eps_c0", eps_c0, eps_c0 < 0.0, "the strain at the strength is negative")?;
        check("eps_cu", eps_cu, eps_cu < eps_c0, "the crushing strain is beyond the strain at the strength")?;
        check("ec_pa", ec_pa, ec_pa > 0.0, "the modulus must be positive")?;
        check("fct_pa", fct_pa, fct_pa >= 0.0, "the tensile strength must be >= 0")?;
        if fct_pa > 0.0 {
            check("eps_tu", eps_tu, eps_tu > fct_pa / ec_pa, "the ultimate tensile strain is beyond cracking")?;
            check("beta", beta, beta > 0.0 && beta < 1.0, "beta must be in (0, 1)")?;
        }
        let s = Concrete04State {
            eps_min: 0.0,
            eps_max: 0.0,
            eps_end: 0.0,
            unload_slope_pa: ec_pa,
            ten_slope_pa: ec_pa,
            eps: 0.0,
            sig: 0.0,
            tangent_pa: ec_pa,
        };
        Ok(Concrete04 {
            fc_pa,
            eps_c0,
            eps_cu,
            ec_pa,
            fct_pa,
            eps_tu,
            beta,
            committed: s,
            trial: s,
            shares_history: true,
        })
    }

    /// Initial modulus, Pa.
    pub fn initial_tangent_pa(&self) -> f64 {
        self.ec_pa
    }

    /// The parameters (fc Pa, eps_c0, eps_cu, Ec Pa), in the order of OpenSees'
    /// `uniaxialMaterial Concrete04` (compression negative).
    pub fn parameters(&self) -> [f64; 4] {
        [self.fc_pa, self.eps_c0, self.eps_cu, self.ec_pa]
    }

    /// Stress and tangent on the compression envelope at strain `eps` (<= 0).
    fn envelope(&self, eps: f64) -> (f64, f64) {
        if eps < self.eps_cu {
            return (0.0, 0.0);
        }
        let esec = self.fc_pa / self.eps_c0;
        let r = if esec >= self.ec_pa { 400.0 } else { self.ec_pa / (self.ec_pa - esec) };
        let eta = eps / self.eps_c0;
        let er = eta.powf(r);
        let sig = self.fc_pa * eta * r / (r - 1.0 + er);
        let tan = self.fc_pa * r * (r - 1.0) * (1.0 - er) / ((r - 1.0 + er).powi(2) * self.eps_c0);
        (sig, tan)
    }

    /// The Karsan-Jirsa unloading line from the envelope point of `t` (its strain the new
    /// largest compression).
    fn set_unloading(&self, t: &mut Concrete04State) {
        let eta = t.eps_min.max(self.eps_cu) / self.eps_c0;
        let ratio = if eta < 2.0 { 0.145 * eta * eta + 0.13 * eta } else { 0.707 * (eta - 2.0) + 0.834 };
        t.eps_end = ratio * self.eps_c0;
        let d = t.eps_min - t.eps_end;
        let elastic = t.sig / self.ec_pa;
        if d > -f64::EPSILON {
            t.unload_slope_pa = self.ec_pa;
        } else if d <= elastic {
            t.unload_slope_pa = t.sig / d;
        } else {
            t.eps_end = t.eps_min - elastic;
            t.unload_slope_pa = self.ec_pa;
        }
    }

    /// Tension envelope at `eps` (> 0).
    fn tension(&self, eps: f64) -> (f64, f64) {
        let et = self.fct_pa / self.ec_pa;
        if eps <= et {
            (eps * self.ec_pa, self.ec_pa)
        } else if eps > self.eps_tu {
            (0.0, 0.0)
        } else {
            let s = self.fct_pa * self.beta.powf((eps - et) / (self.eps_tu - et));
            (s, s * self.beta.ln() / (self.eps_tu - et))
        }
    }

    /// Stress (Pa) and tangent (Pa) at strain `eps` from the committed state.
    #[inline(always)]
    pub fn trial(&mut self, eps: f64) -> (f64, f64) {
        // Fast paths, the same values as the general one: the unloading-reloading line and
        // the zero stress beyond it (inside the envelope, compression), and a crack that
        // stays open without tension (the history already has no tensile slope).
        let c = &self.committed;
        let (sig, tan) = if eps < 0.0 && eps > c.eps_min && (eps - c.eps).abs() >= f64::EPSILON {
            let on_line = if eps <= c.eps { eps < c.eps_end } else { eps <= c.eps_end };
            if on_line { (c.unload_slope_pa * (eps - c.eps_end), c.unload_slope_pa) } else { (0.0, 0.0) }
        } else if eps > 0.0 && self.fct_pa == 0.0 && c.ten_slope_pa == 0.0 {
            (0.0, 0.0)
        } else {
            return self.trial_general(eps);
        };
        if !self.shares_history {
            self.trial = self.committed;
            self.shares_history = true;
        }
        (self.trial.eps, self.trial.sig, self.trial.tangent_pa) = (eps, sig, tan);
        (sig, tan)
    }

    /// The general trial: new history included.
    #[inline(never)]
    fn trial_general(&mut self, eps: f64) -> (f64, f64) {
        self.shares_history = false;
        let c = self.committed;
        let mut t = c;
        if self.fct_pa == 0.0 && eps > 0.0 {
            (t.eps, t.sig, t.tangent_pa, t.ten_slope_pa) = (eps, 0.0, 0.0, 0.0);
            self.trial = t;
            return (0.0, 0.0);
        }
        let d = eps - c.eps;
        if d.abs() < f64::EPSILON {
            self.trial = t;
            return (t.sig, t.tangent_pa);
        }
        t.eps = eps;
        if d <= 0.0 {
            if eps > 0.0 {
                // Unloading in tension, towards the origin.
                (t.sig, t.tangent_pa) = (eps * t.ten_slope_pa, t.ten_slope_pa);
            } else if eps <= t.eps_min {
                t.eps_min = eps;
                (t.sig, t.tangent_pa) = self.envelope(eps);
                self.set_unloading(&mut t);
            } else if eps < t.eps_end {
                (t.sig, t.tangent_pa) = (t.unload_slope_pa * (eps - t.eps_end), t.unload_slope_pa);
            } else {
                (t.sig, t.tangent_pa) = (0.0, 0.0);
            }
        } else if eps >= 0.0 {
            if eps < t.eps_max {
                (t.sig, t.tangent_pa) = (eps * c.ten_slope_pa, c.ten_slope_pa);
                t.ten_slope_pa = c.ten_slope_pa;
            } else {
                t.eps_max = eps;
                (t.sig, t.tangent_pa) = self.tension(eps);
                t.ten_slope_pa = t.sig / eps;
            }
        } else if eps <= t.eps_end {
            (t.sig, t.tangent_pa) = (t.unload_slope_pa * (eps - t.eps_end), t.unload_slope_pa);
        } else {
            (t.sig, t.tangent_pa) = (0.0, 0.0);
        }
        self.trial = t;
        (t.sig, t.tangent_pa)
    }

    /// The straight piece of the committed state: the unloading-reloading line or the
    /// zero stress beyond it inside the envelope, or an open crack without tension;
    /// `None` on the envelope's loading side only (virgin, or tension with strength).
    pub fn linear_piece(&self) -> Option<LinearPiece> {
        let c = &self.committed;
        if c.eps < 0.0 && c.eps >= c.eps_min {
            if c.eps < c.eps_end {
                let k = c.unload_slope_pa;
                return Some(LinearPiece {
                    lo: c.eps_min,
                    hi: c.eps_end,
                    direction: 0.0,
                    slope_pa: k,
                    intercept_pa: -k * c.eps_end,
                    tangent_pa: k,
                });
            }
            let lo = c.eps_end.max(c.eps_min);
            return Some(LinearPiece {
                lo,
                hi: 0.0,
                direction: 0.0,
                slope_pa: 0.0,
                intercept_pa: 0.0,
                tangent_pa: 0.0,
            });
        }
        if c.eps > 0.0 && self.fct_pa == 0.0 && c.ten_slope_pa == 0.0 {
            return Some(LinearPiece {
                lo: 0.0,
                hi: f64::INFINITY,
                direction: 0.0,
                slope_pa: 0.0,
                intercept_pa: 0.0,
                tangent_pa: 0.0,
            });
        }
        None
    }

    /// Accepts the last trial state (with the committed history only its strain, stress
    /// and tangent are new).
    #[inline]
    pub fn commit(&mut self) {
        if self.shares_history {
            let t = &self.trial;
            (self.committed.eps, self.committed.sig, self.committed.tangent_pa) = (t.eps, t.sig, t.tangent_pa);
        } else {
            self.committed = self.trial;
            self.shares_history = true;
        }
    }

    /// Returns to the committed state.
    #[inline]
    pub fn revert(&mut self) {
        if self.shares_history {
            let c = &self.committed;
            (self.trial.eps, self.trial.sig, self.trial.tangent_pa) = (c.eps, c.sig, c.tangent_pa);
        } else {
            self.trial = self.committed;
            self.shares_history = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Elastic below yield, and the monotonic curve tends to the hardening asymptote
    /// sigma = fy + b E0 (eps - eps_y) (closed form of the Menegotto-Pinto law at large
    /// strain).
    #[test]
    fn monotonic_limits() {
        let mut s = Steel02::study(420e6, 200e9, 0.01).unwrap();
        let (sig, e) = s.trial(0.0005);
        // Below yield the curve is within 0.1 % of elastic for R0 = 18.
        assert!((sig - 200e9 * 0.0005).abs() < 1e-3 * 1e8, "{sig}");
        assert!((e - 200e9).abs() < 1e-3 * 200e9, "{e}");
        let mut eps = 0.0;
        for _ in 0..200 {
            eps += 0.0002;
            s.trial(eps);
            s.commit();
        }
        let (_, sig) = s.committed();
        let asym = 420e6 + 0.01 * 200e9 * (eps - 420e6 / 200e9);
        assert!((sig - asym).abs() < 1e-6 * asym, "{sig} {asym}");
    }

    /// OpenSees 3.7.1's Steel02 (openseespy 3.8.0.0) on three cyclic strain histories
    /// (growing cycles to 5 %, partial reversals inside a cycle, no hardening): the same
    /// law, so stress and tangent agree to rounding (1e-9 of the yield stress and of E0).
    #[test]
    fn steel02_equals_opensees_on_cyclic_histories() {
        let v: serde_json::Value =
            serde_json::from_str(include_str!("../tests/data/opensees_steel02.json")).expect("reference file");
        let cases = v["cases"].as_array().expect("cases");
        assert_eq!(cases.len(), 3);
        for c in cases {
            let g = |k: &str| c[k].as_f64().expect("number");
            let arr =
                |k: &str| -> Vec<f64> { c[k].as_array().expect(k).iter().map(|x| x.as_f64().expect(k)).collect() };
            let mut s = Steel02::new(g("fy_pa"), g("e0_pa"), g("b"), g("r0"), g("cr1"), g("cr2")).unwrap();
            let (eps, sig, tan) = (arr("strain"), arr("stress_pa"), arr("tangent_pa"));
            assert!(eps.len() > 150);
            let mut worst = (0.0f64, 0.0f64);
            for i in 0..eps.len() {
                let (s1, t1) = s.trial(eps[i]);
                s.commit();
                worst.0 = worst.0.max((s1 - sig[i]).abs() / g("fy_pa"));
                worst.1 = worst.1.max((t1 - tan[i]).abs() / g("e0_pa"));
            }
            assert!(worst.0 < 1e-9 && worst.1 < 1e-9, "{}: {worst:?}", c["name"]);
        }
    }

    /// Energy dissipated over a closed strain cycle is positive (the loop is run
    /// counter-clockwise) and the loop closes: back at the cycle's start strain on the
    /// same branch, the stress returns to within 1 % of fy.
    #[test]
    fn cycles_dissipate_energy_and_close() {
        let mut s = Steel02::study(420e6, 200e9, 0.01).unwrap();
        let path: Vec<f64> = (0..=400).map(|k| 0.02 * (2.0 * std::f64::consts::PI * k as f64 / 200.0).sin()).collect();
        let mut w = 0.0;
        let mut prev = (0.0, 0.0);
        let mut at = Vec::new();
        for (k, &e) in path.iter().enumerate() {
            let (sig, _) = s.trial(e);
            s.commit();
            w += 0.5 * (sig + prev.1) * (e - prev.0);
            prev = (e, sig);
            if k == 200 || k == 400 {
                at.push(sig);
            }
        }
        // Two cycles of +-2 %: each dissipates about 4 fy eps_max (a rectangle), less
        // the Bauschinger rounding.
        assert!(w > 2.0 * 0.5 * 4.0 * 420e6 * 0.02, "{w}");
        assert!((at[0] - at[1]).abs() < 0.01 * 420e6, "{at:?}");
    }

    /// OpenSees 3.7.1's Concrete04 on three histories (unconfined and confined without
    /// tension, unconfined with tension) through partial unloading, reloading, tension
    /// excursions and crushing: stress and tangent to rounding (1e-9 of |fc| and of E_c).
    #[test]
    fn concrete04_equals_opensees_on_cyclic_histories() {
        let v: serde_json::Value =
            serde_json::from_str(include_str!("../tests/data/opensees_concrete04.json")).expect("reference file");
        for c in v["cases"].as_array().expect("cases") {
            let arr =
                |k: &str| -> Vec<f64> { c[k].as_array().expect(k).iter().map(|x| x.as_f64().expect(k)).collect() };
            let a = arr("args");
            let mut m = if a.len() == 4 {
                Concrete04::new(a[0], a[1], a[2], a[3]).unwrap()
            } else {
                Concrete04::with_tension(a[0], a[1], a[2], a[3], a[4], a[5], a[6]).unwrap()
            };
            let (eps, sig, tan) = (arr("strain"), arr("stress_pa"), arr("tangent_pa"));
            let mut worst = (0.0f64, 0.0f64, 0usize);
            for i in 0..eps.len() {
                let (s1, t1) = m.trial(eps[i]);
                m.commit();
                let ds = (s1 - sig[i]).abs() / a[0].abs();
                if ds > worst.0 {
                    worst.2 = i;
                }
                worst.0 = worst.0.max(ds);
                worst.1 = worst.1.max((t1 - tan[i]).abs() / a[3]);
            }
            assert!(worst.0 < 1e-9 && worst.1 < 1e-9, "{}: {worst:?}", c["name"]);
        }
    }

    /// Popovics' peak: the envelope passes through (eps_c0, fc) with zero slope.
    #[test]
    fn the_envelope_peaks_at_the_strength() {
        let mut c = Concrete04::new(-30e6, -0.002, -0.005, 27e9).unwrap();
        let (s, t) = c.trial(-0.002);
        assert!((s + 30e6).abs() < 1e-6 * 30e6, "{s}");
        assert!(t.abs() < 1e-6 * 27e9, "{t}");
        assert!(Concrete04::new(30e6, -0.002, -0.005, 27e9).unwrap_err().to_string().contains("fc_pa"));
    }

    #[test]
    fn bad_parameters_are_named() {
        let e = Steel02::study(-1.0, 200e9, 0.01).unwrap_err().to_string();
        assert!(e.contains("fy_pa"), "{e}");
        let e = Steel02::study(420e6, 200e9, 1.5).unwrap_err().to_string();
        assert!(e.contains("b = 1.5"), "{e}");
    }
}
