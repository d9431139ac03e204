//! Statistics over fields: mean, standard deviation, quantiles.

/// Mean, sample standard deviation (n - 1) and the 50 / 90 / 99 % quantiles (linear
/// interpolation between order statistics, numpy's default "linear" method) of a
/// sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Moments {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (n - 1 in the denominator; 0 for one value).
    pub std: f64,
    /// Median.
    pub p50: f64,
    /// 90 % quantile.
    pub p90: f64,
    /// 99 % quantile.
    pub p99: f64,
}

/// The q-quantile of sorted values (numpy "linear").
pub fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let h = q * (sorted.len() - 1) as f64;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

impl Moments {
    /// The moments of `x` (empty: all zero).
    pub fn of(x: &[f64]) -> Moments {
        let n = x.len();
        if n == 0 {
            return Moments { mean: 0.0, std: 0.0, p50: 0.0, p90: 0.0, p99: 0.0 };
        }
        let mean = x.iter().sum::<f64>() / n as f64;
        let var = if n > 1 { x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64 } else { 0.0 };
        let mut s = x.to_vec();
        s.sort_by(f64::total_cmp);
        Moments {
            mean,
            std: var.sqrt(),
            p50: quantile_sorted(&s, 0.5),
            p90: quantile_sorted(&s, 0.9),
            p99: quantile_sorted(&s, 0.99),
        }
    }
}

#[cfg(test)]
mod tests {
    /// numpy 2: np.quantile([1, 2, 3, 4, 10], [0.5, 0.9, 0.99]) = 3, 7.6, 9.76; std ddof=1.
    #[test]
    fn numpy_linear_quantiles() {
        let m = super::Moments::of(&[4.0, 1.0, 10.0, 3.0, 2.0]);
        assert_eq!(m.mean, 4.0);
        assert!((m.p50 - 3.0).abs() < 1e-12 && (m.p90 - 7.6).abs() < 1e-12 && (m.p99 - 9.76).abs() < 1e-12);
        assert!((m.std - 12.5f64.sqrt()).abs() < 1e-12);
    }
}
