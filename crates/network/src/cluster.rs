//! `rockfrag portfolio assess --design DIR --bridges chosen.csv --plan hyperqueue|slurm`:
//! direct simulation where it matters (issue 40 part 3). One task per bridge runs
//! `rockfrag assess` of that bridge (its median sample by w_n among the M samples of
//! `portfolio fragility`, written as a bridge file `bridges/ID.ron`: one direct
//! assessment per bridge rather than M, which would cost M times as much; the other
//! samples' spread stays the surrogates'), with the assessment options given after
//! `--` (records, stripes, alphas ...) and `--export nrml`. Then `rockfrag portfolio
//! assess --merge PLAN` puts each bridge's directly simulated functions into a copy of
//! the design's `fragility.xml` in place of the surrogate ones (`{id}_asbuilt`, and
//! `{id}_rocking_aXpXXXX` at the alphas of both), and `merged.csv` says how far each
//! median moved. The optimiser can then be rerun on the merged file. `check.csv` gives
//! each bridge's surrogate curves (before the merge) against its direct stripes, with
//! the surrogate issue's tolerances ([`TOLERANCE_MEAN`], [`TOLERANCE_MAX`]).

use crate::design::rocking_taxonomy;
use crate::error::{Result, invalid, parse_err, read_text, write_text};
use crate::known::read_known;
use rockfrag_portfolio::{FragilitySet, Inventory, InventoryDefaults};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The plan file that the merge reads.
pub const PLAN_FILE: &str = "assess_plan.json";

fn sh(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// The bridge ids of a `chosen.csv` (at its largest budget) or of any CSV with an `id`
/// column (every row).
pub fn read_bridges(path: &Path) -> Result<Vec<String>> {
    let src = path.display().to_string();
    let text = read_text(path)?;
    let mut rdr = csv::ReaderBuilder::new().trim(csv::Trim::All).comment(Some(b'#')).from_reader(text.as_bytes());
    let h = rdr.headers().map_err(|e| parse_err(&src, 1, e.to_string()))?.clone();
    let id = h.iter().position(|c| c == "id").ok_or_else(|| parse_err(&src, 1, "needs an id column"))?;
    let budget = h.iter().position(|c| c == "budget");
    let mut rows = Vec::new();
    for (k, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| parse_err(&src, k + 2, e.to_string()))?;
        let b = budget.and_then(|b| rec.get(b)).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
        rows.push((b, rec.get(id).unwrap_or("").to_string()));
    }
    let top = rows.iter().map(|r| r.0).fold(f64::NEG_INFINITY, f64::max);
    let mut seen = BTreeSet::new();
    let ids: Vec<String> =
        rows.into_iter().filter(|r| r.0 == top).map(|r| r.1).filter(|i| seen.insert(i.clone())).collect();
    if ids.is_empty() {
        return Err(invalid!("{src}: no bridges"));
    }
    Ok(ids)
}

