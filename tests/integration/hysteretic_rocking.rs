//! The rocking bridge with the hysteretic column (issue 44): in full contact it is the
//! as-built SDOF column, with an elastic hysteresis it is the linear model, with a stiff
//! column it is Housner's block, and the uplift condition uses the column's force.
use approx::assert_relative_eq;
use rockfrag_dynamics::*;

const G: f64 = STANDARD_GRAVITY_M_S2;

/// A modulated sine of amplitude `amp` (m/s^2) at 5 rad/s, 20 s at 0.005 s.
fn wave(amp: f64) -> GroundMotion {
    let dt = 0.005;
    let a: Vec<f64> =
        (0..4000).map(|i| amp * (i as f64 * dt * 5.0).sin() * (-(i as f64 * dt - 6.0).powi(2) / 6.0).exp()).collect();
    GroundMotion::new(dt, a).unwrap()
}

/// The calibrated kind of column of the study: modified Clough, strength loss, P-Delta
/// (w_n = 9 rad/s, u_y = 2 cm, so q_y = 1.62 m/s^2).
fn clough_column(he: f64) -> FixedBaseColumn {
    FixedBaseColumn::new(9.0, 0.05, he, 0.02, 0.0, Hysteresis::Degrading)
        .unwrap()
        .with_softening(Softening { u_peak_m: 0.06, u_residual_m: 0.4, residual_ratio: 0.3 })
        .unwrap()
        .with_p_delta(G / he)
        .unwrap()
}

/// Runs to the end of the tail (no early stop in full contact), as the fixed-base run.
fn to_the_end(tail_s: f64) -> RockingOptions {
    RockingOptions { tail_s, settle_periods: 1e6, ..RockingOptions::default() }
}

#[test]
fn full_contact_is_the_asbuilt_sdof_to_solver_tolerance() {
    // A footing too wide to uplift: Eqs. (1)-(4) reduce to Eq. (4) with the column's
    // force, and the contact phase takes the as-built SDOF's Newmark steps, so the peak
    // drift is the fixed-base analysis' to the Newton tolerance (measured: bit for bit),
    // elastic, well into yielding and through collapse.
    let he = 8.0;
    let cracked = clough_column(he).with_cracking(Cracking { omega_0_rad_s: 14.0, u_crack_m: 0.003 }).unwrap();
    for (amp, col) in [1.0, 1.8, 4.5, 0.5, 1.8].into_iter().zip([clough_column(he); 3].into_iter().chain([cracked; 2]))
    {
        let m = wave(amp);
        let asb = simulate_fixed_base(&col, &m, 5.0).unwrap();
        let bridge = RockingBridge::from_he_b(1.0, 0.05, he, 40.0).unwrap().with_column(col).unwrap();
        let r = simulate_rocking(&bridge, &m, &to_the_end(5.0)).unwrap();
        assert_eq!(r.class, ResponseClass::FullContact);
        assert_eq!(r.column_collapsed, asb.collapsed, "amplitude {amp}");
        assert_relative_eq!(r.u_max_m, asb.u_max_m, max_relative = 1e-9);
        if amp > 1.5 {
            assert!(asb.ductility > 2.0, "the check reaches yielding: {asb:?}");
        }
        // The strongest motion brings the column down in both.
        assert_eq!(asb.collapsed, amp > 4.0);
    }
    let col = clough_column(he);
    // The bridge takes the column's w_n and damping.
    let bridge = RockingBridge::from_he_b(1.0, 0.02, he, 1.0).unwrap().with_column(col).unwrap();
    assert_eq!((bridge.omega_n_rad_s, bridge.zeta_n), (9.0, 0.05));
    assert!(RockingBridge::from_he_b(1.0, 0.02, 6.0, 1.0).unwrap().with_column(col).is_err(), "one height");
}

#[test]
fn a_collapsing_column_collapses_in_the_rocking_bridge_too() {
    // With strength loss and P-Delta a long pulse brings the as-built column down; in
    // full contact the rocking bridge's column falls with it, at the same drift.
    let he = 8.0;
    let col = FixedBaseColumn::new(10.0, 0.05, he, 0.01, 0.0, Hysteresis::Degrading)
        .unwrap()
        .with_softening(Softening { u_peak_m: 0.03, u_residual_m: 0.09, residual_ratio: 0.4 })
        .unwrap()
        .with_p_delta(G / he)
        .unwrap();
    let m = GroundMotion::pulse(PulseShape::Sine, 1.5, 2.0).unwrap();
    let asb = simulate_fixed_base(&col, &m, 10.0).unwrap();
    assert!(asb.collapsed);
    let bridge = RockingBridge::from_he_b(1.0, 0.05, he, 40.0).unwrap().with_column(col).unwrap();
    let r = simulate_rocking(&bridge, &m, &to_the_end(10.0)).unwrap();
    assert!(r.column_collapsed && r.drift_ratio >= COLLAPSE_DRIFT, "{r:?}");
    assert_eq!(r.class, ResponseClass::FullContact);
}

