//! The rocking bridge and the as-built column against closed forms and OpenSees.
use approx::assert_relative_eq;
use proptest::prelude::*;
use rockfrag_dynamics::*;
use std::f64::consts::PI;

const G: f64 = STANDARD_GRAVITY_M_S2;

/// The workspace root and the `cases` of a reference file in crates/dynamics/tests/data.
fn reference_cases(file: &str) -> (std::path::PathBuf, Vec<serde_json::Value>) {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("crates/dynamics/tests/data").join(file)).unwrap();
    let refs: serde_json::Value = serde_json::from_str(&text).unwrap();
    (root, refs["cases"].as_array().unwrap().clone())
}

fn quiet(seconds: f64) -> GroundMotion {
    GroundMotion::new(0.01, vec![0.0; (seconds / 0.01) as usize + 1]).unwrap()
}

/// Free rocking under Housner's rule (the closed forms below are for a single-corner
/// landing; `contact` lands the massless footing flat).
fn free_rocking_opts() -> RockingOptions {
    RockingOptions { tail_s: 0.0, record_history: true, impact_rule: ImpactRule::Rigid, ..RockingOptions::default() }
}

/// The rigid impact rule of the scipy oracle (tools/reference/rocking_scipy.py).
fn oracle_opts() -> RockingOptions {
    RockingOptions { impact_rule: ImpactRule::Rigid, ..RockingOptions::default() }
}

/// Time of the first impact (first history point whose pivot flips).
fn first_impact(r: &RockingResponse) -> (f64, f64, f64) {
    let w = r.history.windows(2).find(|w| w[1].pivot == -w[0].pivot && w[0].pivot != 0).expect("an impact");
    (w[1].t_s, w[0].theta_dot_rad_s, w[1].theta_dot_rad_s)
}

#[test]
fn housner_linearised_free_rocking() {
    // Nearly rigid (w_n = 3000 rad/s), slender alpha = 0.02: theta(t) = alpha - (alpha -
    // theta0) cosh(f_r t) (Housner 1963, point-mass pendulum, p = f_r), so the first impact
    // is at t = acosh(alpha / (alpha - theta0)) / f_r.
    let alpha = 0.02;
    let bridge = RockingBridge::from_alpha_r(3000.0, 0.0, alpha, 5.0).unwrap();
    let theta0 = 0.5 * alpha;
    let r = simulate_rocking_from(
        &bridge,
        &quiet(3.0),
        &free_rocking_opts(),
        &InitialState { theta_rad: theta0, ..Default::default() },
    )
    .unwrap();
    let (t_imp, _, _) = first_impact(&r);
    let expected = (alpha / (alpha - theta0)).acosh() / bridge.fr_rad_s();
    assert_relative_eq!(t_imp, expected, max_relative = 1e-3);
}

