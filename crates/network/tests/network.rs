//! rockfrag-network: the solvers against exhaustive search, the per-bridge fragility
//! against its definitions, the samples of a known bridge, determinism and bad input.

use rand::{RngExt, SeedableRng};
use rockfrag_network::optimise::solve::{self, Metrics};
use rockfrag_network::optimise::{Evaluation, Objective, Option_};
use rockfrag_network::surrogate;
use rockfrag_sampling::{Given, GivenColumn, PopulationConfig, Shape, sample_given};

/// A random instance: `n` bridges with 1-2 retrofit options each, `e` fields with a
/// common (correlated) factor, integer costs.
fn instance(n: usize, e: usize, seed: u64) -> Evaluation {
    let mut r = rand::rngs::StdRng::seed_from_u64(seed);
    let common: Vec<f64> = (0..e).map(|_| r.random::<f64>()).collect();
    let mut options = Vec::new();
    let (mut eal, mut ds3, mut reduction) = (Vec::new(), Vec::new(), Vec::new());
    let mut base = vec![0.0; e];
    for i in 0..n {
        let k = 1 + (i % 2);
        let mut opts = vec![Option_::as_built("a")];
        let mut er = vec![vec![]];
        let p0: Vec<f64> =
            (0..e).map(|j| (0.3 * common[j] + 0.7 * r.random::<f64>()).powf(1.0 + (i % 3) as f64)).collect();
        for (j, b) in base.iter_mut().enumerate() {
            *b += p0[j];
        }
        let mut e_row = vec![p0.iter().sum::<f64>() / e as f64 * 1000.0];
        let mut d_row = vec![p0.iter().sum::<f64>() / e as f64];
        for o in 1..=k {
            let keep = 0.2 + 0.3 * o as f64 * r.random::<f64>();
            let red: Vec<f32> = p0.iter().map(|p| (p * (1.0 - keep)) as f32).collect();
            let p3: f64 = p0.iter().zip(&red).map(|(p, d)| p - *d as f64).sum::<f64>() / e as f64;
            d_row.push(p3);
            e_row.push(p3 * 1000.0);
            er.push(red);
            opts.push(Option_ {
                alpha_rad: Some(0.2 + 0.05 * o as f64),
                taxonomy: format!("b{i}_{o}"),
                cost: (1 + r.random_range(0..9) + 3 * o) as f64,
                cost_optimal: o == 1,
            });
        }
        options.push(opts);
        eal.push(e_row);
        ds3.push(d_row);
        reduction.push(er);
    }
    Evaluation {
        eal,
        ds3,
        reduction,
        base,
        weight: vec![1.0 / e as f64; e],
        hazard_score: vec![0.0; n],
        fields: e,
        options,
    }
}

#[test]
fn knapsack_is_the_exhaustive_optimum_of_the_additive_objectives() {
    for seed in 0..6 {
        let ev = instance(12, 200, seed);
        let budgets = [5.0, 12.0, 25.0, 40.0];
        for (per, obj) in [(&ev.eal, Objective::Eal), (&ev.ds3, Objective::Ds3Mean)] {
            let dp = solve::knapsack(&ev, per, &budgets);
            for (b, c) in budgets.iter().zip(&dp) {
                let m = solve::metrics(&ev, c);
                assert!(m.spent <= *b + 1e-9, "seed {seed}: spent {} over budget {b}", m.spent);
                let (_, best) = solve::exhaustive(&ev, obj, *b);
                let v = solve::value(&m, obj);
                assert!(
                    (v - best).abs() <= 1e-9 * best.abs().max(1.0),
                    "seed {seed} budget {b}: DP {v} vs exhaustive {best}"
                );
            }
        }
    }
}