#[test]
fn an_elastic_hysteresis_is_the_linear_model() {
    // u_y far beyond any drift: the hysteretic column is w_n^2 u. The rocking phase is the
    // same RK4; full contact differs only by Newmark's period error against the exact
    // step, (w h)^2 / 12 < 4e-4 at h = T_n / 100.
    let (w, he) = (12.8, 6.0 * (std::f64::consts::PI / 9.0).cos());
    let lin = RockingBridge::from_alpha_r(w, 0.05, std::f64::consts::PI / 9.0, 6.0).unwrap();
    let col = FixedBaseColumn::new(w, 0.05, he, 1e3, 0.0, Hysteresis::Degrading).unwrap();
    let hys = lin.with_column(col).unwrap();
    let mut rocked = 0;
    for amp in [2.0, 3.5, 5.0] {
        let m = wave(amp);
        let a = simulate_rocking(&lin, &m, &RockingOptions::default()).unwrap();
        let b = simulate_rocking(&hys, &m, &RockingOptions::default()).unwrap();
        assert_eq!(a.class, b.class, "amplitude {amp}");
        assert_eq!(a.impacts, b.impacts, "amplitude {amp}");
        assert_relative_eq!(a.u_max_m, b.u_max_m, max_relative = 2e-3);
        assert_relative_eq!(a.theta_max_rad, b.theta_max_rad, max_relative = 5e-3, epsilon = 1e-9);
        rocked += usize::from(a.class == ResponseClass::Rocking);
    }
    assert!(rocked >= 1, "the comparison covers the rocking phase");
}

#[test]
fn a_stiff_hysteretic_column_is_housners_block() {
    // w_n = 3000 rad/s and a strength far above the rocking forces: the bridge rocks as
    // the rigid point-mass pendulum, theta(t) = alpha - (alpha - theta0) cosh(f_r t)
    // (Housner 1963, linearised, alpha = 0.02), so the first impact is at
    // acosh(alpha / (alpha - theta0)) / f_r.
    let alpha = 0.02;
    let lin = RockingBridge::from_alpha_r(3000.0, 0.0, alpha, 5.0).unwrap();
    let col = FixedBaseColumn::new(3000.0, 0.0, lin.he_m, 1.0, 0.0, Hysteresis::Degrading).unwrap();
    let bridge = lin.with_column(col).unwrap();
    let theta0 = 0.5 * alpha;
    let quiet = GroundMotion::new(0.01, vec![0.0; 301]).unwrap();
    let opts =
        RockingOptions { tail_s: 0.0, record_history: true, impact_rule: ImpactRule::Rigid, ..Default::default() };
    let r = simulate_rocking_from(&bridge, &quiet, &opts, &InitialState { theta_rad: theta0, ..Default::default() })
        .unwrap();
    let w = r.history.windows(2).find(|w| w[1].pivot == -w[0].pivot && w[0].pivot != 0).expect("an impact");
    let expected = (alpha / (alpha - theta0)).acosh() / bridge.fr_rad_s();
    assert_relative_eq!(w[1].t_s, expected, max_relative = 1e-3);
    // The rigid column model ignores the column law altogether.
    let rigid = RockingOptions { column: ColumnModel::Rigid, ..opts };
    let a = simulate_rocking_from(&bridge, &quiet, &rigid, &InitialState { theta_rad: theta0, ..Default::default() });
    let b = simulate_rocking_from(&lin, &quiet, &rigid, &InitialState { theta_rad: theta0, ..Default::default() });
    assert_eq!(a.unwrap().history, b.unwrap().history);
}

#[test]
fn a_column_weaker_than_the_uplift_moment_yields_instead_of_rocking() {
    // Eq. (3) with the column's own force: the footing lifts when the column's base
    // moment, m q H_e (P-Delta off), exceeds the deck weight's restoring moment m g b. A
    // column whose strength q_y H_e is below g b can never lift its footing, however
    // strong the motion: it yields (capacity design in reverse). A column 25 % stronger
    // than the uplift moment lifts it under the same motion.
    let (he, w) = (8.0, 9.0);
    let uy = 0.02; // q_y = 1.62 m/s^2
    let qy = w * w * uy;
    let col = FixedBaseColumn::new(w, 0.05, he, uy, 0.0, Hysteresis::Degrading).unwrap();
    let m = wave(4.0);
    let weak = RockingBridge::from_he_b(w, 0.05, he, 1.2 * qy * he / G).unwrap().with_column(col).unwrap();
    let r = simulate_rocking(&weak, &m, &RockingOptions::default()).unwrap();
    assert_eq!(r.class, ResponseClass::FullContact);
    assert!(r.u_max_m > 2.0 * uy, "the column yields: {}", r.u_max_m);
    let strong = RockingBridge::from_he_b(w, 0.05, he, 0.8 * qy * he / G).unwrap().with_column(col).unwrap();
    let r = simulate_rocking(&strong, &m, &RockingOptions::default()).unwrap();
    assert_ne!(r.class, ResponseClass::FullContact);
    // The linear column of the same stiffness lifts the weak column's footing.
    let linear = RockingBridge::from_he_b(w, 0.05, he, 1.2 * qy * he / G).unwrap();
    assert_ne!(simulate_rocking(&linear, &m, &RockingOptions::default()).unwrap().class, ResponseClass::FullContact);
}

