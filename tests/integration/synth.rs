//! Stochastic simulation against what rockfrag did not produce: NGA-West2 ground-motion
//! model medians (pygmm 0.8.0, `tools/reference/gmm_reference.py`), the models' own
//! predictive equations, and the sampled pulse periods.
use rayon::prelude::*;
use rockfrag_motions::integrate::velocity_displacement;
use rockfrag_motions::synth::{
    Fault, PulseChoice, Scenario, SimulatedMotion, SynthModel, SynthOptions, far_field, pulse_period_from_velocity,
    significant_duration_s, simulate,
};
use rockfrag_motions::{BaselineCorrection, ResponseSpectrum, STANDARD_GRAVITY_M_S2, SpectrumGrid};

fn reference() -> serde_json::Value {
    serde_json::from_str(include_str!("../data/gmm_reference.json")).unwrap()
}

fn sims(s: &Scenario, n: usize, seed: u64) -> Vec<SimulatedMotion> {
    (0..n as u64)
        .into_par_iter()
        .map(|i| simulate(s, &format!("m{i}"), seed, i, &SynthOptions::default()).unwrap())
        .collect()
}

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    (m, (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt())
}

/// ln of [PGV, PSA(0.2), PSA(1), PSA(3)] of each motion.
fn ln_ims(ms: &[SimulatedMotion]) -> Vec<[f64; 4]> {
    let grid = SpectrumGrid::new(vec![0.2, 1.0, 3.0], 0.05).unwrap();
    ms.par_iter()
        .map(|m| {
            let r = &m.record;
            let (v, _) = velocity_displacement(r.accel_m_s2(), r.dt_s(), BaselineCorrection::None);
            let pgv = v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            let sp = ResponseSpectrum::compute(r, &grid);
            let psa: Vec<f64> = sp.psa_m_s2.iter().map(|a| a / STANDARD_GRAVITY_M_S2).collect();
            [pgv.ln(), psa[0].ln(), psa[1].ln(), psa[2].ln()]
        })
        .collect()
}

/// Median ratios simulated / GMM (mean of BSSA14 and ASK14 in ln) for PGV, PSA(0.2 s),
/// PSA(1 s), PSA(3 s), and the simulated ln standard deviations against the GMMs'.
#[test]
fn simulated_medians_against_nga_west2_models() {
    let r = reference();
    let mut worst = 0.0f64;
    let mut report = String::new();
    for sc in r["scenarios"].as_array().unwrap() {
        let model = SynthModel::parse(sc["model"].as_str().unwrap()).unwrap();
        let (m, rr, vs) =
            (sc["magnitude"].as_f64().unwrap(), sc["rrup_km"].as_f64().unwrap(), sc["vs30_m_s"].as_f64().unwrap());
        let s = Scenario { pulse: PulseChoice::Auto, ..Scenario::new(model, m, rr, vs, Fault::StrikeSlip) };
        let ims = ln_ims(&sims(&s, 120, 2024));
        let gmm = |k: &str, i: usize| -> (f64, f64) {
            let (mut mu, mut sd) = (0.0, 0.0);
            for g in ["BSSA14", "ASK14"] {
                let e = &sc["gmm"][g];
                if i == 0 {
                    mu += e["pgv_m_s"].as_f64().unwrap().ln() / 2.0;
                    sd += e["ln_std_pgv"].as_f64().unwrap() / 2.0;
                } else {
                    mu += e[k][i - 1].as_f64().unwrap().ln() / 2.0;
                    sd += e["ln_std_psa"][i - 1].as_f64().unwrap() / 2.0;
                }
            }
            (mu, sd)
        };
        report += &format!("{} M{m} R{rr}:", model.name());
        for (i, name) in ["PGV", "PSA0.2", "PSA1", "PSA3"].iter().enumerate() {
            let col: Vec<f64> = ims.iter().map(|x| x[i]).collect();
            let (mu, sd) = mean_sd(&col);
            let (gm, gs) = gmm("psa_g", i);
            let ratio = (mu - gm).exp();
            report += &format!(" {name} x{ratio:.2} (sd {sd:.2}/{gs:.2})");
            // The agreement ARCHITECTURE.md states (120 motions a scenario, so the ln
            // median has a standard error of about 0.06: the bounds sit about one
            // standard error outside the measured extremes). Near fault: within a factor
            // 1.45 of the NGA-West2 median at every IM (measured 0.76-1.38). Far field
            // (firm ground): within [0.42, 1.5] (measured 0.45-1.42); the model's Arias
            // intensity grows by exp(0.60) per magnitude unit, less than the data behind
            // the NGA-West2 models, so it falls below them towards M 7.6 (x0.45-0.63 at
            // M 7.6, 60 km), which is what the published predictive equations give. The
            // spread of ln PSA is the GMMs' total sigma within 0.15 for both.
            let (lo, hi) = match model {
                SynthModel::NearFault => (1.0 / 1.45, 1.45),
                SynthModel::FarField => (0.42, 1.5),
            };
            assert!(ratio > lo && ratio < hi, "{} M{m} R{rr} {name}: x{ratio:.2}\n{report}", model.name());
            assert!((sd - gs).abs() < 0.15, "{} M{m} R{rr} {name}: sd {sd:.2} vs {gs:.2}", model.name());
            worst = worst.max((mu - gm).abs());
        }
        report += "\n";
    }
    eprintln!("{report}");
    // Every scenario and IM was checked above; the worst is the far-field low end.
    assert!(worst > 0.0 && worst < (1.0f64 / 0.42).ln(), "worst |ln ratio| {worst}\n{report}");
}

