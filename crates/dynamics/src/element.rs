//! A force-based (flexibility) beam-column element in two dimensions: Spacone, Filippou
//! and Taucer (1996), "Fibre beam-column model for non-linear analysis of R/C frames",
//! *Earthquake Engng Struct. Dyn.* 25, with the element state determination of
//! Neuenhofer and Filippou (1997) as OpenSees' `forceBeamColumn` does it: the basic
//! forces q = (N, M_i, M_j) of the simply supported basic system interpolate the section
//! forces exactly, N(x) = N and M(x) = M_i (x/L - 1) + M_j x/L; the basic deformations
//! are v = sum_k w_k L b_k^T e_k over the Gauss-Lobatto sections; element-level
//! iterations drive the section forces to b q and v to the imposed deformations.
//!
//! Conventions: v = (elongation, theta_i - psi, theta_j - psi), psi the chord rotation;
//! a section's deformations are (axial strain, curvature) and its forces (N tension
//! positive, M) as in [`FibreSection`].

use crate::section::FibreSection;
use crate::{DynamicsError, Result};

/// Gauss-Lobatto points and weights on [0, 1] for 3 to 7 points.
pub fn lobatto(n: usize) -> Result<(Vec<f64>, Vec<f64>)> {
    let (x, w): (Vec<f64>, Vec<f64>) = match n {
        3 => (vec![-1.0, 0.0, 1.0], vec![1.0 / 3.0, 4.0 / 3.0, 1.0 / 3.0]),
        4 => {
            let a = (1.0f64 / 5.0).sqrt();
            (vec![-1.0, -a, a, 1.0], vec![1.0 / 6.0, 5.0 / 6.0, 5.0 / 6.0, 1.0 / 6.0])
        }
        5 => {
            let a = (3.0f64 / 7.0).sqrt();
            (vec![-1.0, -a, 0.0, a, 1.0], vec![0.1, 49.0 / 90.0, 32.0 / 45.0, 49.0 / 90.0, 0.1])
        }
        6 => {
            let s7 = 7.0f64.sqrt();
            let (a, b) = (((7.0 - 2.0 * s7) / 21.0).sqrt(), ((7.0 + 2.0 * s7) / 21.0).sqrt());
            let (wa, wb) = ((14.0 + s7) / 30.0, (14.0 - s7) / 30.0);
            (vec![-1.0, -b, -a, a, b, 1.0], vec![1.0 / 15.0, wb, wa, wa, wb, 1.0 / 15.0])
        }
        7 => {
            let s = (5.0f64 / 3.0).sqrt();
            let (a, b) = (((5.0 - 2.0 * s) / 11.0).sqrt(), ((5.0 + 2.0 * s) / 11.0).sqrt());
            let s15 = 15.0f64.sqrt();
            let (wa, wb) = ((124.0 + 7.0 * s15) / 350.0, (124.0 - 7.0 * s15) / 350.0);
            (vec![-1.0, -b, -a, 0.0, a, b, 1.0], vec![1.0 / 21.0, wb, wa, 256.0 / 525.0, wa, wb, 1.0 / 21.0])
        }
        _ => {
            return Err(DynamicsError::InvalidParameter {
                name: "integration_points",
                value: n as f64,
                reason: "Gauss-Lobatto integration uses 3 to 7 points",
            });
        }
    };
    Ok((x.iter().map(|x| 0.5 * (x + 1.0)).collect(), w.iter().map(|w| 0.5 * w).collect()))
}