/// Writes the bridge files, the plan file and the scripts into `out`; returns how to
/// submit. `design` is the `portfolio fragility` directory, `assess_args` the options
/// each `rockfrag assess` gets.
pub fn write_plan(
    design: &Path,
    ids: &[String],
    engine: &str,
    assess_args: &[String],
    out: &Path,
    exe: &Path,
) -> Result<String> {
    if engine != "hyperqueue" && engine != "slurm" {
        return Err(invalid!("--plan {engine:?}: the engines are hyperqueue and slurm"));
    }
    let summary: serde_json::Value = serde_json::from_str(&read_text(&design.join("summary.json"))?)
        .map_err(|e| invalid!("{}: {e}", design.join("summary.json").display()))?;
    let m = summary["samples_per_bridge"]
        .as_u64()
        .ok_or_else(|| invalid!("{}: no samples_per_bridge", design.display()))? as usize;
    let seed = summary["seed"].as_u64().ok_or_else(|| invalid!("{}: no seed", design.display()))?;
    let inv = Inventory::read(&design.join("inventory.csv"), &InventoryDefaults::default())?;
    let known = read_known(&inv)?;
    let pop = rockfrag_sampling::PopulationConfig::study_default();
    let ruptures = match summary["hazard"]["ruptures"].as_str() {
        Some(p) => Some(crate::design::read_rated(Path::new(p))?),
        None => None,
    };
    let gmm: rockfrag_motions::gmm::Gmm =
        serde_json::from_value(summary["hazard"]["gmm"].clone()).unwrap_or(rockfrag_motions::gmm::Gmm::Bssa14);
    let mut geometry = serde_json::Map::new();
    let bridges = out.join("bridges");
    std::fs::create_dir_all(&bridges).map_err(|source| crate::NetworkError::Io { path: bridges.clone(), source })?;
    let dir =
        std::fs::canonicalize(out).map_err(|source| crate::NetworkError::Io { path: out.to_path_buf(), source })?;
    for id in ids {
        let i = inv
            .bridges
            .iter()
            .position(|b| &b.id == id)
            .ok_or_else(|| invalid!("bridge {id:?} is not in {}", inv.source))?;
        let samples = crate::design::bridge_samples(&pop, &known[i], m, seed, i)?;
        let mut by_wn: Vec<(f64, usize)> =
            samples.iter().enumerate().map(|(k, s)| ((s.k_cracked_n_m / s.mass_kg).sqrt(), k)).collect();
        by_wn.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let s = &samples[by_wn[by_wn.len() / 2].1];
        let spec = rockfrag_assess::bridge::BridgeSpec::from_sample(id, &s.sample, s.he_m, s.mass_kg, &pop.assumptions);
        let ron = ron::ser::to_string_pretty(&spec, ron::ser::PrettyConfig::default().struct_names(true))
            .map_err(|e| invalid!("{e}"))?;
        write_text(
            &bridges.join(format!("{id}.ron")),
            &format!("// {id}: the median sample by w_n of {m} (rockfrag portfolio assess)\n{ron}\n"),
        )?;
        // The bridge's own hazard, as `portfolio fragility` read its decision.
        let rated = ruptures.as_ref().map(|(l, r)| (l.as_slice(), r.as_slice()));
        let hz = crate::design::bridge_hazard(&inv.bridges[i], rated, gmm)?;
        let mut csv = String::from("im,annual_rate\n");
        for (x, l) in hz.im.iter().zip(&hz.annual_rate) {
            let _ = writeln!(csv, "{x:?},{l:?}");
        }
        write_text(&bridges.join(format!("{id}_hazard.csv")), &csv)?;
        let bents = known[i].bents();
        geometry.insert(
            id.clone(),
            serde_json::json!({"he_m": s.he_m, "footing_height_m": pop.assumptions.footing_height_m, "bents": bents}),
        );
    }
    write_scripts(&dir, design, ids, engine, assess_args, exe, geometry)
}

