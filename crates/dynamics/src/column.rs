//! The as-built column as a fibre beam-column (issue 18): a cantilever of height h, one
//! force-based element ([`ForceBeamColumn`], 5 Gauss-Lobatto sections by default) on a
//! [`FibreSection`], the deck mass lumped at the top, the axial load applied before the
//! lateral analysis, and P-Delta (OpenSees' `PDeltaCrdTransf2d`: the basic deformations
//! are linear in the displacements and the lateral force gains N Delta / h, so the
//! geometric stiffness N / h with N < 0 in compression) on by default.
//!
//! The top node has three degrees of freedom d = (a, w, theta): axial (up), lateral and
//! rotation; the base is fixed. The basic deformations are v = (a, -w/h, theta - w/h),
//! the resisting forces A^T q + (0, N w / h, 0).
//!
//! - Gravity: the axial load in 10 equal increments (Newton, load control), then held.
//! - Pushover: the lateral displacement at the top imposed step by step (displacement
//!   control), a and theta found by Newton with the axial load held and no moment.
//! - Dynamics: Newmark's average-acceleration method (gamma = 1/2, beta = 1/4) with
//!   Newton iterations, mass M on the lateral degree of freedom only, damping
//!   C = (2 zeta / w_n) K_0 with K_0 the initial stiffness (sections' initial tangents,
//!   without the geometric term, as OpenSees' `rayleigh 0 0 $b 0`) and w_n from the
//!   lateral stiffness after gravity (the tangent with a and theta condensed out,
//!   P-Delta included). A step that does not converge in 25 iterations is divided in 2,
//!   4, ... 64 substeps. Collapse is a result: a drift beyond the collapse drift
//!   (15 %) or a step that cannot converge even in 64 substeps ends the analysis with
//!   `collapsed = true`.

use crate::element::{ForceBeamColumn, inv3, mul3};
use crate::error::invalid;
use crate::ground::GroundMotion;
use crate::section::FibreSection;
use crate::{DynamicsError, Result};

type M3 = [[f64; 3]; 3];

/// Options of the fibre column.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ColumnOptions {
    /// P-Delta on (the default) or off.
    pub p_delta: bool,
    /// Gauss-Lobatto sections of the element (3 to 7; 5 by default).
    pub integration_points: usize,
    /// Drift ratio beyond which the column has collapsed (0.15 by default).
    pub collapse_drift: f64,
    /// Plastic-hinge integration (`crate::element::hinge_radau`) with this hinge length
    /// at the base, m, and `integration_points - 2` Gauss-Legendre sections in the
    /// interior; None (the default, OpenSees' `forceBeamColumn` default): Gauss-Lobatto
    /// over the whole height, whose softening branch depends on the number of points.
    #[serde(default)]
    pub hinge_length_m: Option<f64>,
}

impl Default for ColumnOptions {
    fn default() -> Self {
        ColumnOptions { p_delta: true, integration_points: 5, collapse_drift: 0.15, hinge_length_m: None }
    }
}

impl ColumnOptions {
    /// The mesh-objective column: plastic-hinge integration with hinge length `lp_m`
    /// (Scott and Fenves 2006, OpenSees' `HingeRadau` with its 2 interior points: 4
    /// sections), P-Delta, collapse at 15 % drift.
    pub fn hinge(lp_m: f64) -> ColumnOptions {
        ColumnOptions { integration_points: 4, hinge_length_m: Some(lp_m), ..Default::default() }
    }
}

/// A fibre cantilever column after gravity (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct FibreColumn {
    elem: ForceBeamColumn,
    height_m: f64,
    axial_load_n: f64,
    options: ColumnOptions,
    /// Trial and committed displacements (a, w, theta).
    d: [f64; 3],
    dc: [f64; 3],
    /// Lateral stiffness after gravity, N/m.
    k_lateral_n_m: f64,
}

/// One step of a pushover.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PushoverPoint {
    /// Lateral displacement of the top over the height.
    pub drift_ratio: f64,
    /// Base shear, N (the lateral force at the top, P-Delta included).
    pub base_shear_n: f64,
    /// Base moment, N m (from the section at the base).
    pub base_moment_nm: f64,
    /// Curvature of the base section, 1/m.
    pub base_curvature_1_m: f64,
    /// Axial displacement of the top, m (shortening negative).
    pub axial_displacement_m: f64,
}

