//! `rockfrag assess` as a user runs it: on the Fig. 21 bridge, a RON bridge and a
//! population bridge; its files and their columns; the exports' numbers against the
//! fitted curves; bad input refused with the value named, before any analysis and with
//! nothing written.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rockfrag-assess-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

/// A small, fast assessment: 6 records, 3 levels, 2 alphas.
fn small(bridge: &str, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "assess",
        "--bridge",
        bridge,
        "--motions",
        "fema-p695",
        "--records",
        "6",
        "--stripes",
        "pgv:0.2:1.5:3",
        "--alphas",
        "pi/20:pi/10:2",
        "--bootstrap",
        "20",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run(&args)
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

#[test]
fn the_fig21_bridge_with_exports_and_json() {
    let d = tmp("fig21");
    let out = d.join("out");
    let o = small("fig21", &out, &["--asbuilt", "sdof", "--export", "nrml,pelicun", "--models", "study", "--json"]);
    assert!(o.status.success(), "{}", text(&o));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in ["admissible", "paper_reading", "risk_optimal_alpha"] {
        assert!(json["design_answer"].get(k).is_some(), "{json}");
    }
    assert_eq!(json["binding"].as_array().unwrap().len(), 2);
    for f in [
        "assess.csv",
        "curves.csv",
        "decision.json",
        "surrogate.csv",
        "fragility.xml",
        "fragility_pelicun.csv",
        "report.md",
        "report.html",
        "assess_margins.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let assess = std::fs::read_to_string(out.join("assess.csv")).unwrap();
    assert!(assess.starts_with("alpha_rad,level,im,analysed,out_of_range,full_contact,rocking,overturned,p_o,p_c,p_i,asbuilt_ds1,asbuilt_ds2,asbuilt_ds3,asbuilt_ds4,asbuilt_collapsed,"));
    assert_eq!(assess.lines().count(), 1 + 2 * 3);
    // The as-built columns repeat across alphas.
    let rows: Vec<Vec<&str>> = assess.lines().skip(1).map(|l| l.split(',').collect()).collect();
    for l in 0..3 {
        assert_eq!(rows[l][11..16], rows[3 + l][11..16]);
    }
    // NRML: OpenQuake's mean and stddev of the IML in cm/s from the fitted median and beta.
    let curves = std::fs::read_to_string(out.join("curves.csv")).unwrap();
    let ds1 = curves.lines().find(|l| l.starts_with("asbuilt_ds1,")).unwrap();
    let c: Vec<&str> = ds1.split(',').collect();
    let (median, beta): (f64, f64) = (c[2].parse().unwrap(), c[3].parse().unwrap());
    let xml = std::fs::read_to_string(out.join("fragility.xml")).unwrap();
    let mean = 100.0 * median * (beta * beta / 2.0).exp();
    let line = xml.lines().find(|l| l.contains("<params ls=\"ds1\"")).unwrap();
    let got: f64 = line.split("mean=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap();
    assert!((got - mean).abs() < 1e-9 * mean, "{got} against {mean}");
    assert!(xml.contains("imt=\"PGV\""));
    let pel = std::fs::read_to_string(out.join("fragility_pelicun.csv")).unwrap();
    assert!(pel.starts_with(
        "ID,Incomplete,Demand-Type,Demand-Unit,Demand-Offset,Demand-Directional,LS1-Family,LS1-Theta_0,LS1-Theta_1"
    ));
    let asb = pel.lines().find(|l| l.starts_with("asbuilt,")).unwrap();
    assert!(asb.contains(&format!("lognormal,{},{}", c[2], c[3])), "{asb}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report
            .starts_with("# rockfrag assess: fig21\n\n## Summary\n\n- **Admissible slenderness by direct simulation:"),
        "{report}"
    );
}

#[test]
fn a_ron_bridge_and_a_population_bridge() {
    let d = tmp("ron");
    let ron = d.join("bridge.ron");
    std::fs::write(
        &ron,
        r#"BridgeSpec(
    name: "my bridge",
    column: (shape: circular, width_m: 1.2, depth_m: 1.2, cover_m: 0.05, rho_long: 0.012,
        bar_diameter_m: 0.0358, hoop_diameter_m: 0.0127, hoop_spacing_m: 0.3, fc_pa: 30e6,
        fy_pa: 414e6, fyh_pa: 276e6, es_pa: 200e9, hardening_ratio: 0.01, eps_su: 0.09),
    column_height_m: 7.0,
    he_m: 7.9,
    deck_mass_kg: 3.0e5,
    zeta: 0.05,
    footing: Given(mass_kg: 6.0e4, inertia_kg_m2: 9.0e4, height_m: 1.2),
)"#,
    )
    .unwrap();
    let o = small(ron.to_str().unwrap(), &d.join("out"), &["--asbuilt", "sdof"]);
    assert!(o.status.success(), "{}", text(&o));
    let dec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("out/decision.json")).unwrap()).unwrap();
    assert_eq!(dec["bridge"], "my bridge");
    let o = small("population:7", &d.join("pop"), &["--asbuilt", "sdof"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(std::fs::read_to_string(d.join("pop/report.md")).unwrap().contains("population bridge 7"));
}

#[test]
fn bad_input_is_named_before_any_analysis_and_nothing_is_written() {
    let d = tmp("bad");
    let missing = d.join("missing.ron");
    std::fs::write(&missing, "BridgeSpec(name: \"x\", he_m: 8.0)").unwrap();
    let zero_mass = d.join("zero.ron");
    std::fs::write(
        &zero_mass,
        r#"BridgeSpec(name: "x", column: (shape: circular, width_m: 1.2, depth_m: 1.2, cover_m: 0.05, rho_long: 0.012,
        bar_diameter_m: 0.0358, hoop_diameter_m: 0.0127, hoop_spacing_m: 0.3, fc_pa: 30e6, fy_pa: 414e6,
        fyh_pa: 276e6, es_pa: 200e9, hardening_ratio: 0.01, eps_su: 0.09), column_height_m: 7.0, he_m: 7.9,
        deck_mass_kg: -1.0, zeta: 0.05, footing: Massless)"#,
    )
    .unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--bridge", "fig12"], "did you mean `fig21`"),
        (vec!["--bridge", "population:5000"], "bridges 0 to 319"),
        (vec!["--bridge", "population:x"], "is not a bridge id"),
        (vec!["--alphas", "pi/30:pi/3:4"], "outside (0, pi/4)"),
        (vec!["--stripes", "pgv:0.1:2:0"], "N must be at least 1"),
        (vec!["--stripes", "pgv:-0.1:2:3"], "not a positive number"),
        (vec!["--stripes", "pgv:40:50:2"], "needs scale factors outside [0.2, 5]"),
        (vec!["--bridge", missing.to_str().unwrap()], "missing field"),
        (vec!["--bridge", zero_mass.to_str().unwrap()], "deck_mass_kg = -1"),
        (vec!["--impact-rule", "elastic"], "unknown impact rule"),
        (vec!["--export", "hazus"], "`nrml` or `pelicun`"),
    ];
    // Issue 42: more records than the set holds; an implausible deck with --strict.
    let light = d.join("light.ron");
    std::fs::write(
        &light,
        Command::new(BIN)
            .args(["assess", "--print-default-bridge"])
            .output()
            .map(|o| String::from_utf8(o.stdout).unwrap())
            .unwrap()
            .replacen("deck_mass_kg: 160155.1640744616", "deck_mass_kg: 600.0", 1),
    )
    .unwrap();
    for (k, (args, msg)) in [
        (vec!["--records", "200"], "--records 200 is more than the 100 records"),
        (vec!["--records", "3", "--bridge", light.to_str().unwrap(), "--strict"], "is deck_mass_kg in kg?"),
    ]
    .iter()
    .enumerate()
    {
        let out = d.join(format!("more{k}"));
        let mut a = vec!["assess", "--motions", "fema-p695", "--quiet", "--out", out.to_str().unwrap()];
        a.extend_from_slice(args);
        let o = run(&a);
        assert!(!o.status.success() && text(&o).contains(msg), "{args:?}: {}", text(&o));
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    for (k, (args, msg)) in cases.iter().enumerate() {
        let out = d.join(format!("out{k}"));
        let mut a =
            vec!["assess", "--motions", "fema-p695", "--records", "3", "--quiet", "--out", out.to_str().unwrap()];
        a.extend_from_slice(args);
        let o = run(&a);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(text(&o).contains(msg), "{args:?}: {}", text(&o));
        assert!(!text(&o).contains("panicked"), "{}", text(&o));
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}