/// The plan file and the scripts of [`write_plan`] in `dir` (canonical).
fn write_scripts(
    dir: &Path,
    design: &Path,
    ids: &[String],
    engine: &str,
    assess_args: &[String],
    exe: &Path,
    geometry: serde_json::Map<String, serde_json::Value>,
) -> Result<String> {
    let d = dir.display().to_string();
    let design_abs = std::fs::canonicalize(design)
        .map_err(|source| crate::NetworkError::Io { path: design.to_path_buf(), source })?;
    let plan =
        serde_json::json!({"design": design_abs, "bridges": ids, "assess_args": assess_args, "geometry": geometry});
    write_text(&dir.join(PLAN_FILE), &(serde_json::to_string_pretty(&plan).unwrap_or_default() + "\n"))?;
    let task = |id_var: &str| {
        let args: Vec<String> = assess_args.iter().map(|a| sh(a)).collect();
        format!(
            "{} assess --quiet --overwrite --bridge {}/bridges/{id_var}.ron --hazard {}/bridges/{id_var}_hazard.csv --export nrml --out {}/runs/{id_var} {}",
            sh(&exe.display().to_string()),
            sh(&d),
            sh(&d),
            sh(&d),
            args.join(" ")
        )
    };
    let ids_file = dir.join("bridges.txt");
    write_text(&ids_file, &(ids.join("\n") + "\n"))?;
    let merge = format!("{} portfolio assess --merge {}", sh(&exe.display().to_string()), sh(&d));
    let p = dir.join("plan");
    std::fs::create_dir_all(&p).map_err(|source| crate::NetworkError::Io { path: p.clone(), source })?;
    let n = ids.len();
    let line = |var: &str| {
        format!("id=$(sed -n \"$(({var} + 1))p\" {})\n{}", sh(&ids_file.display().to_string()), task("$id"))
    };
    if engine == "hyperqueue" {
        let text = format!(
            "#!/usr/bin/env bash\n# rockfrag portfolio assess: {n} bridge tasks on HyperQueue, then the merge.\nset -euo pipefail\n\
hq submit --wait --array 0-{} -- bash -c {}\n{merge}\n",
            n - 1,
            sh(&line("$HQ_TASK_ID"))
        );
        write_text(&p.join("hq_submit.sh"), &text)?;
        let args: Vec<String> = assess_args.iter().map(|a| format!("{a:?}")).collect();
        let py = format!(
            r#"#!/usr/bin/env python3
"""rockfrag portfolio assess on HyperQueue: {n} bridge tasks, then the merge.

Written by `rockfrag portfolio assess --plan hyperqueue`. Without --server-dir it starts
a local HyperQueue cluster (the `hyperqueue` package from PyPI) with --workers workers.
"""
import argparse
import subprocess
import sys

from hyperqueue import Client, Job
from hyperqueue.cluster import LocalCluster, WorkerConfig

EXE = {exe:?}
OUT = {d:?}
IDS = {ids:?}
ARGS = [{args}]


def run(client):
    job = Job()
    for i in IDS:
        job.program(
            [EXE, "assess", "--quiet", "--overwrite", "--bridge", f"{{OUT}}/bridges/{{i}}.ron",
             "--hazard", f"{{OUT}}/bridges/{{i}}_hazard.csv", "--export", "nrml",
             "--out", f"{{OUT}}/runs/{{i}}"] + ARGS,
            stdout=f"{{OUT}}/plan/hq-{{i}}.out",
            stderr=f"{{OUT}}/plan/hq-{{i}}.err",
        )
    submitted = client.submit(job)
    client.wait_for_jobs([submitted], raise_on_error=False)
    failed = client.get_failed_tasks(submitted)
    if failed:
        sys.exit(f"bridge tasks {{sorted(failed)}} failed (see {{OUT}}/plan)")
    subprocess.run([EXE, "portfolio", "assess", "--merge", OUT], check=True)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--server-dir", help="the server directory of a running HyperQueue server")
    p.add_argument("--workers", type=int, default=2, help="workers of the local cluster")
    a = p.parse_args()
    if a.server_dir:
        run(Client(a.server_dir))
        return
    with LocalCluster() as cluster:
        for _ in range(a.workers):
            cluster.start_worker(WorkerConfig(cores=1))
        run(cluster.client())


if __name__ == "__main__":
    main()
"#,
            exe = exe.display().to_string(),
            ids = ids,
            args = args.join(", "),
        );
        write_text(&p.join("hq_submit.py"), &py)?;
        Ok(format!(
            "submit with: python3 {q}/hq_submit.py (a local cluster, or --server-dir DIR) or bash {q}/hq_submit.sh (a running server)",
            q = p.display()
        ))
    } else {
        let tasks = format!(
            "#!/usr/bin/env bash\n#SBATCH --job-name=rockfrag-assess\n#SBATCH --array=0-{}\n#SBATCH --output={d}/plan/bridge-%a.log\nset -euo pipefail\n{}\n",
            n - 1,
            line("$SLURM_ARRAY_TASK_ID")
        );
        let merge_sb = format!(
            "#!/usr/bin/env bash\n#SBATCH --job-name=rockfrag-assess-merge\n#SBATCH --output={d}/plan/merge.log\nset -euo pipefail\n{merge}\n"
        );
        let submit = format!(
            "#!/usr/bin/env bash\nset -euo pipefail\njid=$(sbatch --parsable {q}/bridges.sbatch)\nsbatch --dependency=afterok:$jid {q}/merge.sbatch\n",
            q = sh(&p.display().to_string())
        );
        write_text(&p.join("bridges.sbatch"), &tasks)?;
        write_text(&p.join("merge.sbatch"), &merge_sb)?;
        write_text(&p.join("submit.sh"), &submit)?;
        Ok(format!("submit with: bash {}/submit.sh", p.display()))
    }
}