/// Result of a dynamic analysis of the fibre column.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FibreColumnResponse {
    /// Peak |w| of the top, m.
    pub u_max_m: f64,
    /// u_max / h.
    pub drift_ratio: f64,
    /// Residual displacement: w at the end less the elastic recovery of the last
    /// lateral force, w_end - F_end / k_lateral, m (signed).
    pub residual_m: f64,
    /// |residual| / h.
    pub residual_drift_ratio: f64,
    /// The column collapsed (drift beyond the collapse drift or no convergence).
    pub collapsed: bool,
    /// When it collapsed, s.
    pub collapse_time_s: Option<f64>,
    /// w_n after gravity, rad/s.
    pub omega_n_rad_s: f64,
    /// Steps that needed substeps.
    pub subdivided_steps: usize,
}

/// Newton's displacement-increment test: max(|da|, |dw|, |dtheta| h) <= tol h.
fn norm_ok(dd: &[f64; 3], h: f64, tol: f64) -> bool {
    dd[0].abs().max(dd[1].abs()).max(dd[2].abs() * h) <= tol * h
}

/// Relative displacement tolerance of static analyses (gravity, pushover).
const STATIC_TOL: f64 = 1e-12;
/// Relative displacement tolerance of the dynamic steps.
const DYNAMIC_TOL: f64 = 1e-7;

impl FibreColumn {
    /// A cantilever of `height_m` on `section` carrying `axial_load_n` (compression
    /// positive, N), after gravity. Errors: a height not positive, an axial load not
    /// finite or beyond what the section carries (gravity does not converge).
    pub fn new(
        section: &FibreSection,
        height_m: f64,
        axial_load_n: f64,
        options: ColumnOptions,
    ) -> Result<FibreColumn> {
        if !(height_m.is_finite() && height_m > 0.0) {
            return Err(invalid("height_m", height_m, "the column height must be positive"));
        }
        if !(axial_load_n.is_finite() && axial_load_n >= 0.0) {
            return Err(invalid("axial_load_n", axial_load_n, "the axial load must be finite and >= 0 (compression)"));
        }
        if !(options.collapse_drift.is_finite() && options.collapse_drift > 0.0) {
            return Err(invalid("collapse_drift", options.collapse_drift, "must be positive"));
        }
        let squash = section.squash_load_n();
        if axial_load_n >= squash {
            return Err(DynamicsError::AxialLoad { axial_load_n, squash_load_n: squash });
        }
        let elem = match options.hinge_length_m {
            None => ForceBeamColumn::new(height_m, section, options.integration_points)?,
            Some(lp) => {
                if !(3..=7).contains(&options.integration_points) {
                    return Err(invalid(
                        "integration_points",
                        options.integration_points as f64,
                        "a hinge integration takes 3 to 7 sections (2 in the hinge, 1 to 5 inside)",
                    ));
                }
                ForceBeamColumn::with_hinge(height_m, section, lp, options.integration_points - 2)?
            }
        };
        let mut col =
            FibreColumn { elem, height_m, axial_load_n, options, d: [0.0; 3], dc: [0.0; 3], k_lateral_n_m: 0.0 };
        // Gravity in 10 increments of load control.
        let steps = 10;
        for i in 1..=steps {
            let p = axial_load_n * i as f64 / steps as f64;
            col.solve_static([-p, 0.0, 0.0], None).map_err(|_| {
                invalid(
                    "axial_load_n",
                    axial_load_n,
                    "the column cannot carry this axial load (gravity did not converge)",
                )
            })?;
            col.commit();
        }
        col.k_lateral_n_m = col.lateral_tangent_n_m();
        if col.k_lateral_n_m.is_nan() || col.k_lateral_n_m <= 0.0 {
            return Err(invalid(
                "axial_load_n",
                axial_load_n,
                "the column has no lateral stiffness under this axial load (buckling)",
            ));
        }
        Ok(col)
    }

    /// Height, m.
    pub fn height_m(&self) -> f64 {
        self.height_m
    }

