//! Plain benchmark harness: `cargo bench -p rockfrag-dynamics`.
use rockfrag_dynamics::*;
use std::time::Instant;

fn median_ms(mut f: impl FnMut(), reps: usize) -> f64 {
    f();
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[reps / 2]
}

/// A deterministic 40 s broadband motion at dt = 0.005 s (sum of decaying sines), scaled
/// to `pga_g`.
fn motion(pga_g: f64) -> GroundMotion {
    let dt = 0.005;
    let n = 8001;
    let mut a: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            let env = (t / 3.0).min(1.0) * (-(t - 10.0).max(0.0) / 8.0).exp();
            env * ((7.3 * t).sin()
                + 0.6 * (13.1 * t + 0.4).sin()
                + 0.8 * (3.1 * t + 1.0).sin()
                + 0.3 * (29.0 * t).sin())
        })
        .collect();
    let peak = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter_mut().for_each(|x| *x *= pga_g * STANDARD_GRAVITY_M_S2 / peak);
    GroundMotion::new(dt, a).expect("motion")
}

fn main() {
    let bridge = RockingBridge::from_alpha_r(10.0, 0.045, std::f64::consts::PI / 15.0, 8.1).expect("bridge");
    let opts = RockingOptions::default();
    for rule in ImpactRule::ALL {
        for pga in [0.1, 0.3, 0.6] {
            let m = motion(pga);
            let o = RockingOptions { impact_rule: rule, ..opts };
            let r = simulate_rocking(&bridge, &m, &o).expect("run");
            // Accuracy of the default step against a converged run (w h = 0.0125).
            let fine = simulate_rocking(&bridge, &m, &RockingOptions { omega_h: 0.0125, ..o }).expect("run");
            let rel = |a: f64, b: f64| if b > 0.0 { (a / b - 1.0).abs() } else { (a - b).abs() };
            let ms = median_ms(
                || {
                    std::hint::black_box(simulate_rocking(&bridge, &m, &o).expect("run"));
                },
                21,
            );
            println!(
                "rocking {}, 40 s at 0.005 s, PGA {pga} g ({}, {} impacts): median {ms:.3} ms; peaks against w h = 0.0125: u {:.1e}, theta {:.1e}, class {}",
                rule.as_str(),
                r.class.as_str(),
                r.impacts,
                rel(r.u_max_m, fine.u_max_m),
                rel(r.theta_max_rad, fine.theta_max_rad),
                if r.class == fine.class { "same" } else { "DIFFERENT" }
            );
        }
    }
    let col = FixedBaseColumn::new(10.0, 0.045, 8.0, 0.03, 0.05, Hysteresis::Bilinear).expect("col");
    let m = motion(0.5);
    let ms = median_ms(
        || {
            std::hint::black_box(simulate_fixed_base(&col, &m, 0.0).expect("run"));
        },
        21,
    );
    println!("fixed base bilinear, 40 s at 0.005 s: median {ms:.3} ms");
    let cold = FixedBaseColumn { hysteresis: Hysteresis::Degrading, ..col };
    let ms = median_ms(
        || {
            std::hint::black_box(simulate_fixed_base(&cold, &m, 0.0).expect("run"));
        },
        21,
    );
    println!("fixed base degrading, 40 s at 0.005 s: median {ms:.3} ms");
    // Issue 44: the rocking bridge with the hysteretic column (the study's kind: modified
    // Clough, strength loss, P-Delta; u_y 3 cm), against the same bridge's linear column.
    let hys = FixedBaseColumn::new(10.0, 0.045, 7.93, 0.03, 0.0, Hysteresis::Degrading)
        .and_then(|c| c.with_softening(Softening { u_peak_m: 0.06, u_residual_m: 0.4, residual_ratio: 0.3 }))
        .and_then(|c| c.with_p_delta(STANDARD_GRAVITY_M_S2 / 7.93))
        .expect("column");
    let lin = RockingBridge::from_he_b(10.0, 0.045, 7.93, 7.93 * (std::f64::consts::PI / 15.0).tan())
        .and_then(|b| b.with_footing(Footing::block(0.26, 1.685, 1.0)?))
        .expect("bridge");
    let nl = lin.with_column(hys).expect("bridge");
    for pga in [0.1, 0.3, 0.6] {
        let m = motion(pga);
        for (what, b) in [("linear", &lin), ("hysteretic", &nl)] {
            let r = simulate_rocking(b, &m, &opts).expect("run");
            let ms = median_ms(
                || {
                    std::hint::black_box(simulate_rocking(b, &m, &opts).expect("run"));
                },
                21,
            );
            println!(
                "rocking contact with the footing block, {what} column, PGA {pga} g ({}, {} impacts, drift {:.4}): median {ms:.3} ms",
                r.class.as_str(),
                r.impacts,
                r.drift_ratio
            );
        }
    }
    // Batch of 640 cases on all threads.
    let motions: Vec<GroundMotion> = (0..640).map(|i| motion(0.05 + 0.6 * (i % 32) as f64 / 32.0)).collect();
    let batch = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
        let s = Instant::now();
        let out = pool.install(|| run_batch(&motions, |m| simulate_rocking(&bridge, m, &opts).expect("run")));
        (s.elapsed().as_secs_f64(), out)
    };
    let (t1, r1) = batch(1);
    let (t2, r2) = batch(2);
    assert_eq!(r1, r2, "1 and 2 threads must agree");
    println!("batch of 640 rocking cases: {t1:.3} s on 1 thread, {t2:.3} s on 2 threads (identical results)");
}
