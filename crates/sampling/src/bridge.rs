//! The sampled bridges and their mechanical properties as the dynamics sees them.

use crate::config::{Assumptions, PopulationConfig};
use crate::error::{Result, SamplingError};
use crate::section::{ColumnSection, ConcreteModel, MomentCurvature, Shape};
use rockfrag_motions::STANDARD_GRAVITY_M_S2 as G;

/// The sampled inputs of one bridge (the columns `rockfrag sample` prints first).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BridgeSample {
    /// 0-based bridge id.
    pub bridge_id: usize,
    /// Concrete strength, MPa.
    pub fc_mpa: f64,
    /// Longitudinal steel yield strength, MPa.
    pub fy_mpa: f64,
    /// Longitudinal reinforcement ratio (fraction).
    pub rho_long: f64,
    /// Damping ratio zeta_n.
    pub zeta: f64,
    /// Number of spans (2 or 3).
    pub spans: u8,
    /// Main span L1, m.
    pub l1_m: f64,
    /// Approach-to-main span ratio (three spans only).
    pub l2_over_l1: Option<f64>,
    /// Deck width B_d, m.
    pub deck_width_m: f64,
    /// Deck depth H_d = ratio x L1, m.
    pub deck_depth_m: f64,
    /// Column clear height H, m.
    pub h_m: f64,
    /// Column shape.
    pub shape: Shape,
    /// Column transverse width b_c, m.
    pub col_width_m: f64,
    /// Column longitudinal depth, m.
    pub col_depth_m: f64,
    /// Footing-to-column width ratio 2b / b_c.
    pub footing_ratio: f64,
}

/// Derived mechanical properties.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BridgeProperties {
    /// Effective height H_e = H + H_d / 2, m.
    pub he_m: f64,
    /// Footing half-width b = ratio x b_c / 2, m.
    pub b_m: f64,
    /// Slenderness alpha = atan(b / H_e), rad.
    pub alpha_rad: f64,
    /// Size R = sqrt(H_e^2 + b^2), m.
    pub r_m: f64,
    /// Frequency parameter f_r = sqrt(g / R), rad/s.
    pub fr_rad_s: f64,
    /// Participating deck mass, kg.
    pub mass_kg: f64,
    /// Transverse column stiffness at the deck, N/m.
    pub k_n_m: f64,
    /// omega_n = sqrt(k / m), rad/s.
    pub omega_n_rad_s: f64,
    /// T_n, s.
    pub tn_s: f64,
    /// Lateral yield force M_n / H_e, N.
    pub yield_force_n: f64,
    /// Yield displacement F_y / k, m.
    pub uy_m: f64,
    /// Post-yield stiffness ratio of the equivalent bilinear column.
    pub post_yield_ratio: f64,
    /// Axial load on the column, N.
    pub axial_load_n: f64,
    /// Effective to gross inertia I_eff / I_g.
    pub ieff_over_ig: f64,
    /// Nominal moment M_n, N m.
    pub nominal_moment_nm: f64,
    /// Equivalent yield curvature, 1/m.
    pub yield_curvature_1_m: f64,
    /// Footing mass m_f, kg: the square block 2b x 2b x h_f of concrete plus the lower
    /// half of the column (the upper half rides with the deck, whose mass the paper's
    /// model already defines, so it is not added to `mass_kg`).
    #[serde(default)]
    pub footing_mass_kg: f64,
    /// Rotary inertia of the footing about its centroid, kg m^2: m_f ((2b)^2 + h_f^2) / 12
    /// (the lumped column mass spread over the block).
    #[serde(default)]
    pub footing_inertia_kg_m2: f64,
    /// Footing height h_f, m.
    #[serde(default)]
    pub footing_height_m: f64,
}

/// A bridge of the population.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Bridge {
    /// Sampled inputs.
    pub sample: BridgeSample,
    /// Derived properties.
    pub props: BridgeProperties,
}

