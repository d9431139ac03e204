//! The fibre as-built column (issue 18) against OpenSees and closed forms.
//!
//! `tests/data/opensees_column.json` holds pushovers and record peaks of OpenSees
//! (openseespy 3.7.1: `forceBeamColumn`, 5 Lobatto points, `Concrete04` core and cover,
//! `Steel02`, `PDelta`) on the fibres rockfrag builds from the same section files, written
//! by `tools/reference/opensees_column.py`.
use rockfrag_dynamics::{ColumnOptions, FibreColumn, GroundMotion, pushover, simulate_fibre_column};
use rockfrag_sampling::{ColumnSection, FIBRE_LAYERS};
use serde_json::Value;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn reference() -> Value {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/opensees_column.json");
    serde_json::from_str(&std::fs::read_to_string(p).expect("reference file")).expect("json")
}

fn section(rel: &str) -> ColumnSection {
    let text = std::fs::read_to_string(root().join(rel)).expect("section file");
    ColumnSection::from_ron(&text, rel).expect("section")
}

#[test]
/// Measured: worst 1.4e-5 relative in base shear over the six pushovers (OpenSees 3.7.1).
fn pushovers_match_opensees_within_3e_5_at_every_step() {
    let r = reference();
    let cases = r["pushovers"].as_array().expect("pushovers");
    assert_eq!(cases.len(), 6);
    for c in cases {
        let sec = section(c["section"].as_str().expect("section"));
        let h = c["height_m"].as_f64().expect("h");
        let p = c["axial_load_kn"].as_f64().expect("p") * 1e3;
        let pd = c["p_delta"].as_bool().expect("p_delta");
        let fs = sec.fibre_section(FIBRE_LAYERS).expect("fibres");
        let ours =
            pushover(&fs, h, p, 0.06, 60, ColumnOptions { p_delta: pd, ..Default::default() }).expect("pushover");
        let theirs = c["points"].as_array().expect("points");
        assert_eq!(theirs.len(), 60, "{c}");
        assert_eq!(ours.len(), 61);
        let mut worst = 0.0f64;
        for (o, t) in ours[1..].iter().zip(theirs) {
            let (d, v) = (t[0].as_f64().expect("d"), t[1].as_f64().expect("v"));
            assert!((o.drift_ratio - d).abs() < 1e-12, "drift {} vs {d}", o.drift_ratio);
            worst = worst.max((o.base_shear_n - v).abs() / v.abs());
        }
        assert!(worst < 3e-5, "{} h {h} P-Delta {pd}: worst base-shear error {worst}", c["section"]);
    }
}

#[test]
/// Measured: worst 1.2e-3 relative in peak drift over the 12 records (OpenSees 3.7.1,
/// the same fibres, Newmark average acceleration in both).
fn record_peaks_match_opensees_within_0p2_percent() {
    let r = reference();
    let cases = r["records"].as_array().expect("records");
    let mut in_range = 0;
    for c in cases {
        let sec = section(c["section"].as_str().expect("section"));
        let h = c["height_m"].as_f64().expect("h");
        let p = c["axial_load_kn"].as_f64().expect("p") * 1e3;
        let rec = rockfrag_motions::read_record(
            &root().join("crates/motions/data/fema-p695").join(c["record"].as_str().expect("record")),
        )
        .expect("record")
        .scaled(c["scale"].as_f64().expect("scale"))
        .expect("scaled");
        let m = GroundMotion::new(rec.dt_s(), rec.accel_m_s2().to_vec()).expect("motion");
        let fs = sec.fibre_section(FIBRE_LAYERS).expect("fibres");
        let ours = simulate_fibre_column(
            &fs,
            h,
            p / rockfrag_dynamics::STANDARD_GRAVITY_M_S2,
            p,
            c["zeta"].as_f64().expect("zeta"),
            &m,
            0.0,
            ColumnOptions::default(),
        )
        .expect("analysis");
        let d = c["drift_ratio"].as_f64().expect("drift");
        let w = c["omega_n_rad_s"].as_f64().expect("w");
        assert!((ours.omega_n_rad_s - w).abs() < 1e-6 * w, "w_n {} vs OpenSees {w}", ours.omega_n_rad_s);
        assert_eq!(ours.collapsed, c["collapsed"].as_bool().expect("collapsed"), "{c}");
        if (0.003..=0.06).contains(&d) {
            in_range += 1;
            assert!(
                (ours.drift_ratio - d).abs() < 2e-3 * d,
                "{}: drift {} vs OpenSees {d}",
                c["record"],
                ours.drift_ratio
            );
        } else if !ours.collapsed {
            // Past 6 % the column is softening toward collapse; the peaks still agree.
            assert!(
                (ours.drift_ratio - d).abs() < 2e-3 * d,
                "{}: drift {} vs OpenSees {d}",
                c["record"],
                ours.drift_ratio
            );
        }
    }
    assert!(in_range >= 8, "only {in_range} records between 0.3 % and 6 % drift");
}

