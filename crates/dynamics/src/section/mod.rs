//! A fibre section for the as-built column of issue 18: strips of confined core and
//! unconfined cover concrete ([`Concrete04`]) and longitudinal bars ([`Steel02`]) at their
//! heights y across the bending direction. Plane sections: the strain of a fibre at y is
//! eps = eps_a - y kappa (OpenSees' 2D convention), so N = sum sigma A and
//! M = -sum sigma y A, with the tangent
//! [[sum E A, -sum E y A], [-sum E y A, sum E y^2 A]].
//!
//! Strips are integrated exactly (area and first moment of each strip of a circle or a
//! rectangle), so the discretisation only lumps each strip's own second moment; bars
//! overlap the concrete (as an OpenSees section of patches and layers does).

use crate::materials::{Concrete04, LinearPiece, Steel02};
use crate::{DynamicsError, Result};
use std::sync::Arc;

/// The material of a fibre.
#[derive(Debug, Clone, PartialEq)]
pub enum FibreMaterial {
    /// Longitudinal steel.
    Steel(Steel02),
    /// Concrete (core or cover).
    Concrete(Concrete04),
}

impl FibreMaterial {
    fn trial(&mut self, eps: f64) -> (f64, f64) {
        match self {
            FibreMaterial::Steel(m) => m.trial(eps),
            FibreMaterial::Concrete(m) => m.trial(eps),
        }
    }
    fn initial_tangent_pa(&self) -> f64 {
        match self {
            FibreMaterial::Steel(m) => m.initial_tangent_pa(),
            FibreMaterial::Concrete(m) => m.initial_tangent_pa(),
        }
    }
}

/// One fibre: its height across the bending direction, area and material.
#[derive(Debug, Clone, PartialEq)]
pub struct Fibre {
    /// Height of the centroid from the section's centre, m.
    pub y_m: f64,
    /// Area, m^2.
    pub area_m2: f64,
    /// Material.
    pub material: FibreMaterial,
}

/// Axial force (N, tension positive), moment (N m) and the 2 x 2 tangent
/// d(N, M) / d(eps_a, kappa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionResponse {
    /// Axial force, N.
    pub axial_n: f64,
    /// Moment, N m.
    pub moment_nm: f64,
    /// Tangent [[dN/de, dN/dk], [dM/de, dM/dk]] (N, N m, N m, N m^2).
    pub tangent: [[f64; 2]; 2],
}

/// A fibre section (module docs).
///
/// The fibres as given are kept, virgin, for [`FibreSection::fibres`]; the state lives
/// in two structure-of-arrays layers, the concrete fibres and the bars (issue 32: one
/// loop per material without dispatch, heights and areas contiguous).
///
/// Most fibres of a column in an earthquake sit, at any step, on a straight piece of
/// their law ([`LinearPiece`]: concrete on its unloading-reloading line, beyond it at
/// zero stress, or cracked; steel on the elastic start of its branch). The section keeps
/// the sums of those pieces (N, M and the tangent are linear in the section
/// deformations on them); a trial checks each fibre's strain against its piece and
/// evaluates only the fibres off it (on the envelope, on the curve, or whose strain
/// left the interval), correcting the sums by them. A fibre that stays on its piece
/// changes no history, so its material is brought to its committed strain only when it
/// next leaves the piece, by the trial and commit that fibre-by-fibre evaluation would
/// have made at that strain: the material histories are the ones fibre-by-fibre
/// evaluation gives, and the section forces differ from it by rounding (another order of
/// the same sums).
#[derive(Debug, Clone, PartialEq)]
pub struct FibreSection {
    fibres: Arc<[Fibre]>,
    concrete: Layer<Concrete04>,
    steel: Layer<Steel02>,
    /// The sums of the pieces (see [`Linear`]).
    linear: Linear,
    /// Piece changes added to `linear` since it was last summed afresh.
    updates: usize,
    /// The deformations (axial strain, curvature) of the last trial, and whether it is
    /// still to be committed or reverted.
    last: (f64, f64),
    pending: bool,
    /// The committed deformations and the number of commits.
    committed: (f64, f64),
    commits: u64,
    /// Trials sum the pieces ([`FibreSection::set_linear_pieces`]); off, every fibre is
    /// evaluated in the order given.
    pieces_on: bool,
}

