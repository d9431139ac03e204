//! The `contact` impact rule, the footing body, the rigid-column limit and the chatter
//! criterion, against closed forms, an independent brute-force complementarity solution
//! and resampled records.
use approx::assert_relative_eq;
use proptest::prelude::*;
use rand::SeedableRng;
use rockfrag_dynamics::*;
use std::f64::consts::PI;

const G: f64 = STANDARD_GRAVITY_M_S2;

fn quiet(seconds: f64) -> GroundMotion {
    GroundMotion::new(0.01, vec![0.0; (seconds / 0.01) as usize + 1]).unwrap()
}

#[test]
fn rigid_column_gives_housners_restitution() {
    // Housner (1963): theta'+ / theta'- = (I_O - 2 m_tot b^2) / I_O, I_O about a corner.
    let bridge = RockingBridge::from_alpha_r(10.0, 0.05, PI / 12.0, 7.0).unwrap();
    let (he, b) = (bridge.he_m, bridge.b_m);
    let imp = impact(&bridge, ImpactRule::Contact, ColumnModel::Rigid, 0.0, 0.0, -0.3, 1.0);
    assert_eq!(imp.landing, Landing::Corner);
    assert_relative_eq!(imp.theta_dot_rad_s / -0.3, (2.0 * bridge.alpha_rad()).cos(), max_relative = 1e-9);
    for (mu, h) in [(0.04, 1.0), (0.3, 1.5), (1.0, 0.6)] {
        let f = Footing::block(mu, b, h).unwrap();
        let fb = bridge.with_footing(f).unwrap();
        // I_O per unit deck mass: deck m (H_e^2 + b^2), footing I_f + m_f (b^2 + h_f^2 / 4).
        let io = he * he + b * b + f.inertia_ratio_m2 + mu * (b * b + h * h / 4.0);
        let expected = (io - 2.0 * (1.0 + mu) * b * b) / io;
        for rule in ImpactRule::ALL {
            let imp = impact(&fb, rule, ColumnModel::Rigid, 0.0, 0.0, 0.25, -1.0);
            assert_eq!(imp.landing, Landing::Corner);
            assert_relative_eq!(imp.theta_dot_rad_s / 0.25, expected, max_relative = 1e-9);
            assert_eq!(imp.u_dot_m_s, 0.0);
        }
    }
    // The same through the time integration: free rocking of the rigid body.
    let opts =
        RockingOptions { column: ColumnModel::Rigid, tail_s: 0.0, record_history: true, ..RockingOptions::default() };
    let r = simulate_rocking_from(
        &bridge,
        &quiet(3.0),
        &opts,
        &InitialState { theta_rad: 0.5 * bridge.alpha_rad(), ..Default::default() },
    )
    .unwrap();
    let w = r.history.windows(2).find(|w| w[1].pivot == -w[0].pivot && w[0].pivot != 0).expect("a corner landing");
    assert_relative_eq!(
        w[1].theta_dot_rad_s / w[0].theta_dot_rad_s,
        (2.0 * bridge.alpha_rad()).cos(),
        max_relative = 1e-9
    );
    assert!(r.landings_corner >= 1);
}

#[test]
fn rigid_column_uplifts_at_the_static_threshold_with_its_footing() {
    // Quasi-static uplift of a rigid body of deck and footing: the overturning moment
    // -a (m H_e + m_f h_f / 2) against the restoring moment g b (m + m_f).
    let bridge = RockingBridge::from_alpha_r(10.0, 0.05, 0.15, 8.0).unwrap();
    let f = Footing::block(0.2, bridge.b_m, 1.2).unwrap();
    let fb = bridge.with_footing(f).unwrap();
    let threshold = G * bridge.b_m * 1.2 / (bridge.he_m + 0.2 * 0.6);
    let dt = 0.005;
    let rate = threshold / 25.0;
    let ramp = GroundMotion::new(dt, (0..=8000).map(|i| -rate * i as f64 * dt).collect()).unwrap();
    let opts = RockingOptions { column: ColumnModel::Rigid, tail_s: 0.0, ..RockingOptions::default() };
    let r = simulate_rocking(&fb, &ramp, &opts).unwrap();
    assert_relative_eq!(r.uplift_time_s.unwrap() * rate, threshold, max_relative = 1e-9);
}