/// Exact time from rest at theta0 to theta = 0 of the rigid point-mass pendulum:
/// integral of d theta / sqrt(2 f_r^2 (cos(alpha - theta) - cos(alpha - theta0))), by
/// Simpson's rule after theta0 - theta = x^2 removes the end singularity.
fn exact_quarter_period(alpha: f64, theta0: f64, fr: f64) -> f64 {
    let n = 20_000;
    let xm = theta0.sqrt();
    let f = |x: f64| {
        if x == 0.0 {
            2.0 / (2.0 * fr * fr * (alpha - theta0).sin()).sqrt()
        } else {
            2.0 * x / (2.0 * fr * fr * ((alpha - theta0 + x * x).cos() - (alpha - theta0).cos()).abs()).sqrt()
        }
    };
    let h = xm / n as f64;
    let mut s = f(0.0) + f(xm);
    for i in 1..n {
        s += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    // x runs from 0 (theta = theta0) to sqrt(theta0) (theta = 0).
    s * h / 3.0
}

#[test]
fn exact_quarter_period_and_restitution_alpha_pi_9() {
    let alpha = PI / 9.0;
    // Damped column (5 %), so the vibration started by the initial state dies out at once.
    let bridge = RockingBridge::from_alpha_r(2000.0, 0.05, alpha, 6.0).unwrap();
    let theta0 = 0.6 * alpha;
    for rule in [ImpactRule::Rigid, ImpactRule::Udot] {
        let opts = RockingOptions { impact_rule: rule, omega_h: 0.05, ..free_rocking_opts() };
        let r = simulate_rocking_from(
            &bridge,
            &quiet(4.0),
            &opts,
            &InitialState { theta_rad: theta0, ..Default::default() },
        )
        .unwrap();
        let (t_imp, pre, post) = first_impact(&r);
        assert_relative_eq!(t_imp, exact_quarter_period(alpha, theta0, bridge.fr_rad_s()), max_relative = 2e-3);
        // Pre-impact speed from energy: f_r sqrt(2 (cos(alpha - theta0) - cos(alpha))).
        let pre_exact = bridge.fr_rad_s() * (2.0 * ((alpha - theta0).cos() - alpha.cos())).sqrt();
        assert_relative_eq!(pre.abs(), pre_exact, max_relative = 2e-3);
        assert_relative_eq!(post / pre, (2.0 * alpha).cos(), max_relative = 2e-3);
    }
    // The impact map itself, exactly rigid.
    let (ud, thd) = impact_velocities(&bridge, ImpactRule::Rigid, 0.0, 0.0, -1.0, 1.0);
    assert_eq!(ud, 0.0);
    assert_relative_eq!(thd, -(2.0 * alpha).cos(), max_relative = 1e-14);
    let (_, thd) = impact_velocities(&bridge, ImpactRule::Udot, 0.0, 0.0, -1.0, 1.0);
    assert_relative_eq!(thd, -(2.0 * alpha).cos(), max_relative = 1e-14);
}

fn ramp(rate_m_s3: f64, seconds: f64) -> GroundMotion {
    let dt = 0.005;
    // Negative ground acceleration pushes the mass toward +x.
    GroundMotion::new(dt, (0..=(seconds / dt) as usize).map(|i| -rate_m_s3 * i as f64 * dt).collect()).unwrap()
}

#[test]
fn uplift_under_slow_ramp_at_the_quasi_static_threshold() {
    // By hand: at rest under a constant ground acceleration a the column drifts
    // u = a / w^2 (its spring carries the deck's inertia force); the footing uplifts
    // when the overturning moment about the corner, m a H_e, reaches the restoring one,
    // m g (b - u). So a H_e = g (b - a / w^2), i.e. a = g b w^2 / (H_e w^2 + g), with
    // b = R sin(alpha), H_e = R cos(alpha); the rigid limit (w -> infinity) is Housner's
    // g tan(alpha).
    for (w, tol) in [(12.0, 2e-3), (400.0, 2e-3)] {
        let (alpha, r) = (0.15f64, 8.0);
        let bridge = RockingBridge::from_alpha_r(w, 0.05, alpha, r).unwrap();
        let (b, he) = (r * alpha.sin(), r * alpha.cos());
        let threshold = G * b * w * w / (he * w * w + G);
        assert_relative_eq!(threshold, bridge.quasi_static_uplift_m_s2(), max_relative = 1e-12);
        let rate = threshold / 25.0;
        let r = simulate_rocking(&bridge, &ramp(rate, 40.0), &RockingOptions { tail_s: 0.0, ..Default::default() })
            .unwrap();
        let t_up = r.uplift_time_s.expect("uplifts");
        assert_relative_eq!(t_up * rate, threshold, max_relative = tol);
        if w > 100.0 {
            assert_relative_eq!(threshold, G * 0.15f64.tan(), max_relative = 0.01);
        }
    }
}

#[test]
fn full_contact_equals_exact_sdof() {
    // A wide footing never uplifts: the drift is the linear SDOF response (Nigam-Jennings,
    // rockfrag_motions::sdof_history, an independent code path), peak between samples.
    let dt = 0.01;
    let a: Vec<f64> =
        (0..2000).map(|i| 2.0 * (i as f64 * dt * 6.0).sin() * (-(i as f64 * dt - 5.0).powi(2) / 4.0).exp()).collect();
    let bridge = RockingBridge::from_he_b(9.0, 0.05, 8.0, 6.0).unwrap();
    let m = GroundMotion::new(dt, a.clone()).unwrap();
    let r = simulate_rocking(&bridge, &m, &RockingOptions { tail_s: 10.0, ..Default::default() }).unwrap();
    assert_eq!(r.class, ResponseClass::FullContact);
    let mut padded = a;
    padded.extend(std::iter::repeat_n(0.0, 1000));
    let (u, _) = rockfrag_motions::sdof_history(&padded, dt, 9.0, 0.05);
    let sampled = u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(r.u_max_m >= sampled * (1.0 - 1e-12));
    assert_relative_eq!(r.u_max_m, sampled, max_relative = 2e-3);
    assert_eq!(r.impacts, 0);
}

#[test]
fn undamped_rocking_conserves_energy_between_impacts() {
    let bridge = RockingBridge::from_alpha_r(15.0, 0.0, 0.2, 6.0).unwrap();
    let opts = RockingOptions { omega_h: 0.005, ..free_rocking_opts() };
    let r = simulate_rocking_from(&bridge, &quiet(2.0), &opts, &InitialState { theta_rad: 0.1, ..Default::default() })
        .unwrap();
    let first_pivot = r.history[0].pivot;
    let segment: Vec<&HistoryPoint> = r.history.iter().take_while(|p| p.pivot == first_pivot).collect();
    assert!(segment.len() > 20, "rocking phase of {} points", segment.len());
    let e0 = mechanical_energy(&bridge, segment[0]);
    let scale = G * bridge.r_m();
    for p in &segment {
        assert!((mechanical_energy(&bridge, p) - e0).abs() <= 1e-8 * scale, "t = {}", p.t_s);
    }
}

#[test]
fn pulses_give_the_three_classes_of_fig_3() {
    // Fig. 3 testbed: R = 6 m, alpha = pi/9, f_r = 1.28 rad/s, w_n = 12.8 rad/s, 5 %.
    let bridge = RockingBridge::from_alpha_r(12.8, 0.05, PI / 9.0, 6.0).unwrap();
    assert_relative_eq!(bridge.fr_rad_s(), 1.28, max_relative = 0.01);
    let run = |ap_g: f64, wp: f64| {
        simulate_rocking(
            &bridge,
            &GroundMotion::pulse(PulseShape::Cosine, ap_g * G, wp).unwrap(),
            &RockingOptions::default(),
        )
        .unwrap()
    };
    assert_eq!(run(0.1, 4.0).class, ResponseClass::FullContact);
    let rock = run(0.6, 8.0);
    assert_eq!(rock.class, ResponseClass::Rocking);
    assert!(rock.theta_ratio > 0.0 && rock.theta_ratio < 1.0 && rock.impacts >= 1);
    let over = run(1.0, 1.0);
    assert_eq!(over.class, ResponseClass::Overturned);
    assert!(over.overturn_time_s.is_some());
}

#[test]
fn bad_parameters_are_errors() {
    assert!(RockingBridge::from_he_b(0.0, 0.05, 8.0, 1.0).is_err());
    assert!(RockingBridge::from_he_b(10.0, -0.1, 8.0, 1.0).is_err());
    assert!(RockingBridge::from_he_b(10.0, 0.05, -8.0, 1.0).is_err());
    assert!(RockingBridge::from_alpha_r(10.0, 0.05, 1.6, 6.0).is_err());
    assert!(GroundMotion::new(0.0, vec![0.0, 1.0]).is_err());
    assert!(GroundMotion::new(0.01, vec![0.0, f64::NAN]).is_err());
    let opts = RockingOptions { omega_h: 0.0, ..RockingOptions::default() };
    let b = RockingBridge::from_he_b(10.0, 0.05, 8.0, 1.0).unwrap();
    assert!(simulate_rocking(&b, &quiet(1.0), &opts).is_err());
}

#[test]
fn linear_elastic_column_equals_exact_sdof() {
    let dt = 0.005;
    let a: Vec<f64> =
        (0..4000).map(|i| 3.0 * (i as f64 * dt * 5.0).sin() * (-(i as f64 * dt - 6.0).powi(2) / 6.0).exp()).collect();
    let m = GroundMotion::new(dt, a.clone()).unwrap();
    let col = FixedBaseColumn::new(9.0, 0.05, 8.0, 10.0, 0.1, Hysteresis::Bilinear).unwrap();
    let r = simulate_fixed_base(&col, &m, 0.0).unwrap();
    let (u, _) = rockfrag_motions::sdof_history(&a, dt, 9.0, 0.05);
    let exact = u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert_relative_eq!(r.u_max_m, exact, max_relative = 2e-3);
    assert!(r.residual_m.abs() < 1e-6);
}

#[test]
fn bilinear_column_matches_opensees() {
    // Reference: tools/reference/opensees_sdof.py with openseespy 3.7.1.2 (Steel01,
    // Newmark average acceleration at dt/20).
    let (root, cases) = reference_cases("opensees_steel01.json");
    assert!(cases.len() >= 4);
    for c in cases {
        let rec = rockfrag_motions::read_record(
            &root.join("crates/motions/tests/data/at2-samples").join(c["record"].as_str().unwrap()),
        )
        .unwrap()
        .scaled(c["scale"].as_f64().unwrap())
        .unwrap();
        let m = GroundMotion::new(rec.dt_s(), rec.accel_m_s2().to_vec()).unwrap();
        let col = FixedBaseColumn::new(
            c["omega_n_rad_s"].as_f64().unwrap(),
            c["zeta"].as_f64().unwrap(),
            8.0,
            c["uy_m"].as_f64().unwrap(),
            c["post_yield_ratio"].as_f64().unwrap(),
            Hysteresis::Bilinear,
        )
        .unwrap();
        let r = simulate_fixed_base(&col, &m, 0.0).unwrap();
        assert_relative_eq!(r.u_max_m, c["u_max_m"].as_f64().unwrap(), max_relative = 0.01);
    }
}

#[test]
fn batch_is_thread_count_independent() {
    let bridge = RockingBridge::from_alpha_r(10.0, 0.045, PI / 15.0, 8.1).unwrap();
    let motions: Vec<GroundMotion> =
        (1..=8).map(|k| GroundMotion::pulse(PulseShape::Sine, 0.1 * k as f64 * G, 3.0 + k as f64).unwrap()).collect();
    let run = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| run_batch(&motions, |m| simulate_rocking(&bridge, m, &RockingOptions::default()).unwrap()))
    };
    assert_eq!(run(1), run(2));
}