/// The fibres of one material: heights (m), areas (m^2), states and their pieces.
#[derive(Debug, Clone, PartialEq)]
struct Layer<M> {
    y_m: Vec<f64>,
    area_m2: Vec<f64>,
    material: Vec<M>,
    /// The piece of each committed state (an empty interval when there is none), and
    /// its interval's ends again, contiguous for the check of every trial.
    piece: Vec<LinearPiece>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    dir: Vec<f64>,
    /// The section's commit at which each fibre's material last committed; a fibre
    /// whose number is older stayed on its piece since, its material at an earlier
    /// point of the piece than the committed strain.
    synced: Vec<u64>,
    /// The fibres evaluated (off their pieces) in the last trial.
    evaluated: Vec<u32>,
}
/// An empty interval: every strain is off it.
const NO_PIECE: LinearPiece = LinearPiece {
    lo: f64::INFINITY,
    hi: f64::NEG_INFINITY,
    direction: 0.0,
    slope_pa: 0.0,
    intercept_pa: 0.0,
    tangent_pa: 0.0,
};

/// A material of a fibre layer.
trait LayerMaterial: Clone {
    fn trial(&mut self, eps: f64) -> (f64, f64);
    fn commit(&mut self);
    fn revert(&mut self);
    fn linear_piece(&self) -> Option<LinearPiece>;
}

impl LayerMaterial for Concrete04 {
    #[inline(always)]
    fn trial(&mut self, eps: f64) -> (f64, f64) {
        Concrete04::trial(self, eps)
    }
    #[inline(always)]
    fn commit(&mut self) {
        Concrete04::commit(self)
    }
    #[inline(always)]
    fn revert(&mut self) {
        Concrete04::revert(self)
    }
    #[inline(always)]
    fn linear_piece(&self) -> Option<LinearPiece> {
        Concrete04::linear_piece(self)
    }
}

impl LayerMaterial for Steel02 {
    #[inline(always)]
    fn trial(&mut self, eps: f64) -> (f64, f64) {
        Steel02::trial(self, eps)
    }
    #[inline(always)]
    fn commit(&mut self) {
        Steel02::commit(self)
    }
    #[inline(always)]
    fn revert(&mut self) {
        Steel02::revert(self)
    }
    #[inline(always)]
    fn linear_piece(&self) -> Option<LinearPiece> {
        Steel02::linear_piece(self)
    }
}

impl<M: LayerMaterial> Layer<M> {
    fn new() -> Layer<M> {
        Layer {
            y_m: Vec::new(),
            area_m2: Vec::new(),
            material: Vec::new(),
            piece: Vec::new(),
            lo: Vec::new(),
            hi: Vec::new(),
            dir: Vec::new(),
            synced: Vec::new(),
            evaluated: Vec::new(),
        }
    }

    fn push(&mut self, y_m: f64, area_m2: f64, m: M) {
        let p = m.linear_piece().unwrap_or(NO_PIECE);
        self.y_m.push(y_m);
        self.area_m2.push(area_m2);
        self.piece.push(p);
        self.lo.push(p.lo);
        self.hi.push(p.hi);
        self.dir.push(p.direction);
        self.material.push(m);
        self.synced.push(0);
    }

    /// One trial at (eps_a, kappa) from the committed (eps_a, kappa) `at` (commit number
    /// `commits`): the fibres off their pieces evaluated, their differences from the
    /// pieces added to `sums`. `DIRECTED`: the pieces may hold on one side of the
    /// committed strain only (steel).
    #[inline(always)]
    fn trial<const DIRECTED: bool>(
        &mut self,
        (eps_a, kappa_1_m): (f64, f64),
        at: (f64, f64),
        commits: u64,
        sums: &mut Sums,
    ) {
        // First the check, a tight loop over contiguous heights and intervals; then the
        // fibres off their pieces.
        let n = self.material.len();
        let (y, lo, hi, dir) = (&self.y_m[..n], &self.lo[..n], &self.hi[..n], &self.dir[..n]);
        self.evaluated.clear();
        for i in 0..n {
            let eps = eps_a - y[i] * kappa_1_m;
            let mut on = eps > lo[i] && eps < hi[i];
            if DIRECTED {
                on &= (eps - (at.0 - y[i] * at.1)) * dir[i] >= 0.0;
            }
            if !on {
                self.evaluated.push(i as u32);
            }
        }
        for k in 0..self.evaluated.len() {
            let i = self.evaluated[k] as usize;
            self.evaluate(i, eps_a - self.y_m[i] * kappa_1_m, at, commits, sums);
        }
    }

