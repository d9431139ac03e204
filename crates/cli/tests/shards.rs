//! Sharded studies, `rockfrag merge`, multiple stripes and the submission plans.
use rockfrag_sampling::ScaleGroup;
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rockfrag-shards-{}-{name}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A small study on the FEMA P695 records: `bridges` bridges, `motions` distinct motions.
fn config(dir: &Path, bridges: usize, motions: usize) -> PathBuf {
    let mut c = rockfrag_study::StudyConfig::default_study();
    c.n_bridges = bridges;
    c.direct = None;
    c.decision_cases = None;
    c.scale_groups = vec![
        ScaleGroup { count: motions, low: 0.8, high: 1.2 },
        ScaleGroup { count: 2 * bridges - motions, low: 1.25, high: 2.5 },
    ];
    c.motions = rockfrag_study::motion_set::MotionSource::FemaP695;
    c.compare_impact_rules = false;
    let p = dir.join("c.ron");
    std::fs::write(&p, rockfrag_study::config_ron(&c).unwrap()).unwrap();
    p
}

fn run(args: &[&str]) -> std::process::Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn ok(o: &std::process::Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn err(o: &std::process::Output) -> String {
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(!e.contains("panicked"), "{e}");
    e
}

#[test]
fn shards_merge_to_the_unsharded_table_and_faults_are_named() {
    let d = tmp("merge");
    let c = config(&d, 12, 10);
    let (cs, full, sh) = (c.to_str().unwrap(), d.join("full"), d.join("sh"));
    ok(&run(&["study", "--quiet", "--cases-only", "--config", cs, "--out", full.to_str().unwrap()]));
    let s = sh.to_str().unwrap();
    for k in 0..3 {
        ok(&run(&["study", "--quiet", "--config", cs, "--out", s, "--shard", &format!("{k}/3")]));
    }
    ok(&run(&["merge", "--quiet", "--cases-only", s]));
    let a = std::fs::read(full.join("cases.csv")).unwrap();
    assert_eq!(a, std::fs::read(sh.join("cases.csv")).unwrap(), "merged table differs");
    assert_eq!(String::from_utf8_lossy(&a).lines().count(), 25);
    // A truncated shard is named, with the command that rebuilds it.
    let p1 = sh.join("shards/1-of-3.csv");
    let good = std::fs::read_to_string(&p1).unwrap();
    let cut: String = good.lines().take(3).map(|l| format!("{l}\n")).collect();
    std::fs::write(&p1, &cut).unwrap();
    let e = err(&run(&["merge", "--quiet", "--cases-only", s]));
    assert!(e.contains("1-of-3.csv") && e.contains("--shard 1/3"), "{e}");
    // A duplicate row is refused.
    let mut dup: Vec<&str> = good.lines().collect();
    dup.insert(2, dup[1]);
    std::fs::write(&p1, dup.join("\n") + "\n").unwrap();
    let e = err(&run(&["merge", "--quiet", "--cases-only", s]));
    assert!(e.contains("1-of-3.csv"), "{e}");
    std::fs::write(&p1, &good).unwrap();
    // A missing shard.
    std::fs::remove_file(sh.join("shards/2-of-3.json")).unwrap();
    let e = err(&run(&["merge", "--quiet", "--cases-only", s]));
    assert!(e.contains("shard 2 of 3") && e.contains("--shard 2/3"), "{e}");
    // Resume a killed shard from its partial file: the same rows.
    std::fs::remove_file(sh.join("shards/2-of-3.csv")).unwrap();
    let all2 = {
        ok(&run(&["study", "--quiet", "--config", cs, "--out", s, "--shard", "2/3"]));
        std::fs::read_to_string(sh.join("shards/2-of-3.csv")).unwrap()
    };
    let half: String = all2.lines().take(3).map(|l| format!("{l}\n")).collect::<String>() + "7,3,trunc";
    std::fs::remove_file(sh.join("shards/2-of-3.csv")).unwrap();
    std::fs::remove_file(sh.join("shards/2-of-3.json")).unwrap();
    std::fs::write(sh.join("shards/2-of-3.partial.csv"), half).unwrap();
    ok(&run(&["study", "--quiet", "--resume", "--config", cs, "--out", s, "--shard", "2/3"]));
    assert_eq!(std::fs::read_to_string(sh.join("shards/2-of-3.csv")).unwrap(), all2);
    ok(&run(&["merge", "--quiet", "--cases-only", s]));
    assert_eq!(a, std::fs::read(sh.join("cases.csv")).unwrap());
    // Another configuration in the same directory is refused.
    let mut other = rockfrag_study::StudyConfig::load(Some(&c)).unwrap();
    assert_ne!(other.design_seed, 5);
    other.design_seed = 5;
    let c2 = d.join("c2.ron");
    std::fs::write(&c2, rockfrag_study::config_ron(&other).unwrap()).unwrap();
    let e = err(&run(&["study", "--quiet", "--config", c2.to_str().unwrap(), "--out", s, "--shard", "0/3"]));
    assert!(e.contains("another configuration"), "{e}");
    // A shard from another configuration is refused by the merge.
    let meta = std::fs::read_to_string(sh.join("shards/0-of-3.json")).unwrap();
    let h = serde_json::from_str::<serde_json::Value>(&meta).unwrap()["config_hash"].as_str().unwrap().to_string();
    std::fs::write(sh.join("shards/0-of-3.json"), meta.replace(&h, "0000000000000000")).unwrap();
    let e = err(&run(&["merge", "--quiet", "--cases-only", s]));
    assert!(e.contains("another configuration") && e.contains("--shard 0/3"), "{e}");
    // Bad shard specifications.
    // Bad shard specifications are refused by the argument parser, before any work:
    // the output directory is never created.
    let fresh = d.join("never-created");
    for bad in ["3/3", "1/0", "x/2", "2"] {
        let e = err(&run(&["study", "--quiet", "--config", cs, "--out", fresh.to_str().unwrap(), "--shard", bad]));
        assert!(e.contains("--shard"), "{bad}: {e}");
        assert!(!fresh.exists(), "{bad}: a refused shard wrote {}", fresh.display());
    }
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_multiple_stripe_study_counts_its_capped_cases() {
    let d = tmp("stripes");
    let c = config(&d, 3, 6);
    let (cs, o) = (c.to_str().unwrap(), d.join("o"));
    ok(&run(&[
        "study",
        "--quiet",
        "--cases-only",
        "--config",
        cs,
        "--stripes",
        "pgv:0.02:3.0:5",
        "--out",
        o.to_str().unwrap(),
    ]));
    let mut r = csv::Reader::from_path(o.join("cases.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |k: &str| h.iter().position(|x| x == k).unwrap();
    let (st, sf, status, pgv) = (col("stripe"), col("scale_factor"), col("status"), col("pgv_m_s"));
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    // 3 bridges x 6 motions x 5 levels, in case-id order.
    assert_eq!(rows.len(), 90);
    let levels: Vec<f64> =
        (0..5).map(|i| (0.02f64.ln() + (3.0f64.ln() - 0.02f64.ln()) * i as f64 / 4.0).exp()).collect();
    let mut capped = 0;
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row[0].parse::<usize>().unwrap(), i);
        let k: usize = row[st].parse().unwrap();
        assert_eq!(k, i % 5);
        let s: f64 = row[sf].parse().unwrap();
        if (0.2..=5.0).contains(&s) {
            assert_eq!(&row[status], "ok");
            // The scaled PGV is the stripe's level.
            let p: f64 = row[pgv].parse().unwrap();
            assert!((p / levels[k] - 1.0).abs() < 1e-9, "case {i}: {p} vs {}", levels[k]);
        } else {
            assert!(row[status].starts_with("out_of_range"), "case {i}");
            capped += 1;
        }
    }
    assert!(capped > 0, "the extreme levels must need factors outside the caps");
    for bad in ["pgv:0.1:2", "pga:0.1:1:3", "pgv:-1:2:3", "pgv:2:1:3", "pgv:0.1:2:0"] {
        let e = err(&run(&[
            "study",
            "--quiet",
            "--cases-only",
            "--config",
            cs,
            "--stripes",
            bad,
            "--out",
            o.to_str().unwrap(),
        ]));
        assert!(e.contains("stripes"), "{bad}: {e}");
    }
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn plans_for_hyperqueue_and_slurm() {
    let d = tmp("plan");
    let c = config(&d, 4, 4);
    let o = d.join("o");
    let os = o.to_str().unwrap();
    ok(&run(&[
        "study",
        "--config",
        c.to_str().unwrap(),
        "--out",
        os,
        "--plan",
        "slurm",
        "--shards",
        "8",
        "--cpus-per-task",
        "2",
    ]));
    let arr = std::fs::read_to_string(o.join("plan/shards.sbatch")).unwrap();
    assert!(arr.contains("#SBATCH --array=0-7") && arr.contains("--cpus-per-task=2"));
    assert!(arr.contains("${SLURM_ARRAY_TASK_ID}/8") && arr.contains("study_config.ron"));
    let sub = std::fs::read_to_string(o.join("plan/submit.sh")).unwrap();
    assert!(sub.contains("--dependency=afterok:${jid}"));
    // The motion set once, before the array, which waits for it.
    let ms = std::fs::read_to_string(o.join("plan/motions.sbatch")).unwrap();
    assert!(ms.contains("study --quiet --motions-only --config"), "{ms}");
    assert!(sub.contains("mid=$(sbatch --parsable") && sub.contains("--dependency=afterok:${mid}"), "{sub}");
    assert!(sub.find("motions.sbatch").unwrap() < sub.find("shards.sbatch").unwrap());
    assert!(std::fs::read_to_string(o.join("plan/merge.sbatch")).unwrap().contains(" merge "));
    ok(&run(&["study", "--config", c.to_str().unwrap(), "--out", os, "--plan", "hyperqueue", "--shards", "4"]));
    let py = std::fs::read_to_string(o.join("plan/hq_submit.py")).unwrap();
    assert!(py.contains("SHARDS = 4") && py.contains("LocalCluster") && py.contains("\"merge\""));
    assert!(
        py.contains("\"--motions-only\"") && py.find("motion_job()").unwrap() < py.find("shard_job(todo)").unwrap()
    );
    let sh = std::fs::read_to_string(o.join("plan/hq_submit.sh")).unwrap();
    assert!(sh.contains("hq submit --array 0-3") && sh.contains("$HQ_TASK_ID/4"));
    assert!(sh.find("--motions-only").unwrap() < sh.find("--array").unwrap(), "{sh}");
    let e = err(&run(&["study", "--config", c.to_str().unwrap(), "--out", os, "--plan", "slurm", "--shards", "0"]));
    assert!(e.contains("--shards"), "{e}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn sa_tn_stripes_scale_each_record_to_the_level_at_the_bridges_period() {
    // Independent check: the unscaled record's 5 % Sa at the bridge's T_n from the
    // motions crate, times the case's factor, is the stripe's level.
    let d = tmp("satn");
    let c = config(&d, 2, 4);
    let o = d.join("o");
    ok(&run(&[
        "study",
        "--quiet",
        "--cases-only",
        "--config",
        c.to_str().unwrap(),
        "--stripes",
        "satn:0.2:0.8:2",
        "--out",
        o.to_str().unwrap(),
    ]));
    let suite = rockfrag_motions::embedded_suite().unwrap();
    let mut r = csv::Reader::from_path(o.join("cases.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |k: &str| h.iter().position(|x| x == k).unwrap();
    let (rec, sf, tn, lvl) = (col("record"), col("scale_factor"), col("tn_s"), col("stripe_level"));
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert_eq!(rows.len(), 2 * 4 * 2);
    for row in &rows {
        let record = &suite.iter().find(|s| s.record.name == row[rec]).unwrap().record;
        let t: f64 = row[tn].parse().unwrap();
        let grid = rockfrag_motions::SpectrumGrid::new(vec![t], 0.05).unwrap();
        let sa = rockfrag_motions::ResponseSpectrum::compute(record, &grid).psa_g()[0];
        let (s, level): (f64, f64) = (row[sf].parse().unwrap(), row[lvl].parse().unwrap());
        assert!((s * sa / level - 1.0).abs() < 1e-9, "{}: {s} x {sa} vs {level}", &row[rec]);
    }
    std::fs::remove_dir_all(&d).ok();
}
