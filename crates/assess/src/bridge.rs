//! The one bridge of an assessment: its column section, heights, deck mass, damping and
//! footing, as a RON file, the paper's Fig. 21 bridge, or a bridge of a population.
//!
//! **One column, two systems.** The rocking bridge's column is the as-built column
//! ([`RockingColumn`]): by default (`Hysteretic`, issue 44) the SDOF column calibrated to
//! the fibre column's pushover, nonlinear at every amplitude, with w_n from its secant
//! stiffness at 0.6 of the peak strength; or (`FibreInitial`) linear at the fibre
//! column's small-amplitude lateral stiffness (the tangent after gravity,
//! [`fibre_initial_stiffness_n_m`]); or (`Caltrans`) linear at the section's cracked
//! stiffness ([`caltrans_stiffness_n_m`]). Either way w_n = sqrt(k / m) is a property of the
//! section, the height and the deck mass, never an input.
//!
//! **Slenderness.** An assessment sweeps alpha at fixed H_e: the footing half-width is
//! b = H_e tan(alpha), R = H_e / cos(alpha) and f_r = sqrt(g / R) change with it.
//!
//! **The Fig. 21 bridge** ([`BridgeSpec::fig21`]): the paper's sample bridge has f_r =
//! 1.1 rad/s at alpha = pi/15, w_n = 10 rad/s and zeta = 4.5 %. rockfrag gives it a real
//! column: H_e = (g / 1.1^2) cos(pi/15) = 7.928 m; a circular 1.5 m column of 35 MPa
//! concrete and Grade 60 steel (rho_long 1.5 %, the population's cover, bars and hoops);
//! clear height H_e - 0.9 m (half a 1.8 m box girder); and the deck mass m that makes
//! the rocking column's stiffness under the deck's own weight m g give w_n = 10 rad/s,
//! solved by fixed point on m = k(m g) / 10^2 (the axial load changes k through the
//! section and P-Delta): the secant stiffness of the calibrated SDOF column by default
//! (the paper's w_n is a cracked stiffness's), the small-amplitude tangent for
//! `FibreInitial`, the Caltrans I_eff for `Caltrans` ([`BridgeSpec::fig21_for`]). The
//! footing is the population's concrete block
//! (2b x 2b x 1 m with the lower half of the column, 23.6 kN/m^3).

use crate::spec::{FibreIntegration, RockingColumn};
use crate::{Context, Result, bail};
use rockfrag_dynamics::{FixedBaseColumn, Footing, RockingBridge};
use rockfrag_motions::STANDARD_GRAVITY_M_S2 as G;
use rockfrag_sampling::{ColumnSection, ConcreteModel, PopulationConfig, Shape};

/// The footing of the rocking bridge.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub enum FootingSpec {
    /// The paper's massless footing.
    Massless,
    /// A square concrete block 2b x 2b x `height_m` whose width follows alpha, with the
    /// lower half of the column lumped into it (the population's footing).
    Block {
        /// Footing height h_f, m.
        height_m: f64,
        /// Concrete unit weight, kN/m^3.
        unit_weight_kn_m3: f64,
    },
    /// A footing of given mass and rotary inertia about its centroid, whatever alpha.
    Given {
        /// Mass, kg.
        mass_kg: f64,
        /// Rotary inertia about the centroid, kg m^2.
        inertia_kg_m2: f64,
        /// Height, m.
        height_m: f64,
    },
}

/// One bridge (a RON file holds exactly this).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BridgeSpec {
    /// A name for the outputs.
    pub name: String,
    /// The column section.
    pub column: ColumnSection,
    /// Clear column height H, m (footing top to deck soffit).
    pub column_height_m: f64,
    /// Height of the deck's centroid above the footing's base pivot H_e, m (the fibre
    /// column's height, where the deck mass sits).
    pub he_m: f64,
    /// Deck mass carried by the column, kg (its weight is the column's axial load).
    pub deck_mass_kg: f64,
    /// Damping ratio of the column.
    pub zeta: f64,
    /// The footing.
    pub footing: FootingSpec,
}

