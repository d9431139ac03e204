//! `rockfrag_study::assess` checked against independent calls: every observed fraction
//! of `assess.csv` recomputed from the dynamics crate's own analyses of the same scaled
//! records (`simulate_rocking`, `simulate_fibre_column`, the calls `rockfrag simulate`
//! makes) and the capacities convolved by hand (statrs' normal CDF); the decision read
//! from the fitted curves; bad stripes refused before any analysis.

use rockfrag_dynamics::{
    ColumnOptions, GroundMotion, ResponseClass, RockingOptions, simulate_fibre_column, simulate_rocking,
};
use rockfrag_motions::{ImOptions, IntensityMeasures, Record, embedded_suite};
use rockfrag_study::assess::bridge::BridgeSpec;
use rockfrag_study::assess::options::{AssessOptions, parse_alphas};
use rockfrag_study::assess::{assess, output};
use rockfrag_study::config::Stripes;
use statrs::distribution::{ContinuousCDF, Normal};

fn records(n: usize) -> (Vec<Record>, Vec<IntensityMeasures>) {
    let all = embedded_suite().unwrap();
    // Spread over the suite: far field and near field.
    let recs: Vec<Record> = (0..n).map(|i| all[i * all.len() / n].record.clone()).collect();
    let ims = recs.iter().map(|r| IntensityMeasures::compute(r, &ImOptions::default()).unwrap()).collect();
    (recs, ims)
}

fn phi(x: f64) -> f64 {
    Normal::standard().cdf(x)
}

#[test]
fn every_fraction_equals_independent_analyses_of_the_scaled_records() {
    let (recs, ims) = records(3);
    let bridge = BridgeSpec::fig21().unwrap().prepare().unwrap();
    let opts = AssessOptions {
        stripes: Stripes { levels: vec![0.3, 1.2], ..Stripes::parse("pgv:0.3:1.2:2").unwrap() },
        alphas: parse_alphas("pi/20:pi/10:2").unwrap(),
        bootstrap: 0,
        rocking_tail_s: 10.0,
        ..AssessOptions::with_defaults()
    };
    let a = assess(bridge.clone(), "test", &recs, &ims, &opts, None, &|| {}).unwrap();
    assert_eq!(a.rows.len(), 4);
    let fs = bridge.spec.column.fibre_section(rockfrag_sampling::FIBRE_LAYERS).unwrap();
    let c1 = |d: f64, m: f64| if d > 0.0 { phi((d / m).ln() / 0.35) } else { 0.0 };
    for row in &a.rows {
        let level = row.im;
        let (mut n, mut fc, mut rk, mut ov, mut pc, mut pi, mut ds1, mut ds4, mut col) =
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let mut out = 0;
        for (r, im) in recs.iter().zip(&ims) {
            let s = level / im.pgv_m_s;
            if !(0.2..=5.0).contains(&s) {
                out += 1;
                continue;
            }
            let sc = r.scaled(s).unwrap();
            let m = GroundMotion::new(sc.dt_s(), sc.accel_m_s2().to_vec()).unwrap();
            let rb = bridge.rocking(row.alpha_rad, false).unwrap();
            let ro = simulate_rocking(&rb, &m, &RockingOptions { tail_s: 10.0, ..Default::default() }).unwrap();
            let ab = simulate_fibre_column(
                &fs,
                bridge.spec.he_m,
                bridge.spec.deck_mass_kg,
                bridge.axial_load_n,
                bridge.spec.zeta,
                &m,
                5.0,
                ColumnOptions::hinge(bridge.spec.column.plastic_hinge_length_m(bridge.spec.he_m)),
            )
            .unwrap();
            n += 1.0;
            match ro.class {
                ResponseClass::FullContact => fc += 1.0,
                ResponseClass::Rocking => rk += 1.0,
                ResponseClass::Overturned => ov += 1.0,
            }
            let over = ro.class == ResponseClass::Overturned;
            pc += if over { 1.0 } else { c1(ro.drift_ratio, 0.007) };
            pi += match ro.class {
                ResponseClass::Overturned => 1.0,
                ResponseClass::Rocking => c1(ro.theta_ratio, 0.25),
                ResponseClass::FullContact => 0.0,
            };
            let d = if ab.collapsed { ab.drift_ratio.max(0.15) } else { ab.drift_ratio };
            ds1 += if ab.collapsed { 1.0 } else { c1(d, 0.007) };
            ds4 += if ab.collapsed { 1.0 } else { c1(d, 0.05) };
            col += f64::from(u8::from(ab.collapsed));
        }
        assert_eq!(row.out_of_range, out);
        assert_eq!(row.analysed as f64, n);
        let eq = |x: f64, y: f64, what: &str| {
            assert!((x - y / n).abs() <= 1e-12 * (1.0 + x.abs()), "{what}: {x} against {}", y / n)
        };
        eq(row.full_contact, fc, "full contact");
        eq(row.rocking, rk, "rocking");
        eq(row.overturned, ov, "overturned");
        eq(row.p_o, ov, "p_o");
        eq(row.p_c, pc, "p_c");
        eq(row.p_i, pi, "p_i");
        eq(row.asbuilt[0], ds1, "ds1");
        eq(row.asbuilt[3], ds4, "ds4");
        eq(row.asbuilt_collapsed, col, "collapsed");
    }
    // The CSV carries the rows in the documented columns.
    let csv = output::assess_csv(&a);
    assert!(csv.starts_with(
        "alpha_rad,level,im,analysed,out_of_range,full_contact,rocking,overturned,p_o,p_c,p_i,asbuilt_ds1,asbuilt_ds2,asbuilt_ds3,asbuilt_ds4,asbuilt_collapsed"
    ));
    assert_eq!(csv.lines().count(), 5);
    assert!(output::curves_csv(&a).starts_with("mode,alpha_rad,median,beta,median_lo,median_hi,beta_lo,beta_hi"));
}

