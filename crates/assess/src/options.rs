//! The options of an assessment, checked before any analysis (`rockfrag assess` flags).

pub use crate::spec::parse_alphas;
use crate::spec::{AsBuiltModel, StripeIm, Stripes, check_alphas};
use crate::{Result, bail};
use rockfrag_dynamics::ImpactRule;
use rockfrag_fragility::HazardCurve;

/// What `--export` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Export {
    /// OpenQuake NRML 0.5 `fragilityModel` (`fragility.xml`).
    Nrml,
    /// pelicun / DamageAndLossModelLibrary CSV (`fragility_pelicun.csv`).
    Pelicun,
}

impl std::str::FromStr for Export {
    type Err = crate::AssessError;
    fn from_str(s: &str) -> Result<Export> {
        match s {
            "nrml" => Ok(Export::Nrml),
            "pelicun" => Ok(Export::Pelicun),
            _ => bail!("--export {s:?}: `nrml` or `pelicun`"),
        }
    }
}

/// Everything an assessment depends on besides the bridge and the records.
#[derive(Debug, Clone)]
pub struct AssessOptions {
    /// The stripes (IM, levels, scale-factor caps).
    pub stripes: Stripes,
    /// The slenderness sweep, rad, increasing, each in (0, pi/4).
    pub alphas: Vec<f64>,
    /// Impact rules; the first gives the main results.
    pub rules: Vec<ImpactRule>,
    /// The as-built model.
    pub asbuilt: AsBuiltModel,
    /// The fibre column's integration along its height.
    pub integration: crate::spec::FibreIntegration,
    /// The hazard curve of the rates (in the stripes' IM and unit).
    pub hazard: HazardCurve,
    /// Bootstrap replicates (records resampled); 0: none.
    pub bootstrap: usize,
    /// Seed of the bootstrap.
    pub seed: u64,
    /// Free-vibration tail of the rocking analyses, s (the study's 30 s).
    pub rocking_tail_s: f64,
    /// Free-vibration tail of the as-built analyses, s (the study's 5 s).
    pub asbuilt_tail_s: f64,
    /// The paper's massless footing instead of the bridge's own.
    pub massless_footing: bool,
    /// Points of the criteria between the first and the last level (log-spaced).
    pub criteria_points: usize,
    /// A criterion fails only where P_rocking - P_as-built exceeds this absolute
    /// probability (`rockfrag_fragility::decision::DecisionRule`).
    pub tolerance: f64,
}

impl AssessOptions {
    /// Defaults of `rockfrag assess`: PGV stripes 0.1-2.0 m/s in 10 levels, caps
    /// [0.2, 5], alpha pi/30 to pi/8 in 8, the contact rule, the fibre column, the
    /// example hazard, 500 replicates, seed 1.
    pub fn with_defaults() -> AssessOptions {
        AssessOptions {
            stripes: Stripes::parse("pgv:0.1:2.0:10").expect("valid"),
            alphas: parse_alphas("pi/30:pi/8:8").expect("valid"),
            rules: vec![ImpactRule::Contact],
            asbuilt: AsBuiltModel::Fibre,
            integration: crate::spec::FibreIntegration::HingeRadau,
            hazard: HazardCurve::example(),
            bootstrap: 500,
            seed: 1,
            rocking_tail_s: 30.0,
            asbuilt_tail_s: 5.0,
            massless_footing: false,
            criteria_points: 50,
            tolerance: rockfrag_fragility::DEFAULT_DECISION_TOLERANCE,
        }
    }

    /// The decision rule: [`AssessOptions::tolerance`], read from the first to the last
    /// stripe (the range of the data).
    pub fn rule(&self) -> rockfrag_fragility::DecisionRule {
        let (lo, hi) = (self.stripes.levels[0], *self.stripes.levels.last().expect("levels"));
        rockfrag_fragility::DecisionRule { tolerance: self.tolerance, data_range: Some((lo, hi)) }
    }