    /// Lateral stiffness after gravity (a and theta condensed out), N/m.
    pub fn lateral_stiffness_n_m(&self) -> f64 {
        self.k_lateral_n_m
    }

    /// The element.
    pub fn element(&self) -> &ForceBeamColumn {
        &self.elem
    }

    /// Trial displacements of the top (a, w, theta).
    pub fn displacements(&self) -> [f64; 3] {
        self.d
    }

    fn v_of(&self, d: &[f64; 3]) -> [f64; 3] {
        let il = 1.0 / self.height_m;
        [d[0], -d[1] * il, d[2] - d[1] * il]
    }

    fn set_d(&mut self, d: [f64; 3]) -> Result<()> {
        self.elem.set_trial(self.v_of(&d))?;
        self.d = d;
        Ok(())
    }

    /// A^T k A for a basic stiffness k.
    fn global(&self, kb: &M3) -> M3 {
        let il = 1.0 / self.height_m;
        let a = [[1.0, 0.0, 0.0], [0.0, -il, 0.0], [0.0, -il, 1.0]];
        let mut k = [[0.0; 3]; 3];
        for (i, ki) in k.iter_mut().enumerate() {
            for (j, kij) in ki.iter_mut().enumerate() {
                let mut s = 0.0;
                for (m, am) in a.iter().enumerate() {
                    for (n, an) in a.iter().enumerate() {
                        s += am[i] * kb[m][n] * an[j];
                    }
                }
                *kij = s;
            }
        }
        k
    }

    /// Resisting forces and tangent at the trial state.
    fn resisting(&self) -> ([f64; 3], M3) {
        let q = self.elem.basic_forces();
        let il = 1.0 / self.height_m;
        let mut f = [q[0], -(q[1] + q[2]) * il, q[2]];
        let mut k = self.global(&self.elem.basic_stiffness());
        if self.options.p_delta {
            f[1] += q[0] * self.d[1] * il;
            k[1][1] += q[0] * il;
        }
        (f, k)
    }

    /// Lateral tangent with a and theta condensed out, N/m.
    pub fn lateral_tangent_n_m(&self) -> f64 {
        let (_, k) = self.resisting();
        let (kaa, kat, ktt) = (k[0][0], k[0][2], k[2][2]);
        let det = kaa * ktt - kat * kat;
        let (kwa, kwt) = (k[1][0], k[1][2]);
        // k_ww - [k_wa k_wt] inv([[kaa kat] [kat ktt]]) [k_aw k_tw]^T
        k[1][1] - (kwa * (ktt * k[0][1] - kat * k[2][1]) + kwt * (kaa * k[2][1] - kat * k[0][1])) / det
    }

    /// Newton on the static equilibrium with external forces `ext`; with `fixed_w`, the
    /// lateral displacement is imposed and only a and theta are solved for.
    fn solve_static(&mut self, ext: [f64; 3], fixed_w: Option<f64>) -> Result<()> {
        let mut d = self.d;
        if let Some(w) = fixed_w {
            // The predictor of OpenSees' DisplacementControl: the tangent's response to a
            // lateral force, scaled to the imposed increment (a and theta move with it).
            let (_, k) = self.resisting();
            let u1 = inv3(&k).map(|ki| mul3(&ki, &[0.0, 1.0, 0.0]));
            match u1 {
                Some(u1) if u1[1].is_finite() && u1[1] != 0.0 => {
                    let f = (w - d[1]) / u1[1];
                    d = [d[0] + f * u1[0], w, d[2] + f * u1[2]];
                }
                _ => d[1] = w,
            }
        }
        self.set_d(d)?;
        for _ in 0..50 {
            let (f, k) = self.resisting();
            let r = [ext[0] - f[0], ext[1] - f[1], ext[2] - f[2]];
            let dd = if fixed_w.is_some() {
                let det = k[0][0] * k[2][2] - k[0][2] * k[2][0];
                if det.abs() <= 1e-300 {
                    break;
                }
                [(k[2][2] * r[0] - k[0][2] * r[2]) / det, 0.0, (k[0][0] * r[2] - k[2][0] * r[0]) / det]
            } else {
                match inv3(&k) {
                    Some(ki) => mul3(&ki, &r),
                    None => break,
                }
            };
            if !dd.iter().all(|x| x.is_finite()) {
                break;
            }
            if norm_ok(&dd, self.height_m, STATIC_TOL) {
                return Ok(());
            }
            let nd = [self.d[0] + dd[0], self.d[1] + dd[1], self.d[2] + dd[2]];
            self.set_d(nd)?;
        }
        Err(DynamicsError::StaticNoConvergence { what: "the static equilibrium (50 Newton iterations)" })
    }