    /// One trial evaluating every fibre in order, the plain sums of their stresses.
    fn trial_every(&mut self, (eps_a, kappa_1_m): (f64, f64), at: (f64, f64), commits: u64, sums: &mut Sums) {
        self.evaluated.clear();
        for i in 0..self.material.len() {
            let y = self.y_m[i];
            self.sync(i, at, commits);
            let (s, e) = self.material[i].trial(eps_a - y * kappa_1_m);
            sums.add(s, e, y, self.area_m2[i]);
            self.evaluated.push(i as u32);
        }
    }

    /// Fibre `i`'s material to its committed strain on its piece (the section committed
    /// at `at`, commit number `commits`), by the trial and commit fibre-by-fibre
    /// evaluation made there, if it stayed on the piece since its last commit.
    #[inline(always)]
    fn sync(&mut self, i: usize, at: (f64, f64), commits: u64) {
        if self.synced[i] != commits {
            let m = &mut self.material[i];
            m.trial(at.0 - self.y_m[i] * at.1);
            m.commit();
            self.synced[i] = commits;
        }
    }

    /// The trial of fibre `i` off its piece at strain `eps`.
    #[inline(always)]
    fn evaluate(&mut self, i: usize, eps: f64, at: (f64, f64), commits: u64, sums: &mut Sums) {
        let (y, a, p) = (self.y_m[i], self.area_m2[i], self.piece[i]);
        self.sync(i, at, commits);
        let (s, e) = self.material[i].trial(eps);
        sums.add(s - (p.slope_pa * eps + p.intercept_pa), e - p.tangent_pa, y, a);
    }

    /// Commits the fibres evaluated in the last trial (commit number `commits`); the
    /// changes of their pieces go into `linear` (their number is returned).
    fn commit(&mut self, commits: u64, linear: &mut Linear) -> usize {
        let mut changed = 0;
        for i in self.evaluated.iter().map(|&i| i as usize) {
            let m = &mut self.material[i];
            m.commit();
            self.synced[i] = commits;
            let p = m.linear_piece().unwrap_or(NO_PIECE);
            if p != self.piece[i] {
                linear.add(&self.piece[i], self.y_m[i], -self.area_m2[i]);
                linear.add(&p, self.y_m[i], self.area_m2[i]);
                (self.piece[i], self.lo[i], self.hi[i], self.dir[i]) = (p, p.lo, p.hi, p.direction);
                changed += 1;
            }
        }
        self.evaluated.clear();
        changed
    }

    fn revert(&mut self) {
        for i in self.evaluated.iter().map(|&i| i as usize) {
            self.material[i].revert();
        }
        self.evaluated.clear();
    }

    fn add_pieces(&self, linear: &mut Linear) {
        for ((p, &y), &a) in self.piece.iter().zip(&self.y_m).zip(&self.area_m2) {
            linear.add(p, y, a);
        }
    }
}

/// The sums over the fibres on pieces: with sigma = k_s eps + c and tangent k_t,
/// N = sum A c + eps_a sum A k_s - kappa sum A k_s y and
/// M = -(sum A c y + eps_a sum A k_s y - kappa sum A k_s y^2).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Linear {
    a_c: f64,
    a_c_y: f64,
    a_ks: f64,
    a_ks_y: f64,
    a_ks_yy: f64,
    a_kt: f64,
    a_kt_y: f64,
    a_kt_yy: f64,
}

impl Linear {
    /// Adds the piece `p` of a fibre at height `y` (m) of area `a` (m^2; negative to
    /// take it out).
    #[inline(always)]
    fn add(&mut self, p: &LinearPiece, y: f64, a: f64) {
        let (c, ks, kt) = (a * p.intercept_pa, a * p.slope_pa, a * p.tangent_pa);
        self.a_c += c;
        self.a_c_y += c * y;
        self.a_ks += ks;
        self.a_ks_y += ks * y;
        self.a_ks_yy += ks * y * y;
        self.a_kt += kt;
        self.a_kt_y += kt * y;
        self.a_kt_yy += kt * y * y;
    }

    /// The sums of the pieces at (eps_a, kappa), as the start of a trial's sums.
    fn at(&self, eps_a: f64, kappa_1_m: f64) -> Sums {
        Sums {
            n: self.a_c + eps_a * self.a_ks - kappa_1_m * self.a_ks_y,
            m: -(self.a_c_y + eps_a * self.a_ks_y - kappa_1_m * self.a_ks_yy),
            k00: self.a_kt,
            k01: -self.a_kt_y,
            k11: self.a_kt_yy,
        }
    }
}

