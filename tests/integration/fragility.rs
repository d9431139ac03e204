//! Fragility curves of the paper's model set: Eqs. (5)-(7), Monte Carlo vs closed form,
//! and the Eq. (15) discrepancy.
use approx::assert_relative_eq;
use rockfrag_fragility::*;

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
            // Eqs. (5)-(7) from the components.
            let (pc, pi, po) = total_probability(a.p_uplift, a.p_overturn_given_uplift, a.p_cd_fc, a.p_cd_r, a.p_id_r);
            assert_eq!((pc, pi, po), (a.p_column, a.p_impact, a.p_overturn));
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
    let (pts, _range) = alpha_sweep(
        &ModelSet::paper_corrected(),
        &Capacities::default(),
        &SampleCase::default(),
        &alphas,
        &pgvs,
        Method::ClosedForm,
    )
    .unwrap();
    assert_eq!(pts.len(), 21);
    // Overturning excess falls as alpha grows (wider footings overturn less).
    assert!(pts.last().unwrap().max_overturn_excess <= pts[0].max_overturn_excess);
    assert!(matches!(ModelSet::builtin("nope"), Err(FragilityError::UnknownModelSet(_))));
    let e = ModelSet::from_ron("ModelSet(name: \"x\",\n notes: 3)", "m.ron").unwrap_err().to_string();
    assert!(e.contains("m.ron") && e.contains("line 2"), "{e}");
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
