//! Fiber moment-curvature analysis of reinforced-concrete column sections.
//!
//! The section is cut into strips across the bending depth (transverse direction). Cover
//! concrete follows Mander's unconfined law (spalling: linear descent from 2 eps_co to
//! zero at eps_sp = 0.005), core concrete Mander's confined law with the light transverse
//! steel of pre-1971 columns (Mander, Priestley and Park 1988: f'cc from the effective
//! lateral pressure f'l = k_e rho_s f_yh / 2, eps_cc = eps_co (1 + 5 (f'cc/f'c - 1)),
//! eps_cu = 0.004 + 1.4 rho_s f_yh eps_su / f'cc). Concrete carries no tension. Steel is
//! elastic-hardening (bilinear, symmetric). Plane sections, axial load P (compression
//! positive) held constant; at each curvature the centroidal strain is found by
//! bisection on the axial equilibrium.
//!
//! Key points (Priestley, Calvi and Kowalsky 2007, *Displacement-Based Seismic Design*):
//! first yield (extreme bar at eps_y or extreme concrete at 0.002), nominal moment M_n at
//! a cover strain of 0.004 or a steel strain of 0.015, equivalent yield curvature
//! phi_y = phi'_y M_n / M'_y, ultimate at the core crushing strain eps_cu or a steel
//! strain of 0.6 eps_su.

use crate::error::{Result, SamplingError, invalid};
use rockfrag_dynamics::section::circle_strip;

/// Strips of the fibre section across the bending direction by default (issue 18):
/// against 80 strips the peak base shear is within 0.04 % and the post-peak base shear
/// 1.4-2.5 % apart on average (single steps up to 9.5 %, where a strip crushes in one
/// section and not yet in the other) on the example sections
/// (`tests/fibre_column.rs::strips_converge_to_a_fine_section`).
pub const FIBRE_LAYERS: usize = 24;

/// Column cross-section shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// Circular, diameter = width.
    Circular,
    /// Oblong (stadium): semicircular ends of diameter `depth`, long axis transverse.
    Oblong,
    /// Rectangular.
    Rectangular,
}

impl Shape {
    /// `circular`, `oblong` or `rectangular`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Shape::Circular => "circular",
            Shape::Oblong => "oblong",
            Shape::Rectangular => "rectangular",
        }
    }
}

/// Concrete constitutive law of the fiber analysis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "snake_case")]
pub enum ConcreteModel {
    /// Mander et al. (1988), confined core and spalling cover (the default).
    #[default]
    Mander,
    /// Linear elastic in compression with E_c, no tension: the cracked elastic section of
    /// hand calculations (used to verify the fiber integration).
    LinearElastic,
}

/// A column section and its materials, SI units (m, Pa).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnSection {
    /// Shape.
    pub shape: Shape,
    /// Dimension in the bending (transverse) direction, m.
    pub width_m: f64,
    /// Dimension perpendicular to it (longitudinal), m (= width for circular).
    pub depth_m: f64,
    /// Clear cover to the hoops, m.
    pub cover_m: f64,
    /// Longitudinal reinforcement ratio A_s / A_g.
    pub rho_long: f64,
    /// Longitudinal bar diameter, m.
    pub bar_diameter_m: f64,
    /// Hoop diameter, m.
    pub hoop_diameter_m: f64,
    /// Hoop spacing, m.
    pub hoop_spacing_m: f64,
    /// Concrete strength f'c, Pa.
    pub fc_pa: f64,
    /// Longitudinal steel yield strength, Pa.
    pub fy_pa: f64,
    /// Hoop yield strength, Pa.
    pub fyh_pa: f64,
    /// Steel modulus, Pa.
    pub es_pa: f64,
    /// Steel hardening ratio E_sh / E_s.
    pub hardening_ratio: f64,
    /// Steel ultimate strain.
    pub eps_su: f64,
    /// Concrete law.
    #[serde(default)]
    pub concrete: ConcreteModel,
}