/// A bridge ready to analyse: the spec with the rocking column's stiffness and law.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AssessBridge {
    /// The description.
    pub spec: BridgeSpec,
    /// The rocking column's (initial) lateral stiffness, N/m: the calibrated SDOF
    /// column's secant stiffness, or the fibre column's tangent after gravity.
    pub k_n_m: f64,
    /// w_n = sqrt(k / m), rad/s.
    pub omega_n_rad_s: f64,
    /// Axial load m g, N.
    pub axial_load_n: f64,
    /// Which column the rocking bridge has.
    pub rocking_column: RockingColumn,
    /// The hysteretic column of the rocking bridge (`Hysteretic`; None: linear).
    pub column_law: Option<FixedBaseColumn>,
}

impl BridgeSpec {
    /// Every field finite and physical.
    pub fn validate(&self) -> Result<()> {
        self.column.validate().map_err(|e| crate::AssessError::Invalid(format!("column: {e}")))?;
        let pos = |v: f64, what: &str| -> Result<()> {
            if v.is_finite() && v > 0.0 { Ok(()) } else { bail!("{what} = {v}: must be a positive number") }
        };
        pos(self.column_height_m, "column_height_m")?;
        pos(self.he_m, "he_m")?;
        pos(self.deck_mass_kg, "deck_mass_kg")?;
        if self.he_m < self.column_height_m {
            bail!(
                "he_m = {} is below the column_height_m = {}: the deck's centroid sits above the column",
                self.he_m,
                self.column_height_m
            );
        }
        if !(self.zeta.is_finite() && self.zeta > 0.0 && self.zeta < 1.0) {
            bail!("zeta = {}: the damping ratio must lie in (0, 1)", self.zeta);
        }
        match self.footing {
            FootingSpec::Massless => {}
            FootingSpec::Block { height_m, unit_weight_kn_m3 } => {
                pos(height_m, "footing height_m")?;
                pos(unit_weight_kn_m3, "footing unit_weight_kn_m3")?;
            }
            FootingSpec::Given { mass_kg, inertia_kg_m2, height_m } => {
                pos(mass_kg, "footing mass_kg")?;
                pos(inertia_kg_m2, "footing inertia_kg_m2")?;
                pos(height_m, "footing height_m")?;
            }
        }
        Ok(())
    }

    /// The paper's Fig. 21 bridge (module docs) for the default rocking column.
    pub fn fig21() -> Result<BridgeSpec> {
        BridgeSpec::fig21_for(RockingColumn::default(), FibreIntegration::default())
    }

