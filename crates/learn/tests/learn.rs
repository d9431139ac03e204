//! The learn crate against statsmodels 0.15.0 and NIST's certified Longley values.
use approx::assert_relative_eq;
use proptest::prelude::*;
use rockfrag_learn::*;
use std::path::PathBuf;

fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data")
}

fn load(name: &str) -> Dataset {
    let mut r = csv::Reader::from_path(data_dir().join(name)).unwrap();
    let names: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let mut cols = vec![Vec::new(); names.len()];
    for row in r.records() {
        for (c, v) in cols.iter_mut().zip(row.unwrap().iter()) {
            c.push(v.parse::<f64>().unwrap());
        }
    }
    Dataset::new(names, cols).unwrap()
}

fn reference() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(data_dir().join("reference.json")).unwrap()).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

fn close(ours: &[f64], theirs: &[f64], rel: f64) {
    assert_eq!(ours.len(), theirs.len());
    for (a, b) in ours.iter().zip(theirs) {
        assert_relative_eq!(*a, *b, max_relative = rel);
    }
}

#[test]
fn longley_against_nist_and_statsmodels() {
    let d = load("longley.csv");
    let f = fit_ols(&d, "TOTEMP", &names(&["GNPDEFL", "GNP", "UNEMP", "ARMED", "POP", "YEAR"])).unwrap();
    // NIST StRD certified values (Longley 1967).
    let nist = [
        -3482258.63459582,
        15.0618722713733,
        -0.358191792925910e-01,
        -2.02022980381683,
        -1.03322686717359,
        -0.511041056535807e-01,
        1829.15146461355,
    ];
    let nist_se = [
        890420.383607373,
        84.9149257747669,
        0.334910077722432e-01,
        0.488399681651699,
        0.214274163161675,
        0.226073200069370,
        455.478499142212,
    ];
    close(&f.coefficients, &nist, 1e-8);
    close(&f.std_errors, &nist_se, 1e-8);
    assert_relative_eq!(f.r2, 0.995479004577296, max_relative = 1e-10);
    assert_relative_eq!(f.residual_variance.sqrt(), 304.854073561965, max_relative = 1e-9);
    let r = &reference()["longley"];
    close(&f.p_values, &floats(&r["pvalues"]), 1e-4);
    assert_relative_eq!(f.log_likelihood, r["llf"].as_f64().unwrap(), max_relative = 1e-9);
    assert_relative_eq!(f.aic, r["aic"].as_f64().unwrap(), max_relative = 1e-9);
    assert_relative_eq!(f.bic, r["bic"].as_f64().unwrap(), max_relative = 1e-9);
    assert_relative_eq!(f.adj_r2, r["rsquared_adj"].as_f64().unwrap(), max_relative = 1e-9);
}

/// A constant response has no variance to explain: R^2 is 0, in the fit and in its
/// cross-validation, never NaN or infinite.
#[test]
fn constant_response_has_zero_r2() {
    let x: Vec<f64> = (0..12).map(|i| (i as f64 * 0.9).sin()).collect();
    let d = Dataset::new(vec!["x".into(), "y".into()], vec![x, vec![2.5; 12]]).unwrap();
    let f = fit_ols(&d, "y", &names(&["x"])).unwrap();
    assert_eq!(f.r2, 0.0);
    let cv = cv_ols(&d, "y", &names(&["x"]), 3, 1).unwrap();
    assert_eq!(cv.r2, 0.0);
    assert!(cv.rmse.is_finite() && cv.rmse < 1e-12);
}

#[test]
fn spector_logit_against_statsmodels() {
    let d = load("spector.csv");
    let preds = names(&["GPA", "TUCE", "PSI"]);
    for (key, w) in [("spector", Weights::Unit), ("spector_weighted", Weights::Minority(1.7))] {
        let f = fit_logistic(&d, "GRADE", &preds, w).unwrap();
        let r = &reference()[key];
        close(&f.coefficients, &floats(&r["params"]), 1e-6);
        close(&f.std_errors, &floats(&r["bse"]), 1e-6);
        close(&f.p_values, &floats(&r["pvalues"]), 1e-4);
        assert_relative_eq!(f.log_likelihood, r["llf"].as_f64().unwrap(), max_relative = 1e-9);
        assert_relative_eq!(f.accuracy, r["accuracy"].as_f64().unwrap(), epsilon = 1e-12);
        assert_relative_eq!(f.recall, r["recall"].as_f64().unwrap(), epsilon = 1e-12);
    }
    // Greene (2003), Table 21.1: -13.021, 2.826, 0.095, 2.379.
    let f = fit_logistic(&d, "GRADE", &preds, Weights::Unit).unwrap();
    close(&f.coefficients, &[-13.021, 2.826, 0.095, 2.379], 5e-3);
}