/// Standard normal quantile.
fn norm_ppf(p: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, Normal};
    Normal::standard().inverse_cdf(p)
}

/// The sampled parameters follow the model's own predictive equations: the median of
/// I_a is exp(mu_Ia) of the lognormal marginal at the scenario's mean, the transformed
/// I_a and D_5-95 have the published standard deviations and correlation.
#[test]
fn far_field_parameters_follow_the_predictive_equations() {
    use rockfrag_motions::synth::far_field;
    use statrs::distribution::{Beta, ContinuousCDF};
    let s = Scenario::new(SynthModel::FarField, 7.0, 30.0, 760.0, Fault::Reverse);
    // The predictive equations evaluated by hand for M 7.0, R_rup 30 km, V_s30 760 m/s,
    // reverse (F = 1), with the published coefficients (Rezaeian, Zhong and Zareian 2015,
    // GMSV toolkit): nu_1 (I_a) = b0 + b1 M/7 + b2 F + b3 ln(R/25) + b4 ln(V/750), nu_2
    // (D_5-95) = b0 + b1 M + b2 F + b3 R + b4 V; total sds sqrt(sigma^2 + tau^2).
    let mu = [
        -2.2962 + 2.9440 * 1.0 - 0.0707 - 1.3564 * (30.0f64 / 25.0).ln() - 0.2654 * (760.0f64 / 750.0).ln(),
        -6.1946 + 0.9703 * 7.0 - 0.7034 + 0.0087 * 30.0 - 0.0007 * 760.0,
    ];
    let sd = [(0.5937f64.powi(2) + 0.2738f64.powi(2)).sqrt(), (0.5688f64.powi(2) + 0.4574f64.powi(2)).sqrt()];
    for i in 0..2 {
        assert!((far_field::normal_means(&s)[i] - mu[i]).abs() < 1e-12, "mu_{}", i + 1);
        assert!((far_field::total_sd()[i] - sd[i]).abs() < 1e-12, "sd_{}", i + 1);
    }
    let n = 4000;
    let mut rng = <rand::rngs::Xoshiro256PlusPlus as rand::SeedableRng>::seed_from_u64(5);
    let beta_d = Beta::new(1.1314, 2.4474).unwrap();
    let (mut v1, mut v2) = (Vec::new(), Vec::new());
    for _ in 0..n {
        let p = far_field::sample(&s, &mut rng).unwrap();
        // Back to the standard normal space: the marginals' inverse.
        v1.push(((p.arias_m_s / STANDARD_GRAVITY_M_S2).ln() + 4.8255) / 1.4318);
        v2.push(norm_ppf(beta_d.cdf((p.d5_95_s - 5.0) / 40.0)));
    }
    let (m1, s1) = mean_sd(&v1);
    let (m2, s2) = mean_sd(&v2);
    let se = |s: f64| 3.0 * s / (n as f64).sqrt();
    assert!((m1 - mu[0]).abs() < se(sd[0]), "nu1 mean {m1} vs {}", mu[0]);
    assert!((m2 - mu[1]).abs() < se(sd[1]), "nu2 mean {m2} vs {}", mu[1]);
    assert!((s1 / sd[0] - 1.0).abs() < 0.05 && (s2 / sd[1] - 1.0).abs() < 0.05, "sd {s1} {s2} vs {sd:?}");
    let r = v1.iter().zip(&v2).map(|(a, b)| (a - m1) * (b - m2)).sum::<f64>() / ((n - 1) as f64 * s1 * s2);
    // Published total-residual correlation of I_a and D_5-95: -0.3555 (se ~ 0.015).
    assert!((r + 0.3555).abs() < 0.05, "correlation {r}");
}

