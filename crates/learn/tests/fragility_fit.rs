//! Maximum-likelihood fragility functions against scipy.optimize and statsmodels
//! (`tools/reference/fragility_fit_reference.py`), and recovery of a known lognormal
//! fragility from synthetic outcomes.
use rand::{RngExt, SeedableRng};
use rockfrag_learn::{Link, fit_fragility};
use statrs::distribution::{ContinuousCDF, Normal};

fn vec(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

#[test]
fn lognormal_fit_matches_scipy_and_statsmodels() {
    let r: serde_json::Value = serde_json::from_str(include_str!("data/fragility_fit_reference.json")).unwrap();
    let f = fit_fragility(&vec(&r["im"]), &vec(&r["failed"]), &[], Link::Probit).unwrap();
    let (m, b) = (r["median"].as_f64().unwrap(), r["beta"].as_f64().unwrap());
    assert!((f.median - m).abs() < 1e-4 * m, "median {} vs {m}", f.median);
    assert!((f.beta - b).abs() < 1e-4 * b, "beta {} vs {b}", f.beta);
    assert!((f.log_likelihood - r["log_likelihood"].as_f64().unwrap()).abs() < 1e-8);
    for (a, c) in f.std_errors.iter().zip(vec(&r["std_errors"])) {
        assert!((a - c).abs() < 1e-6 * c, "se {a} vs {c}");
    }
}

/// Synthetic outcomes from a known fragility (median 0.5 m/s, beta 0.4) at 12 stripes of
/// 40 motions: the fit recovers both within two standard errors, and over 50 data sets
/// the median falls within two standard errors at least 85 % of the time.
#[test]
fn known_fragility_is_recovered() {
    let nd = Normal::standard();
    let levels: Vec<f64> = (0..12).map(|k| 0.1 * 1.3f64.powi(k)).collect();
    let mut hits = 0;
    let reps = 50;
    for rep in 0..reps {
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(100 + rep);
        let (mut im, mut y) = (Vec::new(), Vec::new());
        for &l in &levels {
            for _ in 0..40 {
                let p = nd.cdf((l / 0.5f64).ln() / 0.4);
                im.push(l);
                y.push(if rng.random::<f64>() < p { 1.0 } else { 0.0 });
            }
        }
        let f = fit_fragility(&im, &y, &[], Link::Probit).unwrap();
        if rep == 0 {
            assert!((f.median - 0.5).abs() < 2.0 * f.se_median, "median {} +- {}", f.median, f.se_median);
            assert!((f.beta - 0.4).abs() < 2.0 * f.se_beta, "beta {} +- {}", f.beta, f.se_beta);
        }
        if (f.median - 0.5).abs() < 2.0 * f.se_median {
            hits += 1;
        }
    }
    assert!(hits as f64 >= 0.85 * reps as f64, "coverage {hits}/{reps}");
}

#[test]
fn bad_fragility_data_is_refused() {
    assert!(
        fit_fragility(&[0.1, 0.2], &[0.0, 0.0], &[], Link::Probit).unwrap_err().to_string().contains("both outcomes")
    );
    assert!(fit_fragility(&[0.1, -0.2], &[0.0, 1.0], &[], Link::Probit).unwrap_err().to_string().contains("row 1"));
    assert!(
        fit_fragility(&[0.1, 0.2, 0.3], &[0.0, 1.0, 1.0], &[], Link::Logit)
            .unwrap_err()
            .to_string()
            .contains("separation")
    );
}
