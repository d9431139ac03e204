//! The output-directory rule (issue 42, `rockfrag_outdir`) for every command that
//! writes a directory: a second run with other options is refused, naming what
//! differs, and loses nothing of the first; with `--overwrite` nothing of the first
//! run is left beside the second's results, and a file the user put there is kept.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rockfrag-outdir-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[String]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn args(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}\n{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
}

/// Every file under `d` (relative, sorted) with its bytes.
fn files(d: &Path) -> Vec<(String, Vec<u8>)> {
    fn walk(root: &Path, d: &Path, out: &mut Vec<(String, Vec<u8>)>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.push((p.strip_prefix(root).unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()));
            }
        }
    }
    let mut out = Vec::new();
    walk(d, d, &mut out);
    out.sort();
    out
}

fn names(d: &Path) -> Vec<String> {
    files(d).into_iter().map(|(n, _)| n).collect()
}

/// Runs `first` into `out`, then `second` without and with `--overwrite`: the refusal
/// names `differing` and changes no byte; the overwrite leaves exactly the files a
/// fresh run of `second` writes (compared by name with a run into an empty directory),
/// plus the user's own `notes.txt`.
fn check_rule(
    name: &str,
    first: &dyn Fn(&Path) -> Vec<String>,
    second: &dyn Fn(&Path) -> Vec<String>,
    differing: &str,
) {
    let d = tmp(name);
    let (out, fresh) = (d.join("out"), d.join("fresh"));
    ok(&run(&first(&out)));
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let before = files(&out);
    let o = run(&second(&out));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{name}: a second run with other options was not refused");
    assert!(e.contains(differing) && e.contains("--overwrite"), "{name}: {e}");
    assert_eq!(files(&out), before, "{name}: the refused run changed the first run's files");
    let mut again = second(&out);
    again.push("--overwrite".into());
    ok(&run(&again));
    ok(&run(&second(&fresh)));
    let mut want = names(&fresh);
    want.push("notes.txt".into());
    want.sort();
    assert_eq!(names(&out), want, "{name}: the overwrite left files of the first run (or lost the user's)");
    assert_eq!(std::fs::read(out.join("notes.txt")).unwrap(), b"mine");
    std::fs::remove_dir_all(&d).ok();
}

fn assess(out: &Path, records: &str, extra: &[&str]) -> Vec<String> {
    let mut a = args(&[
        "assess",
        "--motions",
        "fema-p695",
        "--records",
        records,
        "--stripes",
        "pgv:0.3:1.2:2",
        "--alphas",
        "pi/20:pi/10:2",
        "--asbuilt",
        "sdof",
        "--bootstrap",
        "0",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    a.extend(args(extra));
    a
}

#[test]
fn assess_replaces_a_run_of_other_options_only_when_told_and_leaves_nothing_of_it() {
    // The first run writes a surrogate comparison and exports that the second does not.
    check_rule(
        "assess",
        &|out| assess(out, "4", &["--models", "study", "--export", "nrml,pelicun"]),
        &|out| assess(out, "5", &[]),
        "differing: export, models, records",
    );
}

fn ex(f: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/portfolio").join(f).to_string_lossy().into_owned()
}

fn portfolio(cmd: &str, out: &Path, fields: &str, retrofit: bool) -> Vec<String> {
    let mut a = args(&["portfolio", cmd]);
    if cmd == "risk" {
        a.extend(args(&["--ruptures", &ex("ruptures.csv")]));
    } else {
        a.extend(args(&["--rupture", &ex("hayward_m7.xml")]));
    }
    a.extend(args(&[
        "--inventory",
        &ex("bayarea_inventory.csv"),
        "--fragility",
        &ex("fig21_fragility.xml"),
        "--fields",
        fields,
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]));
    if retrofit {
        a.extend(args(&["--retrofit", &ex("retrofit_pre1971.csv")]));
    }
    a
}

#[test]
fn portfolio_scenario_and_risk_follow_the_same_rule() {
    // With a retrofit the scenario writes comparison.csv and retrofit/ too.
    check_rule(
        "scenario",
        &|out| portfolio("scenario", out, "128", true),
        &|out| portfolio("scenario", out, "256", false),
        "differing: fields, retrofit",
    );
    check_rule(
        "risk",
        &|out| portfolio("risk", out, "128", true),
        &|out| portfolio("risk", out, "128", false),
        "differing: retrofit",
    );
    // Another command's directory is named as such.
    let d = tmp("cross");
    ok(&run(&portfolio("scenario", &d, "128", false)));
    let o = run(&portfolio("risk", &d, "128", false));
    assert!(String::from_utf8_lossy(&o.stderr).contains("the results of `rockfrag portfolio scenario`"));
    std::fs::remove_dir_all(&d).ok();
}

/// A planned study, then a small one of another configuration: the plan's files go.
#[test]
fn a_study_of_another_configuration_replaces_the_plan_and_nothing_of_it_is_left() {
    let d = tmp("study-configs");
    let cfg = |dir: &Path, n: usize| -> PathBuf {
        let mut c = rockfrag_study::StudyConfig::default_study();
        c.n_bridges = n;
        c.decision_cases = None;
        let lower = (2 * n * 57).div_ceil(80);
        c.scale_groups = vec![
            rockfrag_sampling::ScaleGroup { count: lower, low: 0.5, high: 1.2 },
            rockfrag_sampling::ScaleGroup { count: 2 * n - lower, low: 1.25, high: 2.5 },
        ];
        let p = dir.join(format!("cfg{n}.ron"));
        std::fs::write(&p, rockfrag_study::config_ron(&c).unwrap()).unwrap();
        p
    };
    let (a, b) = (cfg(&d, 40), cfg(&d, 30));
    let plan = |cfg: &Path, out: &Path| {
        let mut v = args(&["study", "--plan", "slurm", "--shards", "2", "--config"]);
        v.extend([cfg.to_string_lossy().into_owned(), "--out".into(), out.to_string_lossy().into_owned()]);
        v
    };
    let planned = |cfg: &Path, out: &Path| {
        let mut v = plan(cfg, out);
        v[2] = "hyperqueue".into();
        v
    };
    check_rule("study", &|out| plan(&a, out), &|out| planned(&b, out), "differing keys: n_bridges");
    std::fs::remove_dir_all(&d).ok();
}
