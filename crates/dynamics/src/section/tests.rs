//! Tests of the fibre section (`section`).

use super::*;

fn materials() -> (Concrete04, Concrete04, Steel02) {
    let ec = 27e9;
    (
        Concrete04::new(-40e6, -0.004, -0.015, ec).unwrap(),
        Concrete04::new(-30e6, -0.002, -0.005, ec).unwrap(),
        Steel02::study(420e6, 200e9, 0.01).unwrap(),
    )
}

/// Bars evenly on a circle of radius `r`.
fn ring(n: usize, r: f64, a: f64) -> Vec<(f64, f64)> {
    (0..n).map(|i| (r * (2.0 * std::f64::consts::PI * i as f64 / n as f64).sin(), a)).collect()
}

/// Elastic stiffness of a circular section against its closed form: the concrete
/// circle E_c pi D^2 / 4 and E_c pi D^4 / 64, plus the bars E_s A_b and
/// E_s sum A_b y_b^2 (the strips lump their own second moment: 0.1 % at 40 layers).
#[test]
fn circular_elastic_stiffness_is_the_closed_form() {
    let (core, cover, steel) = materials();
    let (d, a_b) = (1.2, 0.000_819);
    let bars = ring(20, 0.5, a_b);
    let s = FibreSection::circular(d, 0.55, &bars, &core, &cover, &steel, 40).unwrap();
    let k = s.initial_tangent();
    let pi = std::f64::consts::PI;
    let ea = 27e9 * pi * d * d / 4.0 + 200e9 * 20.0 * a_b;
    let ei = 27e9 * pi * d.powi(4) / 64.0 + 200e9 * bars.iter().map(|(y, a)| a * y * y).sum::<f64>();
    assert!((k[0][0] - ea).abs() < 1e-12 * ea, "{} {ea}", k[0][0]);
    assert!((k[1][1] - ei).abs() < 1e-3 * ei, "{} {ei}", k[1][1]);
    assert!(k[0][1].abs() < 1e-9 * ei, "symmetric section: no coupling ({})", k[0][1]);
    // A small curvature about a small compression (every fibre compressed, the
    // materials still linear) gives M = EI kappa (concrete carries no tension).
    let mut s = s;
    let r = s.trial(-1e-7, 1e-9);
    assert!((r.moment_nm - k[1][1] * 1e-9).abs() < 1e-3 * k[1][1] * 1e-9, "{r:?}");
}

/// A rectangle's elastic stiffness: E_c b h and E_c b h^3 / 12 (plus the bars).
#[test]
fn rectangular_elastic_stiffness_is_the_closed_form() {
    let (core, cover, steel) = materials();
    let bars = vec![(0.4, 0.001), (-0.4, 0.001)];
    let s = FibreSection::rectangular(1.0, 0.6, 0.05, &bars, &core, &cover, &steel, 50).unwrap();
    let k = s.initial_tangent();
    let ei = 27e9 * 0.6 / 12.0 + 200e9 * 2.0 * 0.001 * 0.16;
    assert!((k[0][0] - (27e9 * 0.6 + 200e9 * 0.002)).abs() < 1e-9 * k[0][0]);
    assert!((k[1][1] - ei).abs() < 5e-4 * ei, "{} {ei}", k[1][1]);
}

/// The tangent is the derivative of the response (central differences), in the
/// nonlinear range (cover crushing, core on its descending branch, bars yielded).
#[test]
fn the_tangent_is_the_derivative() {
    let (core, cover, steel) = materials();
    let s0 = FibreSection::circular(1.0, 0.45, &ring(16, 0.4, 0.0008), &core, &cover, &steel, 30).unwrap();
    for (e0, kap) in [(-0.001, 0.004), (-0.0005, 0.012), (0.0002, 0.02)] {
        let mut s = s0.clone();
        let r = s.trial(e0, kap);
        let (he, hk) = (1e-8, 1e-8);
        let f = |e: f64, k: f64| {
            let mut t = s0.clone();
            let x = t.trial(e, k);
            (x.axial_n, x.moment_nm)
        };
        let (np, mp) = f(e0 + he, kap);
        let (nm, mm) = f(e0 - he, kap);
        let (nkp, mkp) = f(e0, kap + hk);
        let (nkm, mkm) = f(e0, kap - hk);
        let num =
            [[(np - nm) / (2.0 * he), (nkp - nkm) / (2.0 * hk)], [(mp - mm) / (2.0 * he), (mkp - mkm) / (2.0 * hk)]];
        let scale = [r.tangent[0][0].abs(), r.tangent[1][1].abs()];
        for i in 0..2 {
            for j in 0..2 {
                let sc = (scale[i] * scale[j]).sqrt();
                assert!(
                    (num[i][j] - r.tangent[i][j]).abs() < 1e-3 * sc,
                    "{e0} {kap} [{i}][{j}]: {num:?} {:?}",
                    r.tangent
                );
            }
        }
    }
}

/// Moment-curvature cycles at a constant 10 % axial load: every cycle dissipates
/// energy (the loop's area is positive) and the second of two identical cycles
/// retraces the first within 2 % of the peak moment once the loop has stabilised.
#[test]
fn cyclic_moment_curvature_dissipates_and_closes() {
    let (core, cover, steel) = materials();
    let mut s = FibreSection::circular(1.2, 0.55, &ring(20, 0.5, 0.000_819), &core, &cover, &steel, 40).unwrap();
    let p = -0.10 * 40e6 * std::f64::consts::PI * 0.36;
    let kmax = 0.01;
    let cycle: Vec<f64> = (0..=160).map(|k| kmax * (2.0 * std::f64::consts::PI * k as f64 / 160.0).sin()).collect();
    let mut e = 0.0;
    let mut prev = (0.0, 0.0);
    let mut loops = Vec::new();
    for c in 0..3 {
        let (mut w, mut at) = (0.0, Vec::new());
        for &k in &cycle[1..] {
            let (e1, r) = s.solve_axial(p, k, e).unwrap();
            s.commit();
            e = e1;
            w += 0.5 * (r.moment_nm + prev.1) * (k - prev.0);
            prev = (k, r.moment_nm);
            at.push(r.moment_nm);
        }
        assert!(w > 0.0, "cycle {c}: dissipated {w}");
        loops.push(at);
    }
    let peak = loops[2].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let gap = loops[1].iter().zip(&loops[2]).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(gap < 0.02 * peak, "{gap} of {peak}");
    // Axial equilibrium held at every step.
    let r = s.trial(e, prev.0);
    assert!((r.axial_n - p).abs() < 1e-6 * p.abs());
}

#[test]
fn a_core_outside_the_section_is_refused() {
    let (core, cover, steel) = materials();
    let e = FibreSection::circular(1.0, 0.6, &[], &core, &cover, &steel, 20).unwrap_err().to_string();
    assert!(e.contains("core_radius_m = 0.6"), "{e}");
}