/// Gauss-Legendre points and weights on [0, 1] for 1 to 5 points.
pub fn legendre(n: usize) -> Result<(Vec<f64>, Vec<f64>)> {
    let (x, w): (Vec<f64>, Vec<f64>) = match n {
        1 => (vec![0.0], vec![2.0]),
        2 => {
            let a = (1.0f64 / 3.0).sqrt();
            (vec![-a, a], vec![1.0, 1.0])
        }
        3 => {
            let a = (3.0f64 / 5.0).sqrt();
            (vec![-a, 0.0, a], vec![5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0])
        }
        4 => {
            let r = (6.0f64 / 5.0).sqrt() * 2.0 / 7.0;
            let (a, b) = ((3.0 / 7.0 - r).sqrt(), (3.0 / 7.0 + r).sqrt());
            let s30 = 30.0f64.sqrt();
            let (wa, wb) = ((18.0 + s30) / 36.0, (18.0 - s30) / 36.0);
            (vec![-b, -a, a, b], vec![wb, wa, wa, wb])
        }
        5 => {
            let r = 2.0 * (10.0f64 / 7.0).sqrt();
            let (a, b) = ((5.0 - r).sqrt() / 3.0, (5.0 + r).sqrt() / 3.0);
            let s70 = 70.0f64.sqrt();
            let (wa, wb) = ((322.0 + 13.0 * s70) / 900.0, (322.0 - 13.0 * s70) / 900.0);
            (vec![-b, -a, 0.0, a, b], vec![wb, wa, 128.0 / 225.0, wa, wb])
        }
        _ => {
            return Err(DynamicsError::InvalidParameter {
                name: "interior_points",
                value: n as f64,
                reason: "the interior of a hinge integration takes 1 to 5 Gauss-Legendre points",
            });
        }
    };
    Ok((x.iter().map(|x| 0.5 * (x + 1.0)).collect(), w.iter().map(|w| 0.5 * w).collect()))
}

/// Plastic-hinge integration of a cantilever with its hinge at the base (x = 0): Scott
/// and Fenves (2006), "Plastic hinge integration methods for force-based beam-column
/// elements", J. Struct. Eng. 132(2), the modified Gauss-Radau rule of OpenSees'
/// `HingeRadau` with lp_J = 0. The hinge region [0, 4 l_p] is integrated by two-point
/// Gauss-Radau, sections at 0 and 8 l_p / 3 with weights l_p and 3 l_p, so the base
/// section's weight is exactly l_p whatever the mesh: the curvature past peak strength
/// localises over the hinge length, not over an integration weight, and the softening
/// branch is objective. The interior [4 l_p, L] is integrated by `interior` Gauss-Legendre
/// points (OpenSees: 2). Sections as fractions of L and weights as fractions of L.
pub fn hinge_radau(length_m: f64, lp_m: f64, interior: usize) -> Result<(Vec<f64>, Vec<f64>)> {
    if !(lp_m.is_finite() && lp_m > 0.0 && 4.0 * lp_m < length_m) {
        return Err(DynamicsError::InvalidParameter {
            name: "hinge_length_m",
            value: lp_m,
            reason: "the hinge length must be positive and its region 4 l_p shorter than the element",
        });
    }
    let (gx, gw) = legendre(interior)?;
    let (a, l0) = (4.0 * lp_m / length_m, 1.0 - 4.0 * lp_m / length_m);
    let mut xi = vec![0.0, 8.0 / 3.0 * lp_m / length_m];
    let mut wt = vec![lp_m / length_m, 3.0 * lp_m / length_m];
    xi.extend(gx.iter().map(|x| a + l0 * x));
    wt.extend(gw.iter().map(|w| l0 * w));
    Ok((xi, wt))
}

type M3 = [[f64; 3]; 3];

/// Inverse of a 3 x 3 matrix, `None` when singular.
pub(crate) fn inv3(a: &M3) -> Option<M3> {
    let c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
    let c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
    let c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
    let det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
    if !(det.is_finite()) || det.abs() <= 1e-300 || det.abs() <= 1e-14 * (a[0][0] * a[1][1] * a[2][2]).abs() {
        return None;
    }
    let id = 1.0 / det;
    Some([
        [c00 * id, (a[0][2] * a[2][1] - a[0][1] * a[2][2]) * id, (a[0][1] * a[1][2] - a[0][2] * a[1][1]) * id],
        [c01 * id, (a[0][0] * a[2][2] - a[0][2] * a[2][0]) * id, (a[0][2] * a[1][0] - a[0][0] * a[1][2]) * id],
        [c02 * id, (a[0][1] * a[2][0] - a[0][0] * a[2][1]) * id, (a[0][0] * a[1][1] - a[0][1] * a[1][0]) * id],
    ])
}