/// Result of the moment-curvature analysis.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MomentCurvature {
    /// Curvature at first yield phi'_y, 1/m.
    pub first_yield_curvature_1_m: f64,
    /// Moment at first yield M'_y, N m.
    pub first_yield_moment_nm: f64,
    /// Nominal moment M_n, N m.
    pub nominal_moment_nm: f64,
    /// Equivalent yield curvature phi_y = phi'_y M_n / M'_y, 1/m.
    pub yield_curvature_1_m: f64,
    /// Ultimate curvature, 1/m.
    pub ultimate_curvature_1_m: f64,
    /// Moment at the ultimate curvature, N m.
    pub ultimate_moment_nm: f64,
    /// Largest moment of the curve, N m.
    pub peak_moment_nm: f64,
    /// Curvature at the largest moment, 1/m.
    pub peak_curvature_1_m: f64,
    /// Gross area, m^2.
    pub gross_area_m2: f64,
    /// Gross moment of inertia about the bending axis, m^4.
    pub gross_inertia_m4: f64,
    /// Concrete modulus E_c = 4700 sqrt(f'c in MPa) MPa (ACI 318), Pa.
    pub ec_pa: f64,
    /// The curve (curvature 1/m, moment N m), from zero to ultimate.
    pub curve: Vec<(f64, f64)>,
}

/// Width of a stadium/rectangle/circle of transverse size `h` and longitudinal size `d` at
/// distance `y` from the centroid (0 outside).
fn width_at(shape: Shape, h: f64, d: f64, y: f64) -> f64 {
    if h <= 0.0 || d <= 0.0 || y.abs() >= h / 2.0 {
        return 0.0;
    }
    match shape {
        Shape::Rectangular => d,
        Shape::Circular => 2.0 * ((h / 2.0).powi(2) - y * y).max(0.0).sqrt(),
        Shape::Oblong => {
            let ls = (h - d).max(0.0) / 2.0;
            if y.abs() <= ls { d } else { 2.0 * ((d / 2.0).powi(2) - (y.abs() - ls).powi(2)).max(0.0).sqrt() }
        }
    }
}

/// y coordinates of `n` points evenly spaced along the perimeter of the shape of size
/// (h, d).
fn perimeter_y(shape: Shape, h: f64, d: f64, n: usize) -> Vec<f64> {
    let pts = |total: f64, f: &dyn Fn(f64) -> f64| (0..n).map(|i| f(total * (i as f64 + 0.5) / n as f64)).collect();
    match shape {
        Shape::Rectangular => {
            let total = 2.0 * (h + d);
            pts(total, &|s: f64| {
                if s < h {
                    -h / 2.0 + s
                } else if s < h + d {
                    h / 2.0
                } else if s < 2.0 * h + d {
                    h / 2.0 - (s - h - d)
                } else {
                    -h / 2.0
                }
            })
        }
        Shape::Circular | Shape::Oblong => {
            let (ls, r) = if shape == Shape::Circular { (0.0, h / 2.0) } else { ((h - d).max(0.0), d / 2.0) };
            let arc = std::f64::consts::PI * r;
            let total = 2.0 * ls + 2.0 * arc;
            pts(total, &|s: f64| {
                if s < ls {
                    -ls / 2.0 + s
                } else if s < ls + arc {
                    ls / 2.0 + r * ((s - ls) / r).sin()
                } else if s < 2.0 * ls + arc {
                    ls / 2.0 - (s - ls - arc)
                } else {
                    -ls / 2.0 - r * ((s - 2.0 * ls - arc) / r).sin()
                }
            })
        }
    }
}

/// Area and first moment (about the centroid) of the strip y1 < y < y2 of the shape of
/// size (h across the bending direction, d), exactly.
fn shape_strip(shape: Shape, h: f64, d: f64, y1: f64, y2: f64) -> (f64, f64) {
    if h <= 0.0 || d <= 0.0 {
        return (0.0, 0.0);
    }
    match shape {
        Shape::Circular => circle_strip(h / 2.0, y1, y2),
        Shape::Rectangular => {
            let (a, b) = (y1.max(-h / 2.0), y2.min(h / 2.0));
            if b > a { (d * (b - a), d * 0.5 * (b * b - a * a)) } else { (0.0, 0.0) }
        }
        Shape::Oblong => {
            let ls = (h - d).max(0.0) / 2.0;
            let r = d / 2.0;
            let (mut area, mut mom) = (0.0, 0.0);
            let (a, b) = (y1.max(-ls), y2.min(ls));
            if b > a {
                area += d * (b - a);
                mom += d * 0.5 * (b * b - a * a);
            }
            // The caps: half circles centred at +ls and -ls.
            let (a, b) = (y1.max(ls), y2.min(ls + r));
            if b > a {
                let (ar, m) = circle_strip(r, a - ls, b - ls);
                area += ar;
                mom += m + ls * ar;
            }
            let (a, b) = (y1.max(-ls - r), y2.min(-ls));
            if b > a {
                let (ar, m) = circle_strip(r, a + ls, b + ls);
                area += ar;
                mom += m - ls * ar;
            }
            (area, mom)
        }
    }
}

