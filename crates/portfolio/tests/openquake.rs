//! `rockfrag portfolio scenario` against OpenQuake engine 3.26.2 `scenario_damage` on the
//! same inputs (286 Bay Area bridges with V_s30 250-750 m/s, two taxonomies of the
//! study's Fig. 21 fragilities, the Hayward-like M 7 rupture, BSSA14, truncation 3,
//! 10,000 fields, JB2009 and no correlation): `tools/reference/openquake_portfolio.py
//! reference` wrote `data/openquake_reference.json`.
//!
//! The two runs use different random numbers, so they agree within Monte Carlo error:
//! - per bridge, the mean probability of each damage state within 4 standard errors
//!   (the field-to-field variance of the probability bounded by p(1-p)), and on average
//!   over bridges within 0.004;
//! - the mean over fields of the number of bridges at or beyond each state within 4
//!   standard errors, its standard deviation within 10 %;
//! - the spread smaller without correlation than with it, in both tools;
//! - the distances R_rup, R_JB, R_x and R_y0 at every 29th site within 0.1 % + 5 m
//!   (OpenQuake's planar surface against rockfrag's sphere geometry).

use rockfrag_portfolio::correlation::SpatialModel;
use rockfrag_portfolio::request::ScenarioRequest;
use rockfrag_portfolio::{Partial, Scenario, ScenarioResult};
use std::path::PathBuf;

fn data(f: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(f)
}

fn reference() -> serde_json::Value {
    serde_json::from_str(include_str!("data/openquake_reference.json")).unwrap()
}

fn run(correlation: &str, fields: usize) -> (Scenario, Partial, ScenarioResult) {
    let req = ScenarioRequest {
        inventory: data("oq_inventory.csv"),
        rupture: data("hayward_m7.xml"),
        fragility: vec![data("fig21_fragility.xml")],
        correlation: correlation.into(),
        truncation: "3".into(),
        fields,
        seed: 2024,
        ..Default::default()
    };
    let s = req.prepare().unwrap();
    let p = s.run().unwrap();
    let r = ScenarioResult::new(&s, &p).unwrap();
    (s, p, r)
}

#[test]
fn agrees_with_openquake_scenario_damage() {
    let oq = reference();
    assert_eq!(oq["openquake"], "3.26.2");
    let f_oq = oq["fields"].as_f64().unwrap();
    let ls: Vec<String> =
        oq["limit_states"].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect();
    let mut spread = Vec::new();
    for corr in ["jb2009", "none"] {
        let fields = 10_000;
        let (s, _, r) = run(corr, fields);
        assert_eq!(
            s.options.correlation,
            if corr == "jb2009" { SpatialModel::Jb2009 { vs30_clustering: false } } else { SpatialModel::None }
        );
        let ids: Vec<&str> = oq["ids"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
        assert_eq!(ids.len(), s.inventory.bridges.len());
        let mut sum_abs = 0.0;
        let mut count = 0.0;
        for (i, b) in s.inventory.bridges.iter().enumerate() {
            assert_eq!(b.id, ids[i]);
            let ex = &r.systems[0].exceedance[i];
            let ours: Vec<f64> = (0..=ex.len())
                .map(|k| if k == 0 { 1.0 - ex[0] } else { ex[k - 1] - ex.get(k).copied().unwrap_or(0.0) })
                .collect();
            let theirs: Vec<f64> =
                oq[corr]["bridges"][i].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
            for k in 0..ours.len() {
                let p = 0.5 * (ours[k] + theirs[k]);
                let se = (p * (1.0 - p) * (1.0 / fields as f64 + 1.0 / f_oq)).sqrt();
                let d = (ours[k] - theirs[k]).abs();
                // float32 in OpenQuake's outputs: 1e-6 absolute.
                assert!(
                    d <= 4.0 * se + 1e-6,
                    "{corr}: bridge {} state {k}: {} against OpenQuake {}",
                    b.id,
                    ours[k],
                    theirs[k]
                );
                sum_abs += d;
                count += 1.0;
            }
        }
        assert!(sum_abs / count < 0.004, "{corr}: mean |difference| {}", sum_abs / count);
        for (k, name) in ls.iter().enumerate() {
            let m = &r.systems[0].bridges_at_or_beyond[k].moments;
            let o = &oq[corr]["at_or_beyond"][name];
            let (om, os) = (o["mean"].as_f64().unwrap(), o["std"].as_f64().unwrap());
            let se = (m.std * m.std / fields as f64 + os * os / f_oq).sqrt();
            assert!((m.mean - om).abs() < 4.0 * se, "{corr} {name}: mean {} against OpenQuake {om}", m.mean);
            assert!((m.std / os - 1.0).abs() < 0.10, "{corr} {name}: std {} against OpenQuake {os}", m.std);
        }
        let h = r.headline_state();
        spread.push((
            r.systems[0].bridges_at_or_beyond[h].moments.std,
            oq[corr]["at_or_beyond"][&ls[h]]["std"].as_f64().unwrap(),
        ));
    }
    assert!(spread[1].0 < 0.95 * spread[0].0 && spread[1].1 < 0.95 * spread[0].1, "{spread:?}");
}

#[test]
fn distances_agree_with_openquake() {
    let oq = reference();
    let d = &oq["distances"];
    let (s, _, _) = run("none", 1);
    let ids: Vec<&str> = d["ids"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    for (k, id) in ids.iter().enumerate() {
        let i = s.inventory.bridges.iter().position(|b| b.id == *id).unwrap();
        let ours = s.distances[i];
        for (name, v) in
            [("rrup_km", ours.rrup_km), ("rjb_km", ours.rjb_km), ("rx_km", ours.rx_km), ("ry0_km", ours.ry0_km)]
        {
            let t = d[name][k].as_f64().unwrap();
            assert!((v - t).abs() <= 0.001 * t.abs() + 0.005, "{id} {name}: {v} against OpenQuake {t}");
        }
    }
}
