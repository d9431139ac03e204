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

/// The Householder-QR IRLS that `fit_logistic` used until issue 32 (diag(sqrt(w v)) X
/// factored each Newton step, the target R^-1 Q' z, standard errors the row norms of
/// R^-1), from the intercept of the weighted mean, to the same convergence test: the
/// reference of the normal-equation fit.
fn qr_irls(x: &[Vec<f64>], y: &[f64], w: &[f64]) -> (Vec<f64>, Vec<f64>) {
    use nalgebra::{DMatrix, DVector};
    let (n, p) = (y.len(), x.len() + 1);
    let design = DMatrix::from_fn(n, p, |i, j| if j == 0 { 1.0 } else { x[j - 1][i] });
    let sig = |e: f64| 1.0 / (1.0 + (-e).exp());
    let ll = |eta: &DVector<f64>| -> f64 {
        (0..n).map(|i| w[i] * (y[i] * eta[i] - (eta[i].max(0.0) + (-eta[i].abs()).exp().ln_1p()))).sum()
    };
    let (sw, swy) = (w.iter().sum::<f64>(), w.iter().zip(y).map(|(a, b)| a * b).sum::<f64>());
    let ybar = swy / sw;
    let mut beta = DVector::zeros(p);
    beta[0] = (ybar / (1.0 - ybar)).ln();
    let mut eta = &design * &beta;
    let mut llf = ll(&eta);
    for _ in 0..200 {
        let s: Vec<f64> = (0..n).map(|i| (w[i] * sig(eta[i]) * (1.0 - sig(eta[i]))).sqrt()).collect();
        let z = DVector::from_fn(n, |i, _| {
            let p = sig(eta[i]);
            s[i] * (eta[i] + (y[i] - p) / (p * (1.0 - p)))
        });
        let xw = DMatrix::from_fn(n, p, |i, j| s[i] * design[(i, j)]);
        let qr = xw.qr();
        let target = qr.r().try_inverse().unwrap() * (qr.q().transpose() * z);
        let mut step = &target - &beta;
        let mut done = false;
        for _ in 0..40 {
            let cand = &beta + &step;
            let e = &design * &cand;
            let l = ll(&e);
            if l >= llf - 1e-12 * llf.abs().max(1.0) {
                let db = step.iter().zip(cand.iter()).map(|(s, b)| s.abs() / (1.0 + b.abs())).fold(0.0, f64::max);
                done = (l - llf).abs() <= 1e-12 * (l.abs() + 1.0) && db <= 1e-10;
                (beta, eta, llf) = (cand, e, l);
                break;
            }
            step *= 0.5;
        }
        if done {
            break;
        }
    }
    let s: Vec<f64> = (0..n).map(|i| (w[i] * sig(eta[i]) * (1.0 - sig(eta[i]))).sqrt()).collect();
    let rinv = DMatrix::from_fn(n, p, |i, j| s[i] * design[(i, j)]).qr().r().try_inverse().unwrap();
    (beta.iter().copied().collect(), (0..p).map(|j| rinv.row(j).norm()).collect())
}

/// Issue 32's change of algorithm: on a table with columns in very different units (a
/// log-IM near 0, a slenderness in radians, a mass in kg) and a minority weight, the
/// fit by the scaled normal equations equals the QR-based IRLS it replaced to 1e-10 in
/// every coefficient and standard error; a warm start converges to the same estimate;
/// and a table large enough to be summed in parallel gives the same bits on one thread
/// as on two.
#[test]
fn normal_equations_equal_the_qr_irls_and_do_not_depend_on_threads() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(32);
    let n = 3000;
    let x1: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
    let x2: Vec<f64> = (0..n).map(|_| rng.random_range(0.05..0.35)).collect();
    let x3: Vec<f64> = (0..n).map(|_| rng.random_range(2.0e5..9.0e5)).collect();
    let y: Vec<f64> = (0..n)
        .map(|i| {
            let eta = -1.0 + 1.5 * x1[i] - 8.0 * x2[i] + 2.0e-6 * x3[i];
            if rng.random::<f64>() < 1.0 / (1.0 + (-eta).exp()) { 1.0 } else { 0.0 }
        })
        .collect();
    let names: Vec<String> = ["x1", "x2", "x3"].iter().map(|s| s.to_string()).collect();
    let d = Dataset::new(
        vec!["x1".into(), "x2".into(), "x3".into(), "y".into()],
        vec![x1.clone(), x2.clone(), x3.clone(), y.clone()],
    )
    .unwrap();
    let wt = 2.5;
    let f = fit_logistic(&d, "y", &names, Weights::Minority(wt)).unwrap();
    let w: Vec<f64> = y.iter().map(|&v| if v == 1.0 { wt } else { 1.0 }).collect();
    let (b, se) = qr_irls(&[x1.clone(), x2.clone(), x3.clone()], &y, &w);
    for j in 0..4 {
        assert!(
            (f.coefficients[j] - b[j]).abs() <= 1e-10 * b[j].abs().max(1e-3),
            "b{j}: {} vs {}",
            f.coefficients[j],
            b[j]
        );
        assert!((f.std_errors[j] - se[j]).abs() <= 1e-10 * se[j], "se{j}: {} vs {}", f.std_errors[j], se[j]);
    }
    let start = [f.coefficients[0], f.coefficients[1], 0.0, 0.0];
    let g = rockfrag_learn::fit_logistic_from(&d, "y", &names, Weights::Minority(wt), Some(&start)).unwrap();
    for (j, (gj, bj)) in g.coefficients.iter().zip(&b).enumerate() {
        assert!((gj - bj).abs() <= 1e-10 * bj.abs().max(1e-3), "warm b{j}: {gj} vs {bj}");
    }
    // 70 000 rows (parallel blocks): one thread and two give the same fit.
    let big: Vec<usize> = (0..70_000).map(|i| i % n).collect();
    let db = d.subset(&big);
    let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let f2 = two.install(|| fit_logistic(&db, "y", &names, Weights::Unit).unwrap());
    let f1 = one.install(|| fit_logistic(&db, "y", &names, Weights::Unit).unwrap());
    assert_eq!(f1, f2);
    let o2 = two.install(|| rockfrag_learn::fit_ols(&db, "x1", &names[1..]).unwrap());
    let o1 = one.install(|| rockfrag_learn::fit_ols(&db, "x1", &names[1..]).unwrap());
    assert_eq!(o1, o2);
}