#[test]
fn stepwise_matches_the_reference_order() {
    let r = reference();
    let cands: Vec<String> = (1..=8).map(|i| format!("x{i}")).collect();
    let d = load("stepwise_ols.csv");
    let s = stepwise(&d, "y", &cands, Family::Gaussian, Criterion::default()).unwrap();
    let want: Vec<String> =
        r["stepwise_ols"]["final"].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect();
    assert_eq!(s.selected, want);
    let Fit::Ols(f) = &s.fit else { panic!("gaussian") };
    close(&f.coefficients, &floats(&r["stepwise_ols"]["fit"]["params"]), 1e-6);
    close(&f.p_values, &floats(&r["stepwise_ols"]["fit"]["pvalues"]), 1e-4);

    let d = load("stepwise_logit.csv");
    let s = stepwise(&d, "y", &cands, Family::Binomial(Weights::Unit), Criterion::default()).unwrap();
    let want: Vec<String> =
        r["stepwise_logit"]["final"].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect();
    assert_eq!(s.selected, want);
    let Fit::Logistic(f) = &s.fit else { panic!("binomial") };
    close(&f.coefficients, &floats(&r["stepwise_logit"]["fit"]["params"]), 1e-6);
    let wf = fit_logistic(&d, "y", &names(&["x2", "x4"]), Weights::Minority(2.5)).unwrap();
    close(&wf.coefficients, &floats(&r["weighted_logit_x2_x4"]["params"]), 1e-6);
    close(&wf.std_errors, &floats(&r["weighted_logit_x2_x4"]["bse"]), 1e-6);
}

#[test]
fn tiny_p_values_keep_their_digits() {
    // statsmodels: 8.150948807634796e-27 (intercept) and 1.2981031281427609e-70 (x1).
    let d = load("stepwise_ols.csv");
    let f = fit_ols(&d, "y", &names(&["x1"])).unwrap();
    let want = floats(&reference()["strong_ols_x1"]["pvalues"]);
    close(&f.p_values, &want, 1e-4);
}

#[test]
fn cross_validation_is_seeded_and_sane() {
    let d = load("stepwise_ols.csv");
    let preds = names(&["x1", "x3", "x6"]);
    let a = cv_ols(&d, "y", &preds, 5, 9).unwrap();
    let b = cv_ols(&d, "y", &preds, 5, 9).unwrap();
    assert_eq!(a, b);
    let full = fit_ols(&d, "y", &preds).unwrap();
    assert!(a.r2 < full.r2 && a.r2 > full.r2 - 0.05, "cv {} full {}", a.r2, full.r2);
    let folds = kfold(240, 5, 9).unwrap();
    let mut all: Vec<usize> = folds.concat();
    all.sort();
    assert_eq!(all, (0..240).collect::<Vec<_>>());
    assert!(folds.iter().all(|f| f.len() == 48));
    let dl = load("stepwise_logit.csv");
    let (pts, best) = weight_sensitivity(&dl, "y", &names(&["x2", "x4", "x8"]), &[0.25, 0.5, 1.0, 2.0], 5, 3).unwrap();
    // Recall rises with the minority weight; the balance point is among the points.
    assert!(pts.last().unwrap().recall >= pts[0].recall);
    assert!(pts.contains(&best));
}

/// Fold counts: 2 <= k <= n is accepted (k = n: leave-one-out), anything else refused
/// with both numbers named; fold sizes differ by at most one (n = 7, k = 3: 3, 2, 2).
#[test]
fn fold_counts_are_checked_and_folds_balanced() {
    for (n, k) in [(10, 0), (10, 1), (10, 11), (0, 2)] {
        let e = kfold(n, k, 1).unwrap_err().to_string();
        assert!(e.contains(&format!("k = {k}")) && e.contains(&format!("n = {n}")), "{e}");
    }
    for (n, k) in [(2, 2), (10, 10), (10, 2)] {
        let f = kfold(n, k, 1).unwrap();
        assert_eq!(f.len(), k);
        assert_eq!(f.concat().len(), n);
    }
    assert!(kfold(10, 10, 1).unwrap().iter().all(|f| f.len() == 1), "leave-one-out");
    let sizes: Vec<usize> = kfold(7, 3, 4).unwrap().iter().map(Vec::len).collect();
    assert_eq!(sizes, vec![3, 2, 2]);
}

