//! `cargo xtask network [--out DIR] [--table]`: the Bay Area example end to end (issue
//! 40): `rockfrag portfolio fragility` of the 2000 bridges with the rated ruptures,
//! `portfolio optimise` at the README's three budgets, and the check of 5 in-class
//! bridges (those with an admissible alpha at the 10, 30, 50, 70 and 90 % of w_n)
//! against `rockfrag assess` of the same bridges with the defaults (100 FEMA P695
//! records, 10 PGV stripes, 8 alphas, the fibre column): the plan of `portfolio assess`,
//! its tasks run here one after the other, the merge, and the optimiser again on the
//! merged curves. Writes `DIR/network.md`, the table the README shows (`--table`: from
//! the runs already there).
use anyhow::{Context, Result, bail};
use std::fmt::Write as _;
use std::path::Path;
use std::process::{Command, ExitCode};

/// The README's budgets.
const BUDGETS: &str = "5e6,1e7,2e7";

fn run(bin: &Path, root: &Path, args: &[&str]) -> Result<String> {
    let o = Command::new(bin).current_dir(root).args(args).output().with_context(|| format!("running {args:?}"))?;
    if !o.status.success() {
        bail!("{args:?} failed: {}", String::from_utf8_lossy(&o.stderr));
    }
    Ok(String::from_utf8_lossy(&o.stdout).into_owned())
}

fn csv(p: &Path) -> Result<Vec<Vec<String>>> {
    let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
    Ok(text.lines().skip(1).map(split).collect())
}

