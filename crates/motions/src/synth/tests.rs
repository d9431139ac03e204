//! Tests of the stochastic simulation (`synth`).

use super::*;

/// The published correlation matrices are positive definite: their Cholesky factors
/// reproduce them without a diagonal shift.
#[test]
fn published_correlations_factor_exactly() {
    fn check<const N: usize>(rho: &[[f64; N]; N]) {
        let l = crate::select::cholesky_dyn(&rho.iter().map(|r| r.to_vec()).collect::<Vec<_>>());
        for i in 0..N {
            for j in 0..N {
                let v: f64 = (0..N).map(|k| l[i][k] * l[j][k]).sum();
                assert!((v - rho[i][j]).abs() < 1e-12, "({i}, {j}): {v} vs {}", rho[i][j]);
            }
        }
    }
    check(&near_fault_tables::CORR_PULSE);
    check(&near_fault_tables::CORR_NOPULSE);
    check(&far_field::RHO);
}

#[test]
fn gamma_quantile_inverts_statrs_cdf() {
    for k in [0.3, 1.0, 2.7, 8.0, 150.0] {
        let g = Gamma::new(k, 1.0).unwrap();
        for p in [1e-4, 0.05, 0.45, 0.95, 0.9999] {
            let x = gamma_quantile(k, p);
            assert!((g.cdf(x) - p).abs() < 1e-10, "k {k} p {p}: x {x} cdf {}", g.cdf(x));
        }
    }
}

#[test]
fn gamma_modulation_hits_its_times() {
    let (k, l) = gamma_shape_for(10.8, 19.8).unwrap();
    let g = Gamma::new(k, l).unwrap();
    assert!((g.inverse_cdf(0.45) - 10.8).abs() < 1e-6);
    assert!((g.inverse_cdf(0.95) - g.inverse_cdf(0.05) - 19.8).abs() < 1e-6);
}

#[test]
fn power_exp_modulation_fit_reproduces_targets() {
    let m = PowerExpModulation::fit(4.05, 7.3, 16.7).unwrap();
    assert!((m.time_at(0.05) - 4.05).abs() < 0.05, "{m:?}");
    assert!((m.time_at(0.30) - 7.3).abs() < 0.05);
    assert!((m.time_at(0.95) - 20.75).abs() < 0.05);
}

#[test]
fn pulse_has_no_residual_displacement() {
    let p = PulseParameters { vp_m_s: 0.8, tp_s: 2.3, gamma: 2.4, nu_phase: 0.3, t_max_s: 6.0 };
    let dt = 1e-4;
    let n = (12.0 / dt) as usize;
    let (mut v, mut d, mut vprev) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (vel, _) = near_fault::pulse_velocity_acceleration(&p, i as f64 * dt);
        d += 0.5 * (vel + vprev) * dt;
        vprev = vel;
        v = vel;
    }
    assert_eq!(v, 0.0);
    assert!(d.abs() < 1e-6, "residual displacement {d}");
    // The acceleration is the derivative of the velocity.
    let (v1, a) = near_fault::pulse_velocity_acceleration(&p, 5.5);
    let (v2, _) = near_fault::pulse_velocity_acceleration(&p, 5.5 + 1e-7);
    assert!(((v2 - v1) / 1e-7 - a).abs() < 1e-4 * a.abs().max(1.0));
}

#[test]
fn pulse_period_of_a_pure_pulse() {
    for (tp, g, nu) in [(1.5, 2.2, 0.1), (3.0, 2.9, 0.8), (0.8, 2.5, 1.6)] {
        let p = PulseParameters { vp_m_s: 0.5, tp_s: tp, gamma: g, nu_phase: nu, t_max_s: 8.0 };
        let dt = 0.005;
        let v: Vec<f64> = (0..4000).map(|i| near_fault::pulse_velocity_acceleration(&p, i as f64 * dt).0).collect();
        let est = pulse_period_from_velocity(&v, dt).unwrap();
        assert!((est / tp - 1.0).abs() < 0.01, "T_p {tp}: {est}");
    }
}

#[test]
fn double_exponential_inverse_is_the_cdf_inverse() {
    // CDF of the density c e^{b x} (lb <= x < 0), c e^{-a x} (x >= 0), at x.
    let (a, b, c, lb) = (17.095, 6.7729, 4.8512, -2.0);
    let cdf = |x: f64| {
        if x < 0.0 {
            c / b * ((b * x).exp() - (b * lb).exp())
        } else {
            c / b * (1.0 - (b * lb).exp()) + c / a * (1.0 - (-a * x).exp())
        }
    };
    for nu in [-2.0, -0.5, 0.0, 0.4, 1.5] {
        let x = FromNormal.double_exponential(nu, a, b, c, lb);
        assert!((cdf(x) - FromNormal.phi(nu)).abs() < 1e-9, "nu {nu}: x {x}");
    }
}