impl Bridge {
    /// CSV column names, units in the names (inputs first, then derived properties).
    pub const CSV_COLUMNS: [&'static str; 33] = [
        "bridge_id",
        "fc_mpa",
        "fy_mpa",
        "rho_long",
        "zeta",
        "spans",
        "l1_m",
        "l2_over_l1",
        "deck_width_m",
        "deck_depth_m",
        "h_m",
        "shape",
        "col_width_m",
        "col_depth_m",
        "footing_ratio",
        "he_m",
        "b_m",
        "alpha_rad",
        "r_m",
        "fr_rad_s",
        "mass_kg",
        "k_n_m",
        "omega_n_rad_s",
        "tn_s",
        "yield_force_n",
        "uy_m",
        "post_yield_ratio",
        "axial_load_n",
        "ieff_over_ig",
        "nominal_moment_nm",
        "footing_mass_kg",
        "footing_inertia_kg_m2",
        "footing_height_m",
    ];

    /// Values in the order of [`Bridge::CSV_COLUMNS`] (shortest round-trip formatting;
    /// empty for a missing L2/L1).
    pub fn csv_values(&self) -> Vec<String> {
        let (s, p) = (&self.sample, &self.props);
        let f = |x: f64| format!("{x}");
        vec![
            s.bridge_id.to_string(),
            f(s.fc_mpa),
            f(s.fy_mpa),
            f(s.rho_long),
            f(s.zeta),
            s.spans.to_string(),
            f(s.l1_m),
            s.l2_over_l1.map(f).unwrap_or_default(),
            f(s.deck_width_m),
            f(s.deck_depth_m),
            f(s.h_m),
            s.shape.as_str().to_string(),
            f(s.col_width_m),
            f(s.col_depth_m),
            f(s.footing_ratio),
            f(p.he_m),
            f(p.b_m),
            f(p.alpha_rad),
            f(p.r_m),
            f(p.fr_rad_s),
            f(p.mass_kg),
            f(p.k_n_m),
            f(p.omega_n_rad_s),
            f(p.tn_s),
            f(p.yield_force_n),
            f(p.uy_m),
            f(p.post_yield_ratio),
            f(p.axial_load_n),
            f(p.ieff_over_ig),
            f(p.nominal_moment_nm),
            f(p.footing_mass_kg),
            f(p.footing_inertia_kg_m2),
            f(p.footing_height_m),
        ]
    }
}

impl Bridge {
    /// The same bridge with its footing resized to the slenderness `alpha_rad` at the
    /// same effective height (as `rockfrag assess` sweeps alpha): b = H_e tan(alpha), the
    /// footing ratio 2b / b_c, R = H_e / cos(alpha), f_r = sqrt(g / R), and the footing
    /// block's mass and rotary inertia (`properties`' rule: the block's concrete under the
    /// assumptions `a` plus the lower half of the column, kept as the population computed
    /// it). The column, the deck and every stiffness,
    /// strength and period stay as they are (also a rocking column given the fibre
    /// column's stiffness).
    pub fn with_alpha(&self, alpha_rad: f64, a: &Assumptions) -> Result<Bridge> {
        if !(alpha_rad.is_finite() && alpha_rad > 0.0 && alpha_rad < std::f64::consts::FRAC_PI_4) {
            return Err(crate::error::invalid("alpha_rad", format!("{alpha_rad} is outside (0, pi/4)")));
        }
        let mut out = self.clone();
        let (s, p) = (&mut out.sample, &mut out.props);
        let he = p.he_m;
        let b = he * alpha_rad.tan();
        let hf = p.footing_height_m;
        let block = |b: f64| a.concrete_unit_weight_kn_m3 * 1e3 / G * 4.0 * b * b * hf;
        // The lower half of the column, as the population computed it.
        let mass = p.footing_mass_kg - block(p.b_m) + block(b);
        s.footing_ratio = 2.0 * b / s.col_width_m;
        p.b_m = b;
        p.alpha_rad = alpha_rad;
        p.r_m = he.hypot(b);
        p.fr_rad_s = (G / p.r_m).sqrt();
        p.footing_mass_kg = mass;
        p.footing_inertia_kg_m2 = mass * (4.0 * b * b + hf * hf) / 12.0;
        Ok(out)
    }
}