/// Until the first impact (or the end): (uplift time, largest |theta| in the first
/// flight, largest |u| up to the first impact, u at uplift).
fn to_first_impact(r: &RockingResponse) -> (Option<f64>, f64, f64, f64) {
    let (mut t_up, mut th, mut u, mut u_up) = (None, 0.0f64, 0.0f64, 0.0);
    for w in r.history.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        u = u.max(a.u_m.abs());
        if t_up.is_none() && a.pivot == 0 && b.pivot != 0 {
            t_up = Some(b.t_s);
            u_up = b.u_m;
        }
        if t_up.is_some() {
            th = th.max(b.theta_rad.abs());
            // The first flight ends at a landing (the pivot changes or contact resumes).
            if a.pivot != 0 && b.pivot != a.pivot {
                break;
            }
        }
    }
    (t_up, th, u, u_up)
}

#[test]
fn a_yielding_column_rocks_as_in_opensees() {
    // Reference: tools/reference/opensees_rocking.py with openseespy 3.7.1.2: the Fig. 21
    // geometry and footing block, a Steel01 column (u_y 15 mm, 20 % hardening, P-Delta)
    // that yields before it uplifts, footing corners on compression-only springs, to the
    // first impact (OpenSees' elastic contact is not an impact rule). Uplift uses the
    // yielded column's force: measured, the uplift times agree within 1.4 ms (checked to
    // 5 ms), the drift at uplift within 0.6 % and the peak drift within 0.1 % (checked to
    // 1 %), and the first flight's peak rotation within 1.6 % where it is a flight
    // (above 1e-3 rad, checked to 5 %; the other two records graze, 10 % apart).
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("crates/dynamics/tests/data/opensees_rocking.json")).unwrap();
    let refs: serde_json::Value = serde_json::from_str(&text).unwrap();
    let p = &refs["bridge"];
    let f = |k: &str| p[k].as_f64().unwrap();
    let he = f("he_m");
    let col =
        FixedBaseColumn::new(f("omega_n_rad_s"), f("zeta"), he, f("uy_m"), f("post_yield_ratio"), Hysteresis::Bilinear)
            .unwrap()
            .with_p_delta(G / he)
            .unwrap();
    let bridge = RockingBridge::from_he_b(1.0, 0.01, he, f("b_m"))
        .unwrap()
        .with_footing(Footing::new(f("mass_ratio"), f("inertia_ratio_m2"), f("footing_height_m")).unwrap())
        .unwrap()
        .with_column(col)
        .unwrap();
    let cases = refs["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 3);
    let mut flights = 0;
    for c in cases {
        let name = c["record"].as_str().unwrap();
        let rec = rockfrag_motions::read_record(&root.join("crates/motions/tests/data/at2-samples").join(name))
            .unwrap()
            .scaled(c["scale"].as_f64().unwrap())
            .unwrap();
        let m = GroundMotion::new(rec.dt_s(), rec.accel_m_s2().to_vec()).unwrap();
        let r = simulate_rocking(&bridge, &m, &RockingOptions { record_history: true, ..RockingOptions::default() })
            .unwrap();
        let (t_up, th, u, u_up) = to_first_impact(&r);
        let t_ref = c["uplift_time_s"].as_f64().unwrap();
        let t_up = t_up.unwrap_or_else(|| panic!("{name}: no uplift"));
        assert!((t_up - t_ref).abs() < 0.005, "{name}: uplift at {t_up} s, OpenSees {t_ref} s");
        assert_relative_eq!(u_up, c["u_at_uplift_m"].as_f64().unwrap(), max_relative = 0.01);
        assert!(u_up.abs() > 4.0 * f("uy_m"), "{name}: the column has yielded before it uplifts");
        assert_relative_eq!(u, c["u_max_m"].as_f64().unwrap(), max_relative = 0.01);
        let th_ref = c["theta_max_rad"].as_f64().unwrap();
        if th_ref > 1e-3 {
            flights += 1;
            assert_relative_eq!(th, th_ref, max_relative = 0.05);
        }
    }
    assert!(flights >= 1);
}