#[test]
fn elastic_stiffness_is_3ei_over_h3_and_p_delta_removes_p_over_h() {
    let sec = section("examples/sections/circular_1p5m.ron");
    let fs = sec.fibre_section(FIBRE_LAYERS).expect("fibres");
    let ei = fs.initial_tangent()[1][1];
    let h = 9.0;
    let col = FibreColumn::new(&fs, h, 0.0, ColumnOptions { p_delta: false, ..Default::default() }).expect("column");
    let k = 3.0 * ei / h.powi(3);
    assert!((col.lateral_stiffness_n_m() - k).abs() < 1e-9 * k, "{} vs {k}", col.lateral_stiffness_n_m());
    // Under axial load the concrete tangent softens a little; P-Delta removes P / h exactly.
    let p = 5e6;
    let a = FibreColumn::new(&fs, h, p, ColumnOptions { p_delta: false, ..Default::default() }).expect("column");
    let b = FibreColumn::new(&fs, h, p, ColumnOptions::default()).expect("column");
    let dk = a.lateral_stiffness_n_m() - b.lateral_stiffness_n_m();
    assert!((dk - p / h).abs() < 1e-6 * p / h, "{dk} vs {}", p / h);
}

#[test]
fn p_delta_lowers_the_base_shear_by_p_times_drift() {
    let sec = section("examples/sections/rectangular_1p2x1p8m.ron");
    let fs = sec.fibre_section(FIBRE_LAYERS).expect("fibres");
    let (h, p) = (7.0, 4e6);
    let with = pushover(&fs, h, p, 0.05, 25, ColumnOptions::default()).expect("pushover");
    let without = pushover(&fs, h, p, 0.05, 25, ColumnOptions { p_delta: false, ..Default::default() }).expect("po");
    for (a, b) in with.iter().zip(&without).skip(1) {
        let expected = p * a.drift_ratio;
        let got = b.base_shear_n - a.base_shear_n;
        assert!((got - expected).abs() < 0.01 * expected, "drift {}: {got} vs P d = {expected}", a.drift_ratio);
    }
}

