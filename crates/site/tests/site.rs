//! The site's targets against independent computations, its stripes against their
//! targets, determinism, and bad input.

use rockfrag_motions::gmm::{Gmm, GmmScenario};
use rockfrag_motions::synth::{Fault, Scenario, SynthModel, near_fault};
use rockfrag_portfolio::Rupture;
use rockfrag_site::pool::{PoolOptions, Recorded};
use rockfrag_site::stripes::{MATCH_P, StripeOptions, make_stripes};
use rockfrag_site::target::cs_given_pgv;
use rockfrag_site::{Site, SiteHazard};

fn reference() -> serde_json::Value {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/site_cs_reference.json");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn hayward() -> Rupture {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/portfolio/hayward_m7.xml");
    Rupture::read(&p).unwrap()
}

/// The conditional spectrum given PGV at M 7, 5.3 km, V_s30 360 m/s (vertical
/// strike-slip) against `tools/reference/site_cs_reference.py` (pygmm 0.8.0's BSSA14,
/// Bradley 2012 typed from the paper, pygmm's Baker-Jayaram 2008): epsilon, the
/// conditional mean and deviation and the conditional covariance at three levels. The
/// two interpolate BSSA14's table between periods alike (linear in ln T), so they agree
/// to round-off except where pygmm interpolates its sigma differently (1e-3 allowed).
#[test]
fn conditional_spectrum_given_pgv_against_pygmm() {
    let r = reference();
    let periods = floats(&r["periods_s"]);
    let sc = GmmScenario::vertical_strike_slip(7.0, 5.3, 360.0);
    for st in r["stripes"].as_array().unwrap() {
        let x = st["pgv_m_s"].as_f64().unwrap();
        let g = cs_given_pgv(Gmm::Bssa14, &sc, &periods, x).unwrap();
        let eps = st["epsilon"].as_f64().unwrap();
        assert!((g.epsilon - eps).abs() < 1e-6, "PGV {x}: epsilon {} against {eps}", g.epsilon);
        let (m, s) = (floats(&st["mean_ln_sa_g"]), floats(&st["sd_ln_sa"]));
        for k in 0..periods.len() {
            assert!((g.spectrum.mean_ln_sa_g[k] - m[k]).abs() < 1e-3, "PGV {x}, T {}: mean", periods[k]);
            assert!((g.spectrum.sd_ln_sa[k] - s[k]).abs() < 1e-3, "PGV {x}, T {}: sd", periods[k]);
            let c = floats(&st["cond_cov"][k]);
            for (j, cj) in c.iter().enumerate() {
                assert!((g.cov[k][j] - cj).abs() < 1e-3, "PGV {x}: cov[{k}][{j}] {} against {cj}", g.cov[k][j]);
            }
        }
    }
}

/// Shahi and Baker (2014)'s strike-slip pulse probability at 2, 10 and 30 km against the
/// published equation evaluated by the reference script.
#[test]
fn pulse_probability_against_shahi_baker_2014() {
    let r = reference();
    for p in r["pulse"].as_array().unwrap() {
        let s = Scenario {
            s_or_d_km: p["s_km"].as_f64().unwrap(),
            theta_or_phi_deg: p["theta_deg"].as_f64().unwrap(),
            ..Scenario::new(SynthModel::NearFault, 7.0, p["rrup_km"].as_f64().unwrap(), 360.0, Fault::StrikeSlip)
        };
        let want = p["p"].as_f64().unwrap();
        assert!((near_fault::pulse_probability(&s) - want).abs() < 1e-12, "{p}");
    }
}

