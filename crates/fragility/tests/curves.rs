//! Fragility curves of the paper's model set: Eqs. (5)-(7), Monte Carlo vs closed form,
//! and the Eq. (15) discrepancy.
use approx::assert_relative_eq;
use rockfrag_fragility::*;

/// The criteria read exactly (no tolerance) at every level.
const EXACT: DecisionRule = DecisionRule { tolerance: 0.0, data_range: None };

#[test]
fn paper_models_by_monte_carlo_agree_with_the_closed_form() {
    let pgvs = pgv_levels(0.05, 2.0, 12).unwrap();
    let models = ModelSet::paper();
    let caps = Capacities::default();
    let case = SampleCase::default();
    let n = 200_000;
    let cf = fragility_curves(&models, &caps, &case, &pgvs, Method::ClosedForm).unwrap();
    for common in [true, false] {
        let mc =
            fragility_curves(&models, &caps, &case, &pgvs, Method::MonteCarlo { samples: n, seed: 3, common }).unwrap();
        for (a, b) in mc.iter().zip(&cf) {
            let se = |p: f64| (p * (1.0 - p) / n as f64).sqrt().max(1.0 / n as f64);
            for (x, y) in [(a.p_cd_fc, b.p_cd_fc), (a.p_cd_r, b.p_cd_r), (a.p_id_r, b.p_id_r)] {
                assert!((x - y).abs() <= 4.0 * se(y), "{x} vs {y}");
            }
            for k in 0..4 {
                assert!((a.asbuilt[k] - b.asbuilt[k]).abs() <= 4.0 * se(b.asbuilt[k]));
            }
            // Eqs. (5)-(7) written out from the paper (P(R|U) = 1 - P(O|U); a column
            // that overturns is completely damaged and has impacted).
            let (pu, pou) = (a.p_uplift, a.p_overturn_given_uplift);
            let pc = (1.0 - pu) * a.p_cd_fc + pu * (1.0 - pou) * a.p_cd_r + pu * pou;
            let pi = pu * (1.0 - pou) * a.p_id_r + pu * pou;
            assert_relative_eq!(a.p_column, pc, max_relative = 1e-14);
            assert_relative_eq!(a.p_impact, pi, max_relative = 1e-14);
            assert_relative_eq!(a.p_overturn, pu * pou, max_relative = 1e-14);
        }
    }
}

#[test]
fn eqs_5_to_7_by_hand_at_one_level() {
    // Hand calculation at PGV = 0.5 m/s for the Fig. 21 bridge (alpha = pi/15, f_r = 1.1).
    let g = 9.80665f64;
    let a = std::f64::consts::PI / 15.0;
    let pgv = 0.5;
    let eta_u = 8.51 + 3.33 * (pgv / (g * a.tan())).ln();
    let eta_o = 1.50 + 3.92 * (1.1 * pgv / (g * a.tan())).ln();
    let pu = 1.0 / (1.0 + (-eta_u).exp());
    let po = 1.0 / (1.0 + (-eta_o).exp());
    let p = fragility_curves(
        &ModelSet::paper(),
        &Capacities::default(),
        &SampleCase::default(),
        &[pgv],
        Method::ClosedForm,
    )
    .unwrap()[0];
    assert_relative_eq!(p.p_uplift, pu, max_relative = 1e-12);
    assert_relative_eq!(p.p_overturn_given_uplift, po, max_relative = 1e-12);
    assert_relative_eq!(p.p_overturn, pu * po, max_relative = 1e-12);
    let pc = (1.0 - pu) * p.p_cd_fc + pu * (1.0 - po) * p.p_cd_r + pu * po;
    assert_relative_eq!(p.p_column, pc, max_relative = 1e-12);
    // Eq. (6): P_I = P(U) P(R|U) P(ID|R) + P(U) P(O|U).
    let pi = pu * (1.0 - po) * p.p_id_r + pu * po;
    assert_relative_eq!(p.p_impact, pi, max_relative = 1e-12);
    // Overturning is counted as an impact too, so P_I exceeds P_O where P(R|U) P(ID|R) > 0.
    assert!(p.p_impact > p.p_overturn);
}

