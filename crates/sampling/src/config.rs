//! The population definition: a RON configuration with the paper's values as default.

use crate::dist::Dist;
use crate::error::{Result, SamplingError, invalid};
use crate::section::Shape;

/// The embedded default configuration (Table 1, Fig. 5 as documented in the file).
pub const DEFAULT_POPULATION_RON: &str = include_str!("default_population.ron");

/// A column shape with its share and discrete sizes (Fig. 5).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnSpec {
    /// Shape.
    pub shape: Shape,
    /// Share of bridges with this shape, in [0, 1].
    pub share: f64,
    /// Longitudinal dimension, m (ignored for circular: the width is the diameter).
    pub depth_m: f64,
    /// (transverse width m, share) pairs.
    pub widths: Vec<(f64, f64)>,
}

/// How spurious correlation between the LHS columns is reduced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Decorrelation {
    /// Plain Latin hypercube.
    None,
    /// Iman and Conover (1982) rank restructuring toward independence.
    ImanConover,
}

fn default_footing_height_m() -> f64 {
    1.0
}

/// Engineering assumptions of the mechanical model (documented in `default_population.ron`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Assumptions {
    /// Concrete unit weight, kN/m^3.
    pub concrete_unit_weight_kn_m3: f64,
    /// Footing height h_f, m (section 2.1's sample footing: 1 m). The footing is a
    /// square concrete block 2b x 2b x h_f.
    #[serde(default = "default_footing_height_m")]
    pub footing_height_m: f64,
    /// Box-girder top slab thickness, m.
    pub top_slab_m: f64,
    /// Bottom slab thickness, m.
    pub bottom_slab_m: f64,
    /// Web thickness, m.
    pub web_m: f64,
    /// Web spacing, m.
    pub web_spacing_m: f64,
    /// Deck overhang each side (no bottom slab), m.
    pub overhang_m: f64,
    /// Weight of one barrier, kN/m (two barriers).
    pub barrier_kn_m: f64,
    /// Wearing surface, kPa over the roadway (deck width less 2 x 0.5 m).
    pub wearing_surface_kpa: f64,
    /// Clear cover, m.
    pub cover_m: f64,
    /// Longitudinal bar diameter, m.
    pub bar_diameter_m: f64,
    /// Hoop diameter, m.
    pub hoop_diameter_m: f64,
    /// Hoop spacing, m.
    pub hoop_spacing_m: f64,
    /// Hoop yield strength, MPa.
    pub fyh_mpa: f64,
    /// Steel modulus, MPa.
    pub es_mpa: f64,
    /// Steel hardening ratio.
    pub steel_hardening_ratio: f64,
    /// Steel ultimate strain.
    pub eps_su: f64,
}

/// The whole population definition.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PopulationConfig {
    /// Number of bridges.
    pub n: usize,
    /// Seed of the sampling stream.
    pub seed: u64,
    /// Concrete strength, MPa.
    pub fc_mpa: Dist,
    /// Steel yield strength, MPa.
    pub fy_mpa: Dist,
    /// Longitudinal reinforcement ratio (fraction).
    pub rho_long: Dist,
    /// Damping ratio.
    pub zeta: Dist,
    /// Main span L1, m.
    pub l1_m: Dist,
    /// Approach-to-main span ratio (three-span bridges).
    pub l2_over_l1: Dist,
    /// Deck width, m.
    pub deck_width_m: Dist,
    /// Deck depth-to-span ratio H_d / L1.
    pub deck_depth_ratio: f64,
    /// Column height H, m.
    pub h_m: Dist,
    /// Footing-to-column width ratio 2b / b_c.
    pub footing_ratio: Dist,
    /// Share of three-span bridges, in [0, 1].
    pub three_span_share: f64,
    /// Column shapes and sizes.
    pub columns: Vec<ColumnSpec>,
    /// Correlation control.
    pub decorrelation: Decorrelation,
    /// Mechanical assumptions.
    pub assumptions: Assumptions,
}

fn share_ok(x: f64, what: &str) -> Result<()> {
    if (0.0..=1.0).contains(&x) { Ok(()) } else { Err(invalid(what, format!("a share must lie in [0, 1], got {x}"))) }
}