/// The lazy greedy's gap to the exhaustive optimum of the 90 % quantile on 12-16
/// bridges (the measure): printed, and bounded.
#[test]
fn lazy_greedy_gap_on_small_instances() {
    let mut gaps = Vec::new();
    for (seed, n) in [(1u64, 12usize), (2, 13), (3, 14), (4, 12), (5, 13), (6, 14)] {
        let ev = instance(n, 300, seed);
        let order = solve::lazy_greedy_order(&ev);
        let base = solve::metrics(&ev, &vec![0; n]).ds3_q90;
        for b in [8.0, 20.0, 40.0] {
            let g = solve::metrics(&ev, &solve::fill(&ev, &order, b)).ds3_q90;
            let (_, best) = solve::exhaustive(&ev, Objective::Ds3Q90, b);
            assert!(g >= best - 1e-9, "greedy below the exhaustive optimum?");
            // The gap as a share of the optimum's reduction.
            let gap = if base - best > 1e-12 { (g - best) / (base - best) } else { 0.0 };
            gaps.push(gap);
        }
    }
    gaps.sort_by(f64::total_cmp);
    let med = gaps[gaps.len() / 2];
    let max = gaps[gaps.len() - 1];
    eprintln!(
        "lazy greedy gap (share of the optimal reduction of the 90 % quantile): median {med:.4}, largest {max:.4}"
    );
    assert!(med <= 0.05 && max <= 0.25, "median gap {med}, largest {max}");
}

#[test]
fn weighted_quantile_by_hand() {
    let x = [3.0, 1.0, 2.0, 4.0];
    let w = [0.1, 0.4, 0.4, 0.1];
    // Cumulative in order 1, 2, 3, 4: 0.4, 0.8, 0.9, 1.0.
    assert_eq!(solve::weighted_quantile(&x, &w, 0.5), 2.0);
    assert_eq!(solve::weighted_quantile(&x, &w, 0.9), 3.0);
    assert_eq!(solve::weighted_quantile(&x, &w, 0.95), 4.0);
    assert_eq!(solve::weighted_quantile(&x, &w, 0.3), 1.0);
}

#[test]
fn fill_respects_budget_and_order() {
    let ev = instance(6, 50, 9);
    let ranked: Vec<(usize, usize)> = (0..6).map(|i| (i, 1)).collect();
    let c = solve::fill(&ev, &ranked, 10.0);
    let m: Metrics = solve::metrics(&ev, &c);
    assert!(m.spent <= 10.0);
    // Every bridge left out would not have fitted in what was left when its turn came.
    let mut left = 10.0;
    for &(i, o) in &ranked {
        let cost = ev.options[i][o].cost;
        if c[i] == o {
            left -= cost;
        } else {
            assert!(cost > left, "bridge {i} fitted ({cost} <= {left}) but was skipped");
        }
    }
}

#[test]
fn a_lognormal_curve_is_fitted_back_exactly() {
    use statrs::distribution::{ContinuousCDF, Normal};
    let levels = surrogate::curve_levels();
    let n = Normal::standard();
    for (m, b) in [(0.4, 0.5), (1.2, 0.3), (0.08, 0.8)] {
        let p: Vec<f64> = levels.iter().map(|x| n.cdf((x / m).ln() / b)).collect();
        let (mf, bf, err) = surrogate::fit_lognormal(&levels, &p);
        assert!((mf / m - 1.0).abs() < 1e-6 && (bf / b - 1.0).abs() < 1e-6 && err < 1e-7, "{m} {b}: {mf} {bf} {err}");
    }
}

#[test]
fn samples_keep_what_is_known_and_draw_the_rest() {
    let pop = PopulationConfig::study_default();
    let given = Given {
        spans: Some(3),
        deck_length_m: Some(90.0),
        deck_width_m: Some(12.0),
        h_m: None,
        column: Some(GivenColumn { shape: Shape::Circular, width_m: 1.52, depth_m: 1.52 }),
    };
    let s = sample_given(&pop, &given, 20, 7).unwrap();
    assert_eq!(s.len(), 20);
    for x in &s {
        assert_eq!(x.sample.spans, 3);
        assert_eq!(x.sample.deck_width_m, 12.0);
        assert_eq!(x.sample.col_width_m, 1.52);
        // L = L1 (1 + 2 L2/L1).
        let l = x.sample.l1_m * (1.0 + 2.0 * x.sample.l2_over_l1.unwrap());
        assert!((l - 90.0).abs() < 1e-9, "{l}");
    }
    // Latin hypercube over M: each of the 20 strata of H holds one sample (distinct values).
    let mut h: Vec<f64> = s.iter().map(|x| x.sample.h_m).collect();
    h.sort_by(f64::total_cmp);
    assert!(h.windows(2).all(|w| w[1] > w[0]));
    assert_eq!(s, sample_given(&pop, &given, 20, 7).unwrap(), "seeded");
    assert_ne!(s, sample_given(&pop, &given, 20, 8).unwrap());
    assert!(sample_given(&pop, &given, 0, 7).unwrap_err().to_string().contains("M = 0"));
    let bad = Given { spans: Some(5), ..given };
    assert!(sample_given(&pop, &bad, 4, 7).unwrap_err().to_string().contains("spans"));
    let bad = Given { deck_width_m: Some(-3.0), ..given };
    assert!(sample_given(&pop, &bad, 4, 7).unwrap_err().to_string().contains("-3"));
}