#[test]
fn eq_15_as_printed_and_corrected() {
    // Median as-built drift at PGV = 0.25 m/s for the Fig. 21 bridge: about 10 % as
    // printed, about 0.4 % with the omega_p term's sign flipped (issue text; an elastic
    // estimate S_d / H_e with S_v ~ PGV gives PGV / (w_n H_e) = 0.3 %).
    let case = SampleCase::default();
    let sc = case.scenario(0.25);
    let printed = ModelSet::paper().drift_asbuilt.ln_moments(&sc, "x").unwrap().0.exp();
    let fixed = ModelSet::paper_corrected().drift_asbuilt.ln_moments(&sc, "x").unwrap().0.exp();
    assert!((0.08..0.13).contains(&printed), "{printed}");
    assert!((0.003..0.005).contains(&fixed), "{fixed}");
    assert_relative_eq!(case.he_m(), 7.93, max_relative = 2e-3);
}

#[test]
fn design_sweep_and_bad_input() {
    let pi = std::f64::consts::PI;
    let alphas: Vec<f64> = (0..=20).map(|i| pi / 30.0 + (pi / 8.0 - pi / 30.0) * i as f64 / 20.0).collect();
    let pgvs = pgv_levels(0.05, 2.0, 40).unwrap();
    let caps = Capacities::default();
    // Section 5's criteria evaluated here from each alpha's curves: the largest
    // P_O - P(DS4) and P_C - P(DS1) over the PGV range, admissible when both are <= 0,
    // and the range from the smallest to the largest admissible alpha. With the models
    // as printed every alpha of the sweep is admissible for the Fig. 21 bridge; with the
    // corrected Eq. (15) none is (the study's "none"): both outcomes are checked.
    for (models, all) in [(ModelSet::paper(), true), (ModelSet::paper_corrected(), false)] {
        let (pts, range) =
            alpha_sweep(&models, &caps, &SampleCase::default(), &alphas, &pgvs, Method::ClosedForm, &EXACT).unwrap();
        assert_eq!(pts.len(), 21);
        let mut admissible = Vec::new();
        for (p, &a) in pts.iter().zip(&alphas) {
            let c = SampleCase { alpha_rad: a, ..SampleCase::default() };
            let curve = fragility_curves(&models, &caps, &c, &pgvs, Method::ClosedForm).unwrap();
            let mo = curve.iter().map(|q| q.p_overturn - q.asbuilt[3]).fold(f64::NEG_INFINITY, f64::max);
            let mc = curve.iter().map(|q| q.p_column - q.asbuilt[0]).fold(f64::NEG_INFINITY, f64::max);
            assert_eq!((p.alpha_rad, p.max_overturn_excess, p.max_column_excess), (a, mo, mc));
            assert_eq!(p.admissible, mo <= 0.0 && mc <= 0.0, "{} alpha {a}", models.name);
            if p.admissible {
                admissible.push(a);
            }
        }
        assert_eq!(range, admissible.first().map(|&lo| (lo, *admissible.last().unwrap())));
        assert_eq!(admissible.len(), if all { alphas.len() } else { 0 }, "{}: {admissible:?}", models.name);
        // Wider footings overturn less.
        assert!(pts.windows(2).all(|w| w[1].max_overturn_excess <= w[0].max_overturn_excess + 1e-12));
    }
    assert!(matches!(ModelSet::builtin("nope"), Err(FragilityError::UnknownModelSet(_))));
    let e = ModelSet::from_ron("ModelSet(name: \"x\",\n notes: 3)", "m.ron").unwrap_err().to_string();
    assert!(e.contains("m.ron") && e.contains("line 2"), "{e}");
    let e = ModelSet::from_ron("ModelSet(name: \"x\",\n nots: \"y\")", "m.ron").unwrap_err().to_string();
    assert!(e.contains("unknown field `nots`") && e.contains("line 2") && e.ends_with("did you mean `notes`?"), "{e}");
    // The default model set is the default study's refit, shipped with the crate.
    assert_eq!(ModelSet::study().name, "study_paper_form");
    assert!(ModelSet::paper().is_paper_as_printed() && !ModelSet::study().is_paper_as_printed());
    let bad = SampleCase { alpha_rad: 2.0, ..SampleCase::default() };
    assert!(fragility_curves(&ModelSet::paper(), &Capacities::default(), &bad, &[0.1], Method::ClosedForm).is_err());
    assert!(pgv_levels(-1.0, 1.0, 3).is_err());
    let mc0 = Method::MonteCarlo { samples: 0, seed: 1, common: true };
    assert!(fragility_curves(&ModelSet::paper(), &Capacities::default(), &SampleCase::default(), &[0.1], mc0).is_err());
    // A model needing PGA on a scenario without it.
    let mut m = ModelSet::paper();
    m.p_uplift.eta.terms.push((Predictor::LnPgaOverGTanA, 1.0));
    let e =
        fragility_curves(&m, &Capacities::default(), &SampleCase::default(), &[0.1], Method::ClosedForm).unwrap_err();
    assert!(e.to_string().contains("pga_m_s2"), "{e}");
    // Round trip through RON.
    let text = ModelSet::paper().to_ron();
    assert_eq!(ModelSet::from_ron(&text, "t").unwrap(), ModelSet::paper());
}