/// One function replaced by the merge.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Replaced {
    /// Bridge id.
    pub id: String,
    /// The taxonomy.
    pub taxonomy: String,
    /// Per state: (surrogate median, direct median), m/s.
    pub medians: Vec<(f64, f64)>,
}

/// Merges the directly simulated functions of the plan in `dir` into
/// `dir/fragility.xml` (module docs); returns what was replaced.
pub fn merge(dir: &Path) -> Result<Vec<Replaced>> {
    let plan: serde_json::Value = serde_json::from_str(&read_text(&dir.join(PLAN_FILE))?)
        .map_err(|e| invalid!("{}: {e}", dir.join(PLAN_FILE).display()))?;
    let design = PathBuf::from(plan["design"].as_str().unwrap_or(""));
    let ids: Vec<String> = plan["bridges"]
        .as_array()
        .map(|a| a.iter().filter_map(|v| v.as_str().map(String::from)).collect())
        .unwrap_or_default();
    let text = read_text(&design.join("fragility.xml"))?;
    let mut base = FragilitySet::default();
    base.add_nrml(&text, &design.join("fragility.xml").display().to_string())?;
    let mut replaced = Vec::new();
    let mut new_fn: BTreeMap<String, rockfrag_portfolio::FragilityFunction> = BTreeMap::new();
    for id in &ids {
        let f = dir.join("runs").join(id).join("fragility.xml");
        let mut direct = FragilitySet::default();
        direct.add_file(&f).map_err(|e| {
            invalid!("bridge {id}: its assessment {} is missing or unreadable ({e}); did its task run?", f.display())
        })?;
        for (tax, func) in &direct.functions {
            let name = if tax == "asbuilt" {
                format!("{id}_asbuilt")
            } else if let Some(a) = tax.strip_prefix("rocking_a") {
                let alpha: f64 =
                    a.replace('p', ".").parse().map_err(|_| invalid!("{}: function {tax}", f.display()))?;
                rocking_taxonomy(id, alpha)
            } else {
                continue;
            };
            let Some(old) = base.functions.get(&name) else { continue };
            replaced.push(Replaced {
                id: id.clone(),
                taxonomy: name.clone(),
                medians: old.states.iter().zip(&func.states).map(|(o, n)| (o.median, n.median)).collect(),
            });
            new_fn.insert(name.clone(), rockfrag_portfolio::FragilityFunction { id: name, ..func.clone() });
        }
    }
    // Rewrite the design's NRML with the replaced functions' parameters.
    let mut out = String::new();
    let mut skip = false;
    for line in text.lines() {
        if let Some(id) = line.trim().strip_prefix("<fragilityFunction id=\"").and_then(|r| r.split('"').next())
            && let Some(f) = new_fn.get(id)
        {
            skip = true;
            let states: Vec<(f64, f64)> = f.states.iter().map(|l| (l.median, l.beta)).collect();
            out += &crate::export::nrml_function(id, f.imt, &states);
            continue;
        }
        if skip {
            if line.trim() == "</fragilityFunction>" {
                skip = false;
            }
            continue;
        }
        out += line;
        out.push('\n');
    }
    write_text(&dir.join("fragility.xml"), &out)?;
    let mut csv = String::from("id,taxonomy,ds,surrogate_median_m_s,direct_median_m_s,ratio\n");
    for r in &replaced {
        for (k, (a, b)) in r.medians.iter().enumerate() {
            let _ = writeln!(csv, "{},{},ds{},{a:?},{b:?},{:?}", r.id, r.taxonomy, k + 1, b / a);
        }
    }
    write_text(&dir.join("merged.csv"), &csv)?;
    merge_designs(dir, &design, &ids, &plan["geometry"])?;
    let rows: Vec<Check> = ids.iter().map(|id| check(dir, id, &base)).collect::<Result<_>>()?;
    write_text(&dir.join("check.csv"), &check_csv(&rows))?;
    Ok(replaced)
}