/// The sampled population with the LHS correlation report.
#[derive(Debug, Clone, PartialEq)]
pub struct Population {
    /// The bridges, by id.
    pub bridges: Vec<Bridge>,
    /// Largest |rank correlation| between LHS columns before restructuring.
    pub max_rank_correlation_before: f64,
    /// ... and after (equal to before without decorrelation).
    pub max_rank_correlation_after: f64,
    /// Bridges whose first draw could not carry its own axial load (or failed another
    /// check of the section analysis) and were redrawn within their Latin-hypercube
    /// strata: (bridge id, attempts).
    pub redrawn: Vec<(usize, usize)>,
}

/// Weight of the box-girder deck per unit length, N/m: slabs, webs (one per
/// `web_spacing_m`, at least two), two barriers and the wearing surface over the roadway.
pub fn deck_weight_n_m(deck_width_m: f64, deck_depth_m: f64, a: &Assumptions) -> f64 {
    let inner = (deck_width_m - 2.0 * a.overhang_m).max(a.web_m * 2.0);
    let webs = ((inner / a.web_spacing_m).round() as usize + 1).max(2) as f64;
    let web_h = (deck_depth_m - a.top_slab_m - a.bottom_slab_m).max(0.0);
    let area = deck_width_m * a.top_slab_m + inner * a.bottom_slab_m + webs * a.web_m * web_h;
    let road = (deck_width_m - 1.0).max(0.0);
    (area * a.concrete_unit_weight_kn_m3 + 2.0 * a.barrier_kn_m + a.wearing_surface_kpa * road) * 1e3
}

/// Tributary deck length of the single-column bent, m: L1 for two equal spans, (L1 + L2)
/// / 2 for each of the two bents of a three-span bridge.
pub fn tributary_length_m(spans: u8, l1_m: f64, l2_over_l1: Option<f64>) -> f64 {
    match (spans, l2_over_l1) {
        (3, Some(r)) => 0.5 * (l1_m + r * l1_m),
        _ => l1_m,
    }
}

/// Lateral stiffness (N/m) at the deck centroid H_e of a cantilever column of clear
/// height H and flexural rigidity EI carrying a rigid deck segment from H to H_e:
/// 1/k = [H_e H^2 / 2 - H^3 / 6 + (H_e H - H^2 / 2)(H_e - H)] / EI.
pub fn cantilever_stiffness_n_m(h_m: f64, he_m: f64, ei_nm2: f64) -> f64 {
    let flex = he_m * h_m * h_m / 2.0 - h_m.powi(3) / 6.0 + (he_m * h_m - h_m * h_m / 2.0) * (he_m - h_m);
    ei_nm2 / flex
}

/// The column section of a sampled bridge (its shape, size, reinforcement and
/// materials with the population's assumptions for cover, bars and hoops).
pub fn column_section(s: &BridgeSample, a: &Assumptions) -> ColumnSection {
    ColumnSection {
        shape: s.shape,
        width_m: s.col_width_m,
        depth_m: s.col_depth_m,
        cover_m: a.cover_m,
        rho_long: s.rho_long,
        bar_diameter_m: a.bar_diameter_m,
        hoop_diameter_m: a.hoop_diameter_m,
        hoop_spacing_m: a.hoop_spacing_m,
        fc_pa: s.fc_mpa * 1e6,
        fy_pa: s.fy_mpa * 1e6,
        fyh_pa: a.fyh_mpa * 1e6,
        es_pa: a.es_mpa * 1e6,
        hardening_ratio: a.steel_hardening_ratio,
        eps_su: a.eps_su,
        concrete: ConcreteModel::Mander,
    }
}