/// Every parameter of a case is checked at its boundary (cargo-mutants found the checks
/// untested): alpha in the open interval (0, pi/2), every other parameter positive and
/// finite; the error names the parameter.
#[test]
fn sample_case_is_checked_at_every_boundary() {
    let ok = SampleCase::default();
    assert!(ok.validate().is_ok());
    let named = |c: SampleCase, what: &str| {
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains(what), "{e}");
        let e = fragility_curves(&ModelSet::paper(), &Capacities::default(), &c, &[0.1], Method::ClosedForm)
            .unwrap_err()
            .to_string();
        assert!(e.contains(what), "{e}");
    };
    for a in [0.0, -0.1, std::f64::consts::FRAC_PI_2, 2.0, f64::NAN, f64::INFINITY] {
        named(SampleCase { alpha_rad: a, ..ok }, "alpha_rad");
    }
    assert!(SampleCase { alpha_rad: 1e-6, ..ok }.validate().is_ok());
    assert!(SampleCase { alpha_rad: std::f64::consts::FRAC_PI_2 - 1e-9, ..ok }.validate().is_ok());
    for v in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        named(SampleCase { fr_rad_s: v, ..ok }, "fr_rad_s");
        named(SampleCase { omega_n_rad_s: v, ..ok }, "omega_n_rad_s");
        named(SampleCase { zeta: v, ..ok }, "zeta");
        named(SampleCase { omega_p_rad_s: v, ..ok }, "omega_p_rad_s");
        named(SampleCase { omega_v_rad_s: v, ..ok }, "omega_v_rad_s");
        named(SampleCase { cav2_m_s: v, ..ok }, "cav2_m_s");
    }
    assert!(SampleCase { zeta: 1e-9, cav2_m_s: 1e-9, ..ok }.validate().is_ok());
}

/// `CurvePoint::values` is in the order of `CurvePoint::COLUMNS` (the CSV of
/// `rockfrag fragility` and of Python's `fragility` is built from the two).
#[test]
fn curve_point_values_follow_the_columns() {
    let p = CurvePoint {
        pgv_m_s: 1.0,
        p_uplift: 2.0,
        p_overturn_given_uplift: 3.0,
        p_cd_fc: 4.0,
        p_cd_r: 5.0,
        p_id_r: 6.0,
        p_column: 7.0,
        p_impact: 8.0,
        p_overturn: 9.0,
        asbuilt: [10.0, 11.0, 12.0, 13.0],
    };
    let want = [
        ("pgv_m_s", 1.0),
        ("p_uplift", 2.0),
        ("p_overturn_given_uplift", 3.0),
        ("p_cd_fc", 4.0),
        ("p_cd_r", 5.0),
        ("p_id_r", 6.0),
        ("p_column", 7.0),
        ("p_impact", 8.0),
        ("p_overturn", 9.0),
        ("asbuilt_ds1", 10.0),
        ("asbuilt_ds2", 11.0),
        ("asbuilt_ds3", 12.0),
        ("asbuilt_ds4", 13.0),
    ];
    let got: Vec<(&str, f64)> = CurvePoint::COLUMNS.iter().copied().zip(p.values()).collect();
    assert_eq!(got, want.to_vec());
}