/// `cv_ols` by hand: simple regression on 12 points in 3 folds (the folds `kfold`
/// gives), each fold's fit by the closed form b1 = Sxy / Sxx, b0 = ybar - b1 xbar
/// (not QR) and its residual variance SSE / (n_train - 2); the pooled out-of-fold R^2,
/// RMSE and the mean training residual variance follow.
#[test]
fn cross_validated_ols_by_hand() {
    let x: Vec<f64> = (1..=12).map(|i| i as f64).collect();
    let y: Vec<f64> = vec![1.3, 1.9, 3.4, 3.8, 5.6, 5.7, 7.4, 7.7, 9.9, 9.6, 11.8, 11.5]
        .into_iter()
        .map(|v: f64| v * 0.5 + 1.0)
        .collect();
    let d = Dataset::new(vec!["x".into(), "y".into()], vec![x.clone(), y.clone()]).unwrap();
    let cv = cv_ols(&d, "y", &names(&["x"]), 3, 5).unwrap();
    let folds = kfold(12, 3, 5).unwrap();
    let (mut pred, mut s2) = (vec![0.0; 12], 0.0);
    for test in &folds {
        let train: Vec<usize> = (0..12).filter(|i| !test.contains(i)).collect();
        let m = train.len() as f64;
        let (xb, yb) = (train.iter().map(|&i| x[i]).sum::<f64>() / m, train.iter().map(|&i| y[i]).sum::<f64>() / m);
        let sxy: f64 = train.iter().map(|&i| (x[i] - xb) * (y[i] - yb)).sum();
        let sxx: f64 = train.iter().map(|&i| (x[i] - xb).powi(2)).sum();
        let (b1, b0) = (sxy / sxx, yb - sxy / sxx * xb);
        s2 += train.iter().map(|&i| (y[i] - b0 - b1 * x[i]).powi(2)).sum::<f64>() / (m - 2.0);
        for &i in test {
            pred[i] = b0 + b1 * x[i];
        }
    }
    let ybar = y.iter().sum::<f64>() / 12.0;
    let sse: f64 = y.iter().zip(&pred).map(|(a, b)| (a - b).powi(2)).sum();
    let sst: f64 = y.iter().map(|a| (a - ybar).powi(2)).sum();
    assert_eq!(cv.folds, 3);
    for (a, b) in cv.predictions.iter().zip(&pred) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
    assert!((cv.r2 - (1.0 - sse / sst)).abs() < 1e-12);
    assert!((cv.rmse - (sse / 12.0).sqrt()).abs() < 1e-12);
    assert!((cv.residual_variance_mean - s2 / 3.0).abs() < 1e-12, "{} vs {}", cv.residual_variance_mean, s2 / 3.0);
    assert!(cv.r2 > 0.9 && cv.r2 < 1.0 && cv.residual_variance_mean > 0.0);
}

/// `cv_logistic`'s bookkeeping: the positives are exactly the test rows of fold 0, so
/// that fold's training set holds no positive (its fit fails and is counted), the other
/// four fit; accuracy is the mean of the four folds' accuracies, recall the mean over
/// folds with a positive test row (none left: 0); every fold failing is an error.
#[test]
fn cross_validated_logistic_counts_failed_folds() {
    let n = 20;
    let folds = kfold(n, 5, 3).unwrap();
    let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let y: Vec<f64> = (0..n).map(|i| if folds[0].contains(&i) { 1.0 } else { 0.0 }).collect();
    let d = Dataset::new(vec!["x".into(), "y".into()], vec![x.clone(), y.clone()]).unwrap();
    let cv = cv_logistic(&d, "y", &names(&["x"]), Weights::Unit, 5, 3).unwrap();
    assert_eq!(cv.failed_folds, 1, "{cv:?}");
    assert_eq!(cv.accuracy_folds.len(), 4);
    let mean = cv.accuracy_folds.iter().sum::<f64>() / 4.0;
    assert!((cv.accuracy - mean).abs() < 1e-15 && cv.recall == 0.0, "{cv:?}");
    // Each accuracy is a share of a fold's 4 test rows.
    assert!(cv.accuracy_folds.iter().all(|a| (a * 4.0 - (a * 4.0).round()).abs() < 1e-12));
    // Completely separated data: every fold fails.
    let ys: Vec<f64> = (0..n).map(|i| if i >= 10 { 1.0 } else { 0.0 }).collect();
    let ds = Dataset::new(vec!["x".into(), "y".into()], vec![x, ys]).unwrap();
    let e = cv_logistic(&ds, "y", &names(&["x"]), Weights::Unit, 5, 3).unwrap_err().to_string();
    assert!(e.contains("every fold"), "{e}");
}

