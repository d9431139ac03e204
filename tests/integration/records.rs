//! Record reading and IMs on genuine files, against independent tools.
use approx::assert_relative_eq;
use proptest::prelude::*;
use rockfrag_motions::{
    ImOptions, IntensityMeasures, STANDARD_GRAVITY_M_S2, SeriesKind, SpectrumGrid, parse_peer_series, read_record,
    read_series,
};
use std::path::PathBuf;

fn samples_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../crates/motions/tests/data/at2-samples")
}

#[test]
fn every_sample_parses_with_its_npts() {
    // NPTS and DT as printed in each file's header (see SOURCES.md).
    let expected = [
        ("IELC180.AT2", 4000, 0.01, SeriesKind::Acceleration),
        ("IELC180.DT2", 4000, 0.01, SeriesKind::Displacement),
        ("NIS090.AT2", 4096, 0.01, SeriesKind::Acceleration),
        ("RSN15_KERN_TAF021.AT2", 5435, 0.01, SeriesKind::Acceleration),
        ("RSN6_IMPVALL.I_I-ELC180.AT2", 5372, 0.01, SeriesKind::Acceleration),
        ("RSN8883_14383980_13849090.AT2", 16396, 0.005, SeriesKind::Acceleration),
        ("RSN95_MANAGUA_A-ESO090.AT2", 9139, 0.005, SeriesKind::Acceleration),
        ("elCentro_Peknold.AT2", 1559, 0.02, SeriesKind::Acceleration),
    ];
    for (name, npts, dt, kind) in expected {
        let s = read_series(&samples_dir().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.values_si.len(), npts, "{name}");
        assert_relative_eq!(s.dt_s, dt, max_relative = 1e-12);
        assert_eq!(s.kind, kind, "{name}");
    }
    // The DT2 companion is in cm: its first value .3299551E+00 cm is 3.299551e-3 m.
    let d = read_series(&samples_dir().join("IELC180.DT2")).unwrap();
    assert_relative_eq!(d.values_si[0], 0.3299551e-2, max_relative = 1e-12);
}

#[test]
fn ims_match_independent_tools() {
    // Reference values: tools/reference/ims_reference.py with eqsig 1.2.17 (spectra by its
    // Nigam-Jennings routine, CAV, Arias as a rectangle sum), numpy 2.4.6 trapezoids and
    // pyrotd 0.6.1 (frequency-domain Sa). Tolerances: 0.5 % for PGA, PGV, Sa; 1 % for the
    // rest (the acceptance); pyrotd's band-limited interpolation differs from the
    // piecewise-linear one by up to 0.6 % at 0.2 s, so it is held to 1 %.
    let text = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../crates/motions/tests/data/reference_ims.json"),
    )
    .unwrap();
    let refs: serde_json::Value = serde_json::from_str(&text).unwrap();
    let recs = refs["records"].as_object().unwrap();
    assert!(recs.len() >= 5);
    for (name, r) in recs {
        let rec = read_record(&samples_dir().join(name)).unwrap();
        let m = IntensityMeasures::compute(&rec, &ImOptions::default()).unwrap();
        let f = |k: &str| r[k].as_f64().unwrap();
        assert_relative_eq!(m.pga_g, f("pga_g"), max_relative = 5e-3);
        assert_relative_eq!(m.pgv_m_s, f("pgv_m_s"), max_relative = 5e-3);
        // eqsig reads the peak off the samples: at dt = 0.02 s (elCentro_Peknold) that is
        // 3 % low at 0.2 s, see `coarse_record_peak_between_samples`.
        if rec.dt_s() <= 0.01 {
            assert_relative_eq!(m.sa_0p2_g, f("sa_0p2_g_eqsig"), max_relative = 5e-3);
            assert_relative_eq!(m.sa_1p0_g, f("sa_1p0_g_eqsig"), max_relative = 5e-3);
        }
        // pyrotd's band-limited (FFT) interpolation departs further from the linear one at
        // dt = 0.02 s: 1.3 % at 1.0 s for elCentro_Peknold.
        let tol_fd = if rec.dt_s() <= 0.01 { 1e-2 } else { 2e-2 };
        assert_relative_eq!(m.sa_0p2_g, f("sa_0p2_g_pyrotd"), max_relative = tol_fd);
        assert_relative_eq!(m.sa_1p0_g, f("sa_1p0_g_pyrotd"), max_relative = tol_fd);
        for (ours, key) in [
            (m.pgd_m, "pgd_m"),
            (m.cav_m_s, "cav_m_s"),
            (m.cad_m, "cad_m"),
            (m.arias_m_s, "arias_m_s"),
            (m.iv_m2_s, "iv_m2_s"),
        ] {
            assert_relative_eq!(ours, f(key), max_relative = 1e-2);
        }
        // omega_p and omega_v are arg-maxima on the study's 200-period grid. rockfrag finds
        // each oscillator's peak between samples; the reference is eqsig's spectrum of the
        // record linearly refined 10 times (so that it sees those peaks too). rockfrag's
        // frequency must be the reference's, or a near-tie in the reference's own
        // spectrum: its ordinate there within 0.5 % of the reference's peak.
        let grid = SpectrumGrid::study_default();
        for (ours, key, ord_key) in [
            (m.omega_p_rad_s, "omega_p_refined_rad_s", "psa_refined_g"),
            (m.omega_v_rad_s, "omega_v_refined_rad_s", "psv_refined_m_s"),
        ] {
            let ord: Vec<f64> = r[ord_key].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
            assert_eq!(ord.len(), grid.periods_s().len());
            let i = grid
                .periods_s()
                .iter()
                .position(|t| (2.0 * std::f64::consts::PI / t / ours - 1.0).abs() < 1e-12)
                .unwrap_or_else(|| panic!("{name} {key}: {ours} rad/s is not a grid frequency"));
            let peak = ord.iter().cloned().fold(0.0, f64::max);
            assert!(
                ours == f(key) || ord[i] >= 0.995 * peak,
                "{name} {key}: rockfrag {ours} rad/s (reference ordinate {:.4} of the peak), reference {}",
                ord[i] / peak,
                f(key)
            );
        }
        // CAV_2 and the exceedance time at 0.1 g on the piecewise-linear record, against
        // numpy on the record refined 100 times (an independent discretisation).
        let (c2, te) = (f("cav2_0p1g_refined_m_s"), f("t_exceed_0p1g_refined_s"));
        assert!((m.cav2_m_s - c2).abs() <= 5e-3 * c2.max(1e-3), "{name}: {} vs {c2}", m.cav2_m_s);
        assert!((m.t_exceed_s - te).abs() <= 5e-3 * te.max(1e-2), "{name}: {} vs {te}", m.t_exceed_s);
    }
}

