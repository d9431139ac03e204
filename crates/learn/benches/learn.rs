//! Plain benchmark harness: `cargo bench -p rockfrag-learn`.
use rockfrag_learn::*;
use std::time::Instant;

fn main() {
    // 640 rows, 20 candidates, 3 of them informative; deterministic pseudo-random data.
    let n = 640;
    let mut state = 42u64;
    let mut next = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut cols: Vec<Vec<f64>> = (0..20).map(|_| (0..n).map(|_| next()).collect()).collect();
    let y: Vec<f64> = (0..n)
        .map(|i| {
            let eta = -0.5 + 6.0 * cols[0][i] - 4.0 * cols[3][i] + 2.0 * cols[7][i];
            if next() + 0.5 < sigmoid(eta) { 1.0 } else { 0.0 }
        })
        .collect();
    let mut names: Vec<String> = (0..20).map(|j| format!("x{j}")).collect();
    names.push("y".into());
    cols.push(y);
    let d = Dataset::new(names.clone(), cols).expect("data");
    let cands: Vec<String> = names[..20].to_vec();
    let run = || {
        let s = stepwise(&d, "y", &cands, Family::Binomial(Weights::Unit), Criterion::default()).expect("stepwise");
        let cv = cv_logistic(&d, "y", &s.selected, Weights::Unit, 5, 7).expect("cv");
        std::hint::black_box((s, cv));
    };
    run();
    let mut t: Vec<f64> = (0..31)
        .map(|_| {
            let s = Instant::now();
            run();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    println!("logistic stepwise over 20 candidates + 5-fold CV, 640 rows, 1 thread: median {:.2} ms", t[15]);
}
