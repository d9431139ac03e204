//! End-to-end tests of `rockfrag study`: determinism on 1 and 2 threads, a killed run
//! resumed to byte-identical outputs, and bad input named.
use rockfrag_sampling::ScaleGroup;
use rockfrag_study::StudyConfig;
use rockfrag_study::motion_set::MotionSource;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

/// The default study made small, as a configuration value (a field renamed in the
/// library fails to compile here instead of silently leaving the default in place).
fn small_config(dir: &Path) -> PathBuf {
    let mut c = StudyConfig::default_study();
    c.n_bridges = 40;
    c.direct = None;
    // A few training cases across alpha, so that resume and determinism cover them.
    c.decision_cases = Some(rockfrag_study::config::DecisionCases {
        bridges: 6,
        records: 1,
        stripes: "pgv:0.2:1.5:3".into(),
        alphas: "pi/20:pi/8:3".into(),
        seed: 5,
    });
    c.scale_groups =
        vec![ScaleGroup { count: 57, low: 0.5, high: 1.2 }, ScaleGroup { count: 23, low: 1.25, high: 2.5 }];
    c.mc_samples = 20000;
    c.pgv_levels = 12;
    c.rocking_tail_s = 8.0;
    let MotionSource::PaperLike { near_fault, far_field, .. } = &mut c.motions else {
        panic!("the default motion set is the paper-like preset")
    };
    (*near_fault, *far_field) = (90, 90);
    let p = dir.join("small.ron");
    std::fs::write(&p, rockfrag_study::config_ron(&c).unwrap()).unwrap();
    p
}

/// `--print-default-config` prints the configuration the library runs by default.
#[test]
fn the_printed_default_configuration_is_the_library_default() {
    let out = Command::new(BIN).args(["study", "--print-default-config"]).output().unwrap();
    assert!(out.status.success());
    let printed = StudyConfig::from_ron(&String::from_utf8(out.stdout).unwrap(), "stdout").unwrap();
    let ron = |c: &StudyConfig| rockfrag_study::config_ron(c).unwrap();
    assert_eq!(ron(&printed), ron(&StudyConfig::default_study()));
}

fn run(cfg: &Path, out: &Path, threads: &str, extra: &[&str]) {
    let status = Command::new(BIN)
        .args(["study", "--quiet", "--config"])
        .arg(cfg)
        .arg("--out")
        .arg(out)
        .args(extra)
        .env("RAYON_NUM_THREADS", threads)
        .status()
        .unwrap();
    assert!(status.success(), "study failed");
}

