//! rockfrag's BSSA14 and ASK14 against pygmm 0.8.0 (Kottke), an independent
//! implementation of both models (`tools/reference/gmm_pygmm_check.py` wrote
//! `tests/data/gmm_pygmm.json`): every tabulated PSA period, PGA, PGV and eight periods
//! between table rows, for eight scenarios that exercise each term of the models.
//!
//! Tolerance: 1e-9 relative on medians and sigmas (the target is 1e-3; both
//! codes evaluate the same expressions, and the test prints the worst difference it met:
//! 1.9e-15 for BSSA14 and 1.8e-15 for ASK14 in 2352 values). One known difference is checked
//! exactly instead: for T >= 3 s ASK14 sets V_1 = 800 m/s (the paper, and Baker's
//! ask_2014_active.m), pygmm keeps its 0.5-3 s formula, 1500 (T/0.5)^-0.35 = 801.18 m/s
//! at 3 s and beyond; on a site with V_s30 > 800 m/s (the M 8 scenario at 1000 m/s)
//! V_s30* = V_1, so ln Sa differs by a10 ln(800 / V_1,pygmm) (b = 0 at these periods).
use rockfrag_motions::gmm::{Gmm, GmmScenario, Im, Mechanism};
use serde_json::Value;

fn reference() -> Value {
    serde_json::from_str(include_str!("../data/gmm_pygmm.json")).unwrap()
}