impl PopulationConfig {
    /// Parses a RON configuration; errors carry the line and column, an unknown key the
    /// nearest valid one. Top-level keys left out take the embedded default's values
    /// ([`DEFAULT_POPULATION_RON`], what `rockfrag sample --print-default-config`
    /// prints).
    pub fn from_ron(text: &str, source_name: &str) -> Result<PopulationConfig> {
        let cfg: PopulationConfig = rockfrag_config::from_ron_with_defaults(text, DEFAULT_POPULATION_RON, source_name)
            .map_err(|e| SamplingError::Config(e.0))?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// The paper's population (read without defaults: the embedded file holds every
    /// key).
    pub fn study_default() -> PopulationConfig {
        let cfg: PopulationConfig = rockfrag_config::from_ron(DEFAULT_POPULATION_RON, "<default>")
            .expect("the embedded default configuration is valid");
        cfg.validate().expect("the embedded default configuration is valid");
        cfg
    }

    /// Checks every value.
    pub fn validate(&self) -> Result<()> {
        if self.n == 0 {
            return Err(invalid("n", "the population needs at least one bridge"));
        }
        for (d, name) in [
            (&self.fc_mpa, "fc_mpa"),
            (&self.fy_mpa, "fy_mpa"),
            (&self.rho_long, "rho_long"),
            (&self.zeta, "zeta"),
            (&self.l1_m, "l1_m"),
            (&self.l2_over_l1, "l2_over_l1"),
            (&self.deck_width_m, "deck_width_m"),
            (&self.h_m, "h_m"),
            (&self.footing_ratio, "footing_ratio"),
        ] {
            d.validate(name)?;
        }
        for (d, name) in
            [(&self.fc_mpa, "fc_mpa"), (&self.fy_mpa, "fy_mpa"), (&self.rho_long, "rho_long"), (&self.zeta, "zeta")]
        {
            if d.lower_bound() <= 0.0 && !matches!(d, Dist::Lognormal { .. }) {
                return Err(invalid(name, "the law reaches non-positive values: give it a positive `min`"));
            }
        }
        let hf = self.assumptions.footing_height_m;
        if !(hf.is_finite() && hf > 0.0) {
            return Err(invalid(
                "assumptions.footing_height_m",
                format!("the footing height must be positive, got {hf}"),
            ));
        }
        if !(self.deck_depth_ratio.is_finite() && self.deck_depth_ratio > 0.0) {
            return Err(invalid("deck_depth_ratio", format!("must be positive, got {}", self.deck_depth_ratio)));
        }
        share_ok(self.three_span_share, "three_span_share")?;
        if self.columns.is_empty() {
            return Err(invalid("columns", "at least one column shape is needed"));
        }
        let mut total = 0.0;
        for c in &self.columns {
            share_ok(c.share, "columns.share")?;
            total += c.share;
            if c.widths.is_empty() {
                return Err(invalid("columns.widths", format!("{} has no widths", c.shape.as_str())));
            }
            let mut t = 0.0;
            for &(w, sh) in &c.widths {
                share_ok(sh, "columns.widths share")?;
                if !(w.is_finite() && w > 0.3) {
                    return Err(invalid("columns.widths", format!("width {w} m is not a column")));
                }
                t += sh;
            }
            if (t - 1.0).abs() > 1e-6 {
                return Err(invalid("columns.widths", format!("{} width shares add to {t}, not 1", c.shape.as_str())));
            }
            if c.shape != Shape::Circular && !(c.depth_m.is_finite() && c.depth_m > 0.3) {
                return Err(invalid(
                    "columns.depth_m",
                    format!("{} needs a depth, got {}", c.shape.as_str(), c.depth_m),
                ));
            }
        }
        if (total - 1.0).abs() > 1e-6 {
            return Err(invalid("columns.share", format!("shape shares add to {total}, not 1")));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_parses_and_bad_input_is_named() {
        let d = PopulationConfig::study_default();
        assert_eq!(d.n, 320);
        let e = PopulationConfig::from_ron("PopulationConfig(n: 3,\n  seed: x)", "f.ron").unwrap_err().to_string();
        assert!(e.contains("f.ron") && e.contains("line 2"), "{e}");
        let bad = DEFAULT_POPULATION_RON.replace("n: 320", "n: 0");
        assert!(PopulationConfig::from_ron(&bad, "f").unwrap_err().to_string().contains("at least one"));
        let bad = DEFAULT_POPULATION_RON.replace("three_span_share: 0.5", "three_span_share: 1.5");
        assert!(PopulationConfig::from_ron(&bad, "f").is_err());
        let bad = DEFAULT_POPULATION_RON.replace("sd: 3.59", "sd: -3.59");
        assert!(PopulationConfig::from_ron(&bad, "f").unwrap_err().to_string().contains("standard deviation"));
        let bad =
            DEFAULT_POPULATION_RON.replace("UniformRange(low: 1.2, high: 1.8)", "UniformRange(low: 1.9, high: 1.8)");
        assert!(PopulationConfig::from_ron(&bad, "f").is_err());
        // A misspelt key is named with its line and the nearest key.
        let typo = DEFAULT_POPULATION_RON.replacen("three_span_share:", "three_span_shares:", 1);
        let line = typo.lines().position(|l| l.contains("three_span_shares:")).unwrap() + 1;
        let e = PopulationConfig::from_ron(&typo, "f.ron").unwrap_err().to_string();
        assert!(e.contains(&format!("unknown field `three_span_shares` of PopulationConfig at line {line},")), "{e}");
        assert!(e.ends_with("did you mean `three_span_share`?"), "{e}");
        // A key left out takes the printed default.
        let short = PopulationConfig::from_ron("PopulationConfig(n: 40)", "f.ron").unwrap();
        assert_eq!(PopulationConfig { n: 320, ..short }, d);
    }
}
