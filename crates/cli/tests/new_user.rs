//! What a new user meets first (issue 33), tried as they would try it: configuration
//! typos refused with the key, its line and the nearest valid key; a failed or foreign
//! run that loses nothing in an existing study directory; an unknown motion set named
//! with the valid ones; error chains printed once; and defaults that answer like the
//! study (the default study's models, a warning for the paper's equations as printed).
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rockfrag-new-user-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// The default configuration with `edit` applied to its text.
fn default_with(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let printed = String::from_utf8(run(&["study", "--print-default-config"]).stdout).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, edit(printed)).unwrap();
    p
}

/// A study directory whose configuration is written and nothing else run: a plan.
fn planned_study(dir: &Path, cfg: Option<&Path>) -> Output {
    let mut args = vec!["study", "--plan", "slurm", "--shards", "1", "--out", dir.to_str().unwrap()];
    if let Some(c) = cfg {
        args.extend(["--config", c.to_str().unwrap()]);
    }
    run(&args)
}

#[test]
fn configuration_typos_are_refused_with_the_key_its_line_and_the_nearest_key() {
    let dir = tmp("typos");
    let out = dir.join("study");
    for (from, to, want) in [
        ("bootstrap: 500", "bootstrapp: 50", "unknown field `bootstrapp` of StudyConfig at line"),
        ("motions: PaperLike", "motion: PaperLike", "did you mean `motions`?"),
        ("n_bridges: 320", "n_bridge: 40", "did you mean `n_bridges`?"),
        ("impact_rule: contact", "impact_rule: contatc", "unknown variant `contatc`"),
    ] {
        let cfg = default_with(&dir, "typo.ron", |t| t.replacen(from, to, 1));
        let line = std::fs::read_to_string(&cfg).unwrap().lines().position(|l| l.contains(to)).unwrap() + 1;
        let o = run(&["study", "--config", cfg.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        let e = stderr(&o);
        assert!(!o.status.success() && e.contains(want), "{to}: {e}");
        assert!(e.contains(&format!("at line {line},")), "{to}: the line {line} is named: {e}");
        assert!(!out.exists(), "{to}: nothing is written for a configuration that does not read");
    }
    // A key left out takes the printed default, not a value of its own.
    let cfg = dir.join("short.ron");
    std::fs::write(&cfg, "StudyConfig(\n    n_bridges: 320,\n)\n").unwrap();
    let o = planned_study(&out, Some(&cfg));
    assert!(o.status.success(), "{}", stderr(&o));
    let written = std::fs::read_to_string(out.join("study_config.ron")).unwrap();
    let default = rockfrag_study::config_ron(&rockfrag_study::StudyConfig::default_study()).unwrap();
    assert_eq!(written, default, "a file of one key is the default study");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_failed_or_foreign_run_loses_nothing_in_an_existing_study() {
    let dir = tmp("foreign");
    let out = dir.join("study");
    assert!(planned_study(&out, None).status.success());
    let before = std::fs::read(out.join("study_config.ron")).unwrap();
    // A motion folder that does not exist: refused before any work, with the valid names.
    let o = run(&["study", "--motions", "/nonexistent", "--out", out.to_str().unwrap()]);
    let e = stderr(&o);
    assert!(!o.status.success() && e.contains("paper-like") && e.contains("fema-p695"), "{e}");
    let o = run(&["study", "--motions", "fema-p965", "--out", out.to_str().unwrap()]);
    assert!(stderr(&o).contains("did you mean `fema-p695`?"), "{}", stderr(&o));
    // Another configuration into the same directory: refused, naming what differs.
    let other = default_with(&dir, "other.ron", |t| t.replacen("bootstrap: 500", "bootstrap: 50", 1));
    let o = planned_study(&out, Some(&other));
    let e = stderr(&o);
    assert!(!o.status.success() && e.contains("differing keys: bootstrap") && e.contains("--overwrite"), "{e}");
    assert_eq!(std::fs::read(out.join("study_config.ron")).unwrap(), before, "the study's configuration is kept");
    // A configuration naming a file that does not exist writes nothing either.
    let missing = default_with(&dir, "missing.ron", |t| {
        t.replacen("population_file: None", "population_file: Some(\"/no/such.ron\")", 1)
    });
    let o = planned_study(&out, Some(&missing));
    assert!(!o.status.success() && stderr(&o).contains("/no/such.ron"), "{}", stderr(&o));
    assert_eq!(std::fs::read(out.join("study_config.ron")).unwrap(), before);
    // With --overwrite the new configuration replaces the old.
    let o = run(&[
        "study",
        "--plan",
        "slurm",
        "--shards",
        "1",
        "--overwrite",
        "--config",
        other.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(out.join("study_config.ron")).unwrap().contains("bootstrap: 50,"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_error_chain_prints_each_cause_once() {
    let o = run(&["study", "--config", "/nonexistent/study.ron"]);
    let e = stderr(&o);
    assert!(!o.status.success());
    assert_eq!(e.matches("No such file or directory").count(), 1, "{e}");
    assert!(e.contains("/nonexistent/study.ron"), "{e}");
}

/// The curves of `rockfrag fragility --csv` at the Fig. 21 bridge: (PGV, as-built DS1).
fn asbuilt_ds1(extra: &[&str]) -> (Vec<(f64, f64)>, String) {
    let mut args = vec!["fragility", "--csv", "--pgv", "0.05:2:5"];
    args.extend(extra);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout.clone()).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let (pgv, ds1) = (
        header.iter().position(|h| *h == "pgv_m_s").unwrap(),
        header.iter().position(|h| *h == "asbuilt_ds1").unwrap(),
    );
    let rows = lines
        .map(|l| {
            let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (c[pgv], c[ds1])
        })
        .collect();
    (rows, stderr(&o))
}

#[test]
fn the_default_models_answer_like_the_study() {
    // The default study's refit: the as-built column barely reaches slight damage at
    // PGV 0.05 m/s (DS1 median drift 0.7 %), where the printed Eq. (15) gives 0.97.
    let (rows, warn) = asbuilt_ds1(&[]);
    assert!((rows[0].0 - 0.05).abs() < 1e-12, "{}", rows[0].0);
    assert!(rows[0].1 < 0.01, "as-built DS1 at PGV 0.05 m/s by the default models: {}", rows[0].1);
    assert!(warn.is_empty(), "{warn}");
    let (printed, warn) = asbuilt_ds1(&["--models", "paper-as-printed"]);
    assert!(printed[0].1 > 0.9, "{}", printed[0].1);
    assert_eq!(warn.lines().count(), 1, "one line of warning: {warn}");
    assert!(warn.contains("Eq. (15)") && warn.contains("paper-corrected"), "{warn}");
    // `design --json` answers as the study's summary does for its paper-form refit.
    let o = run(&["design", "--hazard", "example", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let expected: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../xtask/expected_summary.json"))
            .unwrap(),
    )
    .unwrap();
    let study = &expected["design_answer"]["study, paper form"];
    assert_eq!(v["admissible"], study["admissible"], "{v}");
    assert_eq!(v["paper_reading"], study["paper_reading"], "{v}");
}

/// `rockfrag validate` refuses what it cannot check before any analysis: a directory
/// that holds no study, stripes of an IM the model sets do not read, and a study with
/// no model files; each error names the file or the value.
#[test]
fn validate_refuses_what_it_cannot_check() {
    let d = tmp("validate");
    let o = run(&["validate", "--study", d.to_str().unwrap(), "--out", d.join("v").to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("has no study_config.ron"), "{}", stderr(&o));
    let o = run(&["validate", "--study", d.to_str().unwrap(), "--stripes", "sa1:0.1:1:3"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("the model sets are PGV models"), "{}", stderr(&o));
    let o = run(&["validate", "--study", d.to_str().unwrap(), "--bridges", "0"]);
    assert!(stderr(&o).contains("bridges 0"), "{}", stderr(&o));
    // A planned study has its configuration but no models yet.
    let s = d.join("planned");
    assert!(planned_study(&s, None).status.success());
    let o = run(&["validate", "--study", s.to_str().unwrap(), "--out", d.join("v2").to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("holds no study models"), "{}", stderr(&o));
    std::fs::remove_dir_all(&d).ok();
}