fn scenario(v: &Value) -> GmmScenario {
    let f = |k: &str| v[k].as_f64().unwrap();
    GmmScenario {
        magnitude: f("magnitude"),
        rrup_km: f("rrup_km"),
        rjb_km: f("rjb_km"),
        rx_km: f("rx_km"),
        vs30_m_s: f("vs30_m_s"),
        ztor_km: f("ztor_km"),
        dip_deg: f("dip_deg"),
        mechanism: v["mechanism"].as_str().unwrap().parse::<Mechanism>().unwrap(),
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// ln(rockfrag / pygmm) of ASK14's Sa at `t` for V_s30 > 800 m/s (see the module docs):
/// a10 (ASK14 Table 4, T = 3, 4, 5, 6, 7.5, 10 s) times ln(800 / V_1,pygmm), interpolated
/// in ln T as both codes do between table rows.
fn ask14_v1_shift(t: f64, vs30: f64) -> f64 {
    const A10: [(f64, f64); 6] = [(3.0, -0.95), (4.0, -0.95), (5.0, -0.93), (6.0, -0.91), (7.5, -0.87), (10.0, -0.80)];
    let v1_pygmm = 1500.0 * 6f64.powf(-0.35);
    if t <= 2.0 || vs30 <= 800.0 {
        return 0.0;
    }
    let at = |a10: f64| a10 * (800.0 / v1_pygmm.min(vs30)).ln();
    if t < 3.0 {
        // Between the 2 s row (no shift) and the 3 s row.
        return (t / 2.0).ln() / 1.5f64.ln() * at(A10[0].1);
    }
    let k = A10.iter().position(|(p, _)| *p >= t - 1e-9).unwrap();
    if (A10[k].0 - t).abs() < 1e-9 {
        return at(A10[k].1);
    }
    let ((t0, a0), (t1, a1)) = (A10[k - 1], A10[k]);
    let w = (t / t0).ln() / (t1 / t0).ln();
    at(a0) + w * (at(a1) - at(a0))
}

#[test]
fn bssa14_and_ask14_match_pygmm() {
    let r = reference();
    assert_eq!(r["pygmm"], "0.8.0");
    let scenarios = r["scenarios"].as_array().unwrap();
    assert_eq!(scenarios.len(), 8);
    for (name, gmm) in [("BSSA14", Gmm::Bssa14), ("ASK14", Gmm::Ask14)] {
        let mut worst = (0.0f64, String::new());
        let mut compared = 0;
        let mut shifted = 0;
        for sc in scenarios {
            let s = scenario(sc);
            let m = &sc["models"][name];
            let mut check = |what: String, got: f64, want: f64| {
                let e = rel(got, want);
                assert!(e < 1e-9, "{name} {what} at {s:?}: rockfrag {got}, pygmm {want} (rel {e:.2e})");
                if e > worst.0 {
                    worst = (e, what);
                }
                compared += 1;
            };
            let pga = gmm.predict(&s, Im::Pga).unwrap();
            check("PGA".into(), pga.median, m["pga_g"].as_f64().unwrap());
            check("sigma PGA".into(), pga.ln_std, m["ln_std_pga"].as_f64().unwrap());
            let pgv = gmm.predict(&s, Im::Pgv).unwrap();
            check("PGV".into(), pgv.median, m["pgv_m_s"].as_f64().unwrap());
            check("sigma PGV".into(), pgv.ln_std, m["ln_std_pgv"].as_f64().unwrap());
            let periods = m["periods_s"].as_array().unwrap();
            for (k, t) in periods.iter().enumerate() {
                let t = t.as_f64().unwrap();
                let p = gmm.predict(&s, Im::Sa(t)).unwrap();
                let want = m["psa_g"][k].as_f64().unwrap();
                let shift = if gmm == Gmm::Ask14 { ask14_v1_shift(t, s.vs30_m_s) } else { 0.0 };
                if shift != 0.0 {
                    let d = (p.median / want).ln() - shift;
                    assert!(d.abs() < 1e-9, "ASK14 Sa({t} s) at V_s30 {}: off the V_1 shift by {d:e}", s.vs30_m_s);
                    shifted += 1;
                    check(format!("Sa({t} s), V_1 shift removed"), p.median / shift.exp(), want);
                } else {
                    check(format!("Sa({t} s)"), p.median, want);
                }
                check(format!("sigma Sa({t} s)"), p.ln_std, m["ln_std_psa"][k].as_f64().unwrap());
            }
        }
        // Every tabulated period of the model is in the reference.
        let n_tab = gmm.periods_s().len();
        assert_eq!(compared, 8 * (4 + 2 * (n_tab + 8)), "{name}");
        // ASK14: T = 3, 4, 5, 6, 7.5, 10 and 2.5, 3.5, 8 s of the 1000 m/s scenario.
        assert_eq!(shifted, if gmm == Gmm::Ask14 { 9 } else { 0 }, "{name}");
        eprintln!("{name}: {compared} values, worst relative difference {:.2e} ({})", worst.0, worst.1);
    }
}

/// The reference's scenarios exercise what they claim: nonlinear site response (V_s30
/// below V_lin), a hanging-wall site of a dipping reverse fault (the ASK14 median is
/// larger than on the footwall), and both sides of the ASK14 magnitude hinges.
#[test]
fn reference_scenarios_exercise_each_term() {
    let r = reference();
    let sc: Vec<GmmScenario> = r["scenarios"].as_array().unwrap().iter().map(scenario).collect();
    assert!(sc.iter().any(|s| s.vs30_m_s < 330.0), "a soft site for ASK14's nonlinear branch");
    assert!(sc.iter().any(|s| s.mechanism == Mechanism::Reverse && s.dip_deg < 90.0 && s.rx_km > 0.0));
    assert!(sc.iter().any(|s| s.mechanism == Mechanism::Normal && s.rx_km < 0.0));
    assert!(sc.iter().any(|s| s.magnitude < 5.0) && sc.iter().any(|s| s.magnitude > 7.5));
    let hw = sc.iter().find(|s| s.mechanism == Mechanism::Reverse).unwrap();
    let fw = GmmScenario { rx_km: -hw.rx_km, ..*hw };
    let (a, b) = (Gmm::Ask14.predict(hw, Im::Sa(0.2)).unwrap(), Gmm::Ask14.predict(&fw, Im::Sa(0.2)).unwrap());
    assert!(a.median > 1.1 * b.median, "hanging wall {} vs footwall {}", a.median, b.median);
}

/// The conditional spectrum (BSSA14, M 7, 15 km, 600 m/s, T* = 1 s, epsilon = 1.5)
/// against pygmm 0.8.0's calc_cond_mean_spectrum and a numpy conditional covariance
/// (`tools/reference/cms_reference.py`); rockfrag's covariance is the target's
/// conditional correlation times its conditional deviations, as `select` uses it.
/// Measured agreement: below 1e-12 absolute in ln units.
#[test]
fn conditional_spectrum_matches_pygmm_and_numpy() {
    use rockfrag_motions::gmm::conditional_spectrum;
    let r: Value = serde_json::from_str(include_str!("../data/cms_reference.json")).unwrap();
    let f = |k: &str| r[k].as_f64().unwrap();
    let v = |k: &str| -> Vec<f64> { r[k].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect() };
    let s = GmmScenario::vertical_strike_slip(f("magnitude"), f("rrup_km"), f("vs30_m_s"));
    let periods = v("periods_s");
    let cs = conditional_spectrum(Gmm::Bssa14, &s, f("t_star_s"), f("epsilon"), &periods).unwrap();
    assert_eq!(cs.periods_s, periods, "T* = 1 s is among the periods: nothing added");
    let (mean, sd) = (v("mean_ln_sa_g"), v("sd_ln_sa"));
    let cov = r["cond_cov"].as_array().unwrap();
    for i in 0..periods.len() {
        assert!((cs.mean_ln_sa_g[i] - mean[i]).abs() < 1e-12, "mean at {} s", periods[i]);
        assert!((cs.sd_ln_sa[i] - sd[i]).abs() < 1e-12, "sd at {} s", periods[i]);
        for j in 0..periods.len() {
            let want = cov[i].as_array().unwrap()[j].as_f64().unwrap();
            let got = cs.correlation(i, j) * cs.sd_ln_sa[i] * cs.sd_ln_sa[j];
            assert!((got - want).abs() < 1e-12, "cov({}, {}): {got} vs {want}", periods[i], periods[j]);
        }
    }
}