/// Mander's concrete law (compression positive, Pa); zero in tension.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Mander {
    fcc: f64,
    ecc: f64,
    r: f64,
    /// Spalling: linear to zero between `e_sp0` and `e_sp` (unconfined); infinite for core.
    e_sp0: f64,
    e_sp: f64,
}

impl Mander {
    pub(crate) fn new(fcc: f64, ecc: f64, ec: f64, spalling: bool) -> Mander {
        let esec = fcc / ecc;
        let r = ec / (ec - esec).max(1e-9 * ec);
        let (e_sp0, e_sp) = if spalling { (2.0 * ecc, 0.005) } else { (f64::INFINITY, f64::INFINITY) };
        Mander { fcc, ecc, r, e_sp0, e_sp }
    }

    /// Linear elastic in compression (r = 0 flag).
    pub(crate) fn linear(ec: f64) -> Mander {
        Mander { fcc: ec, ecc: 1.0, r: 0.0, e_sp0: f64::INFINITY, e_sp: f64::INFINITY }
    }

    pub(crate) fn stress(&self, e: f64) -> f64 {
        if e <= 0.0 {
            return 0.0;
        }
        if self.r == 0.0 {
            return self.fcc * e;
        }
        let curve = |e: f64| {
            let x = e / self.ecc;
            self.fcc * x * self.r / (self.r - 1.0 + x.powf(self.r))
        };
        if e <= self.e_sp0 {
            curve(e)
        } else if e < self.e_sp {
            curve(self.e_sp0) * (self.e_sp - e) / (self.e_sp - self.e_sp0)
        } else {
            0.0
        }
    }
}

struct Fibers {
    y: Vec<f64>,
    area: Vec<f64>,
    /// 0 cover, 1 core.
    kind: Vec<u8>,
    bar_y: Vec<f64>,
    bar_area: f64,
}

impl ColumnSection {
    /// Checks dimensions and materials; an error names the field (as the RON file
    /// spells it) and its value.
    pub fn validate(&self) -> Result<()> {
        let pos = |x: f64, what: &str| {
            if x.is_finite() && x > 0.0 { Ok(()) } else { Err(invalid(what, format!("must be positive, got {x}"))) }
        };
        let nonneg = |x: f64, what: &str| {
            if x.is_finite() && x >= 0.0 { Ok(()) } else { Err(invalid(what, format!("must be >= 0, got {x}"))) }
        };
        pos(self.width_m, "column width_m")?;
        pos(self.depth_m, "column depth_m")?;
        nonneg(self.cover_m, "cover_m")?;
        nonneg(self.hoop_diameter_m, "hoop_diameter_m")?;
        pos(self.fc_pa, "fc_pa")?;
        pos(self.fy_pa, "fy_pa")?;
        pos(self.fyh_pa, "fyh_pa")?;
        pos(self.es_pa, "es_pa")?;
        pos(self.rho_long, "rho_long")?;
        pos(self.bar_diameter_m, "bar_diameter_m")?;
        pos(self.hoop_spacing_m, "hoop_spacing_m")?;
        pos(self.eps_su, "eps_su")?;
        if !(self.hardening_ratio.is_finite() && (0.0..1.0).contains(&self.hardening_ratio)) {
            return Err(invalid("hardening_ratio", format!("must lie in [0, 1), got {}", self.hardening_ratio)));
        }
        if self.shape == Shape::Oblong && self.depth_m > self.width_m {
            return Err(invalid(
                "depth_m",
                format!(
                    "an oblong section's depth ({} m) must not exceed its width ({} m)",
                    self.depth_m, self.width_m
                ),
            ));
        }
        if 2.0 * (self.cover_m + self.hoop_diameter_m + self.bar_diameter_m) >= self.width_m.min(self.depth_m) {
            return Err(invalid("cover_m", "the cover and bars do not fit in the section"));
        }
        if self.rho_long >= 0.08 {
            return Err(invalid("rho_long", format!("{} is beyond any practical column", self.rho_long)));
        }
        Ok(())
    }

