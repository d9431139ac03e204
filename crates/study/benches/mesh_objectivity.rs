//! The as-built column's DS4 and collapse counts over the default study's 640 cases
//! against the fibre column's mesh (issue 30, "an as-built softening branch that does
//! not depend on the mesh"): every case's scaled motion on its bridge's fibre column
//! with Gauss-Lobatto 4, 5 and 6 points and with plastic-hinge integration of 4, 5 and
//! 6 sections, 24 strips, and the hinge with 80 strips. Prints, per variant, the cases
//! past the DS4 median capacity (5 % drift, collapse included) and the collapsed ones,
//! and the wall time; BENCHMARKS.md and ARCHITECTURE.md record the figures.
//!
//! `cargo bench -p rockfrag-study --bench mesh_objectivity` (release, 2 threads; about
//! 3 minutes). `ROCKFRAG_BENCH_MOTIONS=fema-p695` runs the FEMA P695 design instead.
use rayon::prelude::*;
use rockfrag_dynamics::{ColumnOptions, GroundMotion, simulate_fibre_column};
use rockfrag_study::StudyConfig;
use rockfrag_study::motion_set::MotionSource;
use rockfrag_study::run;
use std::time::Instant;

/// A variant: its name, the fibre strips and the column options from the hinge length.
type Variant = (&'static str, usize, fn(f64) -> ColumnOptions);

fn main() {
    let mut cfg = StudyConfig::default_study();
    if let Ok(m) = std::env::var("ROCKFRAG_BENCH_MOTIONS") {
        cfg.motions = MotionSource::from_flag(&m).expect("motions");
    }
    let inp = run::prepare(&cfg).expect("inputs");
    let variants: Vec<Variant> = vec![
        ("Lobatto 4 points, 24 strips", 24, |_| ColumnOptions { integration_points: 4, ..Default::default() }),
        ("Lobatto 5 points, 24 strips", 24, |_| ColumnOptions::default()),
        ("Lobatto 6 points, 24 strips", 24, |_| ColumnOptions { integration_points: 6, ..Default::default() }),
        ("hinge, 4 sections, 24 strips", 24, ColumnOptions::hinge),
        ("hinge, 5 sections, 24 strips", 24, |lp| ColumnOptions { integration_points: 5, ..ColumnOptions::hinge(lp) }),
        ("hinge, 6 sections, 24 strips", 24, |lp| ColumnOptions { integration_points: 6, ..ColumnOptions::hinge(lp) }),
        ("hinge, 4 sections, 80 strips", 80, ColumnOptions::hinge),
    ];
    println!("{} cases, {}", inp.cases.len(), cfg.motion_source().label());
    for (name, strips, opts) in &variants {
        let t = Instant::now();
        let res: Vec<(bool, bool)> = inp
            .cases
            .par_iter()
            .map(|c| {
                let b = &inp.bridges[c.bridge_id];
                let p = &b.props;
                let sec = &inp.columns[c.bridge_id];
                let fs = sec.fibre_section(*strips).expect("fibres");
                let rec = inp.records[c.record_index].scaled(c.scale_factor).expect("scale");
                let g = GroundMotion::new(rec.dt_s(), rec.accel_m_s2().to_vec()).expect("motion");
                let o = opts(sec.plastic_hinge_length_m(p.he_m));
                let r = simulate_fibre_column(
                    &fs,
                    p.he_m,
                    p.mass_kg,
                    p.axial_load_n,
                    b.sample.zeta,
                    &g,
                    cfg.fixed_base_tail_s,
                    o,
                )
                .expect("analysis");
                (r.collapsed || r.drift_ratio >= 0.05, r.collapsed)
            })
            .collect();
        let ds4 = res.iter().filter(|r| r.0).count();
        let col = res.iter().filter(|r| r.1).count();
        println!("{name:32} past DS4 {ds4:4}   collapsed {col:4}   {:.1} s", t.elapsed().as_secs_f64());
    }
}
