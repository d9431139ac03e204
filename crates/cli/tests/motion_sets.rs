//! End-to-end tests of `rockfrag synth` and `rockfrag select`: byte-identical sets on 1
//! and 2 threads, AT2 files that `rockfrag ims` reads back, selection output, and bad
//! input refused with nothing written.
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rockfrag-motions-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .collect();
    v.sort();
    v
}

fn synth(args: &[&str], out: &Path, threads: &str) -> std::process::Output {
    Command::new(BIN).arg("synth").args(args).arg("--out").arg(out).env("RAYON_NUM_THREADS", threads).output().unwrap()
}

#[test]
fn synth_is_thread_independent_and_readable() {
    let base = tmp("synth");
    let scen = base.join("scenarios.csv");
    std::fs::write(
        &scen,
        "model,magnitude,rrup_km,vs30_m_s,count,fault,pulse,s_or_d_km,theta_or_phi_deg\n\
         near-fault,7.0,5,400,3,strike-slip,yes,20,10\n\
         far-field,6.8,30,760,2,reverse,,,\n",
    )
    .unwrap();
    let (a, b) = (base.join("a"), base.join("b"));
    let sa = scen.to_str().unwrap();
    assert!(synth(&["--scenarios", sa, "--seed", "5"], &a, "1").status.success());
    assert!(synth(&["--scenarios", sa, "--seed", "5"], &b, "2").status.success());
    let (fa, fb) = (files(&a), files(&b));
    assert_eq!(fa.len(), 6, "5 AT2 files and motions.csv");
    assert_eq!(fa, fb, "a set must not depend on the thread count");
    // motions.csv: one row per motion, the pulse-like ones with their pulse period.
    let text = String::from_utf8(fa.iter().find(|f| f.0 == "motions.csv").unwrap().1.clone()).unwrap();
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let h = rdr.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 5);
    for r in &rows[..3] {
        assert_eq!(&r[col("pulse")], "1");
        assert!(r[col("tp_s")].parse::<f64>().unwrap() > 0.0);
    }
    // The AT2 files read back through `rockfrag ims` with the PGV of motions.csv.
    let at2 = a.join(&rows[0][col("file")]);
    let out = Command::new(BIN).args(["ims", "--csv"]).arg(&at2).output().unwrap();
    assert!(out.status.success());
    let ims = String::from_utf8(out.stdout).unwrap();
    let mut r2 = csv::Reader::from_reader(ims.as_bytes());
    let h2 = r2.headers().unwrap().clone();
    let row2 = r2.records().next().unwrap().unwrap();
    let pgv_read: f64 = row2[h2.iter().position(|x| x == "pgv_m_s").unwrap()].parse().unwrap();
    let pgv_csv: f64 = rows[0][col("pgv_m_s")].parse().unwrap();
    assert!((pgv_read / pgv_csv - 1.0).abs() < 1e-7, "{pgv_read} vs {pgv_csv}");
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn synth_refuses_bad_input_and_writes_nothing() {
    let base = tmp("synthbad");
    let out = base.join("o");
    let r = synth(&["--model", "far-field", "--magnitude", "8.2", "--rrup-km", "40", "--vs30", "760"], &out, "2");
    assert!(!r.status.success());
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(e.contains("magnitude = 8.2") && e.contains("range of validity"), "{e}");
    assert!(!out.exists(), "nothing written");
    let r =
        synth(&["--model", "near-fault", "--magnitude", "7", "--rrup-km", "5", "--vs30", "400", "--n", "0"], &out, "2");
    assert!(!r.status.success() && String::from_utf8_lossy(&r.stderr).contains("--n"));
    let scen = base.join("bad.csv");
    std::fs::write(&scen, "model,magnitude,rrup_km,vs30_m_s,count\nnear-fault,7.0,five,400,3\n").unwrap();
    let r = synth(&["--scenarios", scen.to_str().unwrap()], &out, "2");
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(!r.status.success() && e.contains(":2") && e.contains("column 3"), "{e}");
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn select_prints_a_design_and_names_what_binds() {
    let base = tmp("select");
    let design = base.join("design.csv");
    let out = Command::new(BIN)
        .args(["select", "--pool", "fema-p695", "--target-im", "pgv_m_s", "--target-median", "0.4"])
        .args([
            "--target-dispersion",
            "0.5",
            "--n",
            "30",
            "--scale-min",
            "0.5",
            "--scale-max",
            "2",
            "--seed",
            "3",
            "--csv",
        ])
        .arg("--out")
        .arg(&design)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("record,scale_factor,pgv_m_s\n"), "{text}");
    assert_eq!(text.lines().count(), 31);
    assert_eq!(std::fs::read_to_string(&design).unwrap(), text);
    assert!(String::from_utf8_lossy(&out.stderr).contains("KS distance"));
    // Every row: a factor within the bounds and the scaled PGV of that record (PGV
    // scales linearly with the amplitude: the record's own PGV, from the library's
    // IMs of the embedded record, times the factor).
    let suite: std::collections::HashMap<String, f64> = rockfrag_motions::embedded_suite()
        .unwrap()
        .into_iter()
        .map(|r| {
            let m = rockfrag_motions::IntensityMeasures::compute(&r.record, &Default::default()).unwrap();
            (r.record.name, m.pgv_m_s)
        })
        .collect();
    let mut uses = std::collections::HashMap::new();
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let s: f64 = f[1].parse().unwrap();
        let pgv: f64 = f[2].parse().unwrap();
        assert!((0.5..=2.0).contains(&s), "{line}");
        let own = suite.get(f[0]).unwrap_or_else(|| panic!("{} is not an embedded record", f[0]));
        assert!((pgv / (s * own) - 1.0).abs() < 1e-12, "{line}: the record's PGV is {own}");
        *uses.entry(f[0].to_string()).or_insert(0) += 1;
    }
    assert!(uses.values().all(|&u| u == 1), "distinct records by default (--max-uses 1): {uses:?}");
    // A target beyond the pool's reach.
    let out = Command::new(BIN)
        .args(["select", "--pool", "fema-p695", "--target-im", "pgv_m_s", "--target-median", "0.02"])
        .args(["--target-dispersion", "0.3", "--n", "50", "--scale-min", "0.8", "--scale-max", "1.2"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("scale bounds [0.8, 1.2] bind") && e.contains("KS distance"), "{e}");
    let out = Command::new(BIN)
        .args(["select", "--pool", "/nonexistent/pool", "--target-im", "pgv_m_s", "--target-median", "0.3"])
        .args(["--target-dispersion", "0.3", "--n", "5"])
        .output()
        .unwrap();
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("/nonexistent/pool"));
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn study_runs_on_a_selected_design() {
    let base = tmp("design");
    let design = base.join("design.csv");
    let out = Command::new(BIN)
        .args(["select", "--pool", "fema-p695", "--target-im", "pgv_m_s", "--target-median", "0.3"])
        .args(["--target-dispersion", "0.6", "--n", "20", "--scale-min", "0.5", "--scale-max", "2", "--max-uses", "1"])
        .arg("--out")
        .arg(&design)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut c = rockfrag_study::StudyConfig::default_study();
    c.n_bridges = 10;
    c.direct = None;
    c.decision_cases = None;
    c.scale_groups = vec![
        rockfrag_sampling::ScaleGroup { count: 14, low: 0.8, high: 1.2 },
        rockfrag_sampling::ScaleGroup { count: 6, low: 1.25, high: 2.5 },
    ];
    c.motions = rockfrag_study::motion_set::MotionSource::Design {
        file: design.to_str().unwrap().to_string(),
        pools: vec!["fema-p695".into()],
    };
    let cfg = base.join("d.ron");
    std::fs::write(&cfg, rockfrag_study::config_ron(&c).unwrap()).unwrap();
    let o = base.join("o");
    let st = Command::new(BIN)
        .args(["study", "--quiet", "--cases-only", "--config"])
        .arg(&cfg)
        .arg("--out")
        .arg(&o)
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    // The cases are the design's motions, each once, with its factor.
    let mut want: Vec<(String, String)> = std::fs::read_to_string(&design)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[0].to_string(), f[1].to_string())
        })
        .collect();
    let mut rdr = csv::Reader::from_path(o.join("cases.csv")).unwrap();
    let mut got: Vec<(String, String)> =
        rdr.records().map(|r| r.unwrap()).map(|r| (r[2].to_string(), r[3].to_string())).collect();
    want.sort();
    got.sort();
    assert_eq!(want, got);
    assert!(o.join("motions.csv").exists());
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn risk_of_a_lognormal_fragility_and_bad_curves() {
    let base = tmp("risk");
    let out = Command::new(BIN)
        .args(["risk", "--hazard", "example", "--fragility-median", "0.5", "--fragility-beta", "0.4", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let (l, p) = (v["annual_rate"].as_f64().unwrap(), v["p_50_years"].as_f64().unwrap());
    // The rate by hand from the shipped curve: lambda = sum over the tabulated segments of
    // the mean fragility times the drop in exceedance rate (trapezoid in lambda), plus
    // F(last) lambda(last) for the tail beyond 3 m/s; F lognormal, median 0.5 m/s,
    // beta 0.4. The binary integrates on log-log-interpolated sub-points, so the two
    // agree to the trapezoid's error on 40 levels (measured 0.8 %; 1.5 % allowed).
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../fragility/data/hazard_example_pgv.csv"))
            .unwrap();
    let pts: Vec<(f64, f64)> = text
        .lines()
        .skip(1)
        .map(|r| {
            let (a, b) = r.split_once(',').unwrap();
            (a.parse().unwrap(), b.parse().unwrap())
        })
        .collect();
    use statrs::distribution::ContinuousCDF;
    let nd = statrs::distribution::Normal::standard();
    let f = |x: f64| nd.cdf((x / 0.5).ln() / 0.4);
    let mut hand: f64 = pts.windows(2).map(|w| 0.5 * (f(w[0].0) + f(w[1].0)) * (w[0].1 - w[1].1)).sum();
    hand += f(pts.last().unwrap().0) * pts.last().unwrap().1;
    assert!((l / hand - 1.0).abs() < 0.015, "{l} against {hand} by hand");
    assert!((p - (1.0 - (-50.0 * l).exp())).abs() < 1e-12);
    let bad = base.join("h.csv");
    std::fs::write(&bad, "im,annual_rate\n0.1,1e-2\n0.2,2e-2\n").unwrap();
    let out = Command::new(BIN).args(["risk", "--hazard"]).arg(&bad).args(["--json"]).output().unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && e.contains("row 2") && e.contains("does not decrease"), "{e}");
    let _ = std::fs::remove_dir_all(&base);
}