    fn commit(&mut self) {
        self.elem.commit();
        self.dc = self.d;
    }

    fn revert(&mut self) {
        self.elem.revert();
        self.d = self.dc;
    }

    fn pushover_point(&self) -> PushoverPoint {
        let (f, _) = self.resisting();
        let (s, e) = self.elem.section_state(0).unwrap_or(([0.0; 2], [0.0; 2]));
        PushoverPoint {
            drift_ratio: self.d[1] / self.height_m,
            base_shear_n: f[1],
            base_moment_nm: s[1],
            base_curvature_1_m: e[1],
            axial_displacement_m: self.d[0],
        }
    }

    /// A displacement-controlled pushover through the drift ratios `drifts` (in order,
    /// any sign: a cyclic history is a list that turns back), each reached in
    /// `substeps` equal increments; one point per drift. The column is left at the last
    /// drift. A drift that cannot be reached (the section fails) ends the list early.
    pub fn pushover(&mut self, drifts: &[f64], substeps: usize) -> Vec<PushoverPoint> {
        let mut out = Vec::with_capacity(drifts.len());
        let ext = [-self.axial_load_n, 0.0, 0.0];
        'outer: for &dr in drifts {
            let w0 = self.dc[1];
            let w1 = dr * self.height_m;
            let n = substeps.max(1);
            for j in 1..=n {
                let w = w0 + (w1 - w0) * j as f64 / n as f64;
                if self.solve_static(ext, Some(w)).is_err() {
                    self.revert();
                    break 'outer;
                }
                self.commit();
            }
            out.push(self.pushover_point());
        }
        out
    }
}

/// A monotonic pushover of a fresh column to `drift_to` in `steps` equal steps (the
/// first point is the state after gravity, at zero drift).
pub fn pushover(
    section: &FibreSection,
    height_m: f64,
    axial_load_n: f64,
    drift_to: f64,
    steps: usize,
    options: ColumnOptions,
) -> Result<Vec<PushoverPoint>> {
    if !(drift_to.is_finite() && drift_to != 0.0) {
        return Err(invalid("drift_to", drift_to, "the target drift must be finite and not zero"));
    }
    if steps == 0 {
        return Err(invalid("steps", 0.0, "a pushover needs at least one step"));
    }
    let mut col = FibreColumn::new(section, height_m, axial_load_n, options)?;
    let mut out = vec![col.pushover_point()];
    let drifts: Vec<f64> = (1..=steps).map(|i| drift_to * i as f64 / steps as f64).collect();
    out.extend(col.pushover(&drifts, 4));
    Ok(out)
}