/// Mechanical properties of a sampled bridge.
pub fn properties(s: &BridgeSample, cfg: &PopulationConfig) -> Result<BridgeProperties> {
    let a = &cfg.assumptions;
    let he = s.h_m + s.deck_depth_m / 2.0;
    let b = s.footing_ratio * s.col_width_m / 2.0;
    let alpha = (b / he).atan();
    let r = he.hypot(b);
    let w = deck_weight_n_m(s.deck_width_m, s.deck_depth_m, a);
    let mass = w * tributary_length_m(s.spans, s.l1_m, s.l2_over_l1) / G;
    let axial = mass * G;
    let section = column_section(s, a);
    let mc: MomentCurvature = section
        .moment_curvature(axial)
        .map_err(|e| SamplingError::Section { bridge: s.bridge_id, reason: e.to_string() })?;
    // Caltrans SDC 2.0 (section 5.6.1): I_eff = M_y / (E_c phi_y) of the idealised curve.
    let ei = mc.nominal_moment_nm / mc.yield_curvature_1_m;
    let k = cantilever_stiffness_n_m(s.h_m, he, ei);
    let omega = (k / mass).sqrt();
    let fy_force = mc.nominal_moment_nm / he;
    let uy = fy_force / k;
    // Plastic hinge length, Priestley, Seible and Calvi (1996), Eq. (5.31), f_y in MPa.
    let lp = (0.08 * s.h_m + 0.022 * s.fy_mpa * a.bar_diameter_m).max(0.044 * s.fy_mpa * a.bar_diameter_m);
    // Post-yield branch of the equivalent bilinear column: from (u_y, F_y) to the peak of
    // the moment-curvature curve, u = u_y M/M_n + (phi - phi_y M/M_n) L_p (H_e - L_p/2).
    // Lightly confined pre-1971 sections soften soon after spalling, so the peak (not the
    // moment at the crushing strain) defines the hardening; never negative.
    let mu_ratio = mc.peak_moment_nm / mc.nominal_moment_nm;
    let u_el = uy * mu_ratio;
    let u_u = u_el + (mc.peak_curvature_1_m - mc.yield_curvature_1_m * mu_ratio).max(0.0) * lp * (he - lp / 2.0);
    let post =
        if u_u > uy * 1.0001 { ((fy_force * mu_ratio - fy_force) / (u_u - uy) / k).clamp(0.0, 1.0) } else { 0.0 };
    let hf = a.footing_height_m;
    let footing_mass = a.concrete_unit_weight_kn_m3 * 1e3 / G * (4.0 * b * b * hf + 0.5 * mc.gross_area_m2 * s.h_m);
    Ok(BridgeProperties {
        footing_mass_kg: footing_mass,
        footing_inertia_kg_m2: footing_mass * (4.0 * b * b + hf * hf) / 12.0,
        footing_height_m: hf,
        he_m: he,
        b_m: b,
        alpha_rad: alpha,
        r_m: r,
        fr_rad_s: (G / r).sqrt(),
        mass_kg: mass,
        k_n_m: k,
        omega_n_rad_s: omega,
        tn_s: 2.0 * std::f64::consts::PI / omega,
        yield_force_n: fy_force,
        uy_m: uy,
        post_yield_ratio: post,
        axial_load_n: axial,
        ieff_over_ig: ei / (mc.ec_pa * mc.gross_inertia_m4),
        nominal_moment_nm: mc.nominal_moment_nm,
        yield_curvature_1_m: mc.yield_curvature_1_m,
    })
}

