//! The bridge population against the study's Fig. 6, and its determinism.
use rockfrag_sampling::*;
use std::f64::consts::PI;

fn csv_of(pop: &Population) -> String {
    let mut s = Bridge::CSV_COLUMNS.join(",");
    s.push('\n');
    for b in &pop.bridges {
        s.push_str(&b.csv_values().join(","));
        s.push('\n');
    }
    s
}

#[test]
fn population_reproduces_fig_6_ranges() {
    let pop = sample_population(&PopulationConfig::study_default()).unwrap();
    assert_eq!(pop.bridges.len(), 320);
    let share = |f: &dyn Fn(&Bridge) -> bool| pop.bridges.iter().filter(|b| f(b)).count() as f64 / 320.0;
    // Fig. 6: T_n mostly 0.3-1.2 s, alpha from pi/30 to pi/8, f_r mostly 1.0-1.3 rad/s.
    assert!(share(&|b| (0.3..=1.2).contains(&b.props.tn_s)) >= 0.8);
    assert!(share(&|b| (PI / 30.0..=PI / 8.0).contains(&b.props.alpha_rad)) >= 0.9);
    assert!(share(&|b| (1.0..=1.3).contains(&b.props.fr_rad_s)) >= 0.9);
    // Two- and three-span bridges in the configured share, all three shapes present.
    let three = share(&|b| b.sample.spans == 3);
    assert!((0.45..=0.55).contains(&three), "{three}");
    for shape in [Shape::Circular, Shape::Oblong, Shape::Rectangular] {
        assert!(pop.bridges.iter().any(|b| b.sample.shape == shape));
    }
    // Iman-Conover restructuring lowers the spurious correlation.
    assert!(pop.max_rank_correlation_after < 0.5 * pop.max_rank_correlation_before);
    // Every property finite and physical.
    for b in &pop.bridges {
        assert!(b.props.mass_kg > 5e4 && b.props.uy_m > 0.0 && b.props.post_yield_ratio >= 0.0);
        assert!(b.csv_values().iter().all(|v| !v.contains("NaN") && !v.contains("inf")));
    }
}

#[test]
fn same_seed_same_bytes_on_1_and_2_threads() {
    let mut cfg = PopulationConfig::study_default();
    cfg.n = 64;
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| csv_of(&sample_population(&cfg).unwrap()))
    };
    let one = run(1);
    assert_eq!(one, run(2));
    let mut other_cfg = cfg.clone();
    other_cfg.seed += 1;
    assert_ne!(one, csv_of(&sample_population(&other_cfg).unwrap()));
}