/// The running sums of a section pass: N, -M and the tangent's three entries.
#[derive(Debug, Clone, Copy, Default)]
struct Sums {
    n: f64,
    m: f64,
    k00: f64,
    k01: f64,
    k11: f64,
}

impl Sums {
    /// Adds one fibre's stress `s` and tangent `e` (Pa) at height `y` (m) of area `a` (m^2).
    #[inline(always)]
    fn add(&mut self, s: f64, e: f64, y: f64, a: f64) {
        let (sa, ea) = (s * a, e * a);
        self.n += sa;
        self.m -= sa * y;
        self.k00 += ea;
        self.k01 -= ea * y;
        self.k11 += ea * y * y;
    }
}

/// Area and first moment of the strip y1 < y < y2 of a circle of radius r centred at 0
/// (exact; the limits are clamped to the circle). The sampling crate's oblong and
/// circular sections use it too.
pub fn circle_strip(r: f64, y1: f64, y2: f64) -> (f64, f64) {
    let cl = |y: f64| y.clamp(-r, r);
    let (a, b) = (cl(y1), cl(y2));
    let f = |y: f64| y * (r * r - y * y).max(0.0).sqrt() + r * r * (y / r).asin();
    let g = |y: f64| -(2.0 / 3.0) * (r * r - y * y).max(0.0).powf(1.5);
    (f(b) - f(a), g(b) - g(a))
}

impl FibreSection {
    /// A section of the given fibres (at least one, every area positive and finite).
    pub fn new(fibres: Vec<Fibre>) -> Result<FibreSection> {
        if fibres.is_empty() {
            return Err(DynamicsError::InvalidParameter {
                name: "fibres",
                value: 0.0,
                reason: "a section needs fibres",
            });
        }
        for f in &fibres {
            if !(f.area_m2 > 0.0 && f.area_m2.is_finite() && f.y_m.is_finite()) {
                return Err(DynamicsError::InvalidParameter {
                    name: "area_m2",
                    value: f.area_m2,
                    reason: "a fibre's area must be positive and its height finite",
                });
            }
        }
        let (mut concrete, mut steel) = (Layer::new(), Layer::new());
        for f in &fibres {
            match &f.material {
                FibreMaterial::Concrete(m) => concrete.push(f.y_m, f.area_m2, m.clone()),
                FibreMaterial::Steel(m) => steel.push(f.y_m, f.area_m2, m.clone()),
            }
        }
        let mut linear = Linear::default();
        concrete.add_pieces(&mut linear);
        steel.add_pieces(&mut linear);
        Ok(FibreSection {
            fibres: fibres.into(),
            concrete,
            steel,
            linear,
            updates: 0,
            last: (0.0, 0.0),
            pending: false,
            committed: (0.0, 0.0),
            commits: 0,
            pieces_on: false,
        })
    }

    /// A circular section of diameter `d_m` whose confined core reaches radius
    /// `core_radius_m` (the outside of the hoops), in `layers` strips across the
    /// bending direction, with bars at (height, area).
    pub fn circular(
        d_m: f64,
        core_radius_m: f64,
        bars: &[(f64, f64)],
        core: &Concrete04,
        cover: &Concrete04,
        steel: &Steel02,
        layers: usize,
    ) -> Result<FibreSection> {
        let ro = 0.5 * d_m;
        if !(core_radius_m > 0.0 && core_radius_m < ro) || layers < 2 {
            return Err(DynamicsError::InvalidParameter {
                name: "core_radius_m",
                value: core_radius_m,
                reason: "the core lies inside the section, in at least 2 layers",
            });
        }
        let strip = |y1: f64, y2: f64| (circle_strip(ro, y1, y2), circle_strip(core_radius_m, y1, y2));
        FibreSection::from_strips(d_m, layers, strip, bars, core, cover, steel)
    }