    /// The Fig. 21 bridge whose rocking column `column` (integrated as `integration`)
    /// has w_n = 10 rad/s under the deck's weight (module docs).
    pub fn fig21_for(column_choice: RockingColumn, integration: FibreIntegration) -> Result<BridgeSpec> {
        let a = PopulationConfig::study_default().assumptions;
        let he = G / (1.1f64 * 1.1) * (std::f64::consts::PI / 15.0).cos();
        let h = he - 0.9;
        let column = ColumnSection {
            shape: Shape::Circular,
            width_m: 1.5,
            depth_m: 1.5,
            cover_m: a.cover_m,
            rho_long: 0.015,
            bar_diameter_m: a.bar_diameter_m,
            hoop_diameter_m: a.hoop_diameter_m,
            hoop_spacing_m: a.hoop_spacing_m,
            fc_pa: 35e6,
            fy_pa: 414e6,
            fyh_pa: a.fyh_mpa * 1e6,
            es_pa: a.es_mpa * 1e6,
            hardening_ratio: a.steel_hardening_ratio,
            eps_su: a.eps_su,
            concrete: ConcreteModel::Mander,
        };
        // The rocking column's stiffness under the axial load p, N/m.
        let zeta = 0.045;
        let stiffness = |m: f64| -> Result<f64> {
            match column_choice {
                RockingColumn::FibreInitial => fibre_initial_stiffness_n_m(&column, he, m * G),
                RockingColumn::Hysteretic => {
                    Ok(calibrated_column(&column, he, m, zeta, integration)?.omega_n_rad_s.powi(2) * m)
                }
                RockingColumn::Caltrans => caltrans_stiffness_n_m(&column, h, he, m * G),
            }
        };
        // m = k(m g) / w_n^2 by fixed point (module docs); converges in a few steps
        // since k depends weakly on the axial load.
        let target = 10.0f64;
        let mut m = fibre_initial_stiffness_n_m(&column, he, 0.0)? / (target * target);
        for _ in 0..50 {
            let next = stiffness(m)? / (target * target);
            let done = ((next - m) / m).abs() < 1e-13;
            m = next;
            if done {
                break;
            }
        }
        Ok(BridgeSpec {
            name: "fig21".into(),
            column,
            column_height_m: h,
            he_m: he,
            deck_mass_kg: m,
            zeta,
            footing: FootingSpec::Block {
                height_m: a.footing_height_m,
                unit_weight_kn_m3: a.concrete_unit_weight_kn_m3,
            },
        })
    }

    /// Bridge `id` of the population `cfg`: its section, heights, deck mass, damping and
    /// footing block (its alpha is replaced by the sweep's).
    pub fn from_population(cfg: &PopulationConfig, id: usize) -> Result<BridgeSpec> {
        let pop = rockfrag_sampling::sample_population(cfg)?;
        let Some(b) = pop.bridges.get(id) else {
            bail!("population:{id}: the population has bridges 0 to {}", pop.bridges.len().saturating_sub(1))
        };
        Ok(BridgeSpec::from_bridge(b, &cfg.assumptions, id))
    }

    /// A sampled bridge (bridge `id` of a population drawn with the assumptions `a`):
    /// its section, heights, deck mass, damping and footing block.
    pub fn from_bridge(b: &rockfrag_sampling::Bridge, a: &rockfrag_sampling::Assumptions, id: usize) -> BridgeSpec {
        BridgeSpec::from_sample(&format!("population bridge {id}"), &b.sample, b.props.he_m, b.props.mass_kg, a)
    }

    /// The bridge `name` of the sampled inputs `s` with effective height `he_m` and deck
    /// mass `mass_kg` (a population bridge's, or a sample of a known bridge's,
    /// `rockfrag portfolio assess`): its section, heights, deck mass, damping and
    /// footing block.
    pub fn from_sample(
        name: &str,
        s: &rockfrag_sampling::BridgeSample,
        he_m: f64,
        mass_kg: f64,
        a: &rockfrag_sampling::Assumptions,
    ) -> BridgeSpec {
        BridgeSpec {
            name: name.to_string(),
            column: rockfrag_sampling::column_section(s, a),
            column_height_m: s.h_m,
            he_m,
            deck_mass_kg: mass_kg,
            zeta: s.zeta,
            footing: FootingSpec::Block {
                height_m: a.footing_height_m,
                unit_weight_kn_m3: a.concrete_unit_weight_kn_m3,
            },
        }
    }

    /// The bridge ready to analyse with the default rocking column (the hysteretic
    /// SDOF column, plastic-hinge integration): [`BridgeSpec::prepare_with`].
    pub fn prepare(self) -> Result<AssessBridge> {
        self.prepare_with(RockingColumn::default(), FibreIntegration::default())
    }

