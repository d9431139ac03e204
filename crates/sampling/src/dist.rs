//! Marginal distributions of Table 1, parameterised by the mean and standard deviation of
//! the variable itself (as the table prints them).

use crate::error::{Result, invalid};
use statrs::distribution::{ContinuousCDF, Normal};

/// A marginal distribution sampled by its quantile function.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Dist {
    /// Normal with the given mean and standard deviation, optionally truncated to
    /// [min, max] (the quantile function of the truncated law is used, so LHS strata stay
    /// equiprobable).
    Normal {
        /// Mean of the variable.
        mean: f64,
        /// Standard deviation of the variable.
        sd: f64,
        /// Lower truncation bound.
        #[serde(default)]
        min: Option<f64>,
        /// Upper truncation bound.
        #[serde(default)]
        max: Option<f64>,
    },
    /// Lognormal whose variable has the given mean and standard deviation:
    /// sigma_ln^2 = ln(1 + sd^2 / mean^2), mu_ln = ln(mean) - sigma_ln^2 / 2.
    Lognormal {
        /// Mean of the variable.
        mean: f64,
        /// Standard deviation of the variable.
        sd: f64,
    },
    /// Uniform with the given mean and standard deviation: bounds mean -/+ sqrt(3) sd.
    Uniform {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        sd: f64,
    },
    /// Uniform on [low, high].
    UniformRange {
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// A fixed value.
    Constant(f64),
}

fn std_normal() -> Normal {
    Normal::standard()
}

impl Dist {
    /// Checks the parameters; `what` names the variable in errors.
    pub fn validate(&self, what: &str) -> Result<()> {
        let finite = |x: f64, p: &str| {
            if x.is_finite() { Ok(()) } else { Err(invalid(format!("{what}.{p}"), format!("{x} is not finite"))) }
        };
        match *self {
            Dist::Normal { mean, sd, min, max } => {
                finite(mean, "mean")?;
                finite(sd, "sd")?;
                if sd < 0.0 {
                    return Err(invalid(format!("{what}.sd"), format!("a standard deviation must be >= 0, got {sd}")));
                }
                if let (Some(a), Some(b)) = (min, max)
                    && a >= b
                {
                    return Err(invalid(what, format!("lower bound {a} is not below upper bound {b}")));
                }
                if sd > 0.0 {
                    let n = std_normal();
                    let pa = min.map(|a| n.cdf((a - mean) / sd)).unwrap_or(0.0);
                    let pb = max.map(|b| n.cdf((b - mean) / sd)).unwrap_or(1.0);
                    if pb - pa < 1e-9 {
                        return Err(invalid(what, "the truncation interval holds no probability"));
                    }
                }
                Ok(())
            }
            Dist::Lognormal { mean, sd } => {
                finite(mean, "mean")?;
                finite(sd, "sd")?;
                if mean <= 0.0 {
                    return Err(invalid(
                        format!("{what}.mean"),
                        format!("a lognormal variable has a positive mean, got {mean}"),
                    ));
                }
                if sd < 0.0 {
                    return Err(invalid(format!("{what}.sd"), format!("a standard deviation must be >= 0, got {sd}")));
                }
                Ok(())
            }
            Dist::Uniform { mean, sd } => {
                finite(mean, "mean")?;
                finite(sd, "sd")?;
                if sd < 0.0 {
                    return Err(invalid(format!("{what}.sd"), format!("a standard deviation must be >= 0, got {sd}")));
                }
                Ok(())
            }
            Dist::UniformRange { low, high } => {
                finite(low, "low")?;
                finite(high, "high")?;
                if low > high {
                    return Err(invalid(what, format!("lower bound {low} is above upper bound {high}")));
                }
                Ok(())
            }
            Dist::Constant(x) => finite(x, "value"),
        }
    }

    /// Quantile (inverse CDF) at probability `p` in (0, 1).
    pub fn quantile(&self, p: f64) -> f64 {
        let n = std_normal();
        match *self {
            Dist::Normal { mean, sd, min, max } => {
                if sd == 0.0 {
                    return mean;
                }
                let pa = min.map(|a| n.cdf((a - mean) / sd)).unwrap_or(0.0);
                let pb = max.map(|b| n.cdf((b - mean) / sd)).unwrap_or(1.0);
                let q = (pa + p * (pb - pa)).clamp(1e-15, 1.0 - 1e-15);
                let x = mean + sd * n.inverse_cdf(q);
                x.clamp(min.unwrap_or(f64::NEG_INFINITY), max.unwrap_or(f64::INFINITY))
            }
            Dist::Lognormal { mean, sd } => {
                let s2 = (1.0 + (sd / mean).powi(2)).ln();
                let mu = mean.ln() - 0.5 * s2;
                (mu + s2.sqrt() * n.inverse_cdf(p.clamp(1e-15, 1.0 - 1e-15))).exp()
            }
            Dist::Uniform { mean, sd } => {
                let h = 3f64.sqrt() * sd;
                mean - h + 2.0 * h * p
            }
            Dist::UniformRange { low, high } => low + (high - low) * p,
            Dist::Constant(x) => x,
        }
    }

    /// The smallest value the law can produce (for physical checks).
    pub fn lower_bound(&self) -> f64 {
        match *self {
            Dist::Normal { sd, min, mean, .. } => {
                if sd == 0.0 {
                    mean
                } else {
                    min.unwrap_or(f64::NEG_INFINITY)
                }
            }
            Dist::Lognormal { .. } => 0.0,
            Dist::Uniform { mean, sd } => mean - 3f64.sqrt() * sd,
            Dist::UniformRange { low, .. } => low,
            Dist::Constant(x) => x,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn lognormal_moments_round_trip() {
        // Median of a lognormal with mean m and sd s: m / sqrt(1 + s^2/m^2).
        let d = Dist::Lognormal { mean: 465.0, sd: 37.3 };
        assert_relative_eq!(d.quantile(0.5), 465.0 / (1.0 + (37.3f64 / 465.0).powi(2)).sqrt(), max_relative = 1e-9);
        // Mean by quadrature of the quantile function.
        let n = 20000;
        let m: f64 = (0..n).map(|i| d.quantile((i as f64 + 0.5) / n as f64)).sum::<f64>() / n as f64;
        assert_relative_eq!(m, 465.0, max_relative = 1e-4);
    }

    #[test]
    fn uniform_from_moments() {
        let d = Dist::Uniform { mean: 0.0225, sd: 0.0052 };
        assert_relative_eq!(d.quantile(0.0), 0.0225 - 3f64.sqrt() * 0.0052, max_relative = 1e-12);
        assert_relative_eq!(d.quantile(1.0), 0.0225 + 3f64.sqrt() * 0.0052, max_relative = 1e-12);
    }

    #[test]
    fn truncated_normal_stays_in_bounds() {
        let d = Dist::Normal { mean: 0.045, sd: 0.01, min: Some(0.01), max: None };
        assert!(d.quantile(1e-12) >= 0.01);
        assert!(Dist::Normal { mean: 1.0, sd: -1.0, min: None, max: None }.validate("x").is_err());
        assert!(Dist::UniformRange { low: 2.0, high: 1.0 }.validate("x").is_err());
        assert!(Dist::Normal { mean: 0.0, sd: 1.0, min: Some(1.0), max: Some(0.5) }.validate("x").is_err());
    }
}