fn outputs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name().unwrap() != "timings.json"
                && p.extension().is_some_and(|e| e != "ron" || !p.ends_with("small.ron"))
        })
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .collect();
    v.sort();
    v
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rockfrag-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn study_is_deterministic_and_resumes_after_a_kill() {
    let base = tmp("det");
    let cfg = small_config(&base);
    let (a, b, c) = (base.join("a"), base.join("b"), base.join("c"));
    run(&cfg, &a, "1", &[]);
    run(&cfg, &b, "2", &[]);
    let oa = outputs(&a);
    assert!(oa.iter().any(|(n, _)| n == "report.md") && oa.iter().any(|(n, _)| n == "models.ron"));
    assert!(oa.iter().any(|(n, _)| n == "cases.csv"));
    assert_eq!(oa, outputs(&b), "1 and 2 threads must give the same bytes");
    let report = String::from_utf8(std::fs::read(a.join("report.md")).unwrap()).unwrap();
    for section in [
        "## Response classes",
        "Eq. (10)",
        "Eq. (15)",
        "Weight sensitivity",
        "Admissible slenderness",
        "impact rule",
        "differs from the paper",
    ] {
        assert!(report.contains(section), "report lacks {section}");
    }
    // The fitted model set loads into `rockfrag fragility`.
    let out = Command::new(BIN)
        .args(["fragility", "--method", "closed-form", "--pgv", "0.1:1:3", "--models"])
        .arg(a.join("models.ron"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // ... and prints the curves that the library computes from that file.
    let models = rockfrag_study::outputs::load_models(&a.join("models.ron").to_string_lossy()).unwrap();
    let pts = rockfrag_fragility::fragility_curves(
        &models,
        &rockfrag_fragility::Capacities::default(),
        &rockfrag_fragility::SampleCase::default(),
        &rockfrag_fragility::pgv_levels(0.1, 1.0, 3).unwrap(),
        rockfrag_fragility::Method::ClosedForm,
    )
    .unwrap();
    assert_eq!(String::from_utf8(out.stdout).unwrap(), rockfrag_study::outputs::curves_csv(&pts).unwrap());
    assert_ne!(models, rockfrag_fragility::ModelSet::paper(), "the study's own models, not the paper's");

    // Kill a run midway, once some (not all) cases are on disk: the test fails if the
    // run finished before the kill or wrote no case.
    std::fs::create_dir_all(&c).unwrap();
    let mut child = Command::new(BIN)
        .args(["study", "--quiet", "--config"])
        .arg(&cfg)
        .arg("--out")
        .arg(&c)
        .env("RAYON_NUM_THREADS", "1")
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let partial = c.join("cases.partial.csv");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(300);
    let mut running = true;
    while std::time::Instant::now() < deadline {
        let lines = std::fs::read_to_string(&partial).map(|t| t.lines().count()).unwrap_or(0);
        if child.try_wait().unwrap().is_some() {
            running = false;
            break;
        }
        if lines >= 2 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    let _ = child.wait();
    assert!(running, "the study finished before it could be killed");
    let rows = std::fs::read_to_string(&partial).unwrap().lines().count() - 1;
    assert!((1..80).contains(&rows), "killed with {rows} of 80 cases on disk");
    assert!(!c.join("cases.csv").exists(), "a killed run leaves no cases.csv");
    // Also make the resume path see a half-written last line.
    let mut t = std::fs::read_to_string(&partial).unwrap();
    t.push_str("41,20,FF01a_RSN953_NORTHR_MUL0");
    std::fs::write(&partial, t).unwrap();
    run(&cfg, &c, "2", &["--resume"]);
    assert_eq!(outputs(&a), outputs(&c), "a resumed run must give the same bytes");
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn a_missing_record_directory_is_named() {
    let base = tmp("bad");
    let mut c = StudyConfig::default_study();
    c.records_dir = Some("/nonexistent/records".into());
    let cfg = base.join("bad.ron");
    std::fs::write(&cfg, rockfrag_study::config_ron(&c).unwrap()).unwrap();
    let out = Command::new(BIN)
        .args(["study", "--quiet", "--config"])
        .arg(&cfg)
        .arg("--out")
        .arg(base.join("o"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/records"), "{err}");
    let bad = base.join("broken.ron");
    std::fs::write(&bad, "StudyConfig(\n  n_bridges: x)").unwrap();
    let out = Command::new(BIN).args(["study", "--config"]).arg(&bad).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("line 2"));
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn ims_of_the_embedded_suite_and_bad_files() {
    let out = Command::new(BIN).args(["ims", "--json"]).output().unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let arr = v.as_array().unwrap();
    assert_eq!(arr.len(), 100);
    let keys: Vec<&str> = arr[0].as_object().unwrap().keys().map(|k| k.as_str()).collect();
    assert_eq!(keys[0], "file");
    assert!(keys.contains(&"cav2_m_s") && keys.contains(&"omega_v_rad_s") && keys.len() == 21);
    let dir = tmp("ims");
    let bad = dir.join("bad.AT2");
    std::fs::write(&bad, "x\ny\nACCELERATION IN G\nNPTS= 3, DT= .01\n1 2\n").unwrap();
    let good = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../motions/tests/data/at2-samples/NIS090.AT2");
    let out = Command::new(BIN).arg("ims").arg(&bad).arg(&good).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("bad.AT2"));
    // The good file is still processed: its row holds the library's IMs of that file.
    let stdout = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 2, "{stdout}");
    let m = rockfrag_motions::IntensityMeasures::compute(
        &rockfrag_motions::read_record(&good).unwrap(),
        &rockfrag_motions::ImOptions::default(),
    )
    .unwrap();
    let mut want = vec![good.display().to_string()];
    want.extend(rockfrag_study::outputs::ims_csv_row(&m));
    assert_eq!(lines[1], want.join(","));
    let _ = std::fs::remove_dir_all(&dir);
}
