//! Selection and scaling to a target: the KS test at the 5 % level for N = 456, every
//! constraint in every output of 80 random draws, clear errors when a constraint binds, and a
//! spectrum target met within a stated error per period.
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rockfrag_motions::select::{ImTarget, SelectOptions, SpectrumTarget, select_to_im, select_to_spectrum};
use statrs::distribution::{ContinuousCDF, Normal};

/// A pool of `n` IM values, lognormal with median `m` and dispersion `b` (not the
/// target's: selection has to reshape it).
fn pool(n: usize, m: f64, b: f64, seed: u64) -> Vec<f64> {
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let z: f64 = StandardNormal.sample(&mut rng);
            m * (b * z).exp()
        })
        .collect()
}

/// Independent KS distance against the lognormal CDF, by brute force over the empirical
/// CDF's jumps.
fn ks_lognormal(v: &[f64], median: f64, beta: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len() as f64;
    let nd = Normal::standard();
    let mut d = 0.0f64;
    for (i, x) in s.iter().enumerate() {
        let f = nd.cdf((x / median).ln() / beta);
        d = d.max(((i + 1) as f64 / n - f).abs()).max((f - i as f64 / n).abs());
    }
    d
}

#[test]
fn pgv_target_passes_ks_at_five_percent_for_456() {
    // The paper-like target: median 0.23 m/s, dispersion 0.96, from a pool of 5000 with
    // a different median and spread, scale factors in the paper's [0.8, 1.2], distinct.
    let ims = pool(5000, 0.35, 1.2, 4);
    let target = ImTarget::Lognormal { median: 0.23, dispersion: 0.96 };
    let opts = SelectOptions { n: 456, scale_min: 0.8, scale_max: 1.2, max_uses: 1, seed: 9 };
    let s = select_to_im(&ims, 1.0, &target, &opts).unwrap();
    let vals: Vec<f64> = s.picks.iter().map(|p| p.im_scaled).collect();
    let d = ks_lognormal(&vals, 0.23, 0.96);
    assert!((d - s.ks_distance).abs() < 1e-12, "{d} vs {}", s.ks_distance);
    // The exact critical value of the one-sample KS test at 5 %, n = 456: 0.06322.
    assert!(d < ks_critical(456), "KS {d}");
    assert!(s.ks_p_value > 0.05);
    let mut used: Vec<usize> = s.picks.iter().map(|p| p.candidate).collect();
    used.sort();
    used.dedup();
    assert_eq!(used.len(), 456, "distinct records");
    assert!(s.picks.iter().all(|p| (0.8..=1.2).contains(&p.scale_factor)));
}

#[test]
fn unscaled_selection_from_a_dense_pool() {
    // Scale fixed at 1 (the paper-like preset's first step): nearest records only.
    let ims = pool(3000, 0.3, 1.1, 12);
    let target = ImTarget::Lognormal { median: 0.23, dispersion: 0.96 };
    let opts = SelectOptions { n: 456, scale_min: 1.0, scale_max: 1.0, max_uses: 1, seed: 2 };
    let s = select_to_im(&ims, 1.0, &target, &opts).unwrap();
    assert!(s.picks.iter().all(|p| p.scale_factor == 1.0 && p.im_scaled == ims[p.candidate]));
    assert!(s.ks_p_value > 0.05, "p {}", s.ks_p_value);
}

#[test]
fn binding_constraints_are_named() {
    let ims = pool(300, 0.15, 0.1, 1);
    let far = ImTarget::Lognormal { median: 1.0, dispersion: 0.5 };
    let e =
        select_to_im(&ims, 1.0, &far, &SelectOptions { n: 100, scale_min: 0.8, scale_max: 1.2, max_uses: 1, seed: 1 })
            .unwrap_err()
            .to_string();
    assert!(e.contains("scale bounds [0.8, 1.2] bind") && e.contains("KS distance"), "{e}");
    // Enough reach but too few uses: 20 records near the target, 100 motions of 2 uses each.
    let near = pool(20, 1.0, 0.3, 2);
    let mut ims2 = pool(200, 0.05, 0.1, 3);
    ims2.extend(near);
    let e =
        select_to_im(&ims2, 1.0, &far, &SelectOptions { n: 100, scale_min: 0.5, scale_max: 2.0, max_uses: 2, seed: 1 })
            .unwrap_err()
            .to_string();
    assert!(e.contains("max uses 2 binds"), "{e}");
    let e = select_to_im(&ims[..10], 1.0, &far, &SelectOptions { n: 20, max_uses: 1, ..SelectOptions::default() })
        .unwrap_err()
        .to_string();
    assert!(e.contains("at most 10 motions"), "{e}");
    assert!(select_to_im(&[], 1.0, &far, &SelectOptions::default()).unwrap_err().to_string().contains("empty"));
    assert!(select_to_im(&ims, 1.0, &far, &SelectOptions { n: 0, ..SelectOptions::default() }).is_err());
    let nan = vec![0.1, f64::NAN];
    assert!(select_to_im(&nan, 1.0, &far, &SelectOptions::default()).unwrap_err().to_string().contains("candidate 1"));
}

