//! The as-built column's softening branch made objective (issue 30): plastic-hinge
//! integration (Scott and Fenves 2006, OpenSees' `HingeRadau`, the hinge at the base with
//! the length of Priestley, Seible and Calvi 1996 Eq. (5.31)) against OpenSees 3.7.1's
//! `HingeRadau` on the same fibres (`tools/reference/opensees_hinge.py`), and the
//! pushover past peak and the DS4 and collapse counts of record analyses against the
//! number of integration points and of fibre strips.
use rockfrag_dynamics::{ColumnOptions, GroundMotion, pushover, simulate_fibre_column};
use rockfrag_sampling::ColumnSection;
use serde_json::Value;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn section(rel: &str) -> ColumnSection {
    let text = std::fs::read_to_string(root().join(rel)).expect("section file");
    ColumnSection::from_ron(&text, rel).expect("section")
}

/// The light column of the issue: 1.2 m, rho 1.2 %, 13 mm hoops at 0.3 m; 8 m, 0.1 f'c A_g.
const LIGHT: &str = "examples/sections/circular_1p2m_light.ron";
const H: f64 = 8.0;
const P_N: f64 = 3393.0e3;

fn shear(sec: &ColumnSection, layers: usize, o: ColumnOptions) -> Vec<f64> {
    let fs = sec.fibre_section(layers).expect("fibres");
    pushover(&fs, H, P_N, 0.08, 80, o).expect("pushover").iter().map(|p| p.base_shear_n).collect()
}

/// Measured: worst 5.6e-6 of the peak strength over both sections and 80 steps to 8 %
/// drift, deep into softening (OpenSees 3.7.1, HingeRadau).
#[test]
fn hinge_pushovers_match_opensees_hinge_radau() {
    let r: Value = serde_json::from_str(include_str!("data/opensees_hinge.json")).expect("reference");
    for c in r["pushovers"].as_array().expect("pushovers") {
        let sec = section(c["section"].as_str().expect("section"));
        let h = c["height_m"].as_f64().expect("h");
        let p = c["axial_load_kn"].as_f64().expect("p") * 1e3;
        let lp = c["hinge_length_m"].as_f64().expect("lp");
        approx::assert_relative_eq!(lp, sec.plastic_hinge_length_m(h), max_relative = 1e-12);
        let fs = sec.fibre_section(rockfrag_sampling::FIBRE_LAYERS).expect("fibres");
        let ours = pushover(&fs, h, p, 0.08, 80, ColumnOptions::hinge(lp)).expect("pushover");
        let theirs = c["points"].as_array().expect("points");
        assert_eq!(theirs.len(), 80);
        let peak = theirs.iter().map(|t| t[1].as_f64().unwrap()).fold(0.0, f64::max);
        let mut worst = 0.0f64;
        for (o, t) in ours.iter().skip(1).zip(theirs) {
            let (d, v) = (t[0].as_f64().unwrap(), t[1].as_f64().unwrap());
            assert!((o.drift_ratio - d).abs() < 1e-12);
            worst = worst.max((o.base_shear_n - v).abs() / peak);
        }
        assert!(worst < 1e-3, "{}: worst {worst:.2e} of the peak", c["section"]);
    }
}

