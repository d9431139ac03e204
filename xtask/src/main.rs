//! `cargo xtask`: project automation.
//!
//! * `cargo xtask reproduce [--motions paper-like|fema-p695|DIR] [--check] [--bless]
//!   [--out DIR]`: runs the paper's study (the embedded default configuration, all seeds
//!   pinned; by default on the paper-like motion set, `--motions fema-p695` on the
//!   embedded FEMA P695 records) in release into `target/reproduce/`, then prints a
//!   one-screen summary. `--check` compares the summary with
//!   `xtask/expected_summary.json` (paper-like) or `xtask/expected_summary_fema_p695.json`
//!   within the tolerances below and fails on a regression; `--bless` rewrites that file
//!   from this run.
use anyhow::{Context, Result, bail};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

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

const PAPER: [(&str, &str, &[f64]); 6] = [
    ("p_uplift", "Eq. (10)", &[8.51, 3.33]),
    ("p_overturn_given_uplift", "Eq. (11)", &[1.50, 3.92]),
    ("drift_full_contact", "Eq. (12)", &[-0.41, 0.90]),
    ("drift_rocking", "Eq. (13)", &[0.13, 0.77, 0.36]),
    ("theta_rocking", "Eq. (14)", &[0.97, -2.66, -1.43, 0.15, 1.18]),
    ("drift_asbuilt", "Eq. (15)", &[3.92, 1.11, -0.86, 0.50, -0.25]),
];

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
        .args(["run", "--release", "--quiet", "-p", "rockfrag-cli", "--", "study", "--motions"])
        .arg(&motions)
        .arg("--out")
        .arg(&out)
        .status()
        .context("running cargo")?;
    if !status.success() {
        bail!("the study failed");
    }
    let wall = t0.elapsed().as_secs_f64();
    let s = read_json(&out.join("summary.json"))?;
    let t = read_json(&out.join("timings.json"))?;
    let c = &s["classes"];
    println!("rockfrag reproduce: {} (motions: {motions})", out.display());
    println!(
        "classes (full contact / rocking / overturned): {} / {} / {}   paper: 178 / 386 / 76",
        c["full_contact"], c["rocking"], c["overturned"]
    );
    if let Some(m) = s["impact_rules"].as_object() {
        println!("impact rules (main: {}):", s["impact_rule"].as_str().unwrap_or("?"));
        for (k, v) in m {
            let c = &v["classes"];
            println!(
                "  {k:8} classes {} / {} / {}, impacts {}, truncated sequences {}",
                c["full_contact"], c["rocking"], c["overturned"], v["impacts"], v["truncated_sequences"]
            );
        }
    }
    println!("paper-form refits (this study | paper):");
    for (key, eq, paper) in PAPER {
        let m = &s["paper_form"][key];
        if m.is_null() {
            println!("  {eq:9} {key:24} not fitted");
            continue;
        }
        let coef: Vec<String> = m["coefficients"]
            .as_array()
            .map(|a| a.iter().map(|v| format!("{:.2}", v.as_f64().unwrap_or(f64::NAN))).collect())
            .unwrap_or_default();
        let pp: Vec<String> = paper.iter().map(|v| format!("{v:.2}")).collect();
        let perf = if let Some(r2) = m["cv_r2"].as_f64() {
            format!("CV R2 {r2:.2}")
        } else if let Some(ar) = m["cv_accuracy_recall"].as_array() {
            format!("CV acc {:.2} rec {:.2}", ar[0].as_f64().unwrap_or(f64::NAN), ar[1].as_f64().unwrap_or(f64::NAN))
        } else {
            String::new()
        };
        println!("  {eq:9} [{}] | [{}]  {perf}", coef.join(", "), pp.join(", "));
    }
    if let Some(b) = s["balance"].as_object() {
        println!(
            "P(O|U) balance point: {:.2} n0/n1, accuracy {:.3}, recall {:.3}   paper: 0.9, 0.81",
            b["factor"].as_f64().unwrap_or(f64::NAN),
            b["accuracy"].as_f64().unwrap_or(f64::NAN),
            b["recall"].as_f64().unwrap_or(f64::NAN)
        );
    }
    println!("admissible alpha (paper: pi/15 to pi/10):");
    if let Some(m) = s["admissible_alpha"].as_object() {
        for (k, v) in m {
            match v.as_array() {
                Some(r) => {
                    let (a, b) = (r[0].as_f64().unwrap_or(f64::NAN), r[1].as_f64().unwrap_or(f64::NAN));
                    println!("  {k:40} pi/{:.1} to pi/{:.1}", std::f64::consts::PI / a, std::f64::consts::PI / b);
                }
                None => println!("  {k:40} none"),
            }
        }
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
    let expected_path = match motions.as_str() {
        "paper-like" => root().join("xtask/expected_summary.json"),
        "fema-p695" => root().join("xtask/expected_summary_fema_p695.json"),
        _ if check || bless => bail!("--check and --bless compare the paper-like or fema-p695 sets only"),
        _ => root().join("xtask/expected_summary.json"),
    };
    if bless {
        std::fs::write(&expected_path, serde_json::to_string_pretty(&s)?)?;
        println!("wrote {}", expected_path.display());
    }
    if check {
        let e = read_json(&expected_path)?;
        let problems = compare(&e, &s);
        if problems.is_empty() {
            println!("check: the summary matches {} within tolerance", expected_path.display());
        } else {
            for p in &problems {
                eprintln!("check: {p}");
            }
            return Ok(ExitCode::FAILURE);
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Tolerances: class counts (of every impact rule) within 2 % of the cases, coefficients within 5 % or 0.05,
/// CV metrics within 0.02, admissible alpha bounds within 0.01 rad.
fn compare(e: &Value, s: &Value) -> Vec<String> {
    let mut p = Vec::new();
    let total: f64 =
        ["full_contact", "rocking", "overturned"].iter().map(|k| e["classes"][k].as_f64().unwrap_or(0.0)).sum();
    for k in ["full_contact", "rocking", "overturned"] {
        let (a, b) = (e["classes"][k].as_f64().unwrap_or(0.0), s["classes"][k].as_f64().unwrap_or(-1.0));
        if (a - b).abs() > 0.02 * total {
            p.push(format!("class {k}: expected {a}, got {b}"));
        }
    }
    if let Some(rules) = e["impact_rules"].as_object() {
        for (rule, v) in rules {
            for k in ["full_contact", "rocking", "overturned"] {
                let a = v["classes"][k].as_f64().unwrap_or(0.0);
                let b = s["impact_rules"][rule]["classes"][k].as_f64().unwrap_or(-1.0);
                if (a - b).abs() > 0.02 * total {
                    p.push(format!("impact rule {rule}, class {k}: expected {a}, got {b}"));
                }
            }
        }
    }
    for set in ["paper_form", "stepwise"] {
        let Some(models) = e[set].as_object() else { continue };
        for (key, m) in models {
            let got = &s[set][key];
            if got.is_null() {
                p.push(format!("{set} {key}: missing"));
                continue;
            }
            if m["predictors"] != got["predictors"] {
                p.push(format!("{set} {key}: predictors {} instead of {}", got["predictors"], m["predictors"]));
                continue;
            }
            let (ca, cb) = (
                m["coefficients"].as_array().cloned().unwrap_or_default(),
                got["coefficients"].as_array().cloned().unwrap_or_default(),
            );
            for (i, (x, y)) in ca.iter().zip(&cb).enumerate() {
                let (x, y) = (x.as_f64().unwrap_or(0.0), y.as_f64().unwrap_or(f64::NAN));
                if !((x - y).abs() <= 0.05 * x.abs() || (x - y).abs() <= 0.05) {
                    p.push(format!("{set} {key}: coefficient {i} expected {x:.4}, got {y:.4}"));
                }
            }
            if let (Some(x), Some(y)) = (m["cv_r2"].as_f64(), got["cv_r2"].as_f64())
                && (x - y).abs() > 0.02
            {
                p.push(format!("{set} {key}: CV R2 expected {x:.3}, got {y:.3}"));
            }
        }
    }
    if let Some(m) = e["admissible_alpha"].as_object() {
        for (k, v) in m {
            let got = &s["admissible_alpha"][k];
            match (v.as_array(), got.as_array()) {
                (Some(a), Some(b)) => {
                    for i in 0..2 {
                        let (x, y) = (a[i].as_f64().unwrap_or(0.0), b[i].as_f64().unwrap_or(f64::NAN));
                        if (x - y).abs() > 0.01 {
                            p.push(format!("admissible alpha {k}: bound {i} expected {x:.4}, got {y:.4}"));
                        }
                    }
                }
                (None, None) => {}
                _ => p.push(format!("admissible alpha {k}: expected {v}, got {got}")),
            }
        }
    }
    p
}