fn inv2(k: &[[f64; 2]; 2]) -> Option<[[f64; 2]; 2]> {
    let det = k[0][0] * k[1][1] - k[0][1] * k[1][0];
    if !(det.is_finite()) || det.abs() <= 1e-300 || det.abs() <= 1e-14 * (k[0][0] * k[1][1]).abs() {
        return None;
    }
    Some([[k[1][1] / det, -k[0][1] / det], [-k[1][0] / det, k[0][0] / det]])
}

pub(crate) fn mul3(a: &M3, x: &[f64; 3]) -> [f64; 3] {
    [
        a[0][0] * x[0] + a[0][1] * x[1] + a[0][2] * x[2],
        a[1][0] * x[0] + a[1][1] * x[1] + a[1][2] * x[2],
        a[2][0] * x[0] + a[2][1] * x[1] + a[2][2] * x[2],
    ]
}

/// The element's state: basic deformations and forces, section deformations, forces
/// and flexibilities, the basic stiffness.
#[derive(Debug, Clone, PartialEq)]
struct State {
    v: [f64; 3],
    q: [f64; 3],
    e: Vec<[f64; 2]>,
    s: Vec<[f64; 2]>,
    fs: Vec<[[f64; 2]; 2]>,
    kb: M3,
}

/// A force-based beam-column element (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceBeamColumn {
    length_m: f64,
    xi: Vec<f64>,
    wt: Vec<f64>,
    sections: Vec<FibreSection>,
    committed: State,
    trial: State,
    /// Scratch: the trial state on entry to [`ForceBeamColumn::set_trial`].
    start: State,
    initial_kb: M3,
    max_iterations: usize,
    tolerance: f64,
}

/// Element flexibility sum_k w_k L b_k^T f_k b_k with b_k = [[1, 0, 0], [0, xi - 1, xi]].
fn flexibility(length_m: f64, xi: &[f64], wt: &[f64], fs: &[[[f64; 2]; 2]]) -> M3 {
    let mut f = [[0.0; 3]; 3];
    for ((&x, &w), fk) in xi.iter().zip(wt).zip(fs) {
        let (b1, b2) = (x - 1.0, x);
        let wl = w * length_m;
        f[0][0] += wl * fk[0][0];
        f[0][1] += wl * fk[0][1] * b1;
        f[0][2] += wl * fk[0][1] * b2;
        f[1][1] += wl * fk[1][1] * b1 * b1;
        f[1][2] += wl * fk[1][1] * b1 * b2;
        f[2][2] += wl * fk[1][1] * b2 * b2;
        // Symmetric sections have fk[0][1] = fk[1][0]; keep the lower part from it.
        f[1][0] += wl * fk[1][0] * b1;
        f[2][0] += wl * fk[1][0] * b2;
    }
    f[2][1] = f[1][2];
    f
}

impl ForceBeamColumn {
    /// An element of length `length_m` with `points` Gauss-Lobatto sections, each a copy
    /// of `section` in its virgin state.
    pub fn new(length_m: f64, section: &FibreSection, points: usize) -> Result<ForceBeamColumn> {
        Self::check_length(length_m)?;
        let (xi, wt) = lobatto(points)?;
        Self::with_points(length_m, section, xi, wt)
    }

    /// An element integrated by [`hinge_radau`]: the hinge at the base with length
    /// `lp_m` and `interior` Gauss-Legendre sections in the rest.
    pub fn with_hinge(length_m: f64, section: &FibreSection, lp_m: f64, interior: usize) -> Result<ForceBeamColumn> {
        Self::check_length(length_m)?;
        let (xi, wt) = hinge_radau(length_m, lp_m, interior)?;
        Self::with_points(length_m, section, xi, wt)
    }