#[test]
fn massless_flat_landing_loses_the_decks_vertical_energy() {
    // Massless footing: the deck keeps its horizontal velocity, loses the vertical one
    // (u - s b) theta'; the energy lost is (u - s b)^2 theta'^2 / 2 per unit mass.
    let bridge = RockingBridge::from_alpha_r(10.0, 0.05, PI / 10.0, 8.0).unwrap();
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    for _ in 0..1000 {
        let s: f64 = if rng.random::<bool>() { 1.0 } else { -1.0 };
        let u = rng.random_range(-0.4..0.4) * bridge.b_m;
        let ud = rng.random_range(-1.0..1.0);
        let thd = -s * rng.random_range(1e-3..1.0);
        let imp = impact(&bridge, ImpactRule::Contact, ColumnModel::Flexible, u, ud, thd, s);
        assert_eq!(imp.landing, Landing::Flat);
        assert_eq!(imp.theta_dot_rad_s, 0.0);
        assert_relative_eq!(imp.u_dot_m_s, ud + bridge.he_m * thd, max_relative = 1e-14);
        let lost = kinetic_energy(&bridge, u, ud, thd, s) - kinetic_energy(&bridge, u, imp.u_dot_m_s, 0.0, -s);
        let expected = 0.5 * (u - s * bridge.b_m).powi(2) * thd * thd;
        // Relative to the energy before the impact (the difference of two energies).
        let before = kinetic_energy(&bridge, u, ud, thd, s);
        assert!((lost - expected).abs() <= 1e-12 * before, "{lost} vs {expected}");
        assert!(imp.impulse_new_m_s >= 0.0 && imp.impulse_old_m_s >= 0.0);
    }
}

/// Generalised mass matrix, contact Jacobian and pre-impact velocity of the bridge at
/// theta = 0, built from the positions of the deck, the footing's centroid and the two
/// corners as functions of q = (y, theta[, u]) by central differences: an independent
/// route to the equations of the impact.
fn impact_system(
    bridge: &RockingBridge,
    rigid: bool,
    u: f64,
    ud: f64,
    thd: f64,
    s: f64,
) -> (Vec<Vec<f64>>, [Vec<f64>; 2], Vec<f64>) {
    let (he, b) = (bridge.he_m, bridge.b_m);
    let f = bridge.footing.unwrap_or(Footing { mass_ratio: 0.0, inertia_ratio_m2: 0.0, height_m: 1.0 });
    let n = if rigid { 2 } else { 3 };
    // q = (y, theta, u): the base centre's height, the rotation (clockwise), the drift.
    let rot = |th: f64, x: f64, yy: f64| (x * th.cos() + yy * th.sin(), -x * th.sin() + yy * th.cos());
    let deck = |q: &[f64]| {
        let uu = if rigid { u } else { q[2] };
        let (x, y) = rot(q[1], uu, he);
        [x, q[0] + y]
    };
    let cent = |q: &[f64]| {
        let (x, y) = rot(q[1], 0.0, 0.5 * f.height_m);
        [x, q[0] + y]
    };
    let corner = |q: &[f64], c: f64| q[0] + rot(q[1], c * b, 0.0).1;
    let q0: Vec<f64> = if rigid { vec![0.0, 0.0] } else { vec![0.0, 0.0, u] };
    let h = 1e-5;
    let jac = |p: &dyn Fn(&[f64]) -> [f64; 2]| -> Vec<[f64; 2]> {
        (0..n)
            .map(|k| {
                let (mut a, mut bq) = (q0.clone(), q0.clone());
                a[k] += h;
                bq[k] -= h;
                let (pa, pb) = (p(&a), p(&bq));
                [(pa[0] - pb[0]) / (2.0 * h), (pa[1] - pb[1]) / (2.0 * h)]
            })
            .collect()
    };
    let (jd, jc) = (jac(&deck), jac(&cent));
    let mut m = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..n {
            m[i][j] =
                jd[i][0] * jd[j][0] + jd[i][1] * jd[j][1] + f.mass_ratio * (jc[i][0] * jc[j][0] + jc[i][1] * jc[j][1]);
        }
    }
    m[1][1] += f.inertia_ratio_m2;
    let wrow = |c: f64| -> Vec<f64> {
        (0..n)
            .map(|k| {
                let (mut a, mut bq) = (q0.clone(), q0.clone());
                a[k] += h;
                bq[k] -= h;
                (corner(&a, c) - corner(&bq, c)) / (2.0 * h)
            })
            .collect()
    };
    // Rotation about corner s: its vertical velocity is zero.
    let w_old = wrow(s);
    let y_dot = -w_old[1] * thd / w_old[0];
    let v = if rigid { vec![y_dot, thd] } else { vec![y_dot, thd, ud] };
    (m, [w_old, wrow(-s)], v)
}