/// The simulated records realise their sampled parameters: Arias intensity (exactly
/// for the near-fault residual, which the model rescales; in expectation for the far
/// field, less the energy the high-pass filter removes) and D_5-95.
#[test]
fn simulated_motions_realise_their_parameters() {
    for (model, m, r, vs) in [(SynthModel::FarField, 7.0, 30.0, 760.0), (SynthModel::NearFault, 7.0, 10.0, 400.0)] {
        let s = Scenario { pulse: PulseChoice::No, ..Scenario::new(model, m, r, vs, Fault::StrikeSlip) };
        let ms = sims(&s, 80, 77);
        let (mut ia, mut d) = (Vec::new(), Vec::new());
        for x in &ms {
            let a = x.record.accel_m_s2();
            ia.push((rockfrag_motions::synth::arias_m_s(a, x.record.dt_s()) / x.params.arias_m_s).ln());
            d.push((significant_duration_s(a, x.record.dt_s(), 0.05, 0.95) / x.params.d5_95_s).ln());
        }
        let (mi, si) = mean_sd(&ia);
        let (md, _) = mean_sd(&d);
        match model {
            SynthModel::NearFault => assert!(mi.abs() < 1e-9 && si < 1e-9, "near-fault Ia ratio {mi} {si}"),
            SynthModel::FarField => assert!(mi.abs() < 0.12, "far-field realised / sampled Ia: exp({mi})"),
        }
        assert!(md.abs() < 0.12, "{}: realised / sampled D5-95 exp({md})", model.name());
    }
}

/// The pulse period read off the velocity trace of a pulse-like motion (pulse plus
/// residual noise) against the model's sampled T_p.
#[test]
fn pulse_period_recovered_from_velocity() {
    let s = Scenario {
        pulse: PulseChoice::Yes,
        ..Scenario::new(SynthModel::NearFault, 7.0, 5.0, 400.0, Fault::StrikeSlip)
    };
    let ms = sims(&s, 300, 11);
    let ratios: Vec<f64> = ms
        .par_iter()
        .map(|x| {
            let r = &x.record;
            let (v, _) = velocity_displacement(r.accel_m_s2(), r.dt_s(), BaselineCorrection::None);
            (pulse_period_from_velocity(&v, r.dt_s()).unwrap() / x.params.pulse.unwrap().tp_s).ln()
        })
        .collect();
    let mut sorted = ratios.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    let within = ratios.iter().filter(|r| r.abs() < 0.2f64.ln_1p()).count() as f64 / ratios.len() as f64;
    eprintln!("pulse period: median ratio {:.3}, share within 20 %: {within:.2}", median.exp());
    assert!(median.abs() < 0.1, "median T_p ratio {}", median.exp());
    // Issue 19's target: at least 90 % within 20 % (measured 0.91 on these 300 motions;
    // 0.77 before the residual's high-pass was made fourth order).
    assert!(within >= 0.9, "share within 20 %: {within}");
}

/// Velocity and displacement of every simulated motion end near rest.
#[test]
fn simulated_motions_end_at_rest() {
    for (model, r, vs) in [(SynthModel::FarField, 20.0, 760.0), (SynthModel::NearFault, 5.0, 400.0)] {
        let s = Scenario::new(model, 7.5, r, vs, Fault::Reverse);
        for x in sims(&s, 20, 3) {
            let rec = &x.record;
            let (v, d) = velocity_displacement(rec.accel_m_s2(), rec.dt_s(), BaselineCorrection::None);
            let peak = |s: &[f64]| s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let (ve, de) = (v.last().unwrap().abs(), d.last().unwrap().abs());
            assert!(ve < 0.01 * peak(&v), "{}: v_end {ve} of PGV {}", rec.name, peak(&v));
            assert!(de < 0.05 * peak(&d), "{}: d_end {de} of PGD {}", rec.name, peak(&d));
        }
    }
}

