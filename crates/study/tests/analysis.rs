//! The analyses of a small real study (40 bridges, 80 cases on the FEMA P695 records,
//! all three impact rules) checked against what they must equal: class counts counted
//! from the CSV text, the design sweep recomputed on the stated alpha grid, the
//! 50-year probabilities from their closed form, the damage-state ordering, the
//! Monte Carlo check within its sampling error, and the summary against the results.
use rockfrag_fragility::{Capacities, Method, ModelSet, SampleCase, alpha_sweep};
use rockfrag_sampling::ScaleGroup;
use rockfrag_study::analysis::{self, Analysis};
use rockfrag_study::motion_set::MotionSource;
use rockfrag_study::run::{self, RunOptions, Shard};
use rockfrag_study::table::Table;
use rockfrag_study::{NoProgress, StudyConfig};
use std::sync::OnceLock;

fn small() -> StudyConfig {
    let mut c = StudyConfig::default_study();
    c.n_bridges = 40;
    c.direct = None;
    c.scale_groups = vec![ScaleGroup { count: 60, low: 0.8, high: 1.5 }, ScaleGroup { count: 20, low: 1.5, high: 3.0 }];
    c.motions = MotionSource::FemaP695;
    c.bootstrap = 40;
    c.mc_samples = 20_000;
    c.pgv_levels = 12;
    c.rocking_tail_s = 8.0;
    c
}

