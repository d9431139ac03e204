//! `cargo xtask sites [--out DIR] [--table]`: the Fig. 21 bridge at the two Bay Area sites of
//! `examples/portfolio/sites.csv` on the Hayward rupture (`rockfrag assess --site`, with
//! the rated ruptures' hazard and the comparison with the scaled FEMA P695 and
//! paper-like sets), each into `DIR/NAME`, and `DIR/sites.md`: the two answers side by
//! side, as the README shows them (`--table`: the table of the runs already there).
use anyhow::{Context, Result, bail};
use serde_json::Value;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::process::{Command, ExitCode};

/// An admissible range of `decision.json` (`{from_rad, to_rad}` or null) as text.
fn range(v: &Value) -> String {
    match (v["from_rad"].as_f64(), v["to_rad"].as_f64()) {
        (Some(lo), Some(hi)) if (lo - hi).abs() < 1e-12 => format!("pi/{:.1}", PI / lo),
        (Some(lo), Some(hi)) => format!("pi/{:.1} to pi/{:.1}", PI / lo, PI / hi),
        _ => "none".into(),
    }
}

/// Runs the task (module docs).
pub fn sites(args: &[String], root: &std::path::Path) -> Result<ExitCode> {
    // `--table`: the table of the runs already in DIR, without running them again.
    let (out, table_only) = crate::common::task_setup(args, root, "target/sites")?;
    let bin = root.join("target/debug/rockfrag");
    let ex = root.join("examples/portfolio");
    let text = std::fs::read_to_string(ex.join("sites.csv")).context("reading examples/portfolio/sites.csv")?;
    let rows: Vec<Vec<String>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    let mut cols: Vec<(String, Value)> = Vec::new();
    for r in &rows {
        let [name, bridge, lon, lat, vs30] = &r[..] else { bail!("sites.csv: a row needs 5 columns: {r:?}") };
        let dir = out.join(name);
        println!("xtask: {name} ({bridge})");
        if table_only {
            let j: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("site.json"))?)?;
            cols.push((format!("{name} ({bridge})"), j));
            continue;
        }
        let st = Command::new(&bin)
            .current_dir(root)
            .arg("assess")
            .arg(format!("--site={lon},{lat},{vs30}"))
            .arg("--rupture")
            .arg(ex.join("hayward_m7.xml"))
            .arg("--ruptures")
            .arg(ex.join("ruptures.csv"))
            .args(["--overwrite", "--quiet", "--out"])
            .arg(&dir)
            .status()?;
        if !st.success() {
            bail!("the assessment of {name} failed");
        }
        let j: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("site.json"))?)?;
        cols.push((format!("{name} ({bridge})"), j));
    }
    let mut m = String::from("# The Fig. 21 bridge at two Bay Area sites on the Hayward rupture\n\n| | ");
    m.push_str(&cols.iter().map(|c| c.0.clone()).collect::<Vec<_>>().join(" | "));
    m.push_str(" |\n| --- |");
    m.push_str(&" --- |".repeat(cols.len()));
    m.push('\n');
    let row = |m: &mut String, label: &str, f: &dyn Fn(&Value) -> String| {
        let _ = writeln!(m, "| {label} | {} |", cols.iter().map(|c| f(&c.1)).collect::<Vec<_>>().join(" | "));
    };
    let f = |v: &Value| v.as_f64().unwrap_or(f64::NAN);
    row(&mut m, "R_rup (km)", &|j| format!("{:.1}", f(&j["site"]["hazard"]["distances"]["rrup_km"])));
    row(&mut m, "median PGV (m/s), BSSA14", &|j| format!("{:.3}", f(&j["site"]["hazard"]["pgv_median_m_s"])));
    row(&mut m, "pulse probability (Shahi-Baker 2014)", &|j| {
        format!("{:.2}", f(&j["site"]["spread"]["pulse_probability"]))
    });
    row(&mut m, "the site's stripes, the block footing", &|j| range(&j["decision"]["admissible"]));
    row(&mut m, "the site's stripes, the massless footing", &|j| {
        range(&j["site"]["other_footing"]["decision"]["admissible"])
    });
    row(&mut m, "FEMA P695 scaled to every stripe", &|j| range(&j["comparisons"][0]["decision"]["admissible"]));
    row(&mut m, "paper-like set scaled to every stripe", &|j| range(&j["comparisons"][1]["decision"]["admissible"]));
    row(&mut m, "share of bootstrap replicates with an admissible alpha (site's stripes)", &|j| {
        format!("{:.2}", f(&j["site"]["bootstrap_any_admissible"]))
    });
    row(&mut m, "scaling bias at the top stripe: P_O where it is near 0.5, scaled / unscaled (5-95 %)", &|j| {
        let b = &j["site"]["bias"];
        let last = &b[b.as_array().map(|a| a.len()).unwrap_or(1).saturating_sub(1)];
        let r = &last["p_o_mid"];
        match (r["ratio"].as_f64(), r["band"][0].as_f64(), r["band"][1].as_f64()) {
            (Some(x), Some(a), Some(c)) => {
                format!("{x:.2} ({a:.2}-{c:.2}) at pi/{:.1}", PI / f(&last["alpha_mid_rad"]))
            }
            (Some(x), _, _) => format!("{x:.2} at pi/{:.1}", PI / f(&last["alpha_mid_rad"])),
            _ => "-".into(),
        }
    });
    row(&mut m, "scaling bias at the top stripe: as-built DS4, scaled / unscaled (5-95 %)", &|j| {
        let b = &j["site"]["bias"];
        let r = &b[b.as_array().map(|a| a.len()).unwrap_or(1).saturating_sub(1)]["asbuilt_ds4"];
        match (r["ratio"].as_f64(), r["band"][0].as_f64(), r["band"][1].as_f64()) {
            (Some(x), Some(a), Some(c)) => format!("{x:.2} ({a:.2}-{c:.2})"),
            (Some(x), _, _) => format!("{x:.2}"),
            _ => "-".into(),
        }
    });
    std::fs::create_dir_all(&out)?;
    std::fs::write(out.join("sites.md"), &m)?;
    print!("{m}");
    Ok(ExitCode::SUCCESS)
}