proptest! {
    #[test]
    fn rigid_impacts_never_gain_energy(
        he in 2.0f64..15.0, b in 0.2f64..3.0, u in -0.1f64..0.1, ud in -2.0f64..2.0, thd in -1.0f64..1.0, s in prop::sample::select(vec![1.0, -1.0])
    ) {
        let bridge = RockingBridge::from_he_b(10.0, 0.05, he, b).unwrap();
        let before = kinetic_energy(&bridge, u, ud, thd, s);
        let (udp, thp) = impact_velocities(&bridge, ImpactRule::Rigid, u, ud, thd, s);
        let after = kinetic_energy(&bridge, u, udp, thp, -s);
        prop_assert!(after <= before * (1.0 + 1e-12) + 1e-15);
    }
}

/// Pulse cases of a reference file against `simulate_rocking` with `opts`: the same
/// class (and the same number of impacts when `impacts`), peaks within `tol`.
fn check_pulse_reference(file: &str, rule: &str, opts: &RockingOptions, tol: f64, impacts: bool) {
    let (_, cases) = reference_cases(file);
    assert!(cases.len() >= 6);
    for c in cases {
        let f = |k: &str| c[k].as_f64().unwrap();
        let bridge = RockingBridge::from_alpha_r(f("omega_n_rad_s"), f("zeta"), f("alpha_rad"), f("r_m")).unwrap();
        let shape = if c["pulse"] == "cosine" { PulseShape::Cosine } else { PulseShape::Sine };
        let m = GroundMotion::pulse(shape, f("ap_m_s2"), f("wp_rad_s")).unwrap();
        let r = simulate_rocking(&bridge, &m, opts).unwrap();
        check_against(&r, &c, rule, tol, impacts);
    }
}