    /// A section from RON text (as serde writes a [`ColumnSection`]): a syntax error or a
    /// missing field names the line and column, an unphysical value the field.
    pub fn from_ron(text: &str, source_name: &str) -> Result<ColumnSection> {
        let s: ColumnSection = rockfrag_config::from_ron(text, source_name).map_err(|e| SamplingError::Config(e.0))?;
        s.validate().map_err(|e| invalid(source_name, e.to_string()))?;
        Ok(s)
    }

    /// Bar positions across the bending depth (m from the centroid) and the area of one
    /// bar (m^2), as the fiber analysis places them.
    pub fn bars(&self) -> (Vec<f64>, f64) {
        let f = self.fibers(120);
        (f.bar_y, f.bar_area)
    }

    fn fibers(&self, strips: usize) -> Fibers {
        let (h, d) = (self.width_m, if self.shape == Shape::Circular { self.width_m } else { self.depth_m });
        let c = self.cover_m;
        let (hc, dc) = (h - 2.0 * c, d - 2.0 * c);
        let dy = h / strips as f64;
        let (mut y, mut area, mut kind) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..strips {
            let yi = -h / 2.0 + (i as f64 + 0.5) * dy;
            let w = width_at(self.shape, h, d, yi);
            let wc = width_at(self.shape, hc, dc, yi).min(w);
            if w - wc > 0.0 {
                y.push(yi);
                area.push((w - wc) * dy);
                kind.push(0);
            }
            if wc > 0.0 {
                y.push(yi);
                area.push(wc * dy);
                kind.push(1);
            }
        }
        let ag: f64 = area.iter().sum();
        let ab = std::f64::consts::PI * self.bar_diameter_m.powi(2) / 4.0;
        let nbars = ((self.rho_long * ag / ab).round() as usize).max(4);
        let off = c + self.hoop_diameter_m + self.bar_diameter_m / 2.0;
        let bar_y = perimeter_y(self.shape, h - 2.0 * off, d - 2.0 * off, nbars);
        Fibers { y, area, kind, bar_y, bar_area: self.rho_long * ag / nbars as f64 }
    }

    /// Mander's confined strength of the core, Pa, with confinement effectiveness k_e
    /// (0.95 circular hoops, 0.75 rectangular; Mander et al. 1988, reduced by the hoop
    /// spacing term (1 - s' / (2 d_s)) for wide pre-1971 spacing).
    fn confinement(&self) -> (f64, f64, f64) {
        let ds = (self.width_m.min(self.depth_m) - 2.0 * self.cover_m - self.hoop_diameter_m).max(0.05);
        let ah = std::f64::consts::PI * self.hoop_diameter_m.powi(2) / 4.0;
        let rho_s = 4.0 * ah / (ds * self.hoop_spacing_m);
        let sp = (self.hoop_spacing_m - self.hoop_diameter_m).max(0.0);
        let ke = match self.shape {
            Shape::Circular => (1.0 - sp / (2.0 * ds)).max(0.0).powi(2),
            _ => 0.75 * (1.0 - sp / (2.0 * ds)).max(0.0),
        }
        .clamp(0.0, 1.0);
        let fl = 0.5 * ke * rho_s * self.fyh_pa;
        let fc = self.fc_pa;
        let fcc = fc * (-1.254 + 2.254 * (1.0 + 7.94 * fl / fc).sqrt() - 2.0 * fl / fc);
        let ecc = 0.002 * (1.0 + 5.0 * (fcc / fc - 1.0));
        let ecu = 0.004 + 1.4 * rho_s * self.fyh_pa * self.eps_su / fcc;
        (fcc.max(fc), ecc, ecu)
    }

    /// Mander's confined core: (f'cc, eps_cc, eps_cu) (compression positive, Pa and
    /// strains), as the moment-curvature analysis uses them.
    pub fn confined_core(&self) -> (f64, f64, f64) {
        self.confinement()
    }

    /// E_c = 4700 sqrt(f'c in MPa) MPa (ACI 318), Pa.
    pub fn ec_pa(&self) -> f64 {
        4700.0 * (self.fc_pa / 1e6).sqrt() * 1e6
    }

    /// Exact gross area, m^2: pi D^2 / 4, b h, or (w - d) d + pi d^2 / 4 for an oblong
    /// section of width w and depth d.
    pub fn gross_area_m2(&self) -> f64 {
        let (h, d) = (self.width_m, self.depth_m);
        match self.shape {
            Shape::Circular => std::f64::consts::PI * h * h / 4.0,
            Shape::Rectangular => h * d,
            Shape::Oblong => (h - d).max(0.0) * d + std::f64::consts::PI * d * d / 4.0,
        }
    }