/// Solves A x = r by Gaussian elimination with partial pivoting.
#[allow(clippy::needless_range_loop)]
fn solve(mut a: Vec<Vec<f64>>, mut r: Vec<f64>) -> Option<Vec<f64>> {
    let n = r.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-13 {
            return None;
        }
        a.swap(c, p);
        r.swap(c, p);
        for i in c + 1..n {
            let f = a[i][c] / a[c][c];
            for j in c..n {
                a[i][j] -= f * a[c][j];
            }
            r[i] -= f * r[c];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        x[i] = (r[i] - (i + 1..n).map(|j| a[i][j] * x[j]).sum::<f64>()) / a[i][i];
    }
    Some(x)
}

/// The impact as a linear complementarity problem, by brute force over the four contact
/// modes (both corners, new only, old only, none): for each active set S, solve
/// M v+ - W_S^T lambda = M v-, W_S v+ = 0, and keep the mode with lambda >= 0 and the
/// inactive corners' post-impact velocity >= 0. Returns every feasible (v+, lambda new,
/// lambda old).
fn brute_force_lcp(m: &[Vec<f64>], w: &[Vec<f64>; 2], v: &[f64]) -> Vec<(Vec<f64>, f64, f64)> {
    let n = v.len();
    let mv: Vec<f64> = (0..n).map(|i| (0..n).map(|j| m[i][j] * v[j]).sum()).collect();
    let scale = v.iter().fold(0.0f64, |a, x| a.max(x.abs())).max(1e-12);
    let tol = 1e-9 * scale;
    let mut out = Vec::new();
    // Modes: indices into w (0 = old corner s, 1 = new corner -s).
    for mode in [vec![0, 1], vec![1], vec![0], vec![]] {
        let k = mode.len();
        let dim = n + k;
        let mut a = vec![vec![0.0; dim]; dim];
        let mut r = vec![0.0; dim];
        for i in 0..n {
            a[i][..n].copy_from_slice(&m[i]);
            for (c, &idx) in mode.iter().enumerate() {
                a[i][n + c] = -w[idx][i];
            }
            r[i] = mv[i];
        }
        for (c, &idx) in mode.iter().enumerate() {
            a[n + c][..n].copy_from_slice(&w[idx]);
        }
        let x = if k == 0 { Some(v.to_vec()) } else { solve(a, r) };
        let Some(x) = x else { continue };
        let vp = x[..n].to_vec();
        let mut lam = [0.0; 2];
        for (c, &idx) in mode.iter().enumerate() {
            lam[idx] = x[n + c];
        }
        let gap = |idx: usize| (0..n).map(|j| w[idx][j] * vp[j]).sum::<f64>();
        let ok = lam.iter().all(|l| *l >= -tol) && (0..2).all(|idx| mode.contains(&idx) || gap(idx) >= -tol);
        if ok {
            out.push((vp, lam[1], lam[0]));
        }
    }
    out
}

