//! The percentile bootstrap band's coverage on synthetic data with a known true curve.
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use rockfrag_learn::bootstrap::{percentile_band, resample};
use rockfrag_learn::{Link, fit_fragility};
use statrs::distribution::{ContinuousCDF, Normal};

/// 200 synthetic data sets of 300 outcomes from a lognormal fragility (median 0.5,
/// beta 0.45, IMs log-uniform over 0.1-2.5); each gets a case-resampling bootstrap
/// (B = 100) of the maximum-likelihood fit and its 90 % percentile band at four IM
/// levels. Coverage of the true probabilities: between 85 % and 95 %.
#[test]
fn ninety_percent_band_covers_the_true_curve() {
    let nd = Normal::standard();
    let truth = |x: f64| nd.cdf((x / 0.5f64).ln() / 0.45);
    let levels = [0.25, 0.5, 0.8, 1.4];
    let (reps, b, n) = (200u64, 100u64, 300usize);
    let hits: Vec<(usize, usize)> = (0..reps)
        .into_par_iter()
        .map(|rep| {
            let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(900 + rep);
            let im: Vec<f64> = (0..n).map(|_| 0.1 * 25f64.powf(rng.random::<f64>())).collect();
            let y: Vec<f64> = im.iter().map(|&x| if rng.random::<f64>() < truth(x) { 1.0 } else { 0.0 }).collect();
            let curves: Vec<Vec<f64>> = (0..b)
                .filter_map(|r| {
                    let idx = resample(n, r, rep);
                    let (bi, by): (Vec<f64>, Vec<f64>) = idx.iter().map(|&i| (im[i], y[i])).unzip();
                    fit_fragility(&bi, &by, &[], Link::Probit)
                        .ok()
                        .map(|f| levels.iter().map(|&x| f.probability(x, &[])).collect())
                })
                .collect();
            let (lo, hi) = percentile_band(&curves, 0.05, 0.95);
            let c = levels.iter().enumerate().filter(|(k, x)| truth(**x) >= lo[*k] && truth(**x) <= hi[*k]).count();
            (c, levels.len())
        })
        .collect();
    let (covered, total) = hits.iter().fold((0, 0), |a, h| (a.0 + h.0, a.1 + h.1));
    let c = covered as f64 / total as f64;
    eprintln!("coverage of the 90 % band: {c:.3}");
    assert!((0.85..=0.95).contains(&c), "coverage {c}");
}

#[test]
fn replicates_are_seeded_and_independent_of_order() {
    assert_eq!(resample(50, 7, 3), resample(50, 7, 3));
    assert_ne!(resample(50, 7, 3), resample(50, 8, 3));
    let (lo, hi) = percentile_band(&[vec![1.0], vec![2.0], vec![3.0], vec![4.0], vec![5.0]], 0.25, 0.75);
    assert_eq!((lo[0], hi[0]), (2.0, 4.0));
}

/// Fewer than two replicates are refused with the count named; two are enough.
#[test]
fn replicate_counts_below_two_are_refused() {
    use rockfrag_learn::bootstrap::check_replicates;
    for b in [0, 1] {
        let e = check_replicates(b).unwrap_err().to_string();
        assert!(e.contains(&format!("B = {b}")) && e.contains("at least 2"), "{e}");
    }
    assert!(check_replicates(2).is_ok() && check_replicates(500).is_ok());
}

/// Type-7 quantiles (numpy.percentile's default "linear" method, numpy 2.4.6) by hand:
/// for [1, 2, 3, 4, 10], p = 0.9 gives h = 3.6, so 4 + 0.6 (10 - 4) = 7.6; p = 0.05
/// gives 1 + 0.2 (2 - 1) = 1.2; p = 0 and 1 the extremes; a band skips non-finite
/// replicate values position by position.
#[test]
fn percentile_band_is_type_7_and_skips_non_finite_values() {
    use rockfrag_learn::bootstrap::quantile_sorted;
    let v = [1.0, 2.0, 3.0, 4.0, 10.0];
    assert!((quantile_sorted(&v, 0.9) - 7.6).abs() < 1e-12);
    assert!((quantile_sorted(&v, 0.05) - 1.2).abs() < 1e-12);
    assert_eq!((quantile_sorted(&v, 0.0), quantile_sorted(&v, 1.0)), (1.0, 10.0));
    assert_eq!(quantile_sorted(&[3.0], 0.3), 3.0);
    assert!(quantile_sorted(&[], 0.5).is_nan());
    let reps = vec![vec![4.0, f64::NAN], vec![1.0, 5.0], vec![10.0, 6.0], vec![2.0, f64::INFINITY], vec![3.0, 7.0]];
    let (lo, hi) = percentile_band(&reps, 0.05, 0.9);
    assert!((lo[0] - 1.2).abs() < 1e-12 && (hi[0] - 7.6).abs() < 1e-12, "{lo:?} {hi:?}");
    // Position 1 holds 5, 6, 7: h = 0.1 -> 5.1, h = 1.8 -> 6.8.
    assert!((lo[1] - 5.1).abs() < 1e-12 && (hi[1] - 6.8).abs() < 1e-12, "{lo:?} {hi:?}");
}