/// Splits a CSV line with quoted cells.
fn split(l: &str) -> Vec<String> {
    let (mut out, mut cur, mut q) = (Vec::new(), String::new(), false);
    for c in l.chars() {
        match c {
            '"' => q = !q,
            ',' if !q => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

/// Runs the task (module docs).
pub fn network(args: &[String], root: &Path) -> Result<ExitCode> {
    // `--table`: the table of the runs already in DIR, without running them again.
    let (out, table_only) = crate::common::task_setup(args, root, "target/network")?;
    let bin = root.join("target/debug/rockfrag");
    let ex = root.join("examples/portfolio");
    let s = |p: &Path| p.to_string_lossy().into_owned();
    let (design, opt, plan, opt2) =
        (out.join("design"), out.join("optimise"), out.join("assess"), out.join("optimise_direct"));
    let inv = s(&ex.join("bayarea_inventory.csv"));
    let rup = s(&ex.join("ruptures.csv"));
    let mut lines = Vec::new();
    if !table_only {
        let t0 = std::time::Instant::now();
        let o = run(
            &bin,
            root,
            &["portfolio", "fragility", "--inventory", &inv, "--ruptures", &rup, "--out", &s(&design), "--overwrite"],
        )?;
        lines.push(format!("portfolio fragility ({:.1} s): {}", t0.elapsed().as_secs_f64(), o.trim()));
        let optimise = |fr: &Path, de: &Path, dir: &Path, extra: &[&str]| -> Result<String> {
            let mut a = vec!["portfolio", "optimise", "--budget", BUDGETS, "--overwrite"];
            let (i, f, d, o) = (s(&design.join("inventory.csv")), s(fr), s(de), s(dir));
            a.extend(["--inventory", &i, "--fragility", &f, "--designs", &d, "--ruptures", &rup, "--out", &o]);
            a.extend(extra);
            run(&bin, root, &a)
        };
        let t0 = std::time::Instant::now();
        let o = optimise(&design.join("fragility.xml"), &design.join("designs.csv"), &opt, &[])?;
        lines.push(format!("portfolio optimise ({:.1} s):\n{}", t0.elapsed().as_secs_f64(), o.trim()));
        // Five bridges with an admissible alpha, spread over w_n.
        let rows = csv(&design.join("designs.csv"))?;
        let mut with: Vec<(f64, String)> = rows
            .iter()
            .filter(|r| r[1] == "true" && !r[6].is_empty())
            .map(|r| (r[20].parse().unwrap_or(0.0), r[0].clone()))
            .collect();
        with.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        if with.len() < 5 {
            bail!("only {} bridges have an admissible alpha", with.len());
        }
        let ids: Vec<String> = [0.1, 0.3, 0.5, 0.7, 0.9]
            .iter()
            .map(|q| with[(q * (with.len() - 1) as f64).round() as usize].1.clone())
            .collect();
        std::fs::create_dir_all(&out)?;
        let chosen = out.join("five.csv");
        std::fs::write(&chosen, format!("id\n{}\n", ids.join("\n")))?;
        run(
            &bin,
            root,
            &[
                "portfolio",
                "assess",
                "--design",
                &s(&design),
                "--bridges",
                &s(&chosen),
                "--plan",
                "hyperqueue",
                "--out",
                &s(&plan),
            ],
        )?;
        for id in &ids {
            let t0 = std::time::Instant::now();
            let b = s(&plan.join("bridges").join(format!("{id}.ron")));
            let h = s(&plan.join("bridges").join(format!("{id}_hazard.csv")));
            let o = s(&plan.join("runs").join(id));
            run(
                &bin,
                root,
                &[
                    "assess",
                    "--quiet",
                    "--overwrite",
                    "--bridge",
                    &b,
                    "--hazard",
                    &h,
                    "--models",
                    "study",
                    "--export",
                    "nrml",
                    "--out",
                    &o,
                ],
            )?;
            lines.push(format!("rockfrag assess {id}: {:.1} s", t0.elapsed().as_secs_f64()));
        }
        run(&bin, root, &["portfolio", "assess", "--merge", &s(&plan)])?;
        let o = optimise(&plan.join("fragility.xml"), &plan.join("designs.csv"), &opt2, &["--compare", &s(&opt)])?;
        lines.push(format!("portfolio optimise on the merged curves:\n{}", o.trim()));
    }
    let md = table(&design, &opt, &plan, &opt2)?;
    std::fs::write(out.join("network.md"), &md)?;
    for l in &lines {
        println!("{l}");
    }
    println!("{md}");
    Ok(ExitCode::SUCCESS)
}

/// `network.md`: the class, the frontier at three budgets and the 5-bridge check.
fn table(design: &Path, opt: &Path, plan: &Path, opt2: &Path) -> Result<String> {
    let sum: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(design.join("summary.json"))?)?;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "{} bridges: {} in the class (pre-1971, two or three spans, main span in the population's range), {} of them with an admissible alpha; the others by HAZUS class {}.\n",
        sum["bridges"], sum["in_class"], sum["in_class_with_an_admissible_alpha"], sum["hazus_classes"]
    );
    md += "| budget | method | bridges | spent | EAL reduction a year | per budget dollar | ds3 mean | ds3 90 % |\n|---|---|---|---|---|---|---|---|\n";
    for r in csv(&opt.join("frontier.csv"))? {
        let _ = writeln!(
            md,
            "| {:.3e} | {} | {} | {:.3e} | {:.0} | {:.2e} | {:.2} | {:.2} |",
            r[0].parse::<f64>()?,
            r[1],
            r[2],
            r[3].parse::<f64>()?,
            r[5].parse::<f64>()?,
            r[6].parse::<f64>()?,
            r[8].parse::<f64>()?,
            r[9].parse::<f64>()?
        );
    }
    md += "\n| bridge | group | stripes | mean abs difference | largest | where | within 0.03 / 0.10 |\n|---|---|---|---|---|---|---|\n";
    for r in csv(&plan.join("check.csv"))? {
        let _ = writeln!(md, "| {} | {} | {} | {} | {} | {} | {} |", r[0], r[1], r[2], r[3], r[4], r[5], r[6]);
    }
    md += "\n| bridge | w_n (rad/s) | design (surrogates, mean of 20 samples) | surrogates at the simulated sample | direct simulation | direct cost-optimal |\n|---|---|---|---|---|---|\n";
    let rows = csv(&design.join("designs.csv"))?;
    for r in csv(&plan.join("check.csv"))?.iter().step_by(2) {
        let id = &r[0];
        let d = rows.iter().find(|x| &x[0] == id).context("a checked bridge not in designs.csv")?;
        let dec: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(plan.join("runs").join(id).join("decision.json"))?)?;
        let range = |v: &serde_json::Value| match (v[0].as_f64(), v[1].as_f64()) {
            (Some(a), Some(b)) => format!("pi/{:.1} to pi/{:.1}", std::f64::consts::PI / a, std::f64::consts::PI / b),
            _ => "none".into(),
        };
        let design_range = match (d[4].parse::<f64>(), d[5].parse::<f64>()) {
            (Ok(a), Ok(b)) => format!("pi/{:.1} to pi/{:.1}", std::f64::consts::PI / a, std::f64::consts::PI / b),
            _ => "none".into(),
        };
        let _ = writeln!(
            md,
            "| {id} | {} | {design_range} | {} | {} | {} |",
            d[20],
            range(&dec["surrogate_design_answer"]["admissible"]),
            range(&dec["design_answer"]["admissible"]),
            dec["cost_optimal_alpha"]
                .as_f64()
                .map(|a| format!("pi/{:.1}", std::f64::consts::PI / a))
                .unwrap_or("none".into())
        );
    }
    let s2: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(opt2.join("summary.json"))?)?;
    for m in s2["choice_moved"].as_array().into_iter().flatten() {
        let _ = writeln!(
            md,
            "\nOn the merged curves, with {}: {} of the optimum's bridges stay, {} are added, {} dropped.",
            m["budget"], m["kept"], m["added"], m["removed"]
        );
    }
    Ok(md)
}