/// The study run once for every test: (configuration, cases.csv text, analysis).
fn study() -> &'static (StudyConfig, String, Analysis) {
    static S: OnceLock<(StudyConfig, String, Analysis)> = OnceLock::new();
    S.get_or_init(|| {
        let cfg = small();
        let dir = std::env::temp_dir().join(format!("rockfrag-study-analysis-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let inp = run::prepare(&cfg).unwrap();
        let csv = dir.join("cases.csv");
        let failures = run::run_cases(&cfg, &inp, &csv, Shard::ALL, RunOptions::default(), &NoProgress).unwrap();
        let text = std::fs::read_to_string(&csv).unwrap();
        let (a, _) = analysis::analyse(&cfg, &inp, Table::read_for_analysis(&csv).unwrap(), None, failures).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        (cfg, text, a)
    })
}

/// With the training cases where the decision is made, the paper's forms (the point
/// fits and every bootstrap replicate) are those of the cloud alone, to the bit, and the
/// class counts are the cloud's; the stepwise models learn from both: the uplift model
/// counts every analysed case of the two tables, and the as-built drift only the first
/// alpha's row of each decision motion.
#[test]
fn the_decision_cases_train_the_studys_own_sets_and_leave_the_papers_forms() {
    let (cfg, _, a) = study();
    let mut c = cfg.clone();
    c.decision_cases = Some(rockfrag_study::config::DecisionCases {
        bridges: 10,
        records: 1,
        stripes: "pgv:0.3:2.0:3".into(),
        alphas: "pi/20:pi/8:3".into(),
        seed: 9,
    });
    let dir = std::env::temp_dir().join(format!("rockfrag-study-decision-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let inp = run::prepare(&c).unwrap();
    let csv = dir.join("cases.csv");
    let failures = run::run_cases(&c, &inp, &csv, Shard::ALL, RunOptions::default(), &NoProgress).unwrap();
    let rows = run::decision::run_decision_cases(&c, &inp, &dir, &NoProgress).unwrap();
    let d = Table::read_for_analysis(&dir.join(run::decision::DECISION_CASES_FILE)).unwrap();
    assert_eq!(d.n, rows);
    let motions = d.f("asbuilt_drift_ratio").unwrap().iter().filter(|x| x.is_finite()).count();
    assert_eq!(rows, 3 * motions, "one row per alpha, the as-built response on the first");
    // Every motion is a record scaled within the caps to a stripe's PGV, a bridge's
    // records at a stripe distinct, and each motion's three rows the sweep's alphas.
    let levels = rockfrag_study::config::Stripes::parse("pgv:0.3:2.0:3").unwrap().levels;
    let alphas = rockfrag_study::config::parse_alphas("pi/20:pi/8:3").unwrap();
    let (pgv, sf, al) = (d.f("pgv_m_s").unwrap(), d.f("scale_factor").unwrap(), d.f("alpha_rad").unwrap());
    let (bridge, record) = (d.f("bridge_id").unwrap(), d.text("record").unwrap());
    let mut seen = std::collections::BTreeSet::new();
    for i in 0..d.n {
        assert!((0.2..=5.0).contains(&sf[i]), "row {i}: scale factor {}", sf[i]);
        assert!(levels.iter().any(|l| (pgv[i] / l - 1.0).abs() < 1e-9), "row {i}: PGV {}", pgv[i]);
        assert!((al[i] - alphas[i % 3]).abs() < 1e-12, "row {i}: alpha {}", al[i]);
        if i % 3 == 0 {
            let level = levels.iter().position(|l| (pgv[i] / l - 1.0).abs() < 1e-9).unwrap();
            assert!(seen.insert((bridge[i] as u64, level, record[i].to_string())), "row {i} repeats a record");
        }
    }
    let (b, _) = analysis::analyse(&c, &inp, Table::read_for_analysis(&csv).unwrap(), Some(d), failures).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(b.learned.paper_form, a.learned.paper_form);
    assert_eq!(b.boot.paper_form, a.boot.paper_form);
    assert_eq!(b.learned.classes, a.learned.classes);
    let n = |l: &rockfrag_study::analysis::learning::Learned, k: &str| {
        l.stepwise_reports.iter().find(|m| m.key == k).map(|m| m.n + m.dropped_rows).unwrap()
    };
    let cloud = a.learned.classes.0 + a.learned.classes.1 + a.learned.classes.2;
    assert_eq!(n(&a.learned, "p_uplift"), cloud);
    assert_eq!(n(&b.learned, "p_uplift"), cloud + rows);
    assert_eq!(n(&b.learned, "drift_asbuilt"), cloud + motions);
    let dc = b.results.decision_cases.as_ref().unwrap();
    assert_eq!((dc.bridges, dc.motions, dc.cases), (10, motions, rows));
    assert_eq!(b.results.summary.decision_cases, Some(dc.classes));
}

/// Class counts of a column, counted from the CSV text with the csv crate.
fn count_from_text(text: &str, column: &str) -> [usize; 3] {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let k = r.headers().unwrap().iter().position(|h| h == column).unwrap();
    let mut n = [0; 3];
    for rec in r.records() {
        match &rec.unwrap()[k] {
            "full_contact" => n[0] += 1,
            "rocking" => n[1] += 1,
            "overturned" => n[2] += 1,
            _ => {}
        }
    }
    n
}

#[test]
fn class_counts_equal_the_cases_table() {
    let (cfg, text, a) = study();
    let r = &a.results;
    assert_eq!(r.setup.n_cases, 80);
    let rules: Vec<String> =
        std::iter::once(cfg.impact_rule).chain(cfg.other_rules()).map(|x| x.as_str().to_string()).collect();
    assert_eq!(r.classes.rules.iter().map(|x| x.rule.clone()).collect::<Vec<_>>(), rules);
    for (k, x) in r.classes.rules.iter().enumerate() {
        let (rule, c) = (&x.rule, &x.classes);
        let col = if k == 0 { "class".to_string() } else { format!("class_{rule}") };
        assert_eq!([c.full_contact, c.rocking, c.overturned], count_from_text(text, &col), "{rule}");
    }
    // The summary carries the same counts.
    let s = &r.summary;
    assert_eq!([s.classes.full_contact, s.classes.rocking, s.classes.overturned], count_from_text(text, "class"));
    assert_eq!(s.impact_rules.0.len(), 3);
    assert_eq!(s.impact_rule, cfg.impact_rule.as_str());
}

#[test]
fn the_design_sweep_is_the_stated_grid() {
    let (cfg, text, a) = study();
    // pi/30 to pi/8 in 45 equal steps, at the Fig. 21 bridge, closed form, each
    // criterion read with the configured tolerance at the levels within the PGV range of
    // the analysed cases (read here from the CSV text).
    let pi = std::f64::consts::PI;
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let h = r.headers().unwrap().clone();
    let (kp, ks) = (h.iter().position(|x| x == "pgv_m_s").unwrap(), h.iter().position(|x| x == "status").unwrap());
    let pgv: Vec<f64> =
        r.records().map(|x| x.unwrap()).filter(|x| &x[ks] == "ok").map(|x| x[kp].parse().unwrap()).collect();
    let range = (pgv.iter().copied().fold(f64::INFINITY, f64::min), pgv.iter().copied().fold(0.0, f64::max));
    let rule = rockfrag_fragility::DecisionRule { tolerance: cfg.decision_tolerance, data_range: Some(range) };
    let alphas: Vec<f64> = (0..46).map(|k| pi / 30.0 + (pi / 8.0 - pi / 30.0) * k as f64 / 45.0).collect();
    let (_, range) = alpha_sweep(
        &ModelSet::paper(),
        &Capacities::default(),
        &SampleCase::default(),
        &alphas,
        &a.pgvs,
        Method::ClosedForm,
        &rule,
    )
    .unwrap();
    let row = a.results.designs.iter().find(|d| d.label == "paper (as printed)").unwrap();
    assert_eq!(row.admissible, range);
    assert_eq!(
        a.results.designs.len(),
        9,
        "five model sets (the held-out selection among them), the paper weighting and its correction, two other rules"
    );
    // The summary lists the same ranges in the same order.
    let labels: Vec<&str> = a.results.summary.admissible_alpha.0.iter().map(|x| x.0.as_str()).collect();
    assert_eq!(labels, a.results.designs.iter().map(|d| d.label.as_str()).collect::<Vec<_>>());
}

#[test]
fn risk_rates_are_ordered_and_their_50_year_probabilities_are_poisson() {
    let (_, _, a) = study();
    let r = &a.results.risk;
    let rate = |k: &str| r.iter().find(|x| x.state == k).unwrap().rate;
    // A higher damage state is never more frequent.
    assert!(rate("asbuilt_ds1") >= rate("asbuilt_ds2"));
    assert!(rate("asbuilt_ds2") >= rate("asbuilt_ds3"));
    assert!(rate("asbuilt_ds3") >= rate("asbuilt_ds4"));
    // Overturning is one way of uplifting.
    assert!(rate("rocking_uplift") >= rate("rocking_overturn"));
    for x in r {
        assert!((x.p_50_years - (1.0 - (-50.0 * x.rate).exp())).abs() < 1e-15, "{}", x.state);
        assert!(x.band.lo <= x.band.hi, "{}", x.state);
    }
}

#[test]
fn the_monte_carlo_check_is_within_its_sampling_error() {
    let (_, _, a) = study();
    let m = &a.results.setup.mc_check;
    assert!(m.max_standard_errors < 5.0, "{m:?}");
    assert!(m.max_difference < 0.02, "{m:?}");
}

#[test]
fn outcome_fits_count_the_cases_they_use() {
    let (_, text, a) = study();
    let analysed = text.lines().skip(1).filter(|l| l.ends_with(",ok")).count();
    let o = &a.results.outcomes;
    assert_eq!(o.states.len(), 7);
    for st in &o.states {
        assert_eq!(st.cases, analysed, "{}", st.name);
        assert!(st.failures <= st.cases);
        assert_eq!(st.psdm.len(), a.pgvs.len());
    }
    // Overturning outcomes are the overturned cases exactly.
    let ov = o.states.iter().find(|s| s.name == "rocking overturning P_O").unwrap();
    assert_eq!(ov.failures, count_from_text(text, "class")[2]);
}