    /// The rocking column's stiffness and law under the deck's weight, and w_n: the
    /// bridge ready to analyse. `integration` is the fibre column's, whose pushover the
    /// hysteretic column is calibrated to.
    pub fn prepare_with(self, rocking_column: RockingColumn, integration: FibreIntegration) -> Result<AssessBridge> {
        self.validate()?;
        let axial = self.deck_mass_kg * G;
        let (k, column_law) = match rocking_column {
            RockingColumn::FibreInitial => {
                let k = fibre_initial_stiffness_n_m(&self.column, self.he_m, axial).with_context(|| {
                    format!("bridge {:?}: the fibre column under the deck weight {axial:.4e} N", self.name)
                })?;
                (k, None)
            }
            RockingColumn::Hysteretic => {
                let c = calibrated_column(&self.column, self.he_m, self.deck_mass_kg, self.zeta, integration)
                    .with_context(|| format!("bridge {:?}: the SDOF column calibrated to its pushover", self.name))?;
                (c.omega_n_rad_s.powi(2) * self.deck_mass_kg, Some(c))
            }
            RockingColumn::Caltrans => {
                let k = caltrans_stiffness_n_m(&self.column, self.column_height_m, self.he_m, axial)
                    .with_context(|| format!("bridge {:?}: the section's idealised yield", self.name))?;
                (k, None)
            }
        };
        Ok(AssessBridge {
            omega_n_rad_s: (k / self.deck_mass_kg).sqrt(),
            k_n_m: k,
            axial_load_n: axial,
            rocking_column,
            column_law,
            spec: self,
        })
    }
}

/// The linear column of cracked stiffness I_eff = M_n / (E_c phi_y) of the section's
/// idealised moment-curvature curve under `axial_load_n` (Caltrans SDC 2.0, section
/// 5.6.1; the population's `Caltrans` column, `rockfrag_sampling::properties`): the
/// lateral stiffness at H_e of the cantilever of clear height `h_m`, N/m.
pub fn caltrans_stiffness_n_m(section: &ColumnSection, h_m: f64, he_m: f64, axial_load_n: f64) -> Result<f64> {
    let mc = section.moment_curvature(axial_load_n)?;
    Ok(rockfrag_sampling::cantilever_stiffness_n_m(h_m, he_m, mc.nominal_moment_nm / mc.yield_curvature_1_m))
}

/// The SDOF column calibrated to the fibre pushover of `section` (height `he_m`, the deck
/// weight of `mass_kg` as axial load, damping `zeta`), with the modified-Clough rule,
/// strength loss and P-Delta (`rockfrag_dynamics::calibrate_sdof_with`).
pub fn calibrated_column(
    section: &ColumnSection,
    he_m: f64,
    mass_kg: f64,
    zeta: f64,
    integration: FibreIntegration,
) -> Result<FixedBaseColumn> {
    let fs = section.fibre_section(rockfrag_sampling::FIBRE_LAYERS)?;
    let o = integration.options(section, he_m);
    Ok(rockfrag_dynamics::calibrate_sdof_with(&fs, he_m, mass_kg, mass_kg * G, zeta, o)?.0)
}

impl AssessBridge {
    /// f_r = sqrt(g / R), R = H_e / cos(alpha), rad/s.
    pub fn fr_rad_s(&self, alpha_rad: f64) -> f64 {
        (G * alpha_rad.cos() / self.spec.he_m).sqrt()
    }

    /// Footing half-width b = H_e tan(alpha), m.
    pub fn b_m(&self, alpha_rad: f64) -> f64 {
        self.spec.he_m * alpha_rad.tan()
    }

    /// The footing per unit deck mass as alpha resizes it (the surrogates' footing
    /// predictors; `rockfrag_fragility::SampleFooting`): the block's, a given footing's,
    /// or none (zero mass and inertia) when massless.
    pub fn sample_footing(&self, massless: bool) -> rockfrag_fragility::SampleFooting {
        use rockfrag_fragility::SampleFooting;
        let m = self.spec.deck_mass_kg;
        match self.spec.footing {
            _ if massless => SampleFooting::MASSLESS,
            FootingSpec::Massless => SampleFooting::MASSLESS,
            FootingSpec::Block { height_m, unit_weight_kn_m3 } => SampleFooting::block(
                unit_weight_kn_m3,
                height_m,
                self.spec.column.gross_area_m2(),
                self.spec.column_height_m,
                m,
            ),
            FootingSpec::Given { mass_kg, inertia_kg_m2, height_m } => SampleFooting {
                block_per_m2: 0.0,
                fixed_mass_ratio: mass_kg / m,
                height_m,
                inertia_ratio_m2: Some(inertia_kg_m2 / m),
            },
        }
    }