/// Dynamic analysis of the fibre column of `section` (height `height_m`, deck mass
/// `mass_kg` at the top, axial load `axial_load_n`, compression positive) under
/// `motion`, followed by `tail_s` of free vibration (module docs).
#[allow(
    clippy::too_many_arguments,
    reason = "the physical parameters of the column, each with its unit in its name, as OpenSees takes them"
)]
pub fn simulate_fibre_column(
    section: &FibreSection,
    height_m: f64,
    mass_kg: f64,
    axial_load_n: f64,
    zeta: f64,
    motion: &GroundMotion,
    tail_s: f64,
    options: ColumnOptions,
) -> Result<FibreColumnResponse> {
    if !(mass_kg.is_finite() && mass_kg > 0.0) {
        return Err(invalid("mass_kg", mass_kg, "the deck mass must be positive"));
    }
    if !(zeta.is_finite() && (0.0..1.0).contains(&zeta)) {
        return Err(invalid("zeta", zeta, "the damping ratio must lie in [0, 1)"));
    }
    if !(tail_s.is_finite() && tail_s >= 0.0) {
        return Err(invalid("tail_s", tail_s, "must be non-negative"));
    }
    let mut col = FibreColumn::new(section, height_m, axial_load_n, options)?;
    // Gravity by every fibre; the time steps by the sums of the fibres on straight
    // pieces (`FibreSection`, issue 32).
    col.elem.set_linear_pieces(true);
    let omega = (col.k_lateral_n_m / mass_kg).sqrt();
    let c = {
        let k0 = col.global(&col.elem.initial_basic_stiffness());
        let b = 2.0 * zeta / omega;
        k0.map(|r| r.map(|x| x * b))
    };
    let dt = motion.dt_s();
    let acc = motion.accel_m_s2();
    let n_motion = acc.len() - 1;
    let n_tail = (tail_s / dt).ceil() as usize;
    let ext_a = -axial_load_n;
    let mut vel = [0.0f64; 3];
    // Initial acceleration: M a0 = -M ag(0) on the lateral degree of freedom.
    let mut acl = [0.0, -acc[0], 0.0];
    let mut umax = 0.0f64;
    let mut subdivided = 0usize;
    let h_col = height_m;
    let mut collapse_time = None;
    let ag_at = |k: usize| if k <= n_motion { acc[k] } else { 0.0 };
    'steps: for k in 0..n_motion + n_tail {
        let (g0, g1) = (ag_at(k), ag_at(k + 1));
        let mut parts = 1usize;
        // The column at the start of the step, cloned only once a step has failed.
        let mut start: Option<(FibreColumn, [f64; 3], [f64; 3])> = None;
        loop {
            let h = dt / parts as f64;
            let mut ok = true;
            let mut peak = umax;
            for j in 1..=parts {
                let ag = g0 + (g1 - g0) * j as f64 / parts as f64;
                if !newmark_step(&mut col, &c, mass_kg, ext_a, ag, h, &mut vel, &mut acl) {
                    ok = false;
                    break;
                }
                col.commit();
                peak = peak.max(col.d[1].abs());
                if peak > options.collapse_drift * h_col {
                    umax = peak;
                    collapse_time = Some((k as f64 + j as f64 / parts as f64) * dt);
                    break 'steps;
                }
            }
            if ok {
                umax = peak;
                if parts > 1 {
                    subdivided += 1;
                }
                break;
            }
            match &start {
                None => {
                    // Nothing was committed: the committed state is the step's start.
                    col.revert();
                    start = Some((col.clone(), vel, acl));
                }
                Some((c0, v0, a0)) => {
                    col = c0.clone();
                    (vel, acl) = (*v0, *a0);
                }
            }
            if parts >= 64 {
                collapse_time = Some(k as f64 * dt);
                break 'steps;
            }
            parts *= 2;
        }
    }
    let (f, _) = col.resisting();
    let residual = col.d[1] - f[1] / col.k_lateral_n_m;
    Ok(FibreColumnResponse {
        u_max_m: umax,
        drift_ratio: umax / h_col,
        residual_m: residual,
        residual_drift_ratio: residual.abs() / h_col,
        collapsed: collapse_time.is_some(),
        collapse_time_s: collapse_time,
        omega_n_rad_s: omega,
        subdivided_steps: subdivided,
    })
}

