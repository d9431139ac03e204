//! The study's rocking bridges with the hysteretic column (issue 44): the uplift
//! tangencies that once chattered without end, on the bridges and records where they
//! were found.
use rockfrag_dynamics::{GroundMotion, ImpactRule, RockingOptions, simulate_rocking};
use rockfrag_study::StudyConfig;

/// Bridge 0 of a 150-bridge FEMA P695 study at alpha = pi/8 under NF07b (Cape Mendocino,
/// Petrolia) at PGV 2 m/s: an uplift located at a tangency of Eq. (3) whose flight
/// lasted no time, then a re-lift at the same instant, 10 000 times (the HyperQueue
/// test's study, issue 44). It rocks under every rule.
#[test]
fn a_flight_of_no_duration_does_not_repeat() {
    let mut cfg = StudyConfig::default_study();
    cfg.n_bridges = 150;
    cfg.scale_groups = vec![
        rockfrag_sampling::ScaleGroup { count: 100, low: 0.8, high: 1.2 },
        rockfrag_sampling::ScaleGroup { count: 200, low: 1.25, high: 2.5 },
    ];
    cfg.motions = rockfrag_study::motion_set::MotionSource::FemaP695;
    let inp = rockfrag_study::run::prepare(&cfg).unwrap();
    let ri = inp.records.iter().position(|r| r.name.contains("NF07b_RSN828")).unwrap();
    let scaled = inp.records[ri].scaled(2.0 / inp.base_ims[ri].pgv_m_s).unwrap();
    let motion = GroundMotion::new(scaled.dt_s(), scaled.accel_m_s2().to_vec()).unwrap();
    let copy = inp.bridges[0].with_alpha(std::f64::consts::PI / 8.0, &inp.assumptions).unwrap();
    let bridge = rockfrag_study::run::rocking_bridge(&cfg, &inp, &copy).unwrap();
    assert!(bridge.column_law.is_some_and(|c| c.cracking.is_some()));
    for rule in ImpactRule::ALL {
        let opts = RockingOptions { impact_rule: rule, tail_s: cfg.rocking_tail_s, ..RockingOptions::default() };
        let r = simulate_rocking(&bridge, &motion, &opts).unwrap_or_else(|e| panic!("{}: {e}", rule.as_str()));
        assert!(r.uplift_time_s.is_some(), "{}", rule.as_str());
        assert!(r.drift_ratio > 0.003 && r.drift_ratio.is_finite(), "{}: {}", rule.as_str(), r.drift_ratio);
    }
}