#[test]
fn base_moment_equals_the_section_analysis_at_the_same_curvature() {
    let sec = section("examples/sections/oblong_2p4x1p2m.ron");
    let fs = sec.fibre_section(FIBRE_LAYERS).expect("fibres");
    let (h, p) = (10.0, 8e6);
    let po = pushover(&fs, h, p, 0.03, 60, ColumnOptions::default()).expect("pushover");
    // Statics of the cantilever with P-Delta: M(0) = V h + P Delta (to the element's
    // section-residual tolerance).
    for pt in &po[1..] {
        let m = pt.base_shear_n * h + p * pt.drift_ratio * h;
        assert!((pt.base_moment_nm - m).abs() < 1e-5 * m.abs(), "{} vs V h + P Delta = {m}", pt.base_moment_nm);
    }
    // A fresh section taken monotonically through the base section's curvatures under
    // the same axial load (Newton on the axial strain) carries the same moment, up to
    // the peak (past it crushing fibres make N(eps) non-monotonic for that Newton).
    let mut s = fs.clone();
    let (mut eps, mut k_prev) = (0.0, 0.0);
    for pt in po[1..].iter().filter(|pt| pt.drift_ratio <= 0.01) {
        for j in 1..=8 {
            let k = k_prev + (pt.base_curvature_1_m - k_prev) * j as f64 / 8.0;
            let (e, _) = s.solve_axial(-p, k, eps).unwrap_or_else(|e| panic!("kappa {k}: {e}"));
            eps = e;
            s.commit();
        }
        k_prev = pt.base_curvature_1_m;
        let m = s.trial(eps, k_prev).moment_nm;
        assert!(
            (m - pt.base_moment_nm).abs() < 1e-3 * pt.base_moment_nm.abs(),
            "kappa {k_prev}: {m} vs {}",
            pt.base_moment_nm
        );
    }
    // And Mander's section analysis of the sampling crate (its own laws: spalling cover,
    // bilinear steel) agrees before the cover spalls (drift below 0.5 %).
    let mc = sec.moment_curvature(p).expect("moment-curvature");
    let kmax = po.iter().filter(|pt| pt.drift_ratio <= 0.005).map(|pt| pt.base_curvature_1_m).fold(0.0, f64::max);
    let mut compared = 0;
    for &(k, m) in mc.curve.iter().filter(|&&(k, _)| k > 0.0 && k <= kmax) {
        let i = po.partition_point(|pt| pt.base_curvature_1_m < k).clamp(1, po.len() - 1);
        let (a, b) = (&po[i - 1], &po[i]);
        let mf = a.base_moment_nm
            + (b.base_moment_nm - a.base_moment_nm) * (k - a.base_curvature_1_m)
                / (b.base_curvature_1_m - a.base_curvature_1_m);
        assert!((m - mf).abs() < 0.03 * m, "kappa {k}: Mander {m} vs fibre column {mf}");
        compared += 1;
    }
    assert!(compared >= 3, "{compared} curvatures compared");
}

#[test]
fn cyclic_loops_close_and_dissipate_energy_in_every_cycle() {
    let sec = section("examples/sections/circular_1p5m.ron");
    let fs = sec.fibre_section(FIBRE_LAYERS).expect("fibres");
    let h = 8.0;
    let mut col = FibreColumn::new(&fs, h, 6e6, ColumnOptions::default()).expect("column");
    let mut last_v = 0.0;
    for amp in [0.005, 0.01, 0.02, 0.03] {
        // One full cycle 0 -> +a -> -a -> 0 in fine steps; the work of the lateral force
        // over a closed displacement loop is the energy dissipated.
        let path: Vec<f64> = (1..=40)
            .map(|i| amp * (i as f64 / 10.0))
            .map(|x| {
                if x <= amp {
                    x
                } else if x <= 3.0 * amp {
                    2.0 * amp - x
                } else {
                    x - 4.0 * amp
                }
            })
            .collect();
        let pts = col.pushover(&path, 2);
        assert_eq!(pts.len(), path.len(), "amplitude {amp}");
        assert!(pts.last().expect("last").drift_ratio.abs() < 1e-12, "the loop closes at zero drift");
        let mut w = 0.0;
        let mut prev = (0.0, last_v);
        for p in &pts {
            w += 0.5 * (p.base_shear_n + prev.1) * (p.drift_ratio - prev.0) * h;
            prev = (p.drift_ratio, p.base_shear_n);
        }
        assert!(w > 0.0, "amplitude {amp}: dissipated energy {w} J");
        last_v = pts.last().expect("last").base_shear_n;
    }
}

