//! `rockfrag portfolio fragility` and `optimise` as a user runs them (issue 40): 120
//! bridges of the Bay Area example, their files, the class rule, the optimum against
//! every baseline at every budget, the same bytes on 1 and 2 threads, the fragility
//! file read back by `portfolio scenario`, and bad input refused with nothing written.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rockfrag-network-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ex(f: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/portfolio").join(f).to_string_lossy().to_string()
}

fn run_env(args: &[&str], threads: &str) -> Output {
    Command::new(BIN).args(args).env("RAYON_NUM_THREADS", threads).output().unwrap()
}

fn run(args: &[&str]) -> Output {
    run_env(args, "2")
}

/// The first `n` bridges of the example (its comment lines kept).
fn inventory(d: &Path, n: usize) -> String {
    let text = std::fs::read_to_string(ex("bayarea_inventory.csv")).unwrap();
    let mut lines: Vec<&str> = text.lines().filter(|l| l.starts_with('#')).collect();
    lines.extend(text.lines().filter(|l| !l.starts_with('#')).take(n + 1));
    let p = d.join("inv.csv");
    std::fs::write(&p, lines.join("\n") + "\n").unwrap();
    p.to_string_lossy().into_owned()
}

fn fragility(inv: &str, out: &Path, threads: &str, extra: &[&str]) -> Output {
    let r = ex_r();
    let mut a = vec!["portfolio", "fragility", "--inventory", inv, "--ruptures", &r, "--samples", "4", "--out"];
    let o = out.to_string_lossy().into_owned();
    a.push(&o);
    a.extend(extra);
    run_env(&a, threads)
}

fn ex_r() -> String {
    ex("ruptures.csv")
}

fn optimise_args(dir: &Path, out: &Path, extra: &[&str]) -> Vec<String> {
    let f = |n: &str| dir.join(n).to_string_lossy().into_owned();
    let mut a: Vec<String> = [
        "portfolio",
        "optimise",
        "--inventory",
        &f("inventory.csv"),
        "--fragility",
        &f("fragility.xml"),
        "--designs",
        &f("designs.csv"),
        "--ruptures",
        &ex_r(),
        "--budget",
        "1e6,3e6,1e7",
        "--fields",
        "256",
        "--out",
        &out.to_string_lossy(),
    ]
    .map(String::from)
    .to_vec();
    a.extend(extra.iter().map(|s| s.to_string()));
    a
}

fn csv_rows(p: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(p).unwrap();
    text.lines().filter(|l| !l.starts_with('#')).skip(1).map(split).collect()
}

/// Splits a CSV line (quoted cells allowed).
fn split(l: &str) -> Vec<String> {
    let mut r = csv::ReaderBuilder::new().has_headers(false).from_reader(l.as_bytes());
    r.records().next().unwrap().unwrap().iter().map(String::from).collect()
}

