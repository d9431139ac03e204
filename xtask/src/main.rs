//! `cargo xtask`: project automation.
//!
//! * `cargo xtask reproduce [--motions paper-like|fema-p695|DIR] [--check] [--bless]
//!   [--out DIR]`: runs the paper's study (the embedded default configuration, all seeds
//!   pinned; by default on the paper-like motion set, `--motions fema-p695` on the
//!   embedded FEMA P695 records) in release into `target/reproduce/`, then prints a
//!   one-screen summary. `--check` compares the summary with
//!   `xtask/expected_summary.json` (paper-like) or `xtask/expected_summary_fema_p695.json`
//!   exactly (the study is byte-deterministic) and names every difference; `--bless`
//!   copies this run's summary over that file, a deliberate act whose diff is read.
use anyhow::{Context, Result, bail};
use rockfrag_study::analysis::Summary;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

/// The workspace root (resolved: no `xtask/..` in the paths it prints).
fn root() -> PathBuf {
    let r = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    std::fs::canonicalize(&r).unwrap_or(r)
}

/// Files of the default study's output that the repository ships, (output file, its
/// copy in the repository): the `study` and `study-stepwise` model sets and the
/// README's headline figure. `--check` fails when a fresh run differs from a copy.
const SHIPPED: [(&str, &str); 3] = [
    ("models_paper_form.ron", "crates/fragility/data/study_paper_form.ron"),
    ("models.ron", "crates/fragility/data/study_stepwise.ron"),
    ("fig21_study_paper_form_overturn.svg", "docs/fig21_study_paper_form_overturn.svg"),
];

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let r = match args.first().map(String::as_str) {
        None | Some("help") | Some("--help") => {
            println!(
                "cargo xtask <task>\n\ntasks:\n  reproduce [--motions paper-like|fema-p695|DIR] [--check] [--bless] [--out DIR]\n                 run the paper's study (default: the paper-like motion set) and summarise it\n  help           this text"
            );
            Ok(ExitCode::SUCCESS)
        }
        Some("reproduce") => reproduce(&args[1..]),
        Some(other) => {
            eprintln!("xtask: unknown task {other:?}; see `cargo xtask help`");
            Ok(ExitCode::FAILURE)
        }
    };
    match r {
        Ok(c) => c,
        Err(e) => {
            eprintln!("xtask: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn read_json(p: &Path) -> Result<Value> {
    let t = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
    serde_json::from_str(&t).with_context(|| format!("parsing {}", p.display()))
}

fn reproduce(args: &[String]) -> Result<ExitCode> {
    let check = args.iter().any(|a| a == "--check");
    let bless = args.iter().any(|a| a == "--bless");
    let out = match args.iter().position(|a| a == "--out") {
        Some(i) => PathBuf::from(args.get(i + 1).context("--out needs a directory")?),
        None => root().join("target/reproduce"),
    };
    let motions = match args.iter().position(|a| a == "--motions") {
        Some(i) => args.get(i + 1).context("--motions needs paper-like, fema-p695 or a folder")?.clone(),
        None => "paper-like".to_string(),
    };
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let t0 = Instant::now();
    let status = Command::new(&cargo)
        .current_dir(root())
        .args([
            "run",
            "--release",
            "--quiet",
            "-p",
            "rockfrag-cli",
            "--",
            "study",
            "--overwrite",
            "--validate",
            "--motions",
        ])
        .arg(&motions)
        .arg("--out")
        .arg(&out)
        .status()
        .context("running cargo")?;
    if !status.success() {
        bail!("the study failed");
    }
    let wall = t0.elapsed().as_secs_f64();
    let summary_path = out.join("summary.json");
    let s = read_summary(&summary_path)?;
    let t = read_json(&out.join("timings.json"))?;
    print_summary(&s, &t, &out, &motions, wall);
    let expected_path = match motions.as_str() {
        "paper-like" => root().join("xtask/expected_summary.json"),
        "fema-p695" => root().join("xtask/expected_summary_fema_p695.json"),
        _ if check || bless => bail!("--check and --bless compare the paper-like or fema-p695 sets only"),
        _ => root().join("xtask/expected_summary.json"),
    };
    // What the default (paper-like) study also owns in the repository: the model sets
    // `rockfrag fragility`, `design` and `risk` default to, and the README's figure.
    let owned: Vec<(PathBuf, PathBuf)> = if motions == "paper-like" {
        SHIPPED.iter().map(|(from, to)| (out.join(from), root().join(to))).collect()
    } else {
        Vec::new()
    };
    if bless {
        std::fs::copy(&summary_path, &expected_path)
            .with_context(|| format!("copying {} to {}", summary_path.display(), expected_path.display()))?;
        println!("wrote {} (read its diff before committing it)", expected_path.display());
        for (from, to) in &owned {
            std::fs::copy(from, to).with_context(|| format!("copying {} to {}", from.display(), to.display()))?;
            println!("wrote {}", to.display());
        }
    }
    if check {
        read_summary(&expected_path)?;
        let mut problems = compare(&read_json(&expected_path)?, &read_json(&summary_path)?);
        for (from, to) in &owned {
            let (a, b) = (std::fs::read(from), std::fs::read(to));
            if a.is_err() || a.ok() != b.ok() {
                problems.push(format!(
                    "{} differs from this run's {} (cargo xtask reproduce --bless replaces it)",
                    to.display(),
                    from.display()
                ));
            }
        }
        if problems.is_empty() {
            println!("check: the summary equals {} exactly", expected_path.display());
        } else {
            for p in &problems {
                eprintln!("check: {p}");
            }
            return Ok(ExitCode::FAILURE);
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The one-screen summary of a run: classes, rules, refits, the balance point, the
/// admissible ranges and answers, the as-built models, and the stage times.
fn print_summary(s: &Summary, t: &Value, out: &Path, motions: &str, wall: f64) {
    let c = &s.classes;
    println!("rockfrag reproduce: {} (motions: {motions})", out.display());
    println!(
        "classes (full contact / rocking / overturned): {} / {} / {}   paper: 178 / 386 / 76",
        c.full_contact, c.rocking, c.overturned
    );
    println!("impact rules (main: {}):", s.impact_rule);
    for (k, v) in &s.impact_rules.0 {
        let c = &v.classes;
        println!(
            "  {k:8} classes {} / {} / {}, impacts {}, truncated sequences {}",
            c.full_contact, c.rocking, c.overturned, v.impacts, v.truncated_sequences
        );
    }
    println!("paper-form refits (this study | paper):");
    let paper = rockfrag_fragility::ModelSet::paper();
    let f2 = |v: &Option<f64>| format!("{:.2}", v.unwrap_or(f64::NAN));
    for (key, eq, _, _) in rockfrag_study::analysis::PAPER_PERFORMANCE {
        let Some(m) = s.paper_form.get(key) else {
            println!("  {eq:9} {key:24} not fitted");
            continue;
        };
        let coef: Vec<String> = m.coefficients.iter().map(f2).collect();
        let pp: Vec<String> = paper.coefficients(key).unwrap_or_default().iter().map(|v| format!("{v:.2}")).collect();
        let perf = if let Some(r2) = m.cv_r2 {
            format!("CV R2 {r2:.2}")
        } else if let Some((a, r)) = &m.cv_accuracy_recall {
            format!("CV acc {} rec {}", f2(a), f2(r))
        } else {
            String::new()
        };
        println!("  {eq:9} [{}] | [{}]  {perf}", coef.join(", "), pp.join(", "));
    }
    if let Some(b) = &s.balance {
        println!(
            "P(O|U) balance point: {} n0/n1, accuracy {:.3}, recall {:.3}   paper: 0.9, 0.81",
            f2(&b.factor),
            b.accuracy.unwrap_or(f64::NAN),
            b.recall.unwrap_or(f64::NAN)
        );
    }
    println!("admissible alpha (paper: pi/15 to pi/10):");
    for (k, v) in &s.admissible_alpha.0 {
        match v {
            Some([a, b]) => {
                println!("  {k:40} pi/{:.1} to pi/{:.1}", std::f64::consts::PI / a, std::f64::consts::PI / b)
            }
            None => println!("  {k:40} none"),
        }
    }
    let pi_of = |x: f64| format!("pi/{:.1}", std::f64::consts::PI / x);
    let range = |r: &Option<[f64; 2]>| match r {
        Some([a, b]) => format!("{} to {}", pi_of(*a), pi_of(*b)),
        None => "none".to_string(),
    };
    println!("design answer (admissible | the paper's reading | risk-optimal alpha):");
    for (k, v) in &s.design_answer.0 {
        println!(
            "  {k:40} {} | {} | {}",
            range(&v.admissible),
            range(&v.paper_reading),
            v.risk_optimal_alpha.map(pi_of).unwrap_or_else(|| "none".into())
        );
    }
    if let Some(v) = &s.design_answer_direct {
        println!(
            "  {:40} {} | {} | {}",
            "Fig. 21 bridge by direct simulation",
            range(&v.admissible),
            range(&v.paper_reading),
            v.risk_optimal_alpha.map(pi_of).unwrap_or_else(|| "none".into())
        );
    }
    if let Some(v) = &s.validation {
        println!(
            "held-out validation on {} bridges (largest mean | largest |surrogate - direct|, P_O / P_C / DS4):",
            v.bridges
        );
        let f = |x: &[Option<f64>; 3]| x.map(|v| v.map(|v| format!("{v:.3}")).unwrap_or("-".into())).join(" / ");
        for (k, m) in &v.sets.0 {
            println!(
                "  {k:52} {:2} of {} bridges within | {} | {} | {}",
                m.bridges_passing,
                v.bridges,
                f(&m.worst_mean),
                f(&m.worst_max),
                if m.passes { "passes" } else { "fails" }
            );
        }
        println!("  the study's answer comes from: {}", v.trusted_route);
    }
    if let Some([p10, p50, p90]) = s.full_contact_drift_ratio {
        println!("rocking / as-built column drift in full contact: median {p50:.3} (10-90 %: {p10:.2}-{p90:.2})");
    }
    for a in &s.asbuilt {
        println!("as-built {}: cases past DS1-DS4 {:?}, collapsed {}", a.model, a.past_ds, a.collapsed);
    }
    if let Some(m) = t["stage_seconds"].as_object() {
        for (k, v) in m {
            println!("  {k:50} {:6.2} s", v.as_f64().unwrap_or(f64::NAN));
        }
    }
    println!(
        "study wall time {:.2} s ({} threads); with the release build {wall:.1} s",
        t["wall_seconds"].as_f64().unwrap_or(f64::NAN),
        t["threads"]
    );
}

/// The summary, read with the study's own types (a missing or mistyped field is an
/// error naming it).
fn read_summary(p: &Path) -> Result<Summary> {
    let t = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
    serde_json::from_str(&t).with_context(|| format!("parsing {} as a study summary", p.display()))
}

/// Exact comparison: the study is byte-deterministic, so every field of the summary
/// (class counts of every rule, every coefficient, CV figures, the balance point, the
/// admissible ranges) must equal the expected one. Every difference is listed with its
/// path, the expected and the actual value; arrays and maps must have the same length
/// and keys in the same order.
fn compare(e: &Value, s: &Value) -> Vec<String> {
    let mut p = Vec::new();
    diff("summary", e, s, &mut p);
    p
}

fn diff(path: &str, e: &Value, s: &Value, out: &mut Vec<String>) {
    match (e, s) {
        (Value::Object(a), Value::Object(b)) => {
            let (ka, kb): (Vec<&String>, Vec<&String>) = (a.keys().collect(), b.keys().collect());
            if ka != kb {
                out.push(format!("{path}: keys {kb:?}, expected {ka:?}"));
            }
            for (k, v) in a {
                if let Some(w) = b.get(k) {
                    diff(&format!("{path}.{k}"), v, w, out);
                }
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                out.push(format!("{path}: {} entries, expected {}", b.len(), a.len()));
            }
            for (i, (v, w)) in a.iter().zip(b).enumerate() {
                diff(&format!("{path}[{i}]"), v, w, out);
            }
        }
        _ if e != s => out.push(format!("{path}: expected {e}, got {s}")),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_difference_is_named_with_its_path() {
        let e: Value = serde_json::json!({"classes": {"rocking": 404}, "c": [1.5, 2.0], "m": {"a": null}});
        let same = e.clone();
        assert!(compare(&e, &same).is_empty());
        let s: Value = serde_json::json!({"classes": {"rocking": 405}, "c": [1.5], "m": {"a": [0.1, 0.2]}});
        let p = compare(&e, &s);
        assert_eq!(
            p,
            vec![
                "summary.classes.rocking: expected 404, got 405".to_string(),
                "summary.c: 1 entries, expected 2".to_string(),
                "summary.m.a: expected null, got [0.1,0.2]".to_string(),
            ]
        );
        // A coefficient that moves in its last digit is a difference.
        let a = serde_json::json!({"x": 0.020000000000000004});
        let b = serde_json::json!({"x": 0.02});
        assert_eq!(compare(&a, &b).len(), 1);
    }

    #[test]
    fn the_committed_expectations_are_summaries() {
        for f in ["expected_summary.json", "expected_summary_fema_p695.json"] {
            read_summary(&root().join("xtask").join(f)).unwrap();
        }
    }
}