/// The surrogate issue's tolerances (issue 39): mean |surrogate - direct| <= 0.03 and
/// largest <= 0.10 over the stripes.
pub const TOLERANCE_MEAN: f64 = 0.03;
/// See [`TOLERANCE_MEAN`].
pub const TOLERANCE_MAX: f64 = 0.10;

/// One bridge's surrogate curves (of `portfolio fragility`, before the merge) against
/// its direct stripes (`runs/ID/assess.csv`): per group, (mean |diff|, largest |diff|,
/// where: alpha or "as built", state, PGV, stripes compared).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Check {
    /// Bridge id.
    pub id: String,
    /// As built, DS1-DS4.
    pub asbuilt: (f64, f64, String, usize),
    /// Rocking DS2-DS4 (column damage or overturning) at every alpha.
    pub rocking: (f64, f64, String, usize),
}

fn check(dir: &Path, id: &str, base: &FragilitySet) -> Result<Check> {
    let f = dir.join("runs").join(id).join("assess.csv");
    let text = read_text(&f)?;
    let src = f.display().to_string();
    let mut rdr = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let h = rdr.headers().map_err(|e| parse_err(&src, 1, e.to_string()))?.clone();
    let col = |n: &str| h.iter().position(|c| c == n).ok_or_else(|| parse_err(&src, 1, format!("no column {n}")));
    let (ia, ii) = (col("alpha_rad")?, col("im")?);
    let ab: Vec<usize> = (1..=4).map(|k| col(&format!("asbuilt_ds{k}"))).collect::<Result<_>>()?;
    let rk: Vec<usize> = (2..=4).map(|k| col(&format!("p_c_ds{k}"))).collect::<Result<_>>()?;
    let mut acc = [(0.0, 0.0, String::new(), 0usize), (0.0, 0.0, String::new(), 0usize)];
    let mut first_alpha = None;
    let mut p = vec![0.0; 4];
    for (k, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| parse_err(&src, k + 2, e.to_string()))?;
        let num = |i: usize| rec.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(f64::NAN);
        let (alpha, im) = (num(ia), num(ii));
        let mut add = |g: usize, sur: f64, dir: f64, at: String| {
            if sur.is_finite() && dir.is_finite() {
                let d = (sur - dir).abs();
                acc[g].0 += d;
                acc[g].3 += 1;
                if d > acc[g].1 {
                    acc[g].1 = d;
                    acc[g].2 = at;
                }
            }
        };
        if first_alpha.is_none_or(|a| a == alpha) {
            first_alpha = Some(alpha);
            if let Some(fun) = base.functions.get(&format!("{id}_asbuilt")) {
                fun.exceedance(im, &mut p);
                for (s, &c) in ab.iter().enumerate() {
                    add(0, p[s], num(c), format!("as built DS{} at PGV {im} m/s", s + 1));
                }
            }
        }
        if let Some(fun) = base.functions.get(&rocking_taxonomy(id, alpha)) {
            fun.exceedance(im, &mut p);
            for (s, &c) in rk.iter().enumerate() {
                add(1, p[s + 1], num(c), format!("alpha {alpha:.4} DS{} at PGV {im} m/s", s + 2));
            }
        }
    }
    let fin = |a: &(f64, f64, String, usize)| (a.0 / a.3.max(1) as f64, a.1, a.2.clone(), a.3);
    Ok(Check { id: id.to_string(), asbuilt: fin(&acc[0]), rocking: fin(&acc[1]) })
}