#[test]
fn contact_rule_equals_a_brute_force_complementarity_solution() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    let (mut flat, mut corner) = (0, 0);
    for i in 0..10_000 {
        let he = rng.random_range(3.0..14.0);
        let b = rng.random_range(0.4..3.0);
        let mut bridge = RockingBridge::from_he_b(10.0, 0.05, he, b).unwrap();
        // Every fourth state massless; the others with footings from light to heavy and
        // rotary inertias large enough to land on the corner at times.
        if i % 4 != 0 {
            let mu = rng.random_range(0.0..1.5);
            let hf = rng.random_range(0.3..1.9f64).min(1.9 * he);
            let inertia = rng.random_range(0.0..3.0) * (1.0 + mu) * b * b;
            bridge = bridge.with_footing(Footing::new(mu, inertia, hf).unwrap()).unwrap();
        }
        let rigid = i % 5 == 0;
        let s: f64 = if rng.random::<bool>() { 1.0 } else { -1.0 };
        let u = if rigid { 0.0 } else { rng.random_range(-0.5..0.5) * b };
        let ud = if rigid { 0.0 } else { rng.random_range(-1.5..1.5) };
        let thd = -s * rng.random_range(1e-3..1.0);
        let column = if rigid { ColumnModel::Rigid } else { ColumnModel::Flexible };
        let imp = impact(&bridge, ImpactRule::Contact, column, u, ud, thd, s);
        let (m, w, v) = impact_system(&bridge, rigid, u, ud, thd, s);
        let sols = brute_force_lcp(&m, &w, &v);
        assert!(!sols.is_empty(), "state {i}: no feasible contact mode");
        let mine: Vec<f64> = if rigid {
            vec![y_dot_after(&imp, s, b), imp.theta_dot_rad_s]
        } else {
            vec![y_dot_after(&imp, s, b), imp.theta_dot_rad_s, imp.u_dot_m_s]
        };
        let scale = v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let matches = sols.iter().any(|(vp, ln, lo)| {
            vp.iter().zip(&mine).all(|(a, b)| (a - b).abs() <= 1e-7 * scale)
                && (ln - imp.impulse_new_m_s).abs() <= 1e-7 * scale * (1.0 + he)
                && (lo - imp.impulse_old_m_s).abs() <= 1e-7 * scale * (1.0 + he)
        });
        assert!(matches, "state {i}: rockfrag {imp:?} against the feasible modes {sols:?}");
        match imp.landing {
            Landing::Flat => flat += 1,
            Landing::Corner => corner += 1,
        }
    }
    // Both outcomes were exercised.
    assert!(flat > 1000 && corner > 1000, "flat {flat}, corner {corner}");
}

/// The base centre's vertical velocity after the impact: rocking about -s (corner) or
/// at rest (flat).
fn y_dot_after(imp: &Impact, s: f64, b: f64) -> f64 {
    match imp.landing {
        Landing::Flat => 0.0,
        Landing::Corner => -s * b * imp.theta_dot_rad_s,
    }
}

proptest! {
    #[test]
    fn contact_never_raises_the_energy(
        he in 2.0f64..15.0, b in 0.2f64..3.0, uf in -0.6f64..0.6, ud in -2.0f64..2.0, w in 1e-4f64..1.0,
        mu in 0.0f64..2.0, inertia in 0.0f64..4.0, hf in 0.2f64..1.9, rigid in any::<bool>(),
        s in prop::sample::select(vec![1.0, -1.0])
    ) {
        let bridge = RockingBridge::from_he_b(10.0, 0.05, he, b).unwrap()
            .with_footing(Footing::new(mu, inertia * b * b, hf).unwrap()).unwrap();
        let (u, ud) = if rigid { (0.0, 0.0) } else { (uf * b, ud) };
        let thd = -s * w;
        let column = if rigid { ColumnModel::Rigid } else { ColumnModel::Flexible };
        let before = kinetic_energy(&bridge, u, ud, thd, s);
        let imp = impact(&bridge, ImpactRule::Contact, column, u, ud, thd, s);
        let after = kinetic_energy(&bridge, u, imp.u_dot_m_s, imp.theta_dot_rad_s, -s);
        prop_assert!(after <= before * (1.0 + 1e-12) + 1e-15, "{after} > {before}");
        prop_assert!(imp.impulse_new_m_s >= -1e-12 && imp.impulse_old_m_s >= -1e-12);
    }

    #[test]
    fn the_massless_footing_always_lands_flat(
        he in 2.0f64..15.0, b in 0.2f64..3.0, uf in -0.99f64..0.99, ud in -2.0f64..2.0, w in 1e-6f64..2.0,
        s in prop::sample::select(vec![1.0, -1.0])
    ) {
        let bridge = RockingBridge::from_he_b(10.0, 0.05, he, b).unwrap();
        let imp = impact(&bridge, ImpactRule::Contact, ColumnModel::Flexible, uf * b, ud, -s * w, s);
        prop_assert_eq!(imp.landing, Landing::Flat);
    }
}