/// Record cases of a reference file (AT2 samples, its tail) against `simulate_rocking`.
fn check_record_reference(file: &str, rule: &str, opts: &RockingOptions, tol: f64, impacts: bool) {
    let (root, cases) = reference_cases(file);
    assert!(cases.len() >= 3);
    for c in cases {
        let f = |k: &str| c[k].as_f64().unwrap();
        let rec = rockfrag_motions::read_record(
            &root.join("crates/motions/tests/data/at2-samples").join(c["record"].as_str().unwrap()),
        )
        .unwrap()
        .scaled(f("scale"))
        .unwrap();
        let m = GroundMotion::new(rec.dt_s(), rec.accel_m_s2().to_vec()).unwrap();
        let bridge = RockingBridge::from_alpha_r(f("omega_n_rad_s"), f("zeta"), f("alpha_rad"), f("r_m")).unwrap();
        let r = simulate_rocking(&bridge, &m, &RockingOptions { tail_s: f("tail_s"), ..*opts }).unwrap();
        check_against(&r, &c, rule, tol, impacts);
    }
}

fn check_against(r: &RockingResponse, c: &serde_json::Value, rule: &str, tol: f64, impacts: bool) {
    // Files written before the rule was recorded are the rigid rule's.
    assert_eq!(c.get("rule").and_then(|x| x.as_str()).unwrap_or(rule), rule);
    assert_eq!(r.class.as_str(), c["class"].as_str().unwrap(), "{c}");
    if impacts {
        assert_eq!(r.impacts as u64, c["impacts"].as_u64().unwrap(), "{c}");
    }
    assert_relative_eq!(r.u_max_m, c["u_max_m"].as_f64().unwrap(), max_relative = tol);
    assert_relative_eq!(r.theta_max_rad, c["theta_max_rad"].as_f64().unwrap(), max_relative = tol);
}