/// A set is the same whatever the thread count (one stream per motion).
#[test]
fn simulation_is_independent_of_threads() {
    let s = Scenario::new(SynthModel::NearFault, 7.0, 8.0, 400.0, Fault::StrikeSlip);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| sims(&s, 6, 9));
    let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap().install(|| sims(&s, 6, 9));
    assert_eq!(one, two);
}

#[test]
fn scenarios_outside_validity_are_refused() {
    let bad = [
        Scenario::new(SynthModel::FarField, 8.0, 40.0, 760.0, Fault::StrikeSlip),
        Scenario::new(SynthModel::FarField, 7.0, 5.0, 760.0, Fault::StrikeSlip),
        Scenario::new(SynthModel::FarField, 7.0, 40.0, 400.0, Fault::StrikeSlip),
        Scenario::new(SynthModel::NearFault, 7.0, 45.0, 400.0, Fault::StrikeSlip),
        Scenario::new(SynthModel::NearFault, f64::NAN, 5.0, 400.0, Fault::StrikeSlip),
        Scenario {
            pulse: PulseChoice::Yes,
            ..Scenario::new(SynthModel::FarField, 7.0, 40.0, 760.0, Fault::StrikeSlip)
        },
    ];
    for b in bad {
        let e = simulate(&b, "x", 1, 0, &SynthOptions::default()).unwrap_err().to_string();
        assert!(e.contains("scenario"), "{e}");
    }
    let e = far_field::MAGNITUDE_RANGE;
    assert_eq!(e, (6.0, 7.6));
}

/// The Shahi and Baker (2014) pulse probability, written out from the paper (and equal to
/// SimCenter smelt's independent `DabaghiDerKiureghian::simulate_pulse_type`):
/// strike-slip 1 / (1 + exp(0.457 + 0.126 R - 0.244 sqrt(s) + 0.013 theta)), other
/// mechanisms 1 / (1 + exp(0.304 + 0.072 R - 0.208 sqrt(d) + 0.021 phi)), R in km, s or d
/// in km, theta or phi in degrees; and the share of pulse-like motions that `auto`
/// simulates is that probability (binomial, 3.5 standard errors).
#[test]
fn shahi_baker_pulse_probability_by_hand_and_in_the_simulated_share() {
    let nf = |r: f64, fault: Fault, sd: f64, ang: f64| Scenario {
        pulse: PulseChoice::Auto,
        s_or_d_km: sd,
        theta_or_phi_deg: ang,
        ..Scenario::new(SynthModel::NearFault, 7.0, r, 400.0, fault)
    };
    let ss = nf(10.0, Fault::StrikeSlip, 20.0, 10.0);
    let hand_ss = 1.0 / (1.0 + (0.457 + 0.126 * 10.0 - 0.244 * 20f64.sqrt() + 0.013 * 10.0).exp());
    assert!((ss.pulse_probability() - hand_ss).abs() < 1e-15, "{} vs {hand_ss}", ss.pulse_probability());
    let rv = nf(5.0, Fault::Reverse, 9.0, 30.0);
    let hand_rv = 1.0 / (1.0 + (0.304f64 + 0.072 * 5.0 - 0.208 * 3.0 + 0.021 * 30.0).exp());
    assert!((rv.pulse_probability() - hand_rv).abs() < 1e-15, "{} vs {hand_rv}", rv.pulse_probability());
    // The choice overrides it; the far-field model has no pulse.
    assert_eq!(Scenario { pulse: PulseChoice::Yes, ..ss }.pulse_probability(), 1.0);
    assert_eq!(Scenario { pulse: PulseChoice::No, ..ss }.pulse_probability(), 0.0);
    assert_eq!(Scenario::new(SynthModel::FarField, 7.0, 20.0, 760.0, Fault::StrikeSlip).pulse_probability(), 0.0);
    // The simulated share at R = 5 km, s = 9 km (P about 0.40 strike-slip).
    let s = nf(5.0, Fault::StrikeSlip, 9.0, 0.0);
    let p = s.pulse_probability();
    let n = 200;
    let k = sims(&s, n, 31).iter().filter(|m| m.params.pulse.is_some()).count();
    let se = (p * (1.0 - p) / n as f64).sqrt();
    assert!((k as f64 / n as f64 - p).abs() < 3.5 * se, "{k} of {n} pulse-like against P = {p:.3}");
}

