//! Plain benchmark harness (no criterion, to keep CI builds small): medians of repeated
//! runs. `cargo bench -p rockfrag-motions`.
use rockfrag_motions::{ImOptions, IntensityMeasures, Record, ResponseSpectrum, SpectrumGrid, embedded_suite};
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

fn main() {
    let suite = embedded_suite().expect("embedded suite");
    // An 8000-sample record: the first suite record long enough, cut to 8000 samples.
    let long = suite.iter().find(|r| r.record.npts() >= 8000).expect("a long record");
    let rec = Record::new("bench", long.record.dt_s(), long.record.accel_m_s2()[..8000].to_vec()).expect("record");
    let grid = SpectrumGrid::study_default();
    let spec = median_ms(
        || {
            std::hint::black_box(ResponseSpectrum::compute(&rec, &grid));
        },
        51,
    );
    println!("spectrum, 8000 samples x 200 periods, 1 thread: median {spec:.3} ms");
    let opts = ImOptions::default();
    let all = median_ms(
        || {
            for r in &suite {
                std::hint::black_box(IntensityMeasures::compute(&r.record, &opts).expect("ims"));
            }
        },
        11,
    );
    println!("all IMs of the 100 embedded records, 1 thread: median {all:.1} ms");
    let load = median_ms(
        || {
            std::hint::black_box(embedded_suite().expect("suite"));
        },
        11,
    );
    println!("decompress + parse the embedded suite: median {load:.1} ms");
}