    /// The bars of the fibre column (issue 18): centres at cover + hoop diameter + half a
    /// bar diameter inside the faces, evenly spaced along that perimeter, their number
    /// round(rho A_g / A_b) (at least 4) and each bar's area rho A_g / n so that rho_long
    /// is exact; bars at the same height are lumped into one fibre. Returns
    /// (height, area) pairs.
    pub fn fibre_bars(&self) -> Vec<(f64, f64)> {
        let (h, d) = (self.width_m, if self.shape == Shape::Circular { self.width_m } else { self.depth_m });
        let ag = self.gross_area_m2();
        let ab = std::f64::consts::PI * self.bar_diameter_m.powi(2) / 4.0;
        let nbars = ((self.rho_long * ag / ab).round() as usize).max(4);
        let area = self.rho_long * ag / nbars as f64;
        let off = self.cover_m + self.hoop_diameter_m + self.bar_diameter_m / 2.0;
        let mut ys = perimeter_y(self.shape, h - 2.0 * off, d - 2.0 * off, nbars);
        ys.sort_by(f64::total_cmp);
        let mut out: Vec<(f64, f64)> = Vec::new();
        for y in ys {
            match out.last_mut() {
                Some((yl, al)) if (y - *yl).abs() <= 1e-9 => *al += area,
                _ => out.push((y, area)),
            }
        }
        out
    }

    /// Plastic hinge length of a column of shear span `shear_span_m` (the cantilever's
    /// height), m: Priestley, Seible and Calvi (1996), Eq. (5.31), l_p = 0.08 L + 0.022
    /// f_y d_bl >= 0.044 f_y d_bl (f_y in MPa, lengths in m), as the population's
    /// bilinear column takes it.
    pub fn plastic_hinge_length_m(&self, shear_span_m: f64) -> f64 {
        let fy_db = self.fy_pa * 1e-6 * self.bar_diameter_m;
        (0.08 * shear_span_m + 0.022 * fy_db).max(0.044 * fy_db)
    }

    /// The fibre section of the as-built column (issue 18) in `layers` strips across the
    /// bending direction: the core inside the hoops (the section less the cover on every
    /// face) of Mander confined concrete as [`ColumnSection::confined_core`] gives it,
    /// the cover of unconfined concrete (f'c at 0.002, spalled at 0.005), both OpenSees
    /// `Concrete04` without tension, and the bars of [`ColumnSection::fibre_bars`] with
    /// OpenSees' `Steel02` (R0 = 18, cR1 = 0.925, cR2 = 0.15, the section's hardening
    /// ratio). Strips are integrated exactly for every shape.
    pub fn fibre_section(&self, layers: usize) -> Result<rockfrag_dynamics::section::FibreSection> {
        let h = self.width_m;
        let edges: Vec<f64> = (0..=layers).map(|k| -0.5 * h + h * k as f64 / layers as f64).collect();
        self.fibre_section_edges(&edges)
    }

    /// [`ColumnSection::fibre_section`] with the strips between `edges` (heights from
    /// the section's centre, m, increasing from -width/2 to width/2).
    pub fn fibre_section_edges(&self, edges: &[f64]) -> Result<rockfrag_dynamics::section::FibreSection> {
        use rockfrag_dynamics::materials::{Concrete04, Steel02};
        self.validate()?;
        if self.concrete != ConcreteModel::Mander {
            return Err(invalid("concrete", "the fibre column needs Mander concrete (concrete: mander)"));
        }
        let dynerr = |e: rockfrag_dynamics::DynamicsError| invalid("fibre section", e.to_string());
        let ec = self.ec_pa();
        let (fcc, ecc, ecu) = self.confinement();
        let core = Concrete04::new(-fcc, -ecc, -ecu.max(ecc * 1.01), ec).map_err(dynerr)?;
        let cover = Concrete04::new(-self.fc_pa, -0.002, -0.005, ec).map_err(dynerr)?;
        let steel = Steel02::study(self.fy_pa, self.es_pa, self.hardening_ratio).map_err(dynerr)?;
        let (h, d) = (self.width_m, if self.shape == Shape::Circular { self.width_m } else { self.depth_m });
        let c = self.cover_m;
        let shape = self.shape;
        let strip =
            |y1: f64, y2: f64| (shape_strip(shape, h, d, y1, y2), shape_strip(shape, h - 2.0 * c, d - 2.0 * c, y1, y2));
        rockfrag_dynamics::section::FibreSection::from_strip_edges(
            edges,
            strip,
            &self.fibre_bars(),
            &core,
            &cover,
            &steel,
        )
        .map_err(dynerr)
    }