/// (5 %, 50 %, 95 %) quantiles of `x` (linear interpolation between order statistics).
pub fn quantiles_5_50_95(x: &[f64]) -> [f64; 3] {
    let mut v = x.to_vec();
    v.sort_by(f64::total_cmp);
    let q = |p: f64| {
        let pos = p * (v.len() - 1) as f64;
        let (i, f) = (pos.floor() as usize, pos.fract());
        if i + 1 < v.len() { v[i] * (1.0 - f) + v[i + 1] * f } else { v[i] }
    };
    [q(0.05), q(0.5), q(0.95)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::population::sample_population;
    use approx::assert_relative_eq;

    /// The default population needs no redraw; a 1000-bridge one (default seed) has
    /// columns that cannot carry their first-drawn decks (bridge 63: 14 MN), which are
    /// redrawn until every bridge's section analysis holds, deterministically.
    #[test]
    fn infeasible_first_draws_are_redrawn() {
        let cfg = PopulationConfig::study_default();
        assert!(sample_population(&cfg).unwrap().redrawn.is_empty());
        let mut big = cfg.clone();
        big.n = 1000;
        let p = sample_population(&big).unwrap();
        assert_eq!(p.bridges.len(), 1000);
        assert!(p.redrawn.iter().any(|(i, _)| *i == 63), "{:?}", p.redrawn);
        assert!(p.redrawn.len() < 20, "a handful, not a new population: {:?}", p.redrawn);
        assert!(p.bridges.iter().enumerate().all(|(i, b)| b.sample.bridge_id == i && b.props.axial_load_n > 0.0));
        // Same seed, same redraws.
        assert_eq!(sample_population(&big).unwrap().redrawn, p.redrawn);
    }

    #[test]
    fn sample_bridge_mass_ratios() {
        // Section 2.1: 32 m span, 10 m deck, 6.6 m column of 1.5 m diameter, 3 x 3 x 1 m
        // footing: column and footing masses about 6 % and 4 % of the participating deck.
        let cfg = PopulationConfig::study_default();
        let a = &cfg.assumptions;
        let deck = deck_weight_n_m(10.0, 0.055 * 32.0, a) * tributary_length_m(2, 32.0, None);
        let column = a.concrete_unit_weight_kn_m3 * 1e3 * std::f64::consts::PI * 1.5f64.powi(2) / 4.0 * 6.6;
        let footing = a.concrete_unit_weight_kn_m3 * 1e3 * 9.0;
        assert!((column / deck - 0.06).abs() < 0.01, "column {}", column / deck);
        assert!((footing / deck - 0.04).abs() < 0.01, "footing {}", footing / deck);
    }

    #[test]
    fn cantilever_stiffness_closed_forms() {
        // Without the rigid segment (H_e = H): 3 EI / H^3.
        assert_relative_eq!(cantilever_stiffness_n_m(6.0, 6.0, 1e9), 3e9 / 216.0, max_relative = 1e-12);
        // Moment-load limit check: the rigid segment only softens the support point.
        assert!(cantilever_stiffness_n_m(6.0, 7.0, 1e9) < 3e9 / 343.0 * 1.2);
    }

    /// `with_alpha` at a bridge's own alpha gives its own footing, ratio, R and f_r (the
    /// population's rule, to round-off); at twice the footing width b doubles and the
    /// block's share of the footing mass four-folds, the column untouched.
    #[test]
    fn with_alpha_resizes_the_footing_and_nothing_else() {
        let cfg = PopulationConfig::study_default();
        let pop = sample_population(&PopulationConfig { n: 8, ..cfg.clone() }).unwrap();
        for b in &pop.bridges {
            let same = b.with_alpha(b.props.alpha_rad, &cfg.assumptions).unwrap();
            for (x, y) in [
                (same.props.b_m, b.props.b_m),
                (same.props.r_m, b.props.r_m),
                (same.props.fr_rad_s, b.props.fr_rad_s),
                (same.props.footing_mass_kg, b.props.footing_mass_kg),
                (same.props.footing_inertia_kg_m2, b.props.footing_inertia_kg_m2),
                (same.sample.footing_ratio, b.sample.footing_ratio),
            ] {
                assert_relative_eq!(x, y, max_relative = 1e-9);
            }
            let wide = b.with_alpha((2.0 * b.props.alpha_rad.tan()).atan(), &cfg.assumptions).unwrap();
            assert_relative_eq!(wide.props.b_m, 2.0 * b.props.b_m, max_relative = 1e-12);
            let a = &cfg.assumptions;
            let block = |bb: f64| a.concrete_unit_weight_kn_m3 * 1e3 / G * 4.0 * bb * bb * b.props.footing_height_m;
            assert_relative_eq!(
                wide.props.footing_mass_kg - block(wide.props.b_m),
                b.props.footing_mass_kg - block(b.props.b_m),
                max_relative = 1e-9
            );
            assert_eq!(
                (wide.props.k_n_m, wide.props.omega_n_rad_s, wide.props.he_m),
                (b.props.k_n_m, b.props.omega_n_rad_s, b.props.he_m)
            );
        }
        assert!(pop.bridges[0].with_alpha(0.9, &cfg.assumptions).unwrap_err().to_string().contains("0.9"));
    }
}