/// Past peak, Gauss-Lobatto's softening depends on the number of points (the base
/// section's weight shrinks with more points, so its curvature and the softening grow);
/// with hinge integration it does not. Measured on the light column: Lobatto 4 against
/// 6 points differ by 42 % of the peak strength (at 2.5 % drift); the hinge with 4, 5 and
/// 6 sections by 0.06 %; the hinge with 24 against 80 strips by at most 6.7 % of the peak
/// strength up to 6 % drift (where the column keeps 20 % of it): the fibres' discrete
/// crushing, which 80 strips resolve better than 24 (200 strips differ from 80 by 1.7 %),
/// not localisation. Tolerances: 0.5 % between points, 7 % between strip counts.
#[test]
fn the_softening_branch_does_not_depend_on_the_mesh() {
    let sec = section(LIGHT);
    let lp = sec.plastic_hinge_length_m(H);
    let lob = |n| shear(&sec, 24, ColumnOptions { integration_points: n, ..Default::default() });
    let hin = |n, layers| shear(&sec, layers, ColumnOptions { integration_points: n, ..ColumnOptions::hinge(lp) });
    let peak = |v: &[f64]| v.iter().cloned().fold(0.0, f64::max);
    let spread = |a: &[f64], b: &[f64], to: usize| {
        let p = peak(a);
        a.iter().zip(b).take(to + 1).map(|(x, y)| (x - y).abs() / p).fold(0.0, f64::max)
    };
    let (l4, l6) = (lob(4), lob(6));
    assert!(spread(&l4, &l6, 80) > 0.3, "Lobatto should localise: {}", spread(&l4, &l6, 80));
    let (h4, h5, h6) = (hin(4, 24), hin(5, 24), hin(6, 24));
    assert!(spread(&h4, &h5, 80) < 0.005, "{}", spread(&h4, &h5, 80));
    assert!(spread(&h4, &h6, 80) < 0.005, "{}", spread(&h4, &h6, 80));
    let h80 = hin(4, 80);
    assert!(spread(&h80, &h4, 60) < 0.07, "24 against 80 strips: {}", spread(&h80, &h4, 60));
}

/// The DS4 (5 % drift) and collapse counts of 12 FEMA P695 records at two intensities on
/// the light column (T_n 1.1 s) with the hinge: the same counts with 4, 5 and 6 sections,
/// and within one case of 24 between 24 and 80 strips (measured: 15 past DS4 and 12
/// collapsed in every case). With Lobatto they move with the points (4 points: 19 and 15;
/// 6 points: 21 and 18).
#[test]
fn ds4_and_collapse_counts_do_not_depend_on_the_mesh() {
    let sec = section(LIGHT);
    let lp = sec.plastic_hinge_length_m(H);
    let suite = rockfrag_motions::embedded_suite().expect("suite");
    let recs: Vec<_> = (0..12).map(|i| suite[i * suite.len() / 12].record.clone()).collect();
    let m = P_N / rockfrag_motions::STANDARD_GRAVITY_M_S2;
    let counts = |layers: usize, o: ColumnOptions| -> (usize, usize) {
        let fs = sec.fibre_section(layers).expect("fibres");
        let mut c = (0, 0);
        for r in &recs {
            let pgv = rockfrag_motions::IntensityMeasures::compute(r, &Default::default()).unwrap().pgv_m_s;
            for target in [1.0, 1.6] {
                let s = r.scaled(target / pgv).unwrap();
                let g = GroundMotion::new(s.dt_s(), s.accel_m_s2().to_vec()).unwrap();
                let res = simulate_fibre_column(&fs, H, m, P_N, 0.05, &g, 2.0, o).unwrap();
                c.0 += usize::from(res.collapsed || res.drift_ratio >= 0.05);
                c.1 += usize::from(res.collapsed);
            }
        }
        c
    };
    let hin = |n| ColumnOptions { integration_points: n, ..ColumnOptions::hinge(lp) };
    let base = counts(24, hin(4));
    assert!(base.0 >= 3, "the intensities should reach DS4: {base:?}");
    assert_eq!(counts(24, hin(5)), base);
    assert_eq!(counts(24, hin(6)), base);
    let fine = counts(80, hin(4));
    assert!(fine.0.abs_diff(base.0) <= 1 && fine.1.abs_diff(base.1) <= 1, "24 strips {base:?}, 80 strips {fine:?}");
    let lob = |n| ColumnOptions { integration_points: n, ..Default::default() };
    assert_ne!(counts(24, lob(4)), counts(24, lob(6)), "Lobatto's counts should move with the points");
}
