//! The equations of motion of the rocking phase (Eqs. (1)-(2) with the footing terms)
//! and the kinetic energy, shared by the integrator and the impact maps.

use super::bridge::RockingBridge;
use crate::fixed_base::{HystState, Sdof};
use rockfrag_motions::STANDARD_GRAVITY_M_S2 as G;

/// Footing terms per unit deck mass: mu = m_f / m, j0 = footing inertia about the centre
/// of its base, j_c = about a corner (j0 + mu b^2), and h_f / 2.
#[derive(Debug, Clone, Copy)]
pub(super) struct FootingTerms {
    pub(super) mu: f64,
    pub(super) j0: f64,
    pub(super) jc: f64,
    pub(super) hf2: f64,
}

impl FootingTerms {
    pub(super) fn of(bridge: &RockingBridge) -> FootingTerms {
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

/// State [theta, u, theta', u'].
pub(super) type State = [f64; 4];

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

pub(super) struct Model {
    pub(super) he: f64,
    pub(super) b: f64,
    pub(super) w2: f64,
    /// The hysteretic column (None: the linear column w_n^2 u).
    pub(super) col: Option<Sdof>,
    pub(super) c_rock: f64,
    pub(super) ft: FootingTerms,
    pub(super) rigid: bool,
}

impl Model {
    /// The column's lateral force per unit mass at drift `u`, m/s^2: w_n^2 u, or the
    /// hysteretic column's trial force from the committed state `st` (module docs, "The
    /// hysteretic column").
    #[inline(always)]
    pub(super) fn force(&self, st: &HystState, u: f64) -> f64 {
        match &self.col {
            None => self.w2 * u,
            Some(c) => c.force(st, u),
        }
    }

    /// The hysteresis committed at drift `u` from `st` (unchanged for the linear column).
    #[inline]
    pub(super) fn commit(&self, st: &HystState, u: f64) -> HystState {
        match &self.col {
            None => *st,
            Some(c) => c.hy.trial(st, u).2,
        }
    }

    /// Derivative of the rocking state for pivot `s` under ground acceleration `ag`:
    /// Eqs. (1)-(2) with the footing terms of the module docs, the column force a trial
    /// from the committed hysteresis `st`.
    #[inline(always)]
    pub(super) fn deriv(&self, y: &State, s: f64, ag: f64, st: &HystState) -> State {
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
        let f2 = thd * thd * r + G * sn - self.force(st, u) - self.c_rock * ud - ag * cs;
        let thdd = (f1 - self.he * f2) / (r * r + ft.jc);
        let udd = f2 - self.he * thdd;
        [thd, ud, thdd, udd]
    }

    #[inline(always)]
    #[allow(clippy::too_many_arguments, reason = "the step, its ground motion and the committed column")]
    pub(super) fn rk4(&self, y: &State, s: f64, h: f64, ag0: f64, ag1: f64, k1: &State, st: &HystState) -> State {
        let agm = 0.5 * (ag0 + ag1);
        let add = |a: &State, k: &State, f: f64| [a[0] + f * k[0], a[1] + f * k[1], a[2] + f * k[2], a[3] + f * k[3]];
        let k2 = self.deriv(&add(y, k1, 0.5 * h), s, agm, st);
        let k3 = self.deriv(&add(y, &k2, 0.5 * h), s, agm, st);
        let k4 = self.deriv(&add(y, &k3, h), s, ag1, st);
        let mut out = *y;
        for i in 0..4 {
            out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        out
    }

    /// Overturning function: >= 0 once the centre of mass of deck and footing is over the
    /// active pivot.
    #[inline]
    pub(super) fn overturn_fn(&self, th: f64, u: f64, s: f64) -> f64 {
        let (sn, cs) = sin_cos_small(s * th);
        let deck = self.he * sn - (self.b - s * u) * cs;
        if self.ft.mu > 0.0 { deck + self.ft.mu * (self.ft.hf2 * sn - self.b * cs) } else { deck }
    }

    /// Kinetic energy per unit deck mass relative to the ground, J/kg.
    pub(super) fn kinetic(&self, u: f64, ud: f64, thd: f64, s: f64) -> f64 {
        kinetic(self.he, self.b, self.ft.jc, u, ud, thd, s)
    }

    /// s theta'' (r^2 + j_c) at theta = theta' = 0 toward pivot s, with the column force
    /// `f` per unit mass (w_n^2 u, or the hysteretic column's) and the damping coefficient
    /// `c` (1/s): Eq. (3) with the footing's weight and inertia. Uplift toward s when
    /// positive.
    #[inline]
    pub(super) fn lift(&self, f: f64, u: f64, ud: f64, s: f64, ag: f64, c: f64) -> f64 {
        let ft = &self.ft;
        let footing = ft.mu * (G * self.b + s * ag * ft.hf2);
        if self.rigid {
            -s * ag * self.he - G * self.b - footing
        } else {
            s * self.he * (f + c * ud) - G * (self.b - s * u) - footing
        }
    }
}

/// (u'^2 + theta'^2 (H_e^2 + (u - s b)^2 + j_c) + 2 H_e u' theta') / 2.
#[inline]
pub(super) fn kinetic(he: f64, b: f64, jc: f64, u: f64, ud: f64, thd: f64, s: f64) -> f64 {
    let r = u - s * b;
    0.5 * (ud * ud + thd * thd * (he * he + r * r + jc) + 2.0 * he * ud * thd)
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