#[test]
fn coarse_record_peak_between_samples() {
    // elCentro_Peknold is sampled at 0.02 s: its sampled Sa(0.2 s) is 0.7925 g, while the
    // continuous peak (eqsig 1.2.17 on the record linearly refined 20 times) is
    // 0.82021 g, and pyrotd 0.6.1 (frequency domain) gives 0.81736 g.
    let rec = read_record(&samples_dir().join("elCentro_Peknold.AT2")).unwrap();
    let m = IntensityMeasures::compute(&rec, &ImOptions::default()).unwrap();
    assert_relative_eq!(m.sa_0p2_g, 0.8202137, max_relative = 2e-3);
    assert_relative_eq!(m.sa_1p0_g, 0.4550914, max_relative = 1e-3);
}

#[test]
fn scaling_scales_every_amplitude_im() {
    let rec = read_record(&samples_dir().join("NIS090.AT2")).unwrap();
    let base = IntensityMeasures::compute(&rec, &ImOptions::default()).unwrap();
    let s = IntensityMeasures::compute(&rec.scaled(1.7).unwrap(), &ImOptions::default()).unwrap();
    assert_relative_eq!(s.pga_g, 1.7 * base.pga_g, max_relative = 1e-12);
    assert_relative_eq!(s.sa_1p0_g, 1.7 * base.sa_1p0_g, max_relative = 1e-12);
    assert_relative_eq!(s.arias_m_s, 1.7 * 1.7 * base.arias_m_s, max_relative = 1e-12);
    assert_relative_eq!(s.omega_v_rad_s, base.omega_v_rad_s, max_relative = 1e-12);
    assert!(rec.scaled(0.0).is_err());
    assert!(base.pga_g * STANDARD_GRAVITY_M_S2 > 4.0);
}

fn real_file() -> String {
    std::fs::read_to_string(samples_dir().join("IELC180.AT2")).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn parser_never_panics_on_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..2000)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = parse_peer_series(&text, "fuzz.AT2");
    }

    #[test]
    fn parser_never_panics_on_mutated_real_file(pos in 0usize..400, len in 0usize..40, junk in "[ -~\n]{0,12}") {
        let mut text = real_file();
        text.truncate(60_000);
        let start = pos.min(text.len());
        let end = (start + len).min(text.len());
        if text.is_char_boundary(start) && text.is_char_boundary(end) {
            text.replace_range(start..end, &junk);
        }
        match parse_peer_series(&text, "mutated.AT2") {
            Ok(s) => prop_assert!(s.values_si.iter().all(|v| v.is_finite()) && s.dt_s > 0.0),
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}