/// One Newmark step of length `h` to ground acceleration `ag`; `false` (state not
/// committed, to be reverted) when Newton does not converge.
#[allow(
    clippy::too_many_arguments,
    reason = "one Newmark step of the column: its state, the step and the load, each a physical quantity"
)]
fn newmark_step(
    col: &mut FibreColumn,
    c: &M3,
    mass_kg: f64,
    ext_a: f64,
    ag: f64,
    h: f64,
    vel: &mut [f64; 3],
    acl: &mut [f64; 3],
) -> bool {
    let (gamma, beta) = (0.5, 0.25);
    let d0 = col.dc;
    let (v0, a0) = (*vel, *acl);
    let (c1, c2) = (1.0 / (beta * h * h), gamma / (beta * h));
    let state = |d: &[f64; 3]| {
        let mut a = [0.0; 3];
        let mut v = [0.0; 3];
        for i in 0..3 {
            let du = d[i] - d0[i];
            a[i] = c1 * du - v0[i] / (beta * h) - (0.5 / beta - 1.0) * a0[i];
            v[i] = c2 * du + (1.0 - gamma / beta) * v0[i] + h * (1.0 - gamma / (2.0 * beta)) * a0[i];
        }
        (v, a)
    };
    for _ in 0..25 {
        let (v, a) = state(&col.d);
        let (f, k) = col.resisting();
        let cv = mul3(c, &v);
        let r = [ext_a - f[0] - cv[0], -mass_kg * ag - mass_kg * a[1] - f[1] - cv[1], -f[2] - cv[2]];
        let mut ke = k;
        for i in 0..3 {
            for j in 0..3 {
                ke[i][j] += c2 * c[i][j];
            }
        }
        ke[1][1] += c1 * mass_kg;
        let Some(ki) = inv3(&ke) else { return false };
        let dd = mul3(&ki, &r);
        if !dd.iter().all(|x| x.is_finite()) {
            return false;
        }
        if norm_ok(&dd, col.height_m, DYNAMIC_TOL) {
            (*vel, *acl) = (v, a);
            return true;
        }
        let nd = [col.d[0] + dd[0], col.d[1] + dd[1], col.d[2] + dd[2]];
        if col.set_d(nd).is_err() {
            return false;
        }
    }
    false
}

/// The SDOF column calibrated to the fibre column's pushover (issue 18): the fast
/// option of large studies with the fibre model's backbone.
///
/// From a pushover without P-Delta to 10 % drift in 50 steps (the material backbone):
/// the peak (u_p, F_p); the effective stiffness k_e, the secant at 0.6 F_p on the rising
/// branch (ASCE 41-17, section 7.4.3.2.5); u_y = F_p / k_e (at most u_p), no hardening
/// from u_y to u_p; past the peak a straight line to the smallest force after it
/// (u_r, F_r), then flat (the strength loss of the fibre column). The column is the
/// degrading (modified Clough) rule on that backbone with w_n = sqrt(k_e / m), P-Delta
/// P / (m h) (P the axial load), and the fibre column's own damping coefficient: the
/// fibre column's damping is proportional to its initial stiffness, c = 2 zeta m w_0
/// with w_0 from its lateral tangent after gravity k_0 ([`simulate_fibre_column`]), so
/// the SDOF column's damping ratio at w_n is zeta sqrt(k_0 / k_e) (issue 44: with
/// `zeta` at w_n the SDOF column had a third less damping than the column it stands
/// for, which alone made its full-contact drift 12 % larger), and below the yield point
/// an uncracked branch (`uncracked_branch`, [`crate::Cracking`]: the fibre column's
/// initial stiffness to the cracking drift, then a line through the pushover at 0.3
/// F_p to the yield point), so that at small amplitude the SDOF column is as stiff as
/// the fibre column; w_n stays the effective stiffness at yield. Also returns the
/// pushover the calibration used.
pub fn calibrate_sdof(
    section: &FibreSection,
    height_m: f64,
    mass_kg: f64,
    axial_load_n: f64,
    zeta: f64,
) -> Result<(crate::FixedBaseColumn, Vec<PushoverPoint>)> {
    calibrate_sdof_with(section, height_m, mass_kg, axial_load_n, zeta, ColumnOptions::default())
}