/// `cv_logistic`'s means and `weight_sensitivity`'s points by hand on the stepwise logit
/// data: accuracy the mean of the folds', recall the mean over the folds holding a
/// positive test row; each weight point is the CV at weight factor x n0 / n1, and the
/// balance point the one with the least |accuracy - recall|; one class only, or no
/// factors, is refused; too few rows for the parameters name both counts.
#[test]
fn classifier_cv_and_weight_sensitivity_by_hand() {
    let d = load("stepwise_logit.csv");
    let preds = names(&["x2", "x4", "x8"]);
    let y = d.column("y").unwrap().to_vec();
    let cv = cv_logistic(&d, "y", &preds, Weights::Minority(2.0), 5, 3).unwrap();
    assert_eq!(cv.failed_folds, 0);
    let folds = kfold(y.len(), 5, 3).unwrap();
    let with_pos: Vec<usize> = (0..5).filter(|&f| folds[f].iter().any(|&i| y[i] == 1.0)).collect();
    assert!(with_pos.len() >= 3, "the data set has positives in most folds");
    let acc = cv.accuracy_folds.iter().sum::<f64>() / 5.0;
    let rec = with_pos.iter().map(|&f| cv.recall_folds[f]).sum::<f64>() / with_pos.len() as f64;
    assert!((cv.accuracy - acc).abs() < 1e-15 && (cv.recall - rec).abs() < 1e-15, "{cv:?}");
    assert!(cv.recall > 0.0 && cv.recall <= 1.0);
    let n1 = y.iter().filter(|v| **v == 1.0).count() as f64;
    let ratio = (y.len() as f64 - n1) / n1;
    let factors = [0.25, 0.5, 1.0, 2.0];
    let (pts, best) = weight_sensitivity(&d, "y", &preds, &factors, 5, 3).unwrap();
    for (p, f) in pts.iter().zip(factors) {
        let c = cv_logistic(&d, "y", &preds, Weights::Minority(f * ratio), 5, 3).unwrap();
        assert_eq!((p.factor, p.weight, p.accuracy, p.recall), (f, f * ratio, c.accuracy, c.recall));
    }
    let gap = |p: &WeightPoint| (p.accuracy - p.recall).abs();
    assert!(pts.iter().all(|p| gap(&best) <= gap(p)) && pts.contains(&best));
    let ones = Dataset::new(vec!["x".into(), "y".into()], vec![vec![1.0, 2.0, 3.0], vec![1.0; 3]]).unwrap();
    assert!(
        weight_sensitivity(&ones, "y", &names(&["x"]), &factors, 2, 1)
            .unwrap_err()
            .to_string()
            .contains("both classes")
    );
    assert!(weight_sensitivity(&d, "y", &preds, &[], 5, 3).unwrap_err().to_string().contains("none given"));
    let tiny = Dataset::new(vec!["x".into(), "y".into()], vec![vec![1.0], vec![1.0]]).unwrap();
    let e = fit_logistic(&tiny, "y", &names(&["x"]), Weights::Unit).unwrap_err();
    assert!(matches!(e, LearnError::TooFewRows { rows: 1, params: 2 }), "{e:?}");
    let e = fit_firth(&tiny, "y", &names(&["x"]), Weights::Unit).unwrap_err();
    assert!(matches!(e, LearnError::TooFewRows { rows: 1, params: 2 }), "Firth: {e:?}");
    let two = Dataset::new(vec!["x".into(), "y".into()], vec![vec![1.0, 2.0], vec![0.0, 1.0]]).unwrap();
    assert!(!matches!(fit_logistic(&two, "y", &names(&["x"]), Weights::Unit), Err(LearnError::TooFewRows { .. })));
    assert!(!matches!(fit_firth(&two, "y", &names(&["x"]), Weights::Unit), Err(LearnError::TooFewRows { .. })));
}

/// The rank check is relative to each column's own norm: a predictor of norm 5e7 that
/// equals 1e6 times another up to 1e-7 (|R_jj| about 1e-15 of its norm) is refused by
/// name, however large its absolute |R_jj|; the same column rescaled stays accepted
/// when it is genuinely independent.
#[test]
fn rank_check_is_relative_to_the_column_norm() {
    let x1: Vec<f64> = (1..=20).map(|i| i as f64).collect();
    let x2: Vec<f64> = x1.iter().enumerate().map(|(i, v)| 1e6 * v + 1e-7 * (i % 3) as f64).collect();
    let x3: Vec<f64> = x1.iter().map(|v| 1e6 * (v * 0.7).sin()).collect();
    let y: Vec<f64> = x1.iter().map(|v| 0.3 * v + (v * 1.3).cos()).collect();
    let d = Dataset::new(vec!["x1".into(), "x2".into(), "x3".into(), "y".into()], vec![x1, x2, x3, y]).unwrap();
    match fit_ols(&d, "y", &names(&["x1", "x2"])) {
        Err(LearnError::RankDeficient { predictor }) => assert_eq!(predictor, "x2"),
        other => panic!("{other:?}"),
    }
    assert!(fit_ols(&d, "y", &names(&["x1", "x3"])).is_ok());
}