#[test]
fn fragility_and_optimise_on_120_bridges() {
    let d = tmp("whole");
    let inv = inventory(&d, 120);
    let (a, b) = (d.join("a"), d.join("b"));
    let o = fragility(&inv, &a, "2", &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o1 = fragility(&inv, &b, "1", &[]);
    assert!(o1.status.success());
    for f in ["fragility.xml", "fragility_pelicun.csv", "inventory.csv", "designs.csv", "curves.csv", "design_map.svg"]
    {
        assert_eq!(std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), "{f} on 1 and 2 threads");
    }
    // The class rule: in class exactly when pre-1971, 2-3 spans, L1 in range.
    let src = csv_rows(Path::new(&inv));
    let rows = csv_rows(&a.join("designs.csv"));
    assert_eq!(rows.len(), 120);
    let (mut inc, mut with) = (0, 0);
    for (r, s) in rows.iter().zip(&src) {
        let year: i32 = s[12].parse().unwrap();
        let spans: u32 = s[14].parse().unwrap();
        let len: f64 = s[13].parse().unwrap();
        let l1 = if spans == 3 { len / 2.14 } else { len / 2.0 };
        let expect = year < 1971 && (spans == 2 || spans == 3) && (15.2..61.5).contains(&l1);
        assert_eq!(r[1] == "true", expect, "{} ({year}, {spans} spans, L1 {l1}): {}", r[0], r[2]);
        if expect {
            inc += 1;
            assert_eq!(r[3], format!("{}_asbuilt", r[0]));
            if !r[6].is_empty() {
                with += 1;
                // The cost-optimal alpha is one of the admissible ones, between the ends.
                let adm: Vec<f64> = r[7].split(';').map(|x| x.parse().unwrap()).collect();
                let c: f64 = r[6].parse().unwrap();
                assert!(adm.contains(&c) && adm.len() == r[19].split(';').count());
            }
        } else {
            assert!(r[3].starts_with("HWB"), "{}", r[3]);
        }
        // Medians increase.
        let m: Vec<f64> = (8..12).map(|k| r[k].parse().unwrap()).collect();
        assert!(m.windows(2).all(|w| w[1] >= w[0]), "{m:?}");
    }
    assert!(inc >= 10 && with >= 1, "{inc} in class, {with} with an admissible alpha");
    // The fragility file reads back: a scenario on the filled inventory runs.
    let sc = d.join("sc");
    let o = run(&[
        "portfolio",
        "scenario",
        "--quiet",
        "--inventory",
        &a.join("inventory.csv").to_string_lossy(),
        "--fragility",
        &a.join("fragility.xml").to_string_lossy(),
        "--rupture",
        &ex("hayward_m7.xml"),
        "--fields",
        "128",
        "--out",
        &sc.to_string_lossy(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The optimiser: the optimum's EAL reduction at least every baseline's at every budget.
    let (oa, ob) = (d.join("oa"), d.join("ob"));
    let args = optimise_args(&a, &oa, &[]);
    let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("retrofit these"));
    let args = optimise_args(&a, &ob, &[]);
    let o = run_env(&args.iter().map(String::as_str).collect::<Vec<_>>(), "1");
    assert!(o.status.success());
    for f in ["frontier.csv", "chosen.csv", "frontier.svg", "chosen_map.svg"] {
        assert_eq!(std::fs::read(oa.join(f)).unwrap(), std::fs::read(ob.join(f)).unwrap(), "{f} on 1 and 2 threads");
    }
    let front = csv_rows(&oa.join("frontier.csv"));
    assert_eq!(front.len(), 12);
    for chunk in front.chunks(4) {
        let budget: f64 = chunk[0][0].parse().unwrap();
        let red: Vec<f64> = chunk.iter().map(|r| r[5].parse().unwrap()).collect();
        for (r, x) in chunk.iter().zip(&red) {
            let spent: f64 = r[3].parse().unwrap();
            assert!(spent <= budget * (1.0 + 1e-12), "{} spends {spent} of {budget}", r[1]);
            assert!(red[0] >= x - 1e-9 * x.abs(), "budget {budget}: optimum {} below {} {x}", red[0], r[1]);
        }
    }
    let chosen = csv_rows(&oa.join("chosen.csv"));
    assert!(!chosen.is_empty());
    let html = std::fs::read_to_string(oa.join("report.html")).unwrap();
    assert!(html.find("class=\"answer\"").unwrap() < html.find("<svg").unwrap(), "the answer first");
    // Another run's directory is refused without --overwrite.
    let args = optimise_args(&a, &oa, &["--objective", "ds3_q90"]);
    let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("overwrite"));
    let args = optimise_args(&a, &oa, &["--objective", "ds3_q90", "--overwrite"]);
    let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_input_is_refused_with_nothing_written() {
    let d = tmp("bad");
    let inv = inventory(&d, 30);
    let a = d.join("a");
    assert!(fragility(&inv, &a, "2", &[]).status.success());
    let check = |args: Vec<String>, needle: &str| {
        let out = PathBuf::from(args.iter().skip_while(|x| *x != "--out").nth(1).unwrap());
        let o = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(needle), "{needle}: {err}");
        assert!(!out.exists(), "{needle}: {} was written", out.display());
    };
    let x = d.join("x");
    let with = |flag: &str, v: &str| {
        let mut a = optimise_args(&a, &x, &[]);
        let k = a.iter().position(|s| s == flag).unwrap();
        a[k + 1] = v.into();
        a
    };
    check(with("--budget", "-5e6"), "--budget -5000000");
    check(with("--budget", "0"), "a budget must be a positive amount");
    check(optimise_args(&a, &x, &["--objective", "max"]), "expected eal, ds3_mean or ds3_q90");
    check(optimise_args(&a, &x, &["--cost-model", "deck:0"]), "--cost-model \"deck:0\"");
    // A retrofit cost column that is not positive.
    let inv_text = std::fs::read_to_string(a.join("inventory.csv")).unwrap();
    let mut lines: Vec<String> = inv_text.lines().map(String::from).collect();
    let h = lines.iter().position(|l| l.starts_with("id,")).unwrap();
    lines[h] += ",retrofit_cost";
    for l in lines.iter_mut().skip(h + 1) {
        *l += ",0";
    }
    let zero = d.join("inv_zero.csv");
    std::fs::write(&zero, lines.join("\n") + "\n").unwrap();
    check(
        with("--inventory", &zero.to_string_lossy())
            .into_iter()
            .chain(["--cost-model".into(), "column".into()])
            .collect(),
        "is not positive",
    );
    // A design row of a bridge the inventory does not have.
    let designs = std::fs::read_to_string(a.join("designs.csv")).unwrap();
    let first_in = designs.lines().skip(1).find(|l| l.split(',').nth(1) == Some("true")).unwrap();
    let id = first_in.split(',').next().unwrap().to_string();
    let bad = d.join("designs_bad.csv");
    std::fs::write(&bad, designs.replace(&format!("{id},true"), "NOPE,true")).unwrap();
    check(with("--designs", &bad.to_string_lossy()), "\"NOPE\" is not in the inventory");
    // An inventory column the mapping needs that does not parse, and M = 0.
    let t = std::fs::read_to_string(&inv).unwrap().replacen(",1962,", ",19x2,", 1);
    let inv_bad = d.join("inv_bad.csv");
    std::fs::write(&inv_bad, t).unwrap();
    let y = d.join("y");
    let args = |i: &str, m: &str| -> Vec<String> {
        ["portfolio", "fragility", "--inventory", i, "--samples", m, "--out", &y.to_string_lossy()]
            .map(String::from)
            .to_vec()
    };
    check(args(&inv_bad.to_string_lossy(), "4"), "yearBuilt = \"19x2\" is not a whole number");
    check(args(&inv, "0"), "M >= 1");
    std::fs::remove_dir_all(&d).ok();
}