/// The decision's probabilities are the fitted curves: at every alpha the overturning
/// margin is the largest of P_O(x) - P_DS4(x) over the criteria's IMs.
#[test]
fn the_decision_reads_the_fitted_curves() {
    let (recs, ims) = records(8);
    let bridge = BridgeSpec::fig21().unwrap().prepare().unwrap();
    let opts = AssessOptions {
        stripes: Stripes::parse("pgv:0.2:1.6:4").unwrap(),
        alphas: parse_alphas("pi/25:pi/10:3").unwrap(),
        asbuilt: rockfrag_study::config::AsBuiltModel::Sdof,
        bootstrap: 10,
        rocking_tail_s: 10.0,
        ..AssessOptions::with_defaults()
    };
    let a = assess(bridge, "test", &recs, &ims, &opts, None, &|| {}).unwrap();
    let c = &a.main_curves;
    for (k, r) in a.decisions[0].rows.iter().enumerate() {
        let best = a
            .criteria_ims
            .iter()
            .map(|&x| {
                let ds4 = (0..4).map(|j| c.asbuilt[j].probability(&a.levels, x)).fold(1.0, f64::min);
                c.rocking[k][1].probability(&a.levels, x) - ds4
            })
            .fold(f64::NEG_INFINITY, f64::max);
        approx::assert_relative_eq!(r.overturn.max_excess, best, epsilon = 1e-12);
    }
    let b = a.bootstrap.as_ref().unwrap();
    assert_eq!(b.replicates, 10);
    assert!(b.admissible_share.iter().all(|s| (0.0..=1.0).contains(s)));
    // Deterministic: the same inputs give the same curves, byte for byte.
    let again = assess(a.bridge.clone(), "test", &recs, &ims, &opts, None, &|| {}).unwrap();
    assert_eq!(output::curves_csv(&a), output::curves_csv(&again));
}

#[test]
fn stripes_no_record_reaches_are_refused_before_any_analysis() {
    let (recs, ims) = records(3);
    let bridge = BridgeSpec::fig21().unwrap().prepare().unwrap();
    let opts = AssessOptions { stripes: Stripes::parse("pgv:30:40:2").unwrap(), ..AssessOptions::with_defaults() };
    let e = assess(bridge, "test", &recs, &ims, &opts, None, &|| panic!("an analysis ran")).unwrap_err().to_string();
    assert!(e.contains("level 0 (30 m/s) needs scale factors outside [0.2, 5]"), "{e}");
}