#[test]
fn bad_input_is_an_error_naming_the_value() {
    let sec = section("examples/sections/circular_1p5m.ron");
    let fs = sec.fibre_section(FIBRE_LAYERS).expect("fibres");
    let e = FibreColumn::new(&fs, -1.0, 1e6, ColumnOptions::default()).unwrap_err().to_string();
    assert!(e.contains("height_m"), "{e}");
    let e = FibreColumn::new(&fs, 8.0, 1e9, ColumnOptions::default()).unwrap_err().to_string();
    assert!(e.contains("squash load"), "{e}");
    let m = GroundMotion::new(0.01, vec![0.0; 10]).expect("motion");
    let e = simulate_fibre_column(&fs, 8.0, 0.0, 1e6, 0.05, &m, 0.0, ColumnOptions::default()).unwrap_err().to_string();
    assert!(e.contains("mass_kg"), "{e}");
    let bad = ColumnSection { cover_m: -0.01, ..sec };
    assert!(bad.fibre_section(FIBRE_LAYERS).unwrap_err().to_string().contains("cover_m"));
    let text = std::fs::read_to_string(root().join("examples/sections/circular_1p5m.ron")).expect("file");
    let e = ColumnSection::from_ron(&text.replace("    rho_long: 0.02,\n", ""), "x.ron").unwrap_err().to_string();
    assert!(e.contains("rho_long") && e.contains("x.ron"), "{e}");
    let e = ColumnSection::from_ron(&text.replace("rho_long:", "rho_lng:"), "x.ron").unwrap_err().to_string();
    assert!(e.contains("unknown field `rho_lng`") && e.ends_with("did you mean `rho_long`?"), "{e}");
}

/// The calibrated SDOF column (P-Delta, the fibre pushover's backbone) on the OpenSees
/// validation records: how far the fast option is from the fibre element, printed and
/// checked at the figures ARCHITECTURE.md states (both past 6 % drift are left out).
#[test]
fn calibrated_sdof_against_opensees_on_the_validation_records() {
    let r = reference();
    let (mut ratios, mut drifts) = (Vec::new(), Vec::new());
    for c in r["records"].as_array().expect("records") {
        let sec = section(c["section"].as_str().expect("section"));
        let h = c["height_m"].as_f64().expect("h");
        let p = c["axial_load_kn"].as_f64().expect("p") * 1e3;
        let m = p / rockfrag_dynamics::STANDARD_GRAVITY_M_S2;
        let rec = rockfrag_motions::read_record(
            &root().join("crates/motions/data/fema-p695").join(c["record"].as_str().expect("record")),
        )
        .expect("record")
        .scaled(c["scale"].as_f64().expect("scale"))
        .expect("scaled");
        let gm = GroundMotion::new(rec.dt_s(), rec.accel_m_s2().to_vec()).expect("motion");
        let fs = sec.fibre_section(FIBRE_LAYERS).expect("fibres");
        let (col, _) =
            rockfrag_dynamics::calibrate_sdof(&fs, h, m, p, c["zeta"].as_f64().expect("zeta")).expect("sdof");
        let s = rockfrag_dynamics::simulate_fixed_base(&col, &gm, 0.0).expect("sdof run");
        let d = c["drift_ratio"].as_f64().expect("drift");
        println!(
            "{} x {}: OpenSees {:.4}, calibrated SDOF {:.4} (ratio {:.2}){}",
            c["record"],
            c["scale"],
            d,
            s.drift_ratio,
            s.drift_ratio / d,
            if s.collapsed { ", SDOF collapsed" } else { "" }
        );
        if d <= 0.06 || s.drift_ratio <= 0.06 {
            ratios.push(s.drift_ratio / d);
            drifts.push(d);
        }
    }
    // ARCHITECTURE.md's figures (issue 44: the SDOF column with the fibre column's own
    // damping coefficient and its uncracked branch): a median ratio of 1.00, 0.87-1.09
    // below 2.5 % drift, up to 1.42 (the two near-fault pulses at 3-4 %); 1.08, 0.8-1.4
    // and up to 2.0 with the bilinear backbone and the damping ratio at w_n before.
    let below_3: Vec<f64> = ratios.iter().zip(&drifts).filter(|(_, d)| **d < 0.025).map(|(r, _)| *r).collect();
    ratios.sort_by(f64::total_cmp);
    let med = ratios[ratios.len() / 2];
    assert!((0.97..=1.03).contains(&med), "median SDOF / OpenSees {med}: {ratios:?}");
    assert!(below_3.len() >= 7 && below_3.iter().all(|r| (0.85..=1.1).contains(r)), "{below_3:?}");
    assert!(ratios.iter().all(|r| (0.85..=1.5).contains(r)), "{ratios:?}");
}