    /// The rocking bridge at `alpha_rad` (module docs) with `massless` overriding the
    /// footing.
    pub fn rocking(&self, alpha_rad: f64, massless: bool) -> Result<RockingBridge> {
        let (he, b) = (self.spec.he_m, self.b_m(alpha_rad));
        let bridge = RockingBridge::from_he_b(self.omega_n_rad_s, self.spec.zeta, he, b)?;
        let bridge = match self.column_law {
            Some(c) => bridge.with_column(c)?,
            None => bridge,
        };
        let m = self.spec.deck_mass_kg;
        let footing = match self.spec.footing {
            _ if massless => return Ok(bridge),
            FootingSpec::Massless => return Ok(bridge),
            FootingSpec::Block { height_m, unit_weight_kn_m3 } => {
                let ag = self.spec.column.gross_area_m2();
                let mass =
                    unit_weight_kn_m3 * 1e3 / G * (4.0 * b * b * height_m + 0.5 * ag * self.spec.column_height_m);
                Footing::new(mass / m, mass * (4.0 * b * b + height_m * height_m) / 12.0 / m, height_m)?
            }
            FootingSpec::Given { mass_kg, inertia_kg_m2, height_m } => {
                Footing::new(mass_kg / m, inertia_kg_m2 / m, height_m)?
            }
        };
        Ok(bridge.with_footing(footing)?)
    }
}