/// `--calibrate bssa14` (rockfrag_motions::synth::calibrate): on two far-field scenarios
/// where the published model falls below NGA-West2 (M 7.0 at 40 km and M 7.6 at 60 km,
/// 750 m/s), a fresh set of 100 calibrated motions (not the pilot's stream) has
/// lognormal medians of PGV and Sa(0.2, 1, 3 s) whose geometric-mean ratio to rockfrag's
/// BSSA14 (itself within 2e-15 of pygmm 0.8.0, `gmm.rs`) is 1 within exp(0.2) (the
/// pilot of 200 and this set of 100 each carry a sampling error: about 0.085 in the
/// difference), every IM within [0.6, 1.6]; before calibration the same set's ratio is
/// below 0.85. A calibrated motion is the uncalibrated one
/// times the amplitude factor, sample for sample.
#[test]
fn calibration_to_bssa14_removes_the_far_field_bias() {
    use rockfrag_motions::gmm::{Gmm, Im};
    use rockfrag_motions::synth::calibrate::{PERIODS_S, calibrate, gmm_scenario};
    for (m, r) in [(7.0, 40.0), (7.6, 60.0)] {
        let s = Scenario::new(SynthModel::FarField, m, r, 750.0, Fault::StrikeSlip);
        let c = calibrate(&s, Gmm::Bssa14, 11, &SynthOptions::default()).unwrap();
        assert!(c.amplitude_factor > 1.1, "M{m}: factor {}", c.amplitude_factor);
        let plain = sims(&s, 100, 2025);
        let cal: Vec<SimulatedMotion> = plain.iter().map(|x| x.clone().calibrated(&c).unwrap()).collect();
        let k = 17;
        let (a, b) = (plain[k].record.accel_m_s2(), cal[k].record.accel_m_s2());
        assert!(a.iter().zip(b).all(|(x, y)| *y == x * c.amplitude_factor), "a calibrated motion is a scaled one");
        assert_eq!(cal[k].arias_calibration, c.arias_factor());
        let gs = gmm_scenario(&s);
        let mut target = vec![Gmm::Bssa14.predict(&gs, Im::Pgv).unwrap().median.ln()];
        target.extend(PERIODS_S.iter().map(|t| Gmm::Bssa14.predict(&gs, Im::Sa(*t)).unwrap().median.ln()));
        for (set, calibrated) in [(&plain, false), (&cal, true)] {
            let ims = ln_ims(set);
            let ratios: Vec<f64> =
                (0..4).map(|i| (ims.iter().map(|x| x[i]).sum::<f64>() / ims.len() as f64 - target[i]).exp()).collect();
            let gm = (ratios.iter().map(|x| x.ln()).sum::<f64>() / 4.0).exp();
            eprintln!("M{m} R{r} calibrated {calibrated}: geometric mean {gm:.3}, per IM {ratios:.3?}");
            if calibrated {
                assert!(gm.ln().abs() < 0.2, "M{m}: calibrated geometric-mean ratio {gm}");
                assert!(ratios.iter().all(|x| (0.6..1.6).contains(x)), "M{m}: {ratios:?}");
            } else {
                assert!(gm < 0.85, "M{m}: the published model's ratio {gm}");
            }
        }
    }
    // The near-fault model is not calibrated.
    let nf = Scenario::new(SynthModel::NearFault, 7.0, 10.0, 400.0, Fault::StrikeSlip);
    assert!(calibrate(&nf, Gmm::Bssa14, 1, &SynthOptions::default()).unwrap_err().to_string().contains("far-field"));
}