    /// Checks what the flags cannot: alphas, replicates, tails.
    pub fn validate(&self) -> Result<()> {
        self.stripes.validate()?;
        check_alphas(&self.alphas)?;
        if self.rules.is_empty() {
            bail!("--impact-rule: at least one rule");
        }
        if self.bootstrap == 1 {
            bail!("--bootstrap 1: use 0 (no bands) or at least 2 replicates");
        }
        for (v, what) in [(self.rocking_tail_s, "rocking tail"), (self.asbuilt_tail_s, "as-built tail")] {
            if !(v.is_finite() && v >= 0.0) {
                bail!("{what} {v} s: must be >= 0");
            }
        }
        if self.criteria_points < 2 {
            bail!("criteria points {}: at least 2", self.criteria_points);
        }
        if !(self.tolerance.is_finite() && (0.0..1.0).contains(&self.tolerance)) {
            bail!("--tolerance {}: an absolute probability in [0, 1)", self.tolerance);
        }
        Ok(())
    }

    /// The IM values where the decision's criteria are read: `criteria_points`
    /// log-spaced from the first to the last level (never beyond the data).
    pub fn criteria_ims(&self) -> Vec<f64> {
        let (lo, hi) = (self.stripes.levels[0], *self.stripes.levels.last().expect("levels"));
        let n = self.criteria_points;
        (0..n).map(|i| (lo.ln() + (hi.ln() - lo.ln()) * i as f64 / (n - 1) as f64).exp()).collect()
    }
}

/// `--impact-rule contact|rigid|udot|all`.
pub fn parse_rules(s: &str) -> Result<Vec<ImpactRule>> {
    if s == "all" {
        return Ok(ImpactRule::ALL.to_vec());
    }
    s.parse::<ImpactRule>()
        .map(|r| vec![r])
        .map_err(|e| crate::AssessError::Invalid(format!("--impact-rule: {e}, or all")))
}

/// `--hazard FILE|example`: the hazard curve, in the unit of `im`'s levels.
pub fn parse_hazard(s: &str, im: StripeIm) -> Result<HazardCurve> {
    if s == "example" {
        if im != StripeIm::Pgv {
            bail!("--hazard example is a PGV curve (m/s); stripes of {} need --hazard FILE in g", im.as_str());
        }
        return Ok(HazardCurve::example());
    }
    let text = std::fs::read_to_string(s).map_err(|e| crate::AssessError::Invalid(format!("--hazard {s:?}: {e}")))?;
    Ok(HazardCurve::from_csv(&text, s)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn alphas_parse_and_bad_ones_are_named() {
        let a = parse_alphas("pi/30:pi/8:8").unwrap();
        assert_eq!(a.len(), 8);
        approx::assert_relative_eq!(a[0], PI / 30.0);
        approx::assert_relative_eq!(a[7], PI / 8.0);
        approx::assert_relative_eq!(parse_alphas("2pi/15").unwrap()[0], 2.0 * PI / 15.0);
        approx::assert_relative_eq!(parse_alphas("0.2").unwrap()[0], 0.2);
        for (bad, msg) in [
            ("pi/3", "outside (0, pi/4)"),
            ("0:0.3:4", "outside (0, pi/4)"),
            ("x/3", "is not an angle"),
            ("0.1:0.2", "expected FROM:TO:N"),
            ("0.1:0.2:0", "at least 1"),
        ] {
            let e = parse_alphas(bad).unwrap_err().to_string();
            assert!(e.contains(msg), "{bad}: {e}");
        }
        // An end out of range is named as typed, not as an interior alpha in rad.
        let e = parse_alphas("pi/30:pi/2:4").unwrap_err().to_string();
        assert!(e.contains("the end \"pi/2\" (1.5708 rad) is outside (0, pi/4)"), "{e}");
    }

    #[test]
    fn the_stripes_im_reads_in_any_case() {
        let a = crate::spec::Stripes::parse("PGV:0.1:2.0:4").unwrap();
        assert_eq!(a, crate::spec::Stripes::parse("pgv:0.1:2.0:4").unwrap());
        assert_eq!(crate::spec::Stripes::parse("Sa1:0.1:1:2").unwrap().im, crate::spec::StripeIm::Sa1);
    }
}
