//! Mean annual frequency of a damage state from a hazard curve:
//! lambda_DS = integral of P(DS | im) |d lambda_IM(im)| (the total-probability integral
//! of performance-based earthquake engineering; Cornell et al. 2002).
//!
//! The hazard curve (IM levels with their annual rates of exceedance) is interpolated
//! linearly in log-log space and the integral is summed on 64 log-spaced sub-intervals
//! of every segment, with P(DS | im) at each sub-interval's geometric midpoint. The
//! rate beyond the last level is counted with P(DS | im_max), a lower bound; below the
//! first level nothing is counted (state both ends of the curve wide enough).

use crate::error::{FragilityError, Result};

/// A hazard curve: IM levels (increasing) and annual rates of exceedance (decreasing).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HazardCurve {
    /// IM levels, increasing, positive.
    pub im: Vec<f64>,
    /// Annual rates of exceedance, positive and strictly decreasing, 1/yr.
    pub annual_rate: Vec<f64>,
}

impl HazardCurve {
    /// A checked curve; errors name the offending row (1-based, as in a CSV body).
    pub fn new(im: Vec<f64>, annual_rate: Vec<f64>) -> Result<HazardCurve> {
        let bad = |row: usize, why: String| FragilityError::Hazard(format!("row {row}: {why}"));
        if im.len() != annual_rate.len() || im.len() < 2 {
            return Err(FragilityError::Hazard(format!(
                "needs at least two (im, annual_rate) rows of equal length, got {} and {}",
                im.len(),
                annual_rate.len()
            )));
        }
        for i in 0..im.len() {
            if !(im[i].is_finite() && im[i] > 0.0) {
                return Err(bad(i + 1, format!("IM {} is not positive", im[i])));
            }
            if !(annual_rate[i].is_finite() && annual_rate[i] > 0.0) {
                return Err(bad(i + 1, format!("annual rate {} is not positive", annual_rate[i])));
            }
            if i > 0 && im[i] <= im[i - 1] {
                return Err(bad(i + 1, format!("IM {} does not increase (previous {})", im[i], im[i - 1])));
            }
            if i > 0 && annual_rate[i] >= annual_rate[i - 1] {
                return Err(bad(
                    i + 1,
                    format!(
                        "annual rate {} does not decrease (previous {}): a hazard curve is decreasing",
                        annual_rate[i],
                        annual_rate[i - 1]
                    ),
                ));
            }
        }
        Ok(HazardCurve { im, annual_rate })
    }

    /// Rate of exceedance at `x` (log-log interpolation; log-log extrapolation from the
    /// end segments).
    pub fn rate(&self, x: f64) -> f64 {
        let n = self.im.len();
        let k = self.im.partition_point(|v| *v < x).clamp(1, n - 1);
        let (x0, x1) = (self.im[k - 1].ln(), self.im[k].ln());
        let (l0, l1) = (self.annual_rate[k - 1].ln(), self.annual_rate[k].ln());
        (l0 + (l1 - l0) * (x.ln() - x0) / (x1 - x0)).exp()
    }

    /// The integration rule of the module docs: IM points and their weights (rate
    /// decrements), so that lambda_DS = sum of weight P(DS | point).
    pub fn integration_points(&self) -> (Vec<f64>, Vec<f64>) {
        self.integration_points_with(64)
    }

    /// The rule with `sub` sub-points per hazard segment (at least 1).
    pub fn integration_points_with(&self, sub: usize) -> (Vec<f64>, Vec<f64>) {
        let sub = sub.max(1);
        let (mut pts, mut w) = (Vec::new(), Vec::new());
        for k in 1..self.im.len() {
            let (a, b) = (self.im[k - 1].ln(), self.im[k].ln());
            for j in 0..sub {
                let x0 = (a + (b - a) * j as f64 / sub as f64).exp();
                let x1 = (a + (b - a) * (j + 1) as f64 / sub as f64).exp();
                pts.push((x0 * x1).sqrt());
                w.push(self.rate(x0) - self.rate(x1));
            }
        }
        let last = *self.im.last().expect("two rows");
        pts.push(last);
        w.push(self.rate(last));
        (pts, w)
    }

    /// lambda_DS for the damage-state probability `p_ds(im)` (module docs).
    pub fn mean_annual_frequency(&self, p_ds: impl Fn(f64) -> f64) -> f64 {
        let (pts, w) = self.integration_points();
        pts.iter().zip(&w).map(|(x, w)| w * p_ds(*x)).sum()
    }
}

/// Probability of at least one exceedance in `years` for a Poisson rate.
pub fn probability_in_years(annual_rate: f64, years: f64) -> f64 {
    -(-annual_rate * years).exp_m1()
}

#[cfg(test)]
mod tests {
    use super::*;
    use statrs::distribution::{ContinuousCDF, Normal};

    /// A lognormal fragility on a power-law hazard k0 im^-k has
    /// lambda = k0 theta^-k exp(k^2 beta^2 / 2) (Cornell et al. 2002).
    #[test]
    fn power_law_closed_form() {
        let (k0, k, theta, beta) = (1e-4, 2.5, 0.6, 0.5);
        let im: Vec<f64> = (0..=60).map(|i| 1e-3 * 10f64.powf(i as f64 * 0.1)).collect();
        let rate: Vec<f64> = im.iter().map(|x| k0 * x.powf(-k)).collect();
        let h = HazardCurve::new(im, rate).unwrap();
        let nd = Normal::standard();
        let lam = h.mean_annual_frequency(|x| nd.cdf((x / theta).ln() / beta));
        let exact = k0 * theta.powf(-k) * (k * k * beta * beta / 2.0).exp();
        assert!((lam / exact - 1.0).abs() < 1e-3, "{lam} vs {exact}");
        assert!((probability_in_years(1e-3, 50.0) - (1.0 - (-0.05f64).exp())).abs() < 1e-15);
    }