fn check_csv(rows: &[Check]) -> String {
    let mut s = String::from("id,group,stripes,mean_abs_difference,largest_abs_difference,where,within_tolerance\n");
    for r in rows {
        for (g, a) in [("asbuilt_ds1_ds4", &r.asbuilt), ("rocking_ds2_ds4", &r.rocking)] {
            let ok = a.0 <= TOLERANCE_MEAN && a.1 <= TOLERANCE_MAX;
            let _ = writeln!(s, "{},{g},{},{:.4},{:.4},{},{ok}", r.id, a.3, a.0, a.1, a.2);
        }
    }
    s
}

/// Writes `dir/designs.csv`: the design's, with each simulated bridge's admissible
/// alphas, cost-optimal alpha and footing volumes from its direct decision
/// (`runs/ID/decision.json`, on the bridge's own hazard).
fn merge_designs(dir: &Path, design: &Path, ids: &[String], geometry: &serde_json::Value) -> Result<()> {
    use crate::export::DESIGN_COLUMNS;
    use crate::text::num;
    let src = design.join("designs.csv");
    let text = read_text(&src)?;
    let col = |n: &str| DESIGN_COLUMNS.iter().position(|c| *c == n).unwrap_or(0);
    let mut rdr = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let mut out = DESIGN_COLUMNS.join(",") + "\n";
    for (k, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| parse_err(&src.display().to_string(), k + 2, e.to_string()))?;
        let mut cells: Vec<String> = rec.iter().map(String::from).collect();
        let id = cells[0].clone();
        if ids.contains(&id) {
            let f = dir.join("runs").join(&id).join("decision.json");
            let d: serde_json::Value =
                serde_json::from_str(&read_text(&f)?).map_err(|e| invalid!("{}: {e}", f.display()))?;
            let adm: Vec<f64> = d["binding"]
                .as_array()
                .map(|a| {
                    a.iter().filter(|r| r["binding"] == "neither").filter_map(|r| r["alpha_rad"].as_f64()).collect()
                })
                .unwrap_or_default();
            let g = &geometry[&id];
            let (he, hf, bents) = (
                g["he_m"].as_f64().unwrap_or(0.0),
                g["footing_height_m"].as_f64().unwrap_or(1.0),
                g["bents"].as_u64().unwrap_or(1) as u32,
            );
            let vols: Vec<String> =
                adm.iter().map(|&a| num(crate::design::footing_volume_m3(he, a, hf, bents))).collect();
            cells[col("admissible_low")] = adm.first().map(|x| num(*x)).unwrap_or_default();
            cells[col("admissible_high")] = adm.last().map(|x| num(*x)).unwrap_or_default();
            cells[col("cost_optimal_alpha")] = d["cost_optimal_alpha"].as_f64().map(num).unwrap_or_default();
            cells[col("admissible_alphas")] = adm.iter().map(|x| num(*x)).collect::<Vec<_>>().join(";");
            cells[col("footing_volumes_m3")] = vols.join(";");
            cells[col("reason")] = "direct simulation (rockfrag portfolio assess)".into();
        }
        let quoted: Vec<String> = cells.iter().map(|c| crate::text::cell(c)).collect();
        out += &(quoted.join(",") + "\n");
    }
    write_text(&dir.join("designs.csv"), &out)
}