/// Every bridge of the 1000-bridge default population (issue 18, section 4) has a fibre
/// column that carries its deck (a positive lateral stiffness after gravity, P-Delta on).
#[test]
fn every_bridge_of_a_1000_bridge_population_has_a_fibre_column() {
    let mut cfg = rockfrag_sampling::PopulationConfig::study_default();
    cfg.n = 1000;
    let pop = rockfrag_sampling::sample_population(&cfg).expect("population");
    assert_eq!(pop.bridges.len(), 1000);
    for b in &pop.bridges {
        let s = rockfrag_sampling::column_section(&b.sample, &cfg.assumptions);
        let fs = s.fibre_section(FIBRE_LAYERS).expect("fibre section");
        let p = &b.props;
        let col = FibreColumn::new(&fs, p.he_m, p.axial_load_n, ColumnOptions::default())
            .unwrap_or_else(|e| panic!("bridge {}: {e}", b.sample.bridge_id));
        assert!(p.axial_load_n < fs.squash_load_n());
        assert!(col.lateral_stiffness_n_m() > 0.0);
    }
}

/// The default 24 strips against 80 (a converged section) on the three example
/// sections, pushed to 6 % drift with P-Delta under their axial load: the base shear at
/// every step after the peak, where strips crush one by one, 1.4-2.5 % apart on average
/// and 0.1-1.6 % at 6 % drift, with single steps up to 9.5 % (where one section has
/// crushed a strip that the other has not yet); the peaks within 0.04 % (measured,
/// printed; the bounds below leave a small margin).
#[test]
fn strips_converge_to_a_fine_section() {
    for (rel, h, p_kn) in [
        ("examples/sections/circular_1p5m.ron", 8.0, 6000.0),
        ("examples/sections/rectangular_1p2x1p8m.ron", 6.0, 8000.0),
        ("examples/sections/oblong_2p4x1p2m.ron", 12.0, 9000.0),
    ] {
        let sec = section(rel);
        let run = |layers: usize| {
            let fs = sec.fibre_section(layers).expect("fibres");
            pushover(&fs, h, p_kn * 1e3, 0.06, 60, ColumnOptions::default()).expect("pushover")
        };
        let (coarse, fine) = (run(FIBRE_LAYERS), run(80));
        let peak = |v: &[rockfrag_dynamics::PushoverPoint]| {
            v.iter()
                .enumerate()
                .fold((0, 0.0f64), |b, (i, p)| if p.base_shear_n > b.1 { (i, p.base_shear_n) } else { b })
        };
        let ((ic, pc), (_, pf)) = (peak(&coarse), peak(&fine));
        let post = coarse[ic..]
            .iter()
            .zip(&fine[ic..])
            .map(|(c, f)| (c.base_shear_n - f.base_shear_n).abs() / f.base_shear_n.abs())
            .fold(0.0f64, f64::max);
        let diffs: Vec<f64> = coarse[ic..]
            .iter()
            .zip(&fine[ic..])
            .map(|(c, f)| (c.base_shear_n - f.base_shear_n).abs() / f.base_shear_n.abs())
            .collect();
        let mean = diffs.iter().sum::<f64>() / diffs.len() as f64;
        let last = diffs[diffs.len() - 1];
        eprintln!(
            "{rel}: peak {:.3} %, post-peak worst {:.2} %, mean {:.2} %, at 6 % drift {:.2} %",
            100.0 * (pc / pf - 1.0),
            100.0 * post,
            100.0 * mean,
            100.0 * last
        );
        assert!((pc / pf - 1.0).abs() < 1e-3, "{rel}: peak {pc} vs {pf}");
        assert!(mean < 0.03 && last < 0.02 && post < 0.10, "{rel}: post-peak {mean} mean, {last} last, {post} worst");
    }
}