/// The stated ratio of the calibrated column's w_n to the cracked column's
/// (`HYSTERETIC_OVER_CRACKED`, the study's 320 bridges) recomputed on 8 population
/// bridges: their median within 4 % of it.
#[test]
fn hysteretic_over_cracked_ratio_on_population_bridges() {
    let pop = PopulationConfig::study_default();
    let given = Given::default();
    let s = sample_given(&pop, &given, 8, 11).unwrap();
    let mut r: Vec<f64> = s
        .iter()
        .map(|x| {
            let sec = rockfrag_sampling::column_section(&x.sample, &pop.assumptions);
            let c =
                rockfrag_assess::bridge::calibrated_column(&sec, x.he_m, x.mass_kg, x.sample.zeta, Default::default())
                    .unwrap();
            c.omega_n_rad_s / (x.k_cracked_n_m / x.mass_kg).sqrt()
        })
        .collect();
    r.sort_by(f64::total_cmp);
    let med = 0.5 * (r[3] + r[4]);
    eprintln!("w_n calibrated / cracked on 8 bridges: {r:?}");
    assert!((med / surrogate::HYSTERETIC_OVER_CRACKED - 1.0).abs() < 0.04, "median {med}");
}

/// The cracked rigidity of the shortened march equals the full moment-curvature's.
#[test]
fn cracked_rigidity_equals_the_full_analysis() {
    let pop = PopulationConfig::study_default();
    for x in sample_given(&pop, &Given::default(), 10, 3).unwrap() {
        let sec = rockfrag_sampling::column_section(&x.sample, &pop.assumptions);
        let mc = sec.moment_curvature(x.mass_kg * 9.80665).unwrap();
        let ei = sec.cracked_rigidity_nm2(x.mass_kg * 9.80665).unwrap();
        let full = mc.nominal_moment_nm / mc.yield_curvature_1_m;
        assert!((ei / full - 1.0).abs() < 1e-6, "{ei} vs {full}");
    }
}

#[test]
fn rocking_states_follow_their_definitions() {
    let pop = PopulationConfig::study_default();
    let s = &sample_given(&pop, &Given::default(), 1, 5).unwrap()[0];
    let case = surrogate::sample_case(s, 9.0, &pop.assumptions);
    let models = rockfrag_fragility::ModelSet::study();
    let caps = rockfrag_fragility::Capacities::default();
    let levels = [0.2, 0.8, 1.6];
    let alphas = [0.2, 0.3];
    let c = surrogate::sample_curves(&models, &caps, &case, &alphas, &levels).unwrap();
    for (k, &a) in alphas.iter().enumerate() {
        let pts = rockfrag_fragility::fragility_curves(
            &models,
            &caps,
            &surrogate::at_alpha(&case, a),
            &levels,
            rockfrag_fragility::Method::ClosedForm,
        )
        .unwrap();
        for (l, p) in pts.iter().enumerate() {
            assert_eq!(c[k + 1][l][0], p.p_column.max(p.p_impact));
            for (x, y) in c[0][l].iter().zip(&p.asbuilt) {
                assert!((x - y).abs() <= 1e-12 * y, "as built does not depend on alpha");
            }
            // DS4 = column DS4 or overturning: at least P_O, at most P_C (DS1 capacity).
            assert!(c[k + 1][l][3] >= p.p_overturn - 1e-15 && c[k + 1][l][3] <= p.p_column + 1e-15);
            assert!(c[k + 1][l].windows(2).all(|w| w[1] <= w[0] + 1e-15), "states nested");
        }
    }
    // H_e is held as alpha resizes the footing.
    let (a, b) = (surrogate::at_alpha(&case, 0.1), surrogate::at_alpha(&case, 0.35));
    assert!((a.he_m() - b.he_m()).abs() < 1e-12 && (a.he_m() - s.he_m).abs() < 1e-12);
}
