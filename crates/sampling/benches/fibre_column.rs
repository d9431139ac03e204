//! Plain benchmark harness of the fibre as-built column (issue 18):
//! `cargo bench -p rockfrag-sampling --bench fibre_column`. One 40 s motion at
//! dt = 0.005 s (8000 steps) on one core, for the example sections and strip counts.
//! Env: `ROCKFRAG_BENCH_ONLY=oblong` (the sections whose file name contains it),
//! `ROCKFRAG_BENCH_MIN` (the fastest run instead of the median), `ROCKFRAG_BENCH_ONCE`
//! (one run each, for instruction counts under valgrind), `ROCKFRAG_BENCH_DUMP` (every
//! response to stderr with all its digits, to compare two builds), `ROCKFRAG_BENCH_LAYERS`.
use rockfrag_dynamics::{ColumnOptions, GroundMotion, STANDARD_GRAVITY_M_S2, pushover, simulate_fibre_column};
use rockfrag_sampling::{ColumnSection, FIBRE_LAYERS};
use std::time::Instant;

fn median_ms(mut f: impl FnMut(), reps: usize) -> f64 {
    // ROCKFRAG_BENCH_ONCE: one run each (for instruction counts under valgrind).
    let reps = if std::env::var("ROCKFRAG_BENCH_ONCE").is_ok() { 1 } else { reps };
    f();
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    if std::env::var("ROCKFRAG_BENCH_MIN").is_ok() { t[0] } else { t[reps / 2] }
}

/// The deterministic 40 s broadband motion of the dynamics benchmark, scaled to `pga_g`.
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
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/sections");
    let layers: Vec<usize> = std::env::var("ROCKFRAG_BENCH_LAYERS")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.parse().ok()).collect())
        .unwrap_or_else(|| vec![FIBRE_LAYERS]);
    for (file, h, p) in [
        ("circular_1p5m.ron", 8.0, 6.0e6),
        ("rectangular_1p2x1p8m.ron", 6.0, 5.0e6),
        ("oblong_2p4x1p2m.ron", 12.0, 9.0e6),
    ] {
        // ROCKFRAG_BENCH_ONLY: the sections whose file name contains it.
        if std::env::var("ROCKFRAG_BENCH_ONLY").is_ok_and(|o| !file.contains(&o)) {
            continue;
        }
        let text = std::fs::read_to_string(root.join(file)).expect("section");
        let sec = ColumnSection::from_ron(&text, file).expect("section");
        for &l in &layers {
            let fs = sec.fibre_section(l).expect("fibres");
            let po = median_ms(
                || {
                    std::hint::black_box(pushover(&fs, h, p, 0.06, 60, ColumnOptions::default()).expect("pushover"));
                },
                5,
            );
            for pga in [0.2, 0.5] {
                let m = motion(pga);
                let run = || {
                    simulate_fibre_column(&fs, h, p / STANDARD_GRAVITY_M_S2, p, 0.05, &m, 0.0, ColumnOptions::default())
                };
                let r = run().expect("run");
                if std::env::var("ROCKFRAG_BENCH_DUMP").is_ok() {
                    eprintln!("dump {file} {pga} {:?}", r);
                }
                let ms = median_ms(
                    || {
                        std::hint::black_box(run().expect("run"));
                    },
                    5,
                );
                println!(
                    "fibre column {file} h {h} m, {l} strips ({} fibres), 40 s at 0.005 s, PGA {pga} g: median {ms:.1} ms (drift {:.4}{}); pushover to 6 % in 60 steps: {po:.1} ms",
                    fs.fibres().len(),
                    r.drift_ratio,
                    if r.collapsed { ", collapsed" } else { "" }
                );
            }
        }
    }
}