/// Exact 5 % critical values of the one-sample KS statistic, n = 1..500 (scipy 1.17.1
/// `kstwo.ppf(0.95, n)`, tools/reference/ks_reference.py).
fn ks_critical(n: usize) -> f64 {
    let v: serde_json::Value = serde_json::from_str(include_str!("../data/ks_critical.json")).unwrap();
    v["critical_d"][n - 1].as_f64().unwrap()
}

/// Every output satisfies every constraint, its KS distance recomputed from the picks
/// passes the exact test at 5 %, an error is a selection error that names the binding
/// constraint, and most draws (of targets the pool can reach) succeed: a selection that
/// always failed would fail here.
#[test]
fn constraints_hold_in_every_output() {
    use rand::RngExt;
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(2026);
    let (draws, mut ok) = (80, 0);
    for _ in 0..draws {
        let n_pool = rng.random_range(100..400usize);
        let k = rng.random_range(1..4usize);
        let n = rng.random_range(1..(n_pool * k / 3).min(200));
        let smin = rng.random_range(0.3..1.0);
        let smax = smin + rng.random_range(0.5..3.0);
        let (med, beta) = (rng.random_range(0.1..1.0), rng.random_range(0.3..1.2));
        let seed = rng.random_range(0..1000u64);
        let expo = [0.0, 1.0, 2.0][rng.random_range(0..3usize)];
        let ims = pool(n_pool, 0.3, 1.0, seed);
        let opts = SelectOptions { n, scale_min: smin, scale_max: smax, max_uses: k, seed };
        match select_to_im(&ims, expo, &ImTarget::Lognormal { median: med, dispersion: beta }, &opts) {
            Ok(s) => {
                ok += 1;
                assert_eq!(s.picks.len(), n);
                let mut uses = vec![0usize; n_pool];
                for p in &s.picks {
                    uses[p.candidate] += 1;
                    assert!(p.scale_factor >= smin * (1.0 - 1e-12) && p.scale_factor <= smax * (1.0 + 1e-12));
                    let want = ims[p.candidate] * p.scale_factor.powf(expo);
                    assert!((p.im_scaled - want).abs() <= 1e-9 * want);
                }
                assert!(uses.iter().all(|u| *u <= k));
                let vals: Vec<f64> = s.picks.iter().map(|p| p.im_scaled).collect();
                let d = ks_lognormal(&vals, med, beta);
                // Stephens' p-value is within 0.5 % of the exact one at the 5 % level
                // (motions' unit test), hence the 1 % margin on the exact critical value.
                assert!(d <= 1.01 * ks_critical(n), "n {n}: KS {d} against {}", ks_critical(n));
            }
            Err(e) => {
                let e = e.to_string();
                assert!(e.starts_with("selection:") && (e.contains("bind") || e.contains("at most")), "{e}");
            }
        }
    }
    assert!(ok * 4 >= draws * 3, "only {ok} of {draws} selections succeeded");
}

#[test]
fn spectrum_target_met_within_stated_error() {
    // Candidate spectra: ln Sa at 6 periods, a common shape plus record-to-record
    // scatter; the target: the same shape 0.4 higher with sd 0.5 at every period.
    let periods = vec![0.1, 0.2, 0.5, 1.0, 2.0, 3.0];
    let shape = [-0.9, -0.6, -0.9, -1.6, -2.4, -2.9];
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(5);
    let cands: Vec<Vec<f64>> = (0..2000)
        .map(|_| {
            let common: f64 = StandardNormal.sample(&mut rng);
            shape
                .iter()
                .map(|m| {
                    let e: f64 = StandardNormal.sample(&mut rng);
                    m + 0.6 * common + 0.35 * e
                })
                .collect()
        })
        .collect();
    let target = SpectrumTarget {
        periods_s: periods,
        mean_ln_sa_g: shape.iter().map(|m| m + 0.4).collect(),
        sd_ln_sa: vec![0.5; 6],
        conditioning_period_s: None,
    };
    let opts = SelectOptions { n: 40, scale_min: 0.5, scale_max: 4.0, max_uses: 1, seed: 3 };
    let s = select_to_spectrum(&cands, &target, &opts).unwrap();
    // The selected set's ln Sa (each pick's candidate spectrum plus ln of its factor),
    // recomputed here: its mean within 0.05 and its sample standard deviation within
    // 0.05 of the target at every period (the accuracy stated in the selection's docs).
    for (k, (tm, ts)) in target.mean_ln_sa_g.iter().zip(&target.sd_ln_sa).enumerate() {
        let v: Vec<f64> = s.picks.iter().map(|p| cands[p.candidate][k] + p.scale_factor.ln()).collect();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt();
        let (em, es) = (mean - tm, sd - ts);
        assert!(em.abs() < 0.05 && es.abs() < 0.05, "period {k}: mean error {em:.3}, sd error {es:.3}");
        // The errors the selection reports are these (population or sample sd).
        assert!((s.mean_error[k] - em).abs() < 1e-9, "{} vs {em}", s.mean_error[k]);
        assert!((s.sd_error[k] - es).abs() < 0.01, "{} vs {es}", s.sd_error[k]);
    }
    let mut used: Vec<usize> = s.picks.iter().map(|p| p.candidate).collect();
    used.sort();
    used.dedup();
    assert_eq!(used.len(), 40);
    assert!(s.picks.iter().all(|p| (0.5..=4.0).contains(&p.scale_factor)));
}