/// The uncracked branch of the calibrated backbone (issue 44): w_0^2 from the fibre
/// column's lateral tangent after gravity without P-Delta (the backbone's own, P-Delta
/// is added to the whole), and the cracking drift where that line meets the line
/// through the pushover's point at 0.3 F_p and the yield point (u_y, F_p), from a
/// pushover to the 0.6 F_p point `u06` in 30 steps. None where the fibre column is not
/// stiffer there than the trilinear needs (no uncracked branch: the bilinear backbone).
fn uncracked_branch(
    section: &FibreSection,
    height_m: f64,
    mass_kg: f64,
    axial_load_n: f64,
    options: ColumnOptions,
    (u06, fp, uy): (f64, f64, f64),
) -> Option<crate::Cracking> {
    let no_pd = ColumnOptions { p_delta: false, ..options };
    let kc = FibreColumn::new(section, height_m, axial_load_n, no_pd).ok()?.lateral_stiffness_n_m();
    let po = pushover(section, height_m, axial_load_n, u06 / height_m, 30, no_pd).ok()?;
    let target = 0.3 * fp;
    let k = po.iter().position(|p| p.base_shear_n >= target)?.max(1);
    let (a, b) = (&po[k - 1], &po[k]);
    let (u0, f0, u1, f1) = (a.drift_ratio * height_m, a.base_shear_n, b.drift_ratio * height_m, b.base_shear_n);
    let u03 = if f1 > f0 { u0 + (target - f0) * (u1 - u0) / (f1 - f0) } else { u1 };
    let k1 = (fp - target) / (uy - u03);
    let uc = (target - k1 * u03) / (kc - k1);
    let ok = k1 > 0.0 && kc > k1 && uc > 0.0 && uc < u03 && kc * uc < fp && kc * uy > fp;
    ok.then(|| crate::Cracking { omega_0_rad_s: (kc / mass_kg).sqrt(), u_crack_m: uc })
}

/// [`calibrate_sdof`] on the pushover of the fibre column with `options` (its
/// integration; the pushover itself runs without P-Delta, which the SDOF column adds).
pub fn calibrate_sdof_with(
    section: &FibreSection,
    height_m: f64,
    mass_kg: f64,
    axial_load_n: f64,
    zeta: f64,
    options: ColumnOptions,
) -> Result<(crate::FixedBaseColumn, Vec<PushoverPoint>)> {
    if !(mass_kg.is_finite() && mass_kg > 0.0) {
        return Err(invalid("mass_kg", mass_kg, "the deck mass must be positive"));
    }
    let po = pushover(section, height_m, axial_load_n, 0.10, 50, ColumnOptions { p_delta: false, ..options })?;
    let pts: Vec<(f64, f64)> = po.iter().map(|p| (p.drift_ratio * height_m, p.base_shear_n)).collect();
    let (ip, &(up, fp)) = pts.iter().enumerate().max_by(|a, b| a.1.1.total_cmp(&b.1.1)).ok_or(invalid(
        "steps",
        0.0,
        "the pushover has no points",
    ))?;
    if fp.is_nan() || fp <= 0.0 || ip == 0 {
        return Err(invalid("axial_load_n", axial_load_n, "the column has no lateral strength under this axial load"));
    }
    // Secant at 0.6 F_p on the rising branch.
    let target = 0.6 * fp;
    let k = pts[..=ip].iter().position(|p| p.1 >= target).unwrap_or(ip).max(1);
    let (u0, f0) = pts[k - 1];
    let (u1, f1) = pts[k];
    let u06 = if f1 > f0 { u0 + (target - f0) * (u1 - u0) / (f1 - f0) } else { u1 };
    let ke = target / u06;
    let uy = (fp / ke).min(up);
    let omega = (ke / mass_kg).sqrt();
    let k0 = FibreColumn::new(section, height_m, axial_load_n, options)?.lateral_stiffness_n_m();
    let zeta_e = zeta * (k0 / ke).sqrt();
    if !(zeta_e.is_finite() && zeta_e < 1.0) {
        return Err(invalid(
            "zeta",
            zeta,
            "the fibre column's damping is overcritical at the SDOF column's effective stiffness",
        ));
    }
    let col = crate::FixedBaseColumn::new(omega, zeta_e, height_m, uy, 0.0, crate::Hysteresis::Degrading)?;
    let col = match uncracked_branch(section, height_m, mass_kg, axial_load_n, options, (u06, fp, uy)) {
        Some(c) => col.with_cracking(c)?,
        None => col,
    };
    let after = &pts[ip..];
    let (ir, &(ur, fr)) = after.iter().enumerate().min_by(|a, b| a.1.1.total_cmp(&b.1.1)).expect("the peak itself");
    let col = if ir > 0 && fr < 0.99 * fp && ur > up.max(uy) {
        col.with_softening(crate::Softening {
            u_peak_m: up.max(uy),
            u_residual_m: ur,
            residual_ratio: (fr / fp).clamp(0.0, 1.0),
        })?
    } else {
        col
    };
    let col = col.with_p_delta(axial_load_n / (mass_kg * height_m))?;
    Ok((col, po))
}