#[test]
fn bad_input_is_named() {
    let e = Dataset::new(vec!["a".into(), "b".into()], vec![vec![1.0, f64::NAN], vec![1.0, 2.0]]).unwrap_err();
    assert!(e.to_string().contains("row 1") && e.to_string().contains("\"a\""));
    let d = Dataset::new(vec!["a".into(), "y".into()], vec![vec![1.0, 2.0], vec![1.0, 2.0]]).unwrap();
    assert!(matches!(fit_ols(&d, "y", &names(&["a"])), Err(LearnError::TooFewRows { .. })));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    #[test]
    fn coefficients_invariant_to_row_order_and_scale(seed in 0u64..1000, scale in 0.01f64..100.0) {
        let d = load("stepwise_ols.csv");
        let preds = names(&["x1", "x3", "x6"]);
        let base = fit_ols(&d, "y", &preds).unwrap();
        // Row permutation.
        let n = d.rows();
        let idx: Vec<usize> = (0..n).map(|i| (i * 7 + seed as usize) % n).collect();
        let mut seen = idx.clone();
        seen.sort();
        seen.dedup();
        prop_assume!(seen.len() == n);
        let p = fit_ols(&d.subset(&idx), "y", &preds).unwrap();
        for (a, b) in base.coefficients.iter().zip(&p.coefficients) {
            prop_assert!((a - b).abs() <= 1e-9 * (1.0 + b.abs()));
        }
        // Scaling x1 by c scales its coefficient by 1/c.
        let mut cols: Vec<Vec<f64>> = d.names().iter().map(|nm| d.column(nm).unwrap().to_vec()).collect();
        let j = d.names().iter().position(|nm| nm == "x1").unwrap();
        cols[j].iter_mut().for_each(|v| *v *= scale);
        let ds = Dataset::new(d.names().to_vec(), cols).unwrap();
        let s = fit_ols(&ds, "y", &preds).unwrap();
        prop_assert!((s.coefficients[1] * scale - base.coefficients[1]).abs() <= 1e-9 * base.coefficients[1].abs());
        prop_assert!((s.p_values[1] - base.p_values[1]).abs() <= 1e-6 * base.p_values[1].max(1e-300));
    }

    #[test]
    fn noise_predictor_raises_adjusted_r2_iff_abs_t_exceeds_1(seed in 0u64..10_000) {
        let d = load("stepwise_ols.csv");
        let preds = names(&["x1", "x3", "x6"]);
        let base = fit_ols(&d, "y", &preds).unwrap();
        let mut state = seed.wrapping_mul(2862933555777941757).wrapping_add(3037000493);
        let noise: Vec<f64> = (0..d.rows()).map(|_| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }).collect();
        let mut nm = d.names().to_vec();
        nm.push("noise".into());
        let mut cols: Vec<Vec<f64>> = d.names().iter().map(|c| d.column(c).unwrap().to_vec()).collect();
        cols.push(noise);
        let dn = Dataset::new(nm, cols).unwrap();
        let mut p2 = preds.clone();
        p2.push("noise".into());
        let f = fit_ols(&dn, "y", &p2).unwrap();
        // Adding one predictor raises adjusted R^2 exactly when its |t| exceeds 1: with p
        // parameters before and p + 1 after, SSE_1 = SSE_2 (1 + t^2 / (n - p - 1)), so
        // 1 - adjR2_2 = (1 - adjR2_1) (n - p) / (n - p - 1) / (1 + t^2 / (n - p - 1)),
        // which is below 1 - adjR2_1 iff t^2 > 1. An identity: it holds for every seed.
        let t = f.t_values.last().unwrap().abs();
        if (t - 1.0).abs() > 1e-9 {
            prop_assert_eq!(f.adj_r2 > base.adj_r2, t > 1.0, "t = {}", t);
        }
        let k = p2.len() as f64;
        let n = d.rows() as f64;
        let want = 1.0 - (1.0 - base.adj_r2) * (n - k) / (n - k - 1.0) / (1.0 + t * t / (n - k - 1.0));
        prop_assert!((f.adj_r2 - want).abs() < 1e-9, "adjusted R^2 {} vs {} from t", f.adj_r2, want);
    }
}