    /// A rectangular section `h_m` deep in the bending direction and `b_m` wide, whose
    /// core reaches `cover_m` inside every face, in `layers` strips.
    #[allow(
        clippy::too_many_arguments,
        reason = "the section's dimensions and materials, each with its unit, as OpenSees' patch and layer commands take them"
    )]
    pub fn rectangular(
        h_m: f64,
        b_m: f64,
        cover_m: f64,
        bars: &[(f64, f64)],
        core: &Concrete04,
        cover: &Concrete04,
        steel: &Steel02,
        layers: usize,
    ) -> Result<FibreSection> {
        if !(cover_m > 0.0 && 2.0 * cover_m < h_m.min(b_m)) || layers < 2 {
            return Err(DynamicsError::InvalidParameter {
                name: "cover_m",
                value: cover_m,
                reason: "the cover must be positive and leave a core, in at least 2 layers",
            });
        }
        let (yc, bc) = (0.5 * h_m - cover_m, b_m - 2.0 * cover_m);
        let strip = |y1: f64, y2: f64| {
            let (c1, c2) = (y1.max(-yc), y2.min(yc));
            let core = if c2 > c1 { (bc * (c2 - c1), bc * 0.5 * (c2 * c2 - c1 * c1)) } else { (0.0, 0.0) };
            ((b_m * (y2 - y1), b_m * 0.5 * (y2 * y2 - y1 * y1)), core)
        };
        FibreSection::from_strips(h_m, layers, strip, bars, core, cover, steel)
    }

    /// The fibres of `layers` equal strips across a section `h_m` deep: `strip(y1, y2)`
    /// gives the (area, first moment) of the whole section and of the core between y1
    /// and y2; the core is one fibre, the rest of the strip a cover fibre, at their
    /// centroids; the bars (height, area) follow. Any shape whose strips can be
    /// integrated (the sampling crate's oblong sections use it).
    pub fn from_strips(
        h_m: f64,
        layers: usize,
        strip: impl Fn(f64, f64) -> ((f64, f64), (f64, f64)),
        bars: &[(f64, f64)],
        core: &Concrete04,
        cover: &Concrete04,
        steel: &Steel02,
    ) -> Result<FibreSection> {
        let edges: Vec<f64> = (0..=layers).map(|k| -0.5 * h_m + h_m * k as f64 / layers as f64).collect();
        Self::from_strip_edges(&edges, strip, bars, core, cover, steel)
    }

    /// [`FibreSection::from_strips`] with the strips between consecutive `edges`
    /// (increasing heights, m, from one face to the other).
    pub fn from_strip_edges(
        edges: &[f64],
        strip: impl Fn(f64, f64) -> ((f64, f64), (f64, f64)),
        bars: &[(f64, f64)],
        core: &Concrete04,
        cover: &Concrete04,
        steel: &Steel02,
    ) -> Result<FibreSection> {
        let mut fibres = Vec::new();
        for w in edges.windows(2) {
            let ((ao, so), (ac, sc)) = strip(w[0], w[1]);
            if ac > 0.0 {
                fibres.push(Fibre { y_m: sc / ac, area_m2: ac, material: FibreMaterial::Concrete(core.clone()) });
            }
            if ao - ac > 1e-15 * ao {
                fibres.push(Fibre {
                    y_m: (so - sc) / (ao - ac),
                    area_m2: ao - ac,
                    material: FibreMaterial::Concrete(cover.clone()),
                });
            }
        }
        for &(y, a) in bars {
            fibres.push(Fibre { y_m: y, area_m2: a, material: FibreMaterial::Steel(steel.clone()) });
        }
        FibreSection::new(fibres)
    }

    /// The fibres as given (their materials in the state they were given in, not the
    /// section's current state).
    pub fn fibres(&self) -> &[Fibre] {
        &self.fibres
    }

    /// Initial tangent [[EA, -ES], [-ES, EI]] (ES the first moment of the stiffness).
    pub fn initial_tangent(&self) -> [[f64; 2]; 2] {
        let mut k = [[0.0; 2]; 2];
        for f in self.fibres.iter() {
            let ea = f.material.initial_tangent_pa() * f.area_m2;
            k[0][0] += ea;
            k[0][1] -= ea * f.y_m;
            k[1][1] += ea * f.y_m * f.y_m;
        }
        k[1][0] = k[0][1];
        k
    }

    /// The response at axial strain `eps_a` and curvature `kappa_1_m` from the
    /// committed state.
    pub fn trial(&mut self, eps_a: f64, kappa_1_m: f64) -> SectionResponse {
        let (at, commits) = (self.committed, self.commits);
        let d = (eps_a, kappa_1_m);
        let sums = if self.pieces_on {
            let mut sums = self.linear.at(eps_a, kappa_1_m);
            self.concrete.trial::<false>(d, at, commits, &mut sums);
            self.steel.trial::<true>(d, at, commits, &mut sums);
            sums
        } else {
            let mut sums = Sums::default();
            self.concrete.trial_every(d, at, commits, &mut sums);
            self.steel.trial_every(d, at, commits, &mut sums);
            sums
        };
        self.last = (eps_a, kappa_1_m);
        self.pending = true;
        SectionResponse { axial_n: sums.n, moment_nm: sums.m, tangent: [[sums.k00, sums.k01], [sums.k01, sums.k11]] }
    }

    /// The axial strain at which the section carries the axial force `axial_n` (N,
    /// tension positive) at curvature `kappa_1_m`, by Newton's method on dN/de from the
    /// committed state (starting at `eps_guess`), halving a step that does not reduce
    /// |N - P|. The trial state is left at the solution. An axial load the section
    /// cannot carry at that curvature is an error naming it.
    pub fn solve_axial(&mut self, axial_n: f64, kappa_1_m: f64, eps_guess: f64) -> Result<(f64, SectionResponse)> {
        let scale = self.initial_tangent()[0][0] * 1e-12 + axial_n.abs() * 1e-10 + 1.0;
        let mut e = eps_guess;
        let mut r = self.trial(e, kappa_1_m);
        for _ in 0..100 {
            let res = r.axial_n - axial_n;
            if res.abs() <= scale {
                return Ok((e, r));
            }
            let k = r.tangent[0][0];
            // A vanishing tangent (every fibre cracked or crushed): step on the initial one.
            let k = if k.abs() > 1e-6 * self.initial_tangent()[0][0] { k } else { self.initial_tangent()[0][0] };
            let mut step = -res / k;
            let mut accepted = false;
            for _ in 0..30 {
                let t = self.trial(e + step, kappa_1_m);
                if (t.axial_n - axial_n).abs() < res.abs() {
                    e += step;
                    r = t;
                    accepted = true;
                    break;
                }
                step *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        Err(DynamicsError::InvalidParameter {
            name: "axial_load_n",
            value: axial_n,
            reason: "the section cannot carry this axial load at this curvature",
        })
    }

    /// The squash load, N (compression positive): the largest compression the section
    /// carries under a uniform strain, from a sweep of 400 strains to the largest crushing
    /// strain of its concrete (each from the virgin state).
    pub fn squash_load_n(&self) -> f64 {
        let eps_max = self
            .fibres
            .iter()
            .filter_map(|f| match &f.material {
                FibreMaterial::Concrete(c) => Some(-c.parameters()[2]),
                FibreMaterial::Steel(_) => None,
            })
            .fold(0.005f64, f64::max);
        let mut fresh: Vec<FibreMaterial> = self.fibres.iter().map(|f| f.material.clone()).collect();
        let mut best = 0.0f64;
        for i in 1..=400 {
            let e = -eps_max * i as f64 / 400.0;
            let n: f64 = fresh.iter_mut().zip(self.fibres.iter()).map(|(m, f)| m.trial(e).0 * f.area_m2).sum();
            best = best.max(-n);
        }
        best
    }

    /// Accepts the last trial state of every fibre.
    pub fn commit(&mut self) {
        if !self.pending {
            return;
        }
        self.pending = false;
        self.commits += 1;
        self.committed = self.last;
        let mut linear = self.linear;
        self.updates += self.concrete.commit(self.commits, &mut linear);
        self.updates += self.steel.commit(self.commits, &mut linear);
        // The sums afresh after as many piece changes as there are fibres, so that the
        // rounding of added and removed pieces does not build up.
        if self.updates > self.concrete.material.len() + self.steel.material.len() {
            linear = Linear::default();
            self.concrete.add_pieces(&mut linear);
            self.steel.add_pieces(&mut linear);
            self.updates = 0;
        }
        self.linear = linear;
    }

    /// Trials by the sums of the fibres on straight pieces (the type's docs), or (`false`,
    /// the default) by every fibre's evaluation in the order given, whose sums are the
    /// plain loop's to the bit. The dynamic analysis turns them on; static analyses
    /// (gravity, pushovers: few steps) keep the plain sums, so the stiffness after
    /// gravity and the calibrated SDOF column are those of fibre-by-fibre evaluation.
    pub fn set_linear_pieces(&mut self, on: bool) {
        if on && !self.pieces_on {
            let mut linear = Linear::default();
            self.concrete.add_pieces(&mut linear);
            self.steel.add_pieces(&mut linear);
            (self.linear, self.updates) = (linear, 0);
        }
        self.pieces_on = on;
    }

    /// Returns every fibre to its committed state.
    pub fn revert(&mut self) {
        self.pending = false;
        self.concrete.revert();
        self.steel.revert();
    }
}

#[cfg(test)]
mod tests;