/// The directivity geometry by hand: a vertical strike-slip rupture 30 km long running
/// due north from its epicentre (37 N, 122 W; strike 0). A site 5 km east and 10 km north
/// of the epicentre has s = 10 km and theta = atan(5 / 10) = 26.565 degrees; one 50 km
/// north has s limited to the rupture's 30 km and theta = atan(5 / 50) = 5.711 degrees.
/// (The site is placed in the same local flat frame about the epicentre that the module
/// uses, 111.195 km a degree, so the values are exact to round-off.) And a site 5.3 km
/// off the Hayward rupture is at R_rup 5.3 km.
#[test]
fn directivity_geometry_by_hand() {
    let (lon0, lat0, l_km) = (-122.0f64, 37.0f64, 30.0);
    let dlat = |km: f64| km / 111.195;
    let dlon = |km: f64| km / (111.195 * lat0.to_radians().cos());
    let xml = format!(
        r#"<nrml xmlns="http://openquake.org/xmlns/nrml/0.5"><singlePlaneRupture><magnitude>7.0</magnitude><rake>180.0</rake>
<hypocenter lat="{lat0}" lon="{lon0}" depth="5.0"/><planarSurface strike="0.0" dip="90.0">
<topLeft lon="{lon0}" lat="{lat0}" depth="0.0"/><topRight lon="{lon0}" lat="{top}" depth="0.0"/>
<bottomLeft lon="{lon0}" lat="{lat0}" depth="12.0"/><bottomRight lon="{lon0}" lat="{top}" depth="12.0"/>
</planarSurface></singlePlaneRupture></nrml>"#,
        top = lat0 + dlat(l_km)
    );
    let rup = Rupture::parse(&xml, "north.xml").unwrap();
    for (north, s_km, theta) in [(10.0, 10.0, 26.56505117707799), (50.0, 30.0, 5.710593137499643)] {
        let site = Site { lon_deg: lon0 + dlon(5.0), lat_deg: lat0 + dlat(north), vs30_m_s: 360.0 };
        let h = SiteHazard::new(&rup, site, Gmm::Bssa14).unwrap();
        assert!((h.directivity.s_or_d_km - s_km).abs() < 1e-9, "{north} km north: {:?}", h.directivity);
        assert!((h.directivity.theta_or_phi_deg - theta).abs() < 1e-9, "{north} km north: {:?}", h.directivity);
    }
    let near = SiteHazard::new(&hayward(), Site::parse("-122.1859,37.7165").unwrap(), Gmm::Bssa14).unwrap();
    assert!((near.distances.rrup_km - 5.3).abs() < 0.1, "{:?}", near.distances);
}

fn fema() -> Vec<Recorded> {
    rockfrag_motions::embedded_suite()
        .unwrap()
        .into_iter()
        .map(|s| Recorded {
            ims: rockfrag_motions::IntensityMeasures::compute(&s.record, &Default::default()).unwrap(),
            pulse_like: s.set == "near-field-pulse",
            record: s.record,
        })
        .collect()
}

/// The validation of the issue: at the near Bay Area site (5.3 km from the Hayward
/// rupture), three stripes of 20 records whose selected ln Sa reproduces the
/// conditional mean and standard deviation at every period within the KS test's 5 %
/// level (p >= 0.05), within 0.15 in mean and deviation, with the pulse-like share
/// round(n p) / n, distinct records, and every factor within the caps.
#[test]
fn the_stripes_of_a_site_match_their_targets() {
    let h = SiteHazard::new(&hayward(), Site::parse("-122.1859,37.7165").unwrap(), Gmm::Bssa14).unwrap();
    let o = StripeOptions { n: 20, ..StripeOptions::default() };
    let levels = [0.3, 0.6, 1.2];
    let s = make_stripes(&h, 0.63, &levels, &fema(), &o).unwrap();
    for (t, sel) in s.targets.iter().zip(&s.selections) {
        let m = &sel.matched;
        assert_eq!(sel.picks.len(), 20);
        for (k, p) in m.ks_p_value.iter().enumerate() {
            assert!(*p >= MATCH_P, "PGV {}: KS p {p} at {} s", t.level_m_s, s.periods_s[k]);
            assert!((m.mean_ln_sa[k] - t.spectrum.mean_ln_sa_g[k]).abs() < 0.15, "PGV {}: mean at {}", t.level_m_s, k);
            assert!((m.sd_ln_sa[k] - t.spectrum.sd_ln_sa[k]).abs() < 0.15, "PGV {}: sd at {}", t.level_m_s, k);
        }
        let want = (20.0 * t.pulse_probability).round() / 20.0;
        assert!(
            (m.pulse_share - want).abs() < 1e-12,
            "PGV {}: pulse share {} against {want}",
            t.level_m_s,
            m.pulse_share
        );
        let mut ids: Vec<usize> = sel.picks.iter().map(|p| p.0).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), 20, "distinct records");
        for &(i, f) in &sel.picks {
            assert!((0.5..=2.0).contains(&f));
            assert!((s.pool[i].ims.pgv_m_s * f / t.level_m_s - 1.0).abs() < 1e-12, "scaled to the level");
        }
    }
    // The pulse probability rises with PGV (module `target` docs).
    assert!(s.targets.windows(2).all(|w| w[1].pulse_probability > w[0].pulse_probability));
}