#[test]
fn pulses_match_an_independent_high_accuracy_solver() {
    // Reference: tools/reference/rocking_scipy.py, scipy 1.17.1 solve_ivp (DOP853,
    // rtol 1e-11) with its own events, analytic pulses, rigid impact rule: nine pulses,
    // six of which rock without overturning (an overturned case's theta_max is about
    // alpha whatever the solver does). Same classes and impact counts; peaks measured
    // within 1.2e-4 at the default RK4 step, pinned at 3e-4.
    check_pulse_reference("scipy_rocking.json", "rigid", &oracle_opts(), 3e-4, true);
}

#[test]
fn udot_rule_matches_an_independent_high_accuracy_solver() {
    // Reference: rocking_scipy.py udot (u'+ = u'-, the deck's angular momentum about the
    // new corner conserved), the nine pulses. Same class everywhere. The rule can gain
    // energy at an impact and its chattering sequences are chaotic (module docs): the
    // oracle ends a sequence at a velocity threshold, rockfrag at its accumulation
    // point, so impact counts differ, and where the peak comes after a chattering
    // sequence (the 0.3 g, 4 rad/s and 0.2 g, 5 rad/s cosines) so do the peaks (by 6 %
    // and 32 %). Everywhere else the peaks agree within 1e-3 (measured 7e-4).
    let (_, cases) = reference_cases("scipy_rocking_udot.json");
    assert_eq!(cases.len(), 9);
    let opts = RockingOptions { impact_rule: ImpactRule::Udot, ..RockingOptions::default() };
    let mut close = 0;
    for c in &cases {
        assert_eq!(c["rule"].as_str().unwrap_or("udot"), "udot");
        let f = |k: &str| c[k].as_f64().unwrap();
        let bridge = RockingBridge::from_alpha_r(f("omega_n_rad_s"), f("zeta"), f("alpha_rad"), f("r_m")).unwrap();
        let shape = if c["pulse"] == "cosine" { PulseShape::Cosine } else { PulseShape::Sine };
        let r = simulate_rocking(&bridge, &GroundMotion::pulse(shape, f("ap_m_s2"), f("wp_rad_s")).unwrap(), &opts)
            .unwrap();
        assert_eq!(r.class.as_str(), c["class"].as_str().unwrap(), "{c}");
        let du = (r.u_max_m / f("u_max_m") - 1.0).abs();
        let dth = (r.theta_max_rad / f("theta_max_rad") - 1.0).abs();
        if du < 1e-3 && dth < 1e-3 {
            close += 1;
        }
    }
    assert!(close >= 7, "only {close} of 9 udot pulses within 1e-3 of the oracle");
}