    /// Moment-curvature analysis under axial load `axial_n` (compression positive, N).
    pub fn moment_curvature(&self, axial_n: f64) -> Result<MomentCurvature> {
        self.analyse(axial_n, false)
    }

    /// The cracked flexural rigidity M_n / phi_y of the idealised curve (Caltrans SDC
    /// 2.0, section 5.6.1; the population's `Caltrans` stiffness) under `axial_n`, N m^2,
    /// from the same march stopped once the nominal point is bracketed and located with
    /// 30 bisections instead of 40 (about 3 times faster; the curvatures agree to 1e-9
    /// relative, `M_n` is the curve's peak when that comes first, as in
    /// [`ColumnSection::moment_curvature`]). For many samples of a bridge
    /// (`rockfrag portfolio fragility`), where the ultimate point is not needed.
    pub fn cracked_rigidity_nm2(&self, axial_n: f64) -> Result<f64> {
        let mc = self.analyse(axial_n, true)?;
        Ok(mc.nominal_moment_nm / mc.yield_curvature_1_m)
    }

    /// The march of [`ColumnSection::moment_curvature`]; `to_nominal` stops it at the
    /// nominal point (the ultimate fields are then the nominal point's).
    fn analyse(&self, axial_n: f64, to_nominal: bool) -> Result<MomentCurvature> {
        self.validate()?;
        let bisections = if to_nominal { 30 } else { 40 };
        let fib = self.fibers(120);
        let ec = 4700.0 * (self.fc_pa / 1e6).sqrt() * 1e6;
        let (fcc, ecc, ecu) = self.confinement();
        let (cover, core) = match self.concrete {
            ConcreteModel::Mander => (Mander::new(self.fc_pa, 0.002, ec, true), Mander::new(fcc, ecc, ec, false)),
            ConcreteModel::LinearElastic => (Mander::linear(ec), Mander::linear(ec)),
        };
        let es = self.es_pa;
        let ey = self.fy_pa / es;
        let steel = |e: f64| {
            let a = e.abs();
            let s = if a <= ey { es * a } else { self.fy_pa + self.hardening_ratio * es * (a - ey) };
            s * e.signum()
        };
        let ag: f64 = fib.area.iter().sum();
        let ig: f64 = fib.area.iter().zip(&fib.y).map(|(a, y)| a * y * y).sum();
        let h = self.width_m;
        // Strain at y: e0 + phi y (compression positive on the +y side).
        let forces = |e0: f64, phi: f64| {
            let mut n = 0.0;
            let mut m = 0.0;
            for i in 0..fib.y.len() {
                let e = e0 + phi * fib.y[i];
                let s = if fib.kind[i] == 0 { cover.stress(e) } else { core.stress(e) };
                n += s * fib.area[i];
                m += s * fib.area[i] * fib.y[i];
            }
            for &yb in &fib.bar_y {
                let e = e0 + phi * yb;
                // Bars displace concrete: subtract the concrete stress on the bar area.
                let s = steel(e) - core.stress(e);
                n += s * fib.bar_area;
                m += s * fib.bar_area * yb;
            }
            (n, m)
        };
        // Axial equilibrium by the Illinois method (regula falsi with halving), bracketed.
        let solve = |phi: f64| -> Option<(f64, f64)> {
            let (mut a, mut b) = (-0.05, 0.05);
            let (mut fa, mut fb) = (forces(a, phi).0 - axial_n, forces(b, phi).0 - axial_n);
            if fa > 0.0 || fb < 0.0 {
                return None;
            }
            let mut side = 0;
            for _ in 0..100 {
                let c = if fb != fa { (a * fb - b * fa) / (fb - fa) } else { 0.5 * (a + b) };
                let fc = forces(c, phi).0 - axial_n;
                if fc.abs() <= 1e-9 * (axial_n.abs() + self.fc_pa * 1e-4) || (b - a).abs() < 1e-15 {
                    a = c;
                    b = c;
                    break;
                }
                if fc > 0.0 {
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
            let e0 = 0.5 * (a + b);
            Some((e0, forces(e0, phi).1))
        };
        let ymax_c = h / 2.0;
        let core_y = h / 2.0 - self.cover_m;
        let ybar_min = fib.bar_y.iter().cloned().fold(f64::INFINITY, f64::min);
        // Strains of interest at curvature phi.
        let strains = |e0: f64, phi: f64| (e0 + phi * ymax_c, e0 + phi * core_y, -(e0 + phi * ybar_min));
        let fail = |what: &str| invalid("section", format!("no axial equilibrium {what} (axial load {axial_n} N)"));
        // Find phi where g(phi) crosses 0 by bisection on [a, b].
        let locate = |g: &dyn Fn(f64, f64, f64) -> f64, mut a: f64, mut b: f64| -> Result<(f64, f64)> {
            for _ in 0..bisections {
                let mid = 0.5 * (a + b);
                let (e0, _) = solve(mid).ok_or_else(|| fail("while locating a limit state"))?;
                let (ct, cc, st) = strains(e0, mid);
                if g(ct, cc, st) >= 0.0 { b = mid } else { a = mid }
            }
            let (_, m) = solve(b).ok_or_else(|| fail("at a limit state"))?;
            Ok((b, m))
        };
        // March in curvature to bracket each limit state.
        let dphi = 0.2 * ey / h;
        let mut curve = vec![(0.0, 0.0)];
        let (mut fy_b, mut nom_b, mut ult_b) = (None, None, None);
        let mut prev = 0.0;
        let mut phi = dphi;
        let first_yield = |ct: f64, _cc: f64, st: f64| (st - ey).max(ct - 0.002);
        let nominal = |ct: f64, _cc: f64, st: f64| (ct - 0.004).max(st - 0.015);
        let ultimate = |_ct: f64, cc: f64, st: f64| (cc - ecu).max(st - 0.6 * self.eps_su);
        for _ in 0..20_000 {
            let (e0, m) = solve(phi).ok_or_else(|| fail("during the curvature march"))?;
            let (ct, cc, st) = strains(e0, phi);
            curve.push((phi, m));
            if fy_b.is_none() && first_yield(ct, cc, st) >= 0.0 {
                fy_b = Some((prev, phi));
            }
            if nom_b.is_none() && nominal(ct, cc, st) >= 0.0 {
                nom_b = Some((prev, phi));
            }
            if ultimate(ct, cc, st) >= 0.0 {
                ult_b = Some((prev, phi));
                break;
            }
            if to_nominal && fy_b.is_some() && nom_b.is_some() {
                break;
            }
            prev = phi;
            phi += dphi;
        }
        let (a, b) = fy_b.ok_or_else(|| fail("before first yield"))?;
        let (phi_fy, m_fy) = locate(&first_yield, a, b)?;
        // Stopped at the nominal point, the ultimate fields are the nominal point's.
        let (ua, ub) = match (to_nominal, nom_b, ult_b) {
            (true, Some(n), _) => n,
            (_, _, u) => u.ok_or_else(|| fail("before the ultimate strain"))?,
        };
        let (phi_u, m_u) = locate(if to_nominal && nom_b.is_some() { &nominal } else { &ultimate }, ua, ub)?;
        let m_n = match nom_b {
            Some((a, b)) if !to_nominal => locate(&nominal, a, b)?.1,
            _ => m_u,
        };
        let (peak_phi, peak_m) = curve.iter().cloned().fold((0.0, 0.0), |a, p| if p.1 > a.1 { p } else { a });
        let m_n = m_n.min(peak_m);
        Ok(MomentCurvature {
            first_yield_curvature_1_m: phi_fy,
            first_yield_moment_nm: m_fy,
            nominal_moment_nm: m_n,
            yield_curvature_1_m: phi_fy * m_n / m_fy,
            ultimate_curvature_1_m: phi_u,
            ultimate_moment_nm: m_u,
            peak_moment_nm: peak_m,
            peak_curvature_1_m: peak_phi,
            gross_area_m2: ag,
            gross_inertia_m4: ig,
            ec_pa: ec,
            curve,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn circular(d: f64, rho: f64) -> ColumnSection {
        ColumnSection {
            shape: Shape::Circular,
            width_m: d,
            depth_m: d,
            cover_m: 0.05,
            rho_long: rho,
            bar_diameter_m: 0.0358,
            hoop_diameter_m: 0.0127,
            hoop_spacing_m: 0.305,
            fc_pa: 29e6,
            fy_pa: 465e6,
            fyh_pa: 276e6,
            es_pa: 200e9,
            hardening_ratio: 0.01,
            eps_su: 0.09,
            concrete: ConcreteModel::Mander,
        }
    }

    #[test]
    fn geometry_of_the_strips() {
        // Gross area and inertia of a 1.5 m circle: pi D^2 / 4 and pi D^4 / 64.
        let s = circular(1.5, 0.02);
        let mc = s.moment_curvature(4.0e6).unwrap();
        assert_relative_eq!(mc.gross_area_m2, std::f64::consts::PI * 1.5f64.powi(2) / 4.0, max_relative = 2e-3);
        assert_relative_eq!(mc.gross_inertia_m4, std::f64::consts::PI * 1.5f64.powi(4) / 64.0, max_relative = 3e-3);
        // An oblong of 2.44 x 1.22: rectangle 1.22 x 1.22 plus a circle of 1.22.
        let o = ColumnSection { shape: Shape::Oblong, width_m: 2.44, depth_m: 1.22, ..s };
        let mo = o.moment_curvature(4.0e6).unwrap();
        let expected = 1.22 * 1.22 + std::f64::consts::PI * 1.22f64.powi(2) / 4.0;
        assert_relative_eq!(mo.gross_area_m2, expected, max_relative = 3e-3);
    }

    #[test]
    fn rectangular_first_yield_hand_calculation() {
        // Cracked elastic section (transformed-area hand calculation): 0.9 m x 0.6 m,
        // no axial load, n = E_s / E_c. Neutral axis depth c from the first moment of the
        // transformed area, sum(b c^2 / 2) + (n - 1) A_s (c - d_i) [compression bars]
        // - n A_s (d_i - c) [tension bars] = 0; first yield when the deepest bar reaches
        // eps_y: phi_y = eps_y / (d_max - c), M_y = E_c phi_y I_cr.
        let s = ColumnSection {
            shape: Shape::Rectangular,
            width_m: 0.9,
            depth_m: 0.6,
            concrete: ConcreteModel::LinearElastic,
            ..circular(0.9, 0.02)
        };
        let (bars, ab) = s.bars();
        let ec = 4700.0 * 29f64.sqrt() * 1e6;
        let n = 200e9 / ec;
        let top = 0.45;
        let d: Vec<f64> = bars.iter().map(|y| top - y).collect();
        let first_moment = |c: f64| {
            0.6 * c * c / 2.0
                + d.iter().map(|&di| if di < c { (n - 1.0) * ab * (c - di) } else { -n * ab * (di - c) }).sum::<f64>()
        };
        let (mut lo, mut hi) = (1e-6, 0.9);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if first_moment(mid) > 0.0 { hi = mid } else { lo = mid }
        }
        let c = 0.5 * (lo + hi);
        let icr = 0.6 * c.powi(3) / 3.0
            + d.iter()
                .map(|&di| if di < c { (n - 1.0) * ab * (c - di).powi(2) } else { n * ab * (di - c).powi(2) })
                .sum::<f64>();
        let dmax = d.iter().cloned().fold(0.0, f64::max);
        let phi_y = (465e6 / 200e9) / (dmax - c);
        let m_y = ec * phi_y * icr;
        let mc = s.moment_curvature(0.0).unwrap();
        assert_relative_eq!(mc.first_yield_curvature_1_m, phi_y, max_relative = 5e-3);
        assert_relative_eq!(mc.first_yield_moment_nm, m_y, max_relative = 5e-3);
    }

    #[test]
    fn circular_yield_curvature_matches_priestley() {
        // Priestley, Calvi and Kowalsky (2007), Eq. (4.57a): phi_y = 2.25 eps_y / D for
        // circular columns, within about 10 % over practical axial loads and steel ratios.
        for (d, rho, p_ratio) in [(1.22, 0.015, 0.05), (1.52, 0.02, 0.1), (1.83, 0.03, 0.15), (1.5, 0.025, 0.08)] {
            let s = circular(d, rho);
            let ag = std::f64::consts::PI * d * d / 4.0;
            let mc = s.moment_curvature(p_ratio * 29e6 * ag).unwrap();
            let expected = 2.25 * (465e6 / 200e9) / d;
            let ratio = mc.yield_curvature_1_m / expected;
            assert!((0.88..=1.12).contains(&ratio), "D {d} rho {rho} P {p_ratio}: ratio {ratio}");
            assert!(mc.ultimate_curvature_1_m > mc.yield_curvature_1_m);
        }
    }
}
