//! Uniaxial materials of the fibre section (issue 18): longitudinal steel by the
//! Menegotto-Pinto law with the Filippou, Popov and Bertero (1983) curvature update, as
//! OpenSees' `Steel02` (no isotropic hardening). Each material keeps a committed state
//! and a trial state: [`Steel02::trial`] evaluates a strain from the committed state,
//! [`Steel02::commit`] accepts it, so a Newton iteration may try many strains per step.
//!
//! Checked against OpenSees 3.7.1 (openseespy) on cyclic strain histories
//! (`tools/reference/opensees_materials.py`, `tests/data/opensees_steel02.json`).

use crate::{DynamicsError, Result};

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
}

impl Steel02 {
    /// Yield stress `fy_pa` (Pa), modulus `e0_pa` (Pa), hardening ratio `b` (0 <= b < 1)
    /// and the transition parameters R0, cR1, cR2 (18, 0.925, 0.15 in the study).
    pub fn new(fy_pa: f64, e0_pa: f64, b: f64, r0: f64, cr1: f64, cr2: f64) -> Result<Steel02> {
        let check = |name: &'static str, v: f64, ok: bool, reason: &'static str| {
            if ok && v.is_finite() { Ok(()) } else { Err(DynamicsError::InvalidParameter { name, value: v, reason }) }
        };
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
        };
        Ok(Steel02 { fy_pa, e0_pa, b, r0, cr1, cr2, committed: s, trial: s })
    }

    /// The study's steel: R0 = 18, cR1 = 0.925, cR2 = 0.15.
    pub fn study(fy_pa: f64, e0_pa: f64, b: f64) -> Result<Steel02> {
        Steel02::new(fy_pa, e0_pa, b, 18.0, 0.925, 0.15)
    }

    /// Initial modulus, Pa.
    pub fn initial_tangent_pa(&self) -> f64 {
        self.e0_pa
    }

    /// Stress (Pa) and tangent (Pa) at strain `eps` from the committed state.
    pub fn trial(&mut self, eps: f64) -> (f64, f64) {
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
        let xi = ((t.eps_pl - t.eps_0) / ey).abs();
        let r = self.r0 * (1.0 - self.cr1 * xi / (self.cr2 + xi));
        let span = t.eps_0 - t.eps_r;
        let x = (eps - t.eps_r) / span;
        let d1 = 1.0 + x.abs().powf(r);
        let d2 = d1.powf(1.0 / r);
        let star = b * x + (1.0 - b) * x / d2;
        t.sig = star * (t.sig_0 - t.sig_r) + t.sig_r;
        t.tangent_pa = (b + (1.0 - b) / (d1 * d2)) * (t.sig_0 - t.sig_r) / span;
        self.trial = t;
        (t.sig, t.tangent_pa)
    }

    /// Accepts the last trial state.
    pub fn commit(&mut self) {
        self.committed = self.trial;
    }

    /// Returns to the committed state.
    pub fn revert(&mut self) {
        self.trial = self.committed;
    }

    /// Committed strain and stress (Pa).
    pub fn committed(&self) -> (f64, f64) {
        (self.committed.eps, self.committed.sig)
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

    #[test]
    fn bad_parameters_are_named() {
        let e = Steel02::study(-1.0, 200e9, 0.01).unwrap_err().to_string();
        assert!(e.contains("fy_pa"), "{e}");
        let e = Steel02::study(420e6, 200e9, 1.5).unwrap_err().to_string();
        assert!(e.contains("b = 1.5"), "{e}");
    }
}