/// The lateral tangent stiffness after gravity of the fibre cantilever of `section`
/// (height `he_m`, axial load `axial_load_n`, P-Delta on), N/m.
pub fn fibre_initial_stiffness_n_m(
    section: &rockfrag_sampling::ColumnSection,
    he_m: f64,
    axial_load_n: f64,
) -> Result<f64> {
    let fs = section.fibre_section(rockfrag_sampling::FIBRE_LAYERS)?;
    let col =
        rockfrag_dynamics::FibreColumn::new(&fs, he_m, axial_load_n, rockfrag_dynamics::ColumnOptions::default())?;
    Ok(col.lateral_stiffness_n_m())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bridge_file::parse_bridge;

    /// The Fig. 21 bridge's footing block by hand at pi/15: b = 7.92756 tan(pi/15) =
    /// 1.685056 m; m_f = (23.6 kN/m^3 / g) (4 b^2 x 1 m + 1.76715 m^2 x 7.02756 m / 2) =
    /// 42275.5 kg, 0.2639662 of the 160155.2 kg deck; I_f / m = (m_f / m) ((2b)^2 + 1) / 12
    /// = 0.2718334 m^2. The rocking bridge's footing and the surrogates' (`sample_footing`,
    /// the same block in another order of operations) both give it, and the fragility
    /// crate's default sample case carries the same block.
    #[test]
    fn the_fig21_footing_block_by_hand() {
        let b = BridgeSpec::fig21().unwrap().prepare().unwrap();
        let a = std::f64::consts::PI / 15.0;
        approx::assert_relative_eq!(b.b_m(a), 1.685056, max_relative = 1e-6);
        let f = b.rocking(a, false).unwrap().footing.unwrap();
        approx::assert_relative_eq!(f.mass_ratio, 0.2639662, max_relative = 1e-6);
        approx::assert_relative_eq!(f.inertia_ratio_m2, 0.2718334, max_relative = 1e-6);
        assert_eq!(b.sample_footing(false), rockfrag_fragility::SampleFooting::fig21());
        let d = rockfrag_fragility::SampleCase::default();
        let (m, i) = d.footing_ratios().unwrap();
        let r = b.spec.he_m / a.cos();
        approx::assert_relative_eq!(m, 0.2639662, max_relative = 1e-6);
        approx::assert_relative_eq!(i * r * r, 0.2718334, max_relative = 1e-6);
        assert!(b.rocking(a, true).unwrap().footing.is_none());
        assert_eq!(b.sample_footing(true).ratios(1.0, 8.0), (0.0, 0.0));
    }

    /// The three rocking columns of a population bridge: `caltrans` is the population's
    /// own cracked stiffness (the same I_eff = M_n / (E_c phi_y) and cantilever), the
    /// hysteretic column's w_n its calibrated SDOF column's, and the fibre tangent the
    /// stiffest (uncracked).
    #[test]
    fn the_three_rocking_columns_of_a_population_bridge() {
        let mut pop = PopulationConfig::study_default();
        pop.n = 20;
        let sampled = rockfrag_sampling::sample_population(&pop).unwrap().bridges[7].clone();
        let spec = BridgeSpec::from_population(&pop, 7).unwrap();
        let cal = spec.clone().prepare_with(RockingColumn::Caltrans, FibreIntegration::default()).unwrap();
        approx::assert_relative_eq!(cal.k_n_m, sampled.props.k_n_m, max_relative = 1e-12);
        approx::assert_relative_eq!(cal.omega_n_rad_s, sampled.props.omega_n_rad_s, max_relative = 1e-12);
        assert!(cal.column_law.is_none());
        let hys = spec.clone().prepare().unwrap();
        let law = hys.column_law.unwrap();
        assert_eq!((hys.rocking_column, law.omega_n_rad_s), (RockingColumn::Hysteretic, hys.omega_n_rad_s));
        let fib = spec.prepare_with(RockingColumn::FibreInitial, FibreIntegration::default()).unwrap();
        assert!(fib.k_n_m > hys.k_n_m && fib.k_n_m > cal.k_n_m, "{} {} {}", fib.k_n_m, hys.k_n_m, cal.k_n_m);
    }

    /// The Fig. 21 bridge has the paper's w_n, f_r at pi/15 and zeta.
    #[test]
    fn fig21_has_the_papers_parameters() {
        let b = BridgeSpec::fig21().unwrap().prepare().unwrap();
        approx::assert_relative_eq!(b.omega_n_rad_s, 10.0, max_relative = 1e-10);
        approx::assert_relative_eq!(b.fr_rad_s(std::f64::consts::PI / 15.0), 1.1, max_relative = 1e-12);
        assert_eq!(b.spec.zeta, 0.045);
        let r = b.rocking(std::f64::consts::PI / 15.0, false).unwrap();
        approx::assert_relative_eq!(r.alpha_rad(), std::f64::consts::PI / 15.0, max_relative = 1e-12);
        approx::assert_relative_eq!(r.fr_rad_s(), 1.1, max_relative = 1e-12);
    }

    #[test]
    fn bad_bridges_are_named() {
        let mut pop = PopulationConfig::study_default();
        pop.n = 320;
        let e = parse_bridge("fig12", &pop, RockingColumn::Hysteretic, FibreIntegration::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("did you mean `fig21`"), "{e}");
        let e = parse_bridge("population:100000", &pop, RockingColumn::Hysteretic, FibreIntegration::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("bridges 0 to 319"), "{e}");
        let mut s = BridgeSpec::fig21().unwrap();
        s.zeta = 1.5;
        assert!(s.validate().unwrap_err().to_string().contains("zeta = 1.5"));
        s.zeta = 0.05;
        s.deck_mass_kg = f64::NAN;
        assert!(s.validate().unwrap_err().to_string().contains("deck_mass_kg = NaN"));
    }
}