#[test]
fn contact_rule_matches_an_independent_high_accuracy_solver() {
    // Reference: tools/reference/rocking_scipy.py contact (scipy 1.17.1 solve_ivp DOP853,
    // its own events; the massless footing's flat landing written from the crate docs):
    // nine analytic pulses (rtol 1e-11) and three real records (rtol 1e-10, max_step
    // dt/2, 10 s tail). Same class and number of impacts; peaks measured within 3e-5 on
    // the records (the flat landing leaves no chattering sequence), pinned at 2e-4; on
    // the pulses within 1.6e-3 (the 0.2 g, 5 rad/s cosine, 16 landings, at any RK4 step;
    // the others within 9e-5), pinned at 2e-3.
    let opts = RockingOptions::default();
    assert_eq!(opts.impact_rule, ImpactRule::Contact);
    check_pulse_reference("scipy_rocking_contact.json", "contact", &opts, 2e-3, true);
    check_record_reference("scipy_rocking_records_contact.json", "contact", &opts, 2e-4, true);
}

#[test]
fn record_cases_converge_in_the_rk4_step() {
    // Self-convergence on real records under the contact and rigid rules: the default
    // w_c h = 0.3 against 0.00625 (48 times finer). Classes and impact counts identical;
    // peaks measured within 6.6e-5 (BENCHMARKS.md: 8e-5 on its cases), pinned at 2e-4.
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../crates/motions/tests/data/at2-samples");
    for (file, scale, alpha) in [
        ("NIS090.AT2", 1.0, PI / 15.0),
        ("IELC180.AT2", 1.5, PI / 20.0),
        ("RSN95_MANAGUA_A-ESO090.AT2", 1.2, PI / 12.0),
    ] {
        let rec = rockfrag_motions::read_record(&root.join(file)).unwrap().scaled(scale).unwrap();
        let m = GroundMotion::new(rec.dt_s(), rec.accel_m_s2().to_vec()).unwrap();
        let bridge = RockingBridge::from_alpha_r(10.0, 0.045, alpha, 8.1).unwrap();
        for rule in [ImpactRule::Contact, ImpactRule::Rigid] {
            let o = RockingOptions { impact_rule: rule, ..Default::default() };
            let coarse = simulate_rocking(&bridge, &m, &o).unwrap();
            let fine = simulate_rocking(&bridge, &m, &RockingOptions { omega_h: 0.00625, ..o }).unwrap();
            assert_eq!(coarse.class, fine.class, "{file}");
            assert!(coarse.impacts > 0, "{file}: the case must rock to test the rocking phase");
            assert_eq!(coarse.impacts, fine.impacts, "{file} {}", rule.as_str());
            assert_relative_eq!(coarse.u_max_m, fine.u_max_m, max_relative = 2e-4);
            assert_relative_eq!(coarse.theta_max_rad, fine.theta_max_rad, max_relative = 2e-4);
        }
    }
}

#[test]
fn records_match_an_independent_high_accuracy_solver() {
    // Reference: tools/reference/rocking_scipy.py (scipy 1.17.1 DOP853, rtol
    // 1e-10, max_step dt/2, the record linearly interpolated), rigid impact rule, 10 s tail.
    // Same classes and impact counts; peaks measured within 4.9e-4 at the default RK4
    // step (IELC180's u_max; 1.3e-7 at a 16 times finer step), pinned at 1e-3.
    check_record_reference("scipy_rocking_records.json", "rigid", &oracle_opts(), 1e-3, true);
}