    #[test]
    fn bad_curves_are_named() {
        assert!(HazardCurve::new(vec![0.1, 0.2], vec![1e-2, 2e-2]).unwrap_err().to_string().contains("row 2"));
        assert!(HazardCurve::new(vec![0.1, 0.2], vec![1e-2, -1.0]).unwrap_err().to_string().contains("not positive"));
        assert!(
            HazardCurve::new(vec![0.2, 0.1], vec![1e-2, 1e-3]).unwrap_err().to_string().contains("does not increase")
        );
    }
}

/// The example PGV hazard curve shipped with rockfrag: a documented PSHA of a
/// hypothetical site (`data/hazard_example_pgv.md`; `tools/reference/hazard_example.py`
/// regenerates it), not a published site hazard.
pub const HAZARD_EXAMPLE_CSV: &str = include_str!("../data/hazard_example_pgv.csv");

impl HazardCurve {
    /// Parses a hazard curve CSV with the columns `im` and `annual_rate` (any order,
    /// others ignored); `name` is used in errors, which name the line.
    pub fn from_csv(text: &str, name: &str) -> Result<HazardCurve> {
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let header: Vec<&str> = lines.next().map(|(_, l)| l.split(',').map(str::trim).collect()).unwrap_or_default();
        let col = |n: &str| {
            header
                .iter()
                .position(|x| *x == n)
                .ok_or_else(|| FragilityError::HazardFile(format!("{name}: no column {n} (need im,annual_rate)")))
        };
        let (ci, cr) = (col("im")?, col("annual_rate")?);
        let (mut im, mut rate) = (Vec::new(), Vec::new());
        for (i, line) in lines {
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            let num = |c: usize| -> Result<f64> {
                let t = cells.get(c).copied().unwrap_or("");
                t.parse::<f64>().map_err(|e| {
                    FragilityError::HazardFile(format!("{name}: line {}: {t:?} is not a number: {e}", i + 1))
                })
            };
            im.push(num(ci)?);
            rate.push(num(cr)?);
        }
        HazardCurve::new(im, rate)
            .map_err(|e| FragilityError::HazardValues { name: name.to_string(), source: Box::new(e) })
    }

    /// The example curve ([`HAZARD_EXAMPLE_CSV`]).
    pub fn example() -> HazardCurve {
        HazardCurve::from_csv(HAZARD_EXAMPLE_CSV, "the example hazard curve").expect("the example curve is valid")
    }
}

/// Mean annual frequency of every damage state of `models` at `case` on `hazard`
/// (closed-form curves at the hazard's integration points), as (name, rate) pairs:
/// rocking column DS1, impact, overturning, uplift, then as-built DS1-DS4.
pub fn damage_state_rates(
    models: &crate::ModelSet,
    case: &crate::SampleCase,
    hazard: &HazardCurve,
) -> Result<Vec<(String, f64)>> {
    let (pts, w) = hazard.integration_points();
    let curves = crate::fragility_curves(models, &crate::Capacities::default(), case, &pts, crate::Method::ClosedForm)?;
    let sum = |f: &dyn Fn(&crate::CurvePoint) -> f64| curves.iter().zip(&w).map(|(c, w)| w * f(c)).sum::<f64>();
    Ok(vec![
        ("rocking_column_ds1".into(), sum(&|c| c.p_column)),
        ("rocking_impact".into(), sum(&|c| c.p_impact)),
        ("rocking_overturn".into(), sum(&|c| c.p_overturn)),
        ("rocking_uplift".into(), sum(&|c| c.p_uplift)),
        ("asbuilt_ds1".into(), sum(&|c| c.asbuilt[0])),
        ("asbuilt_ds2".into(), sum(&|c| c.asbuilt[1])),
        ("asbuilt_ds3".into(), sum(&|c| c.asbuilt[2])),
        ("asbuilt_ds4".into(), sum(&|c| c.asbuilt[3])),
    ])
}

#[cfg(test)]
mod csv_tests {
    use super::*;

    #[test]
    fn hazard_csv_errors_name_the_line_and_column() {
        let e = HazardCurve::from_csv("im,annual_rate\n0.1,0.01\n0.2,x\n", "h.csv").unwrap_err().to_string();
        assert!(e.contains("h.csv: line 3: \"x\" is not a number"), "{e}");
        let e = HazardCurve::from_csv("pgv,annual_rate\n0.1,0.01\n", "h.csv").unwrap_err().to_string();
        assert!(e.contains("no column im"), "{e}");
        // Columns in any order, values as written.
        let h = HazardCurve::from_csv("annual_rate,im\n0.01,0.1\n0.001,0.5\n", "h.csv").unwrap();
        assert!((h.rate(0.1) - 0.01).abs() < 1e-15 && (h.rate(0.5) - 0.001).abs() < 1e-15);
    }
}
