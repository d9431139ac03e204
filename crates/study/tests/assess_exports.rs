//! The exports of `rockfrag assess` loaded in the tools they are for: OpenQuake engine
//! 3.26.2 (its NRML reader and risk converters, its continuous fragility function
//! evaluated against the lognormal rockfrag fitted) and pelicun 3.10 (the CSV loaded as
//! a damage model), by `tools/reference/check_assess_exports.py` on the release binary;
//! its committed result is checked here (CI has neither package: OpenQuake needs GDAL).

#[test]
fn openquake_and_pelicun_read_the_exports_as_written() {
    let r: serde_json::Value = serde_json::from_str(include_str!("data/assess_exports_check.json")).unwrap();
    assert_eq!(r["openquake"], "3.26.2");
    assert!(r["pelicun"].as_str().unwrap().starts_with("3."));
    let f: Vec<&str> = r["functions"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert_eq!(f[0], "asbuilt");
    assert_eq!(f.len(), 9, "as built and 8 alphas");
    assert_eq!(r["limit_states"], serde_json::json!(["ds1", "ds2", "ds3", "ds4"]));
    assert_eq!(r["imt"], serde_json::json!(["PGV"]));
    assert!(r["max_abs_probability_difference_openquake"].as_f64().unwrap() < 1e-12);
    assert!(r["max_rel_parameter_difference_pelicun"].as_f64().unwrap() < 1e-12);
}
