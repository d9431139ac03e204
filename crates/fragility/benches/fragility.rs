//! Plain benchmark harness: `cargo bench -p rockfrag-fragility` (uses all cores).
use rockfrag_fragility::*;
use std::time::Instant;

fn median_s(mut f: impl FnMut(), reps: usize) -> f64 {
    f();
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[reps / 2]
}

fn main() {
    let models = ModelSet::paper();
    let caps = Capacities::default();
    let case = SampleCase::default();
    let pgvs = pgv_levels(0.02, 2.0, 50).expect("levels");
    let mc = Method::MonteCarlo { samples: 1_000_000, seed: 1, common: true };
    let ind = Method::MonteCarlo { samples: 1_000_000, seed: 1, common: false };
    let one_ind = median_s(
        || {
            std::hint::black_box(fragility_curves(&models, &caps, &case, &pgvs, ind).expect("curves"));
        },
        3,
    );
    println!("one curve set, independent per-level streams (7 quantities): median {one_ind:.3} s");
    let one = median_s(
        || {
            std::hint::black_box(fragility_curves(&models, &caps, &case, &pgvs, mc).expect("curves"));
        },
        5,
    );
    println!(
        "one curve set, 50 PGV levels, N = 1e6 (demand and capacity sampled; 3 rocking + 4 as-built states), {} threads: median {one:.3} s",
        rayon::current_num_threads()
    );
    let cf = median_s(
        || {
            std::hint::black_box(fragility_curves(&models, &caps, &case, &pgvs, Method::ClosedForm).expect("curves"));
        },
        21,
    );
    println!("same, closed form: median {:.3} ms", cf * 1e3);
    let pi = std::f64::consts::PI;
    let alphas = [pi / 30.0, pi / 24.0, pi / 20.0, pi / 15.0, pi / 12.0, pi / 10.0, pi / 9.0, pi / 8.0];
    let fig21 = median_s(
        || {
            let cache = common_normals(mc);
            for a in alphas {
                let c = SampleCase { alpha_rad: a, ..case };
                std::hint::black_box(
                    fragility_curves_with(&models, &caps, &c, &pgvs, mc, cache.as_ref()).expect("curves"),
                );
            }
        },
        3,
    );
    println!("Fig. 21 set (8 alpha values, all quantities, N = 1e6): median {fig21:.3} s");
}