/// PGV levels log-spaced from FROM to TO (by hand: 0.1, sqrt(0.1), 1), one level for
/// N = 1, and every bad bound refused.
#[test]
fn pgv_levels_by_hand_and_bad_bounds() {
    let v = pgv_levels(0.1, 1.0, 3).unwrap();
    assert_eq!(v.len(), 3);
    for (a, b) in v.iter().zip([0.1, 0.1f64.sqrt(), 1.0]) {
        assert!((a / b - 1.0).abs() < 1e-15, "{a} vs {b}");
    }
    let v = pgv_levels(0.02, 2.0, 5).unwrap();
    for (i, x) in v.iter().enumerate() {
        assert!((x / (0.02 * 10f64.powf(i as f64 * 0.5)) - 1.0).abs() < 1e-14, "{i}: {x}");
    }
    assert_eq!(pgv_levels(0.3, 3.0, 1).unwrap(), vec![0.3]);
    assert_eq!(pgv_levels(0.3, 0.3, 4).unwrap(), vec![0.3; 4]);
    for (a, b, n) in [
        (0.0, 1.0, 3),
        (-0.1, 1.0, 3),
        (f64::NAN, 1.0, 3),
        (0.5, 0.4, 3),
        (0.1, f64::NAN, 3),
        (0.1, f64::INFINITY, 3),
        (0.1, 1.0, 0),
    ] {
        assert!(pgv_levels(a, b, n).is_err(), "{a}:{b}:{n}");
    }
    // A bad level in a list given directly is refused too.
    for bad in [0.0, -0.2, f64::NAN, f64::INFINITY] {
        let e = fragility_curves(
            &ModelSet::paper(),
            &Capacities::default(),
            &SampleCase::default(),
            &[0.1, bad],
            Method::ClosedForm,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("pgv_m_s"), "{e}");
    }
}

/// Common random numbers (the default Monte Carlo): every level uses the same variates,
/// so a repeated level gives the same estimate and the estimates rise with PGV exactly
/// (the demand's median rises with PGV, the capacities' variates are fixed). With
/// independent streams a repeated level is a fresh estimate.
#[test]
fn common_random_numbers_across_levels() {
    let models = ModelSet::paper();
    let caps = Capacities::default();
    let case = SampleCase::default();
    let mc = |common: bool, pgvs: &[f64]| {
        fragility_curves(&models, &caps, &case, pgvs, Method::MonteCarlo { samples: 2000, seed: 5, common }).unwrap()
    };
    let same = mc(true, &[0.5, 0.5]);
    assert_eq!(same[0], same[1]);
    let fresh = mc(false, &[0.5, 0.5]);
    assert_ne!(fresh[0].p_cd_fc, fresh[1].p_cd_fc);
    let close: Vec<f64> = (0..200).map(|i| 0.5 + 1e-4 * i as f64).collect();
    let rising = mc(true, &close);
    assert!(rising.windows(2).all(|w| w[1].p_cd_fc >= w[0].p_cd_fc && w[1].asbuilt[0] >= w[0].asbuilt[0]));
    let noisy = mc(false, &close);
    assert!(noisy.windows(2).any(|w| w[1].p_cd_fc < w[0].p_cd_fc), "independent streams should be noisy");
}

/// The sweep's grid: evenly spaced from lo to hi (by hand), lo alone for one value, none
/// for zero; the study's range is the paper's pi/30 to pi/8 (section 5, Fig. 21) in 46
/// values, steps of (pi/8 - pi/30) / 45.
#[test]
fn alpha_grid_by_hand_and_the_papers_range() {
    let g = alpha_grid(0.1, 0.5, 5);
    for (a, b) in g.iter().zip([0.1, 0.2, 0.3, 0.4, 0.5]) {
        assert!((a - b).abs() < 1e-15, "{a} vs {b}");
    }
    assert_eq!(alpha_grid(0.2, 0.4, 1), vec![0.2]);
    assert!(alpha_grid(0.2, 0.4, 0).is_empty());
    let pi = std::f64::consts::PI;
    assert_eq!(DESIGN_ALPHA_RANGE_RAD, (pi / 30.0, pi / 8.0));
    assert_eq!(DESIGN_ALPHA_COUNT, 46);
    let g = alpha_grid(DESIGN_ALPHA_RANGE_RAD.0, DESIGN_ALPHA_RANGE_RAD.1, DESIGN_ALPHA_COUNT);
    assert!((g[1] - g[0] - (pi / 8.0 - pi / 30.0) / 45.0).abs() < 1e-15);
    assert_eq!((g[0], g[45]), (pi / 30.0, pi / 8.0));
}