    fn check_length(length_m: f64) -> Result<()> {
        if !(length_m.is_finite() && length_m > 0.0) {
            return Err(DynamicsError::InvalidParameter {
                name: "height_m",
                value: length_m,
                reason: "the element's length must be positive",
            });
        }
        Ok(())
    }

    /// An element with sections at `xi` (fractions of the length) of weights `wt`.
    fn with_points(length_m: f64, section: &FibreSection, xi: Vec<f64>, wt: Vec<f64>) -> Result<ForceBeamColumn> {
        let points = xi.len();
        let k0 = section.initial_tangent();
        let f0 = inv2(&k0).ok_or(DynamicsError::InvalidParameter {
            name: "section",
            value: k0[1][1],
            reason: "the section's initial tangent is singular",
        })?;
        let fs = vec![f0; points];
        let kb = inv3(&flexibility(length_m, &xi, &wt, &fs)).ok_or(DynamicsError::InvalidParameter {
            name: "section",
            value: k0[1][1],
            reason: "the element's initial flexibility is singular",
        })?;
        let st = State { v: [0.0; 3], q: [0.0; 3], e: vec![[0.0; 2]; points], s: vec![[0.0; 2]; points], fs, kb };
        Ok(ForceBeamColumn {
            length_m,
            xi,
            wt,
            sections: vec![section.clone(); points],
            committed: st.clone(),
            start: st.clone(),
            trial: st,
            initial_kb: kb,
            max_iterations: 20,
            tolerance: 1e-10,
        })
    }

    /// Length, m.
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    /// Positions of the sections along the element, as fractions of its length.
    pub fn section_positions(&self) -> &[f64] {
        &self.xi
    }

    /// Trial basic forces (N, M_i, M_j), N and N m.
    pub fn basic_forces(&self) -> [f64; 3] {
        self.trial.q
    }

    /// Trial basic stiffness, the inverse of the element flexibility.
    pub fn basic_stiffness(&self) -> M3 {
        self.trial.kb
    }

    /// The basic stiffness from the sections' initial tangents.
    pub fn initial_basic_stiffness(&self) -> M3 {
        self.initial_kb
    }

    /// Trial section forces (N, M) and deformations (axial strain, curvature) at section k.
    pub fn section_state(&self, k: usize) -> Option<([f64; 2], [f64; 2])> {
        Some((*self.trial.s.get(k)?, *self.trial.e.get(k)?))
    }

    /// Imposes the trial basic deformations `v`, iterating inside the element until the
    /// section forces equal b q (the section deformation residual within the tolerance);
    /// an increment that does not converge in 20 iterations is divided in 4, 16 and 64
    /// parts. `Err` when even that fails (the trial state is then the one on entry).
    pub fn set_trial(&mut self, v: [f64; 3]) -> Result<()> {
        let v0 = self.trial.v;
        let dv = [v[0] - v0[0], v[1] - v0[1], v[2] - v0[2]];
        if dv == [0.0; 3] {
            return Ok(());
        }
        if self.iterate(v) {
            return Ok(());
        }
        // Divide the increment; the entry state was overwritten, so it is rebuilt from
        // a copy taken now (failures are rare: the copy is not made on the fast path).
        self.restore_entry(v0)?;
        let mut parts = 4usize;
        while parts <= 64 {
            let mut ok = true;
            for p in 1..=parts {
                let f = p as f64 / parts as f64;
                let target = [v0[0] + f * dv[0], v0[1] + f * dv[1], v0[2] + f * dv[2]];
                if !self.iterate(target) {
                    ok = false;
                    break;
                }
            }
            if ok {
                return Ok(());
            }
            self.trial.clone_from(&self.start);
            self.sections.iter_mut().zip(&self.start.e).for_each(|(s, e)| {
                s.trial(e[0], e[1]);
            });
            parts *= 4;
        }
        Err(DynamicsError::StaticNoConvergence { what: "the element's iterations (the increment divided in 64)" })
    }