#[test]
fn undamped_rocking_with_a_footing_conserves_energy() {
    // The footing terms of the equations of motion against the energy of the same
    // Lagrangian (mechanical_energy adds the footing's kinetic and potential energy).
    let bridge = RockingBridge::from_alpha_r(15.0, 0.0, 0.2, 6.0).unwrap();
    let fb = bridge.with_footing(Footing::block(0.3, bridge.b_m, 1.0).unwrap()).unwrap();
    for column in [ColumnModel::Flexible, ColumnModel::Rigid] {
        let opts = RockingOptions { omega_h: 0.005, column, tail_s: 0.0, record_history: true, ..Default::default() };
        let r = simulate_rocking_from(&fb, &quiet(2.0), &opts, &InitialState { theta_rad: 0.1, ..Default::default() })
            .unwrap();
        let first = r.history[0].pivot;
        let seg: Vec<&HistoryPoint> = r.history.iter().take_while(|p| p.pivot == first).collect();
        assert!(seg.len() > 20);
        let e0 = mechanical_energy(&fb, seg[0]);
        for p in &seg {
            assert!((mechanical_energy(&fb, p) - e0).abs() <= 1e-8 * G * fb.r_m(), "{column:?} t = {}", p.t_s);
        }
    }
}

/// A record resampled at dt / k by linear interpolation: the same piecewise-linear
/// ground acceleration.
fn resampled(m: &GroundMotion, k: usize) -> GroundMotion {
    let a = m.accel_m_s2();
    let mut out = Vec::with_capacity((a.len() - 1) * k + 1);
    for i in 0..a.len() - 1 {
        for j in 0..k {
            out.push(a[i] + (a[i + 1] - a[i]) * j as f64 / k as f64);
        }
    }
    out.push(a[a.len() - 1]);
    GroundMotion::new(m.dt_s() / k as f64, out).unwrap()
}

#[test]
fn results_do_not_depend_on_the_records_sampling_interval() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../crates/motions/tests/data/at2-samples");
    let mut rocked = 0;
    for (file, scale, alpha) in [
        ("NIS090.AT2", 1.0, PI / 15.0),
        ("IELC180.AT2", 1.5, PI / 20.0),
        ("RSN95_MANAGUA_A-ESO090.AT2", 1.2, PI / 12.0),
    ] {
        let rec = rockfrag_motions::read_record(&root.join(file)).unwrap().scaled(scale).unwrap();
        let m = GroundMotion::new(rec.dt_s(), rec.accel_m_s2().to_vec()).unwrap();
        let bridge = RockingBridge::from_alpha_r(10.0, 0.045, alpha, 8.1).unwrap();
        // `udot` can gain energy at an impact: its long chattering sequences are chaotic
        // and not reproducible to 1 % under any sampling (documented in the crate).
        for rule in [ImpactRule::Contact, ImpactRule::Rigid] {
            let opts = RockingOptions { impact_rule: rule, ..Default::default() };
            let base = simulate_rocking(&bridge, &m, &opts).unwrap();
            rocked += usize::from(base.impacts > 0);
            for k in [2, 4] {
                let r = simulate_rocking(&bridge, &resampled(&m, k), &opts).unwrap();
                let what = format!("{file}, {}, dt/{k}", rule.as_str());
                assert_eq!(r.class, base.class, "{what}");
                assert_eq!(r.impacts, base.impacts, "{what}");
                assert_relative_eq!(r.u_max_m, base.u_max_m, max_relative = 0.01);
                if base.theta_max_rad > 0.0 {
                    assert_relative_eq!(r.theta_max_rad, base.theta_max_rad, max_relative = 0.01);
                }
            }
        }
    }
    assert!(rocked >= 5, "the cases must rock to test impacts and chatter ({rocked})");
}

