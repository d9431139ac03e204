//! `rockfrag pushover` and `rockfrag simulate --fixed-base --column fibre` (issue 18):
//! outputs against closed forms and the OpenSees reference, and bad input.
use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn section(name: &str) -> String {
    root().join("examples/sections").join(name).display().to_string()
}

fn run(args: &[&str]) -> std::process::Output {
    Command::new(BIN).args(args).output().unwrap()
}

#[test]
fn pushover_csv_matches_opensees_and_the_p_delta_closed_form() {
    let sec = section("circular_1p5m.ron");
    let csv = |extra: &[&str]| {
        let mut a = vec!["pushover", "--section", &sec, "--height-m", "8", "--axial-load-kn", "6000", "--csv"];
        a.extend_from_slice(extra);
        let o = run(&a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8(o.stdout).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next(),
            Some("drift_ratio,base_shear_kn,base_moment_knm,base_curvature_1_m,axial_displacement_m")
        );
        lines.map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect::<Vec<f64>>()).collect::<Vec<_>>()
    };
    let with = csv(&[]);
    let without = csv(&["--no-p-delta"]);
    assert_eq!(with.len(), 61, "gravity and 60 steps to 6 %");
    // OpenSees 3.7.1 (tools/reference/opensees_column.py) at 1 % and 6 % drift.
    let r: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("crates/sampling/tests/data/opensees_column.json")).unwrap(),
    )
    .unwrap();
    let c = &r["pushovers"][0];
    assert_eq!(c["section"], "examples/sections/circular_1p5m.ron");
    for k in [9usize, 59] {
        let v = c["points"][k][1].as_f64().unwrap() / 1e3;
        assert!((with[k + 1][1] - v).abs() < 0.03 * v, "step {k}: {} kN vs OpenSees {v}", with[k + 1][1]);
    }
    // P-Delta removes P d at every drift.
    for (a, b) in with.iter().zip(&without).skip(1) {
        let pd = 6000.0 * a[0];
        assert!((b[1] - a[1] - pd).abs() < 0.01 * pd, "drift {}: {} vs P d = {pd}", a[0], b[1] - a[1]);
    }
}

#[test]
fn simulate_fibre_reports_drift_collapse_and_frequency() {
    let sec = section("rectangular_1p2x1p8m.ron");
    let rec = root().join("crates/motions/data/fema-p695/NF01a_RSN181_IMPVALL_H-E06_233.AT2.gz");
    let rec = rec.display().to_string();
    let mass = format!("{}", 5000e3 / 9.80665);
    let go = |scale: &str| {
        let o = run(&[
            "simulate",
            "--fixed-base",
            "--column",
            "fibre",
            "--section",
            &sec,
            "--height-m",
            "6",
            "--mass-kg",
            &mass,
            "--zeta",
            "0.05",
            "--record",
            &rec,
            "--scale",
            scale,
            "--tail",
            "0",
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    // OpenSees: w_n 14.6494 rad/s, peak drift 0.03978 at scale 1.5, collapse at 3.0.
    let v = go("1.5");
    assert!((v["omega_n_rad_s"].as_f64().unwrap() - 14.649397886072308).abs() < 1e-6);
    assert!((v["drift_ratio"].as_f64().unwrap() - 0.039777898760943314).abs() < 0.05 * 0.0398);
    assert_eq!(v["collapsed"], false);
    assert!(v["residual_drift_ratio"].as_f64().unwrap() >= 0.0);
    assert!((v["axial_load_kn"].as_f64().unwrap() - 5000.0).abs() < 1e-6, "the axial load defaults to M g");
    let c = go("3.0");
    assert_eq!(c["collapsed"], true);
    assert!(c["drift_ratio"].as_f64().unwrap() >= 0.15);
    assert!(c["collapse_time_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn bad_column_input_is_named_and_nothing_is_printed() {
    let dir = std::env::temp_dir().join(format!("rockfrag-column-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(section("circular_1p5m.ron")).unwrap();
    let write = |name: &str, t: String| {
        let p = dir.join(name);
        std::fs::write(&p, t).unwrap();
        p.display().to_string()
    };
    let missing = write("missing.ron", text.replace("    cover_m: 0.05,\n", ""));
    let negative = write("negative.ron", text.replace("hoop_spacing_m: 0.305", "hoop_spacing_m: -0.305"));
    let good = section("circular_1p5m.ron");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["pushover", "--section", &missing, "--height-m", "8", "--axial-load-kn", "1000"],
            "missing field `cover_m` in the structure ColumnSection that opens at line",
        ),
        (vec!["pushover", "--section", &negative, "--height-m", "8", "--axial-load-kn", "1000"], "hoop_spacing_m"),
        (
            vec!["pushover", "--section", &good, "--height-m", "-8", "--axial-load-kn", "1000"],
            "for '--height-m <HEIGHT_M>': must be positive, got -8",
        ),
        (
            vec!["pushover", "--section", &good, "--height-m", "8", "--axial-load-kn", "90000"],
            "exceeds the section's squash load",
        ),
        (
            vec![
                "simulate",
                "--fixed-base",
                "--column",
                "fibre",
                "--section",
                &good,
                "--height-m",
                "8",
                "--mass-kg",
                "0",
                "--zeta",
                "0.05",
                "--pulse",
                "sine",
                "--ap",
                "1",
                "--wp",
                "6",
            ],
            "for '--mass-kg <MASS_KG>': must be positive, got 0",
        ),
        (
            vec![
                "simulate",
                "--fixed-base",
                "--column",
                "fibre",
                "--section",
                &good,
                "--height-m",
                "8",
                "--mass-kg",
                "6e5",
                "--zeta",
                "0.05",
                "--omega-n",
                "9",
                "--pulse",
                "sine",
                "--ap",
                "1",
                "--wp",
                "6",
            ],
            "--omega-n does not apply",
        ),
    ];
    for (args, want) in cases {
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?} printed {}", String::from_utf8_lossy(&o.stdout));
        assert!(!err.contains("panicked"), "{err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn design_json_gives_the_answer_of_one_model_set() {
    let o = run(&["design", "--models", "paper", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    use std::f64::consts::PI;
    // The printed equations: admissible over the whole sweep (pi/30 to pi/8); the paper's
    // reading starts where overturning first falls below as-built collapse (pi/30).
    let a = v["admissible"].as_array().unwrap();
    assert!((a[0].as_f64().unwrap() - PI / 30.0).abs() < 1e-12 && (a[1].as_f64().unwrap() - PI / 8.0).abs() < 1e-12);
    let pr = v["paper_reading"].as_array().unwrap();
    assert!((pr[0].as_f64().unwrap() - PI / 30.0).abs() < 1e-12);
    let rows = v["alphas"].as_array().unwrap();
    assert_eq!(rows.len(), 46);
    assert!(rows.iter().all(|r| r["binding"] == "neither"), "admissible everywhere means no criterion fails");
    // The upper end is the alpha of the least mean P_C: a row of the sweep.
    let hi = pr[1].as_f64().unwrap();
    assert!(rows.iter().any(|r| r["alpha_rad"].as_f64().unwrap() == hi));
    // Overturning falls with alpha, so the least overturning rate is at the widest footing.
    assert_eq!(v["least_overturning_alpha"].as_f64().unwrap(), PI / 8.0);
    let rates: Vec<f64> = rows.iter().map(|r| r["overturn_rate"].as_f64().unwrap()).collect();
    assert!(rates.windows(2).all(|w| w[1] <= w[0]), "{rates:?}");
}