    /// After a failed increment from the trial basic deformations `v0`: the trial state
    /// back to the committed one, then iterated to `v0` (the state on entry, which is
    /// also kept in `start`).
    fn restore_entry(&mut self, v0: [f64; 3]) -> Result<()> {
        self.trial.clone_from(&self.committed);
        self.sections.iter_mut().zip(&self.committed.e).for_each(|(s, e)| {
            s.trial(e[0], e[1]);
        });
        if self.trial.v != v0 && !self.iterate(v0) {
            return Err(DynamicsError::StaticNoConvergence {
                what: "the element's iterations (the increment divided in 64)",
            });
        }
        self.start.clone_from(&self.trial);
        Ok(())
    }

    /// Element iterations from the current trial state to the basic deformations `v`.
    fn iterate(&mut self, v: [f64; 3]) -> bool {
        let t = &mut self.trial;
        let dv = [v[0] - t.v[0], v[1] - t.v[1], v[2] - t.v[2]];
        let mut dq = mul3(&t.kb, &dv);
        let scale = {
            let q0 = t.q.iter().map(|x| x.abs()).fold(0.0, f64::max) + dq.iter().map(|x| x.abs()).fold(0.0, f64::max);
            let v0 = v.iter().map(|x| x.abs()).fold(0.0, f64::max);
            (q0 * v0).max(1e-300)
        };
        let n = self.xi.len();
        for _ in 0..self.max_iterations {
            for (qi, d) in t.q.iter_mut().zip(&dq) {
                *qi += d;
            }
            let mut vr = [0.0; 3];
            let mut bad = false;
            for k in 0..n {
                let x = self.xi[k];
                let target = [t.q[0], t.q[1] * (x - 1.0) + t.q[2] * x];
                let ds = [target[0] - t.s[k][0], target[1] - t.s[k][1]];
                let f = &t.fs[k];
                t.e[k][0] += f[0][0] * ds[0] + f[0][1] * ds[1];
                t.e[k][1] += f[1][0] * ds[0] + f[1][1] * ds[1];
                let r = self.sections[k].trial(t.e[k][0], t.e[k][1]);
                t.s[k] = [r.axial_n, r.moment_nm];
                match inv2(&r.tangent) {
                    Some(fk) => t.fs[k] = fk,
                    None => {
                        bad = true;
                        break;
                    }
                }
                // Residual section deformation f (b q - s), integrated into v.
                let rs = [target[0] - t.s[k][0], target[1] - t.s[k][1]];
                let fk = &t.fs[k];
                let ek =
                    [t.e[k][0] + fk[0][0] * rs[0] + fk[0][1] * rs[1], t.e[k][1] + fk[1][0] * rs[0] + fk[1][1] * rs[1]];
                let wl = self.wt[k] * self.length_m;
                vr[0] += wl * ek[0];
                vr[1] += wl * (x - 1.0) * ek[1];
                vr[2] += wl * x * ek[1];
            }
            if bad || !vr.iter().all(|x| x.is_finite()) {
                return false;
            }
            match inv3(&flexibility(self.length_m, &self.xi, &self.wt, &t.fs)) {
                Some(kb) => t.kb = kb,
                None => return false,
            }
            let dvr = [v[0] - vr[0], v[1] - vr[1], v[2] - vr[2]];
            dq = mul3(&t.kb, &dvr);
            let energy = (dvr[0] * dq[0] + dvr[1] * dq[1] + dvr[2] * dq[2]).abs();
            if energy <= self.tolerance * scale {
                t.v = v;
                return true;
            }
        }
        false
    }

    /// Section trials by the sums of fibres on straight pieces or by every fibre
    /// ([`FibreSection::set_linear_pieces`]).
    pub fn set_linear_pieces(&mut self, on: bool) {
        self.sections.iter_mut().for_each(|s| s.set_linear_pieces(on));
    }

    /// Accepts the trial state.
    pub fn commit(&mut self) {
        self.sections.iter_mut().for_each(|s| s.commit());
        self.committed.clone_from(&self.trial);
    }

    /// Returns to the committed state.
    pub fn revert(&mut self) {
        self.sections.iter_mut().for_each(|s| s.revert());
        self.trial.clone_from(&self.committed);
    }
}