/// The stripes do not depend on the thread count: one stream per motion, the pool
/// collected in order.
#[test]
fn stripes_are_the_same_on_one_and_two_threads() {
    let h = SiteHazard::new(&hayward(), Site::parse("-122.1859,37.7165").unwrap(), Gmm::Bssa14).unwrap();
    let o = StripeOptions {
        n: 6,
        pool: PoolOptions { site_motions: 20, per_stripe: 16, rounds: 1, seed: 3 },
        ..StripeOptions::default()
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| make_stripes(&h, 0.63, &[0.4, 0.8], &[], &o).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.selections, b.selections);
    assert_eq!(a.pool.len(), b.pool.len());
    for (x, y) in a.pool.iter().zip(&b.pool) {
        assert_eq!(x.record.accel_m_s2(), y.record.accel_m_s2());
    }
}

/// Refused before any analysis, with the value named: a site outside the model's
/// range, N = 0, caps that are not a range, and a stripe no pool within the caps can
/// fill (the stripe and the closest count named).
#[test]
fn bad_input_is_refused_with_the_value() {
    let rup = hayward();
    let e = SiteHazard::new(&rup, Site::parse("-122.1859,37.7165,2000").unwrap(), Gmm::Bssa14).unwrap_err().to_string();
    assert!(e.contains("2000"), "{e}");
    let e = SiteHazard::new(&rup, Site::parse("-122.1859,37.7165,1100").unwrap(), Gmm::Ask14).unwrap_err().to_string();
    assert!(e.contains("1100") && e.contains("180-1000"), "{e}");
    for (bad, what) in [("-122.1", "LON,LAT"), ("x,37", "longitude"), ("-122,95", "latitude"), ("-122,37,-5", "V_s30")]
    {
        let e = Site::parse(bad).unwrap_err().to_string();
        assert!(e.contains(what), "{bad}: {e}");
    }
    let h = SiteHazard::new(&rup, Site::parse("-122.1859,37.7165").unwrap(), Gmm::Bssa14).unwrap();
    let small = PoolOptions { site_motions: 20, per_stripe: 10, rounds: 1, seed: 3 };
    let e = make_stripes(&h, 0.63, &[0.5], &[], &StripeOptions { n: 0, pool: small, ..Default::default() })
        .unwrap_err()
        .to_string();
    assert!(e.contains("--per-stripe 0"), "{e}");
    let e = make_stripes(
        &h,
        0.63,
        &[0.5],
        &[],
        &StripeOptions { scale_min: 2.0, scale_max: 1.0, pool: small, ..Default::default() },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("[2, 1]"), "{e}");
    let e = make_stripes(&h, 0.63, &[0.5, 40.0], &[], &StripeOptions { n: 10, pool: small, ..Default::default() })
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("stripe 1 (PGV 40.000 m/s) cannot be filled") && e.contains("closest achievable count is 0"),
        "{e}"
    );
    assert!(Rupture::parse("<nrml><singlePlaneRupture>", "bad.xml").unwrap_err().to_string().contains("bad.xml"));
}