#[test]
fn bad_footings_are_refused_and_coarse_records_warned() {
    let e = Footing::new(-0.1, 0.0, 1.0).unwrap_err().to_string();
    assert!(e.contains("-0.1") && e.contains("mass"), "{e}");
    let e = Footing::new(0.1, -2.0, 1.0).unwrap_err().to_string();
    assert!(e.contains("-2") && e.contains("inertia"), "{e}");
    for h in [0.0, -1.0, f64::NAN] {
        assert!(Footing::new(0.1, 0.1, h).unwrap_err().to_string().contains("height"));
    }
    let bridge = RockingBridge::from_he_b(10.0, 0.05, 8.0, 1.0).unwrap();
    assert!(bridge.with_footing(Footing { mass_ratio: 0.1, inertia_ratio_m2: 0.1, height_m: 17.0 }).is_err());
    // T_n = 0.63 s: dt = 0.1 s > T_n / 10 is kept and flagged.
    let coarse = GroundMotion::new(0.1, vec![0.0, 1.0, -1.0, 0.5, 0.0]).unwrap();
    let r = simulate_rocking(&bridge, &coarse, &RockingOptions::default()).unwrap();
    assert!(r.coarse_sampling);
    let fine = GroundMotion::new(0.01, vec![0.0, 1.0, -1.0, 0.5, 0.0]).unwrap();
    assert!(!simulate_rocking(&bridge, &fine, &RockingOptions::default()).unwrap().coarse_sampling);
}

#[test]
fn a_full_contact_case_has_zero_peak_rotation() {
    let bridge = RockingBridge::from_he_b(9.0, 0.05, 8.0, 6.0).unwrap();
    let m = GroundMotion::pulse(PulseShape::Sine, 0.05 * G, 6.0).unwrap();
    let r = simulate_rocking(&bridge, &m, &RockingOptions::default()).unwrap();
    assert_eq!(r.class, ResponseClass::FullContact);
    assert_eq!((r.theta_max_rad, r.theta_ratio, r.landings_flat, r.landings_corner), (0.0, 0.0, 0, 0));
}

#[test]
fn a_decaying_impact_sequence_ends_at_its_accumulation_point() {
    // Housner's block (rigid column) rocking freely: the flights shrink geometrically by
    // cos(2 alpha) near theta = 0, so infinitely many impacts accumulate in finite time.
    // With the re-contact speed threshold out of the way, the accumulation-point
    // criterion ends the sequence once, and the peaks are those of the full sequence.
    let bridge = RockingBridge::from_alpha_r(10.0, 0.05, 0.3, 6.0).unwrap();
    let base = RockingOptions {
        column: ColumnModel::Rigid,
        impact_rule: ImpactRule::Contact,
        recontact_factor: 1e-13,
        tail_s: 0.0,
        record_history: true,
        ..Default::default()
    };
    let init = InitialState { theta_rad: 0.2, ..Default::default() };
    let r = simulate_rocking_from(&bridge, &quiet(20.0), &base, &init).unwrap();
    assert_eq!(r.truncated_sequences, 1);
    assert!(r.landings_corner > 10, "{} corner landings", r.landings_corner);
    assert_eq!(r.history.last().unwrap().pivot, 0);
    // The flights before the truncation shrink by cos(2 alpha) (the linearised limit).
    let impacts: Vec<f64> =
        r.history.windows(2).filter(|w| w[0].pivot != 0 && w[1].pivot != w[0].pivot).map(|w| w[1].t_s).collect();
    let n = impacts.len();
    let ratio = (impacts[n - 1] - impacts[n - 2]) / (impacts[n - 2] - impacts[n - 3]);
    assert_relative_eq!(ratio, (2.0 * 0.3f64).cos(), max_relative = 1e-3);
    // The remaining flights sum to less than the window.
    let last = impacts[n - 1] - impacts[n - 2];
    assert!(last * ratio / (1.0 - ratio) < base.zeno_periods * bridge.tn_s());
    let tight =
        simulate_rocking_from(&bridge, &quiet(20.0), &RockingOptions { zeno_periods: 1e-9, ..base }, &init).unwrap();
    assert!(tight.impacts > r.impacts);
    assert_eq!(tight.theta_max_rad, r.theta_max_rad);
}
