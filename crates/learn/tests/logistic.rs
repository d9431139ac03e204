//! Logistic regression near and at separation, against statsmodels 0.15.0 and an
//! independent implementation of Firth's modified score
//! (`tools/reference/logistic_reference.py`, `crates/learn/tests/data/logistic_reference.json`).
use rockfrag_learn::{Dataset, LearnError, Weights, fit_firth, fit_logistic};

fn reference() -> serde_json::Value {
    serde_json::from_str(include_str!("data/logistic_reference.json")).unwrap()
}

fn vec(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// A nearly separable set whose MLE exists (slope 29.8, standard error 14.2, linear
/// predictor up to 44): fitted, with statsmodels' coefficients to 1e-6 and p-values to
/// 1e-4.
#[test]
fn nearly_separable_set_fits_like_statsmodels() {
    let r = reference();
    let n = &r["near_separable"];
    let d = Dataset::new(vec!["x".into(), "y".into()], vec![vec(&n["x"]), vec(&n["y"])]).unwrap();
    let f = fit_logistic(&d, "y", &["x".into()], Weights::Unit).unwrap();
    for (i, (a, b)) in f.coefficients.iter().zip(vec(&n["coefficients"])).enumerate() {
        assert!((a - b).abs() <= 1e-6 * b.abs().max(1.0), "coefficient {i}: {a} vs {b}");
    }
    for (a, b) in f.std_errors.iter().zip(vec(&n["std_errors"])) {
        assert!((a - b).abs() <= 1e-6 * b.abs(), "se {a} vs {b}");
    }
    for (a, b) in f.p_values.iter().zip(vec(&n["p_values"])) {
        assert!((a - b).abs() <= 1e-4, "p {a} vs {b}");
    }
    assert!((f.log_likelihood - n["log_likelihood"].as_f64().unwrap()).abs() < 1e-8);
}

/// A separated set: the plain fit is refused naming the separating predictors; Firth's
/// fit matches the independent reference, unweighted and with minority weight 3.
#[test]
fn firth_matches_the_independent_modified_score() {
    let r = reference();
    let s = &r["firth_separated"];
    let d = Dataset::new(vec!["x1".into(), "x2".into(), "y".into()], vec![vec(&s["x1"]), vec(&s["x2"]), vec(&s["y"])])
        .unwrap();
    let preds = vec!["x1".to_string(), "x2".to_string()];
    match fit_logistic(&d, "y", &preds, Weights::Unit) {
        Err(LearnError::Separation { kind: "complete", predictors, .. }) => {
            assert!(predictors.contains(&"x1".to_string()))
        }
        other => panic!("expected complete separation, got {other:?}"),
    }
    for (key, w) in [("unweighted", Weights::Unit), ("minority_weight_3", Weights::Minority(3.0))] {
        let f = fit_firth(&d, "y", &preds, w).unwrap();
        let e = &s[key];
        for (a, b) in f.coefficients.iter().zip(vec(&e["coefficients"])) {
            assert!((a - b).abs() <= 1e-6 * b.abs().max(1.0), "{key}: coefficient {a} vs {b}");
        }
        for (a, b) in f.std_errors.iter().zip(vec(&e["std_errors"])) {
            assert!((a - b).abs() <= 1e-6 * b.abs(), "{key}: se {a} vs {b}");
        }
        assert!((f.penalized_log_likelihood - e["penalized_log_likelihood"].as_f64().unwrap()).abs() < 1e-8);
        if key == "unweighted" {
            // Profile intervals against scipy's constrained maximisation: both ends for
            // x2 and the lower end for x1. The upper end for x1 lies where the penalised
            // likelihood is not concave in the other coefficients (two local maxima at
            // beta_x1 near 34): rockfrag's Newton path reaches a higher maximum there
            // than scipy's optimiser (deviance 2.59 against 3.84 at 34.26), so that end
            // is checked only to lie beyond scipy's.
            let (c1, c2) = (vec(&e["ci_x1"]), vec(&e["ci_x2"]));
            assert!((f.ci_lower[1] - c1[0]).abs() < 1e-4, "x1 lower {} vs {}", f.ci_lower[1], c1[0]);
            assert!(f.ci_upper[1] >= c1[1] - 1e-4, "x1 upper {} vs {}", f.ci_upper[1], c1[1]);
            assert!(
                (f.ci_lower[2] - c2[0]).abs() < 1e-4 && (f.ci_upper[2] - c2[1]).abs() < 1e-4,
                "x2 {:?} vs {c2:?}",
                (f.ci_lower[2], f.ci_upper[2])
            );
        }
        // Profile intervals bracket the estimate and are finite although the MLE is not.
        for j in 0..3 {
            assert!(f.ci_lower[j] < f.coefficients[j] && f.coefficients[j] < f.ci_upper[j], "{key} {j}");
            assert!(f.ci_lower[j].is_finite() && f.ci_upper[j].is_finite());
        }
    }
}
