//! `cargo xtask`: project automation.
//!
//! * `cargo xtask reproduce [--motions paper-like|fema-p695|DIR] [--check] [--bless]
//!   [--out DIR]`: runs the paper's study (the embedded default configuration, all seeds
//!   pinned; by default on the paper-like motion set, `--motions fema-p695` on the
//!   embedded FEMA P695 records) into `target/reproduce/` with the binary of the one
//!   build (`cargo test --workspace --no-run`, which `cargo test` then reuses: issue
//!   43), then prints its one-screen summary (`rockfrag summary`). `--check` compares the summary with
//!   `xtask/expected_summary.json` (paper-like) or `xtask/expected_summary_fema_p695.json`
//!   exactly (the study is byte-deterministic) and names every difference; `--bless`
//!   copies this run's summary over that file, a deliberate act whose diff is read.
//! * `cargo xtask sites [--out DIR]`: the Fig. 21 bridge at the two Bay Area sites of
//!   the README (`sites`).
//! * `cargo xtask network [--out DIR] [--table]`: the Bay Area network's per-bridge
//!   designs, the retrofit frontier and the 5-bridge check against direct simulation
//!   (`network`).
mod common;
mod network;
mod sites;

use anyhow::{Context, Result, bail};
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
    // The README's figure: the answer the README states (direct simulation).
    ("fig25_direct_overturn.svg", "docs/fig25_direct_overturn.svg"),
];

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let r = match args.first().map(String::as_str) {
        None | Some("help") | Some("--help") => {
            println!(
                "cargo xtask <task>\n\ntasks:\n  reproduce [--motions paper-like|fema-p695|DIR] [--check] [--bless] [--out DIR]\n                 run the paper's study (default: the paper-like motion set) and summarise it\n  sites [--out DIR]\n                 the Fig. 21 bridge at the README's two Bay Area sites (assess --site)\n  network [--out DIR] [--table]\n                 the Bay Area network: per-bridge designs, the retrofit frontier, 5 bridges against assess\n  help           this text"
            );
            Ok(ExitCode::SUCCESS)
        }
        Some("reproduce") => reproduce(&args[1..]),
        Some("sites") => sites::sites(&args[1..], &root()),
        Some("network") => network::network(&args[1..], &root()),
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
    // The one build (issue 43): the binary as `cargo test --workspace` builds it, with the
    // features the tests' dependencies unify to, so that the tests reuse every crate
    // (`cargo build -p rockfrag-cli` resolves other features and compiles the stack
    // again). Not --quiet: cargo's progress shows (a fresh clone builds for minutes).
    let built = Command::new(&cargo)
        .current_dir(root())
        .args(["test", "--workspace", "--no-run"])
        .status()
        .context("running cargo")?;
    if !built.success() {
        bail!("the build failed");
    }
    let bin = root().join("target/debug/rockfrag");
    let status = Command::new(&bin)
        .current_dir(root())
        .args(["study", "--overwrite", "--validate", "--motions"])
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
    let screen = Command::new(&bin).arg("summary").arg(&out).args(["--motions", &motions]).status()?;
    if !screen.success() {
        bail!("{} does not read as a study summary", summary_path.display());
    }
    println!("with the build: {wall:.1} s");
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
}
