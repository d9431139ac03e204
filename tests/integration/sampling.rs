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

/// ARCHITECTURE.md: modelling the deck segment from H to H_e as column instead of rigid
/// changes the flexibility by a median 0.14 % and at most 1.2 % (the default population,
/// measured here and printed). The column's
/// cantilever flexibility to H_e, H_e^3 / (3 EI), against the rigid-segment closed form
/// of `cantilever_stiffness_n_m` (both by hand here: the latter is
/// [H_e H^2 / 2 - H^3 / 6 + (H_e H - H^2 / 2)(H_e - H)] / EI).
#[test]
fn deck_segment_as_column_changes_the_flexibility_by_a_fraction_of_a_percent() {
    let pop = sample_population(&PopulationConfig::study_default()).unwrap();
    let mut d: Vec<f64> = pop
        .bridges
        .iter()
        .map(|b| {
            let (h, he) = (b.sample.h_m, b.props.he_m);
            let rigid = he * h * h / 2.0 - h.powi(3) / 6.0 + (he * h - h * h / 2.0) * (he - h);
            let column = he.powi(3) / 3.0;
            column / rigid - 1.0
        })
        .collect();
    d.sort_by(f64::total_cmp);
    let (med, max) = (d[d.len() / 2], d[d.len() - 1]);
    eprintln!("flexibility difference: median {:.3} %, largest {:.3} %", 100.0 * med, 100.0 * max);
    assert!(d[0] >= 0.0, "a column segment is never stiffer than a rigid one");
    assert!(max < 1.5e-2 && med < 2e-3, "median {med}, largest {max}");
}