/// The non-pulse near-fault spectral shape against BSSA14 (rockfrag's, within 2e-15 of
/// pygmm 0.8.0) at 0.2, 1 and 3 s for three scenarios, 100 motions each: the ratios of
/// the simulated lognormal medians to the model's, printed and bounded at the measured
/// values (ARCHITECTURE.md states them): 1.16-1.25 at 0.2 s, 0.70-0.83 at 1 s,
/// 0.84-1.00 at 3 s. The bounds leave about two standard errors of a 100-motion ln mean
/// (0.07) around the measured ranges.
#[test]
fn near_fault_non_pulse_spectral_shape_against_bssa14() {
    use rockfrag_motions::gmm::{Gmm, GmmScenario, Im};
    let mut report = String::new();
    let mut all = Vec::new();
    for (m, r, vs) in [(6.5, 10.0, 400.0), (7.0, 15.0, 400.0), (7.5, 20.0, 600.0)] {
        let s =
            Scenario { pulse: PulseChoice::No, ..Scenario::new(SynthModel::NearFault, m, r, vs, Fault::StrikeSlip) };
        let ims = ln_ims(&sims(&s, 100, 77));
        let gs = GmmScenario::vertical_strike_slip(m, r, vs);
        report += &format!("M{m} R{r} Vs{vs}:");
        let mut ratios = [0.0; 3];
        for (k, t) in [0.2, 1.0, 3.0].iter().enumerate() {
            let mean = ims.iter().map(|x| x[k + 1]).sum::<f64>() / ims.len() as f64;
            ratios[k] = (mean - Gmm::Bssa14.predict(&gs, Im::Sa(*t)).unwrap().median.ln()).exp();
            report += &format!(" Sa({t}) x{:.2}", ratios[k]);
        }
        report += "\n";
        all.push(ratios);
    }
    eprintln!("{report}");
    for r in &all {
        assert!((1.0..1.45).contains(&r[0]), "Sa(0.2 s)\n{report}");
        assert!((0.6..0.95).contains(&r[1]), "Sa(1 s)\n{report}");
        assert!((0.72..1.15).contains(&r[2]), "Sa(3 s)\n{report}");
    }
}

/// Issue 19: the near-fault pulse period against the model's own predictive equation
/// (the median of 4000 sampled T_p) and against the medians of Baker (2007) and Shahi
/// and Baker (2011) at M 6.0-7.5 (R_rup 5 km, V_s30 400 m/s, strike-slip, s = 0).
#[test]
fn pulse_period_against_its_equation_and_published_models() {
    use rockfrag_motions::synth::Scenario as S;
    use rockfrag_motions::synth::near_fault::{
        baker_2007_pulse_period_s, median_pulse_period_s, sample, shahi_baker_2011_pulse_period_s,
    };
    let mut prev: Option<f64> = None;
    // (M, model / Baker 2007, model / Shahi-Baker 2011) as measured by this test.
    let expected = [(6.0, 0.942, 0.911), (6.5, 0.756, 0.744), (7.0, 0.607, 0.608), (7.5, 0.487, 0.497)];
    for (m, vs_b07, vs_sb11) in expected {
        let s = S { pulse: PulseChoice::Yes, ..S::new(SynthModel::NearFault, m, 5.0, 400.0, Fault::StrikeSlip) };
        let eq = median_pulse_period_s(&s);
        let mut rng = <rand::rngs::Xoshiro256PlusPlus as rand::SeedableRng>::seed_from_u64(7);
        let mut tp: Vec<f64> = (0..4000).map(|_| sample(&s, true, &mut rng).unwrap().pulse.unwrap().tp_s).collect();
        tp.sort_by(f64::total_cmp);
        let sampled = tp[tp.len() / 2];
        let (b07, sb11) = (baker_2007_pulse_period_s(m), shahi_baker_2011_pulse_period_s(m));
        eprintln!(
            "M {m}: equation {eq:.2} s, sampled median {sampled:.2} s, Baker 2007 {b07:.2} s ({:.2}), Shahi-Baker 2011 {sb11:.2} s ({:.2})",
            eq / b07,
            eq / sb11
        );
        // The sampler reproduces its equation (the redraws of long pulses lower it a little).
        assert!((sampled / eq - 1.0).abs() < 0.06, "M {m}: sampled {sampled} against equation {eq}");
        assert!((eq / b07 - vs_b07).abs() < 2e-3, "M {m}: model / Baker 2007 = {}", eq / b07);
        assert!((eq / sb11 - vs_sb11).abs() < 2e-3, "M {m}: model / Shahi-Baker 2011 = {}", eq / sb11);
        if let Some(p) = prev {
            // d ln T_p / dM of the model: 0.670 (Baker 2007: 1.11; Shahi-Baker 2011: 1.075).
            assert!(((eq / p).ln() / 0.5 - 0.670).abs() < 1e-3, "slope {}", (eq / p).ln() / 0.5);
        }
        prev = Some(eq);
    }
}
