//! `rockfrag portfolio` as a user runs it: a scenario on the Bay Area example (its files,
//! columns and the retrofit side by side), sharded and merged byte-identical to one
//! process, a risk run over two rated ruptures, the plans, and bad input refused before
//! any work with nothing written.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rockfrag-portfolio-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ex(f: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/portfolio").join(f).to_string_lossy().to_string()
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

/// The README's example with fewer fields.
fn scenario_args(out: &Path, extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "portfolio",
        "scenario",
        "--inventory",
        &ex("bayarea_caltrans_state_bridges.csv"),
        "--vs30",
        "360",
        "--taxonomy",
        "asbuilt",
        "--rupture",
        &ex("hayward_m7.xml"),
        "--fragility",
        &ex("fig21_fragility.xml"),
        "--retrofit",
        &ex("retrofit_pre1971.csv"),
        "--fields",
        "300",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    a.extend(extra.iter().map(|s| s.to_string()));
    a
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}\n{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
}

#[test]
fn scenario_writes_the_outputs_and_shards_merge_to_the_same_bytes() {
    let d = tmp("scenario");
    let one = d.join("one");
    let a = scenario_args(&one, &[]);
    let o = Command::new(BIN).args(&a).output().unwrap();
    ok(&o);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("as_built:") && text.contains("retrofit:") && text.contains("assumed: V_s30 = 360"),
        "{text}"
    );
    let bridges = std::fs::read_to_string(one.join("damage_by_bridge.csv")).unwrap();
    let head = bridges.lines().next().unwrap();
    assert!(head.starts_with("id,taxonomy,lon,lat,no_damage,ds1,ds2,ds3,ds4,name,county"), "{head}");
    assert_eq!(bridges.lines().count(), 2001);
    // Each row's states sum to 1.
    for l in bridges.lines().skip(1).take(50) {
        let v: Vec<f64> = l.split(',').skip(4).take(5).map(|x| x.parse().unwrap()).collect();
        assert!((v.iter().sum::<f64>() - 1.0).abs() < 1e-9, "{l}");
    }
    let events = std::fs::read_to_string(one.join("damage_by_event.csv")).unwrap();
    assert!(events.starts_with("event_id,ds1,ds2,ds3,ds4\n"));
    assert_eq!(events.lines().count(), 301);
    let retro = std::fs::read_to_string(one.join("retrofit/damage_by_bridge.csv")).unwrap();
    assert_eq!(retro.lines().filter(|l| l.contains(",rocking_a0p3104,")).count(), 1044);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(one.join("summary.json")).unwrap()).unwrap();
    let (a3, r3) = (
        s["as_built"]["bridges_at_or_beyond"]["ds3"]["mean"].as_f64().unwrap(),
        s["retrofit"]["bridges_at_or_beyond"]["ds3"]["mean"].as_f64().unwrap(),
    );
    assert!(r3 < a3 && a3 > 1.0, "{a3} {r3}");
    assert_eq!(s["retrofit"]["retrofitted_bridges"], 1044);
    for f in ["map.svg", "distribution.svg", "retrofit/map.svg", "comparison.csv", "sites.csv", "report.html"] {
        assert!(one.join(f).exists(), "{f}");
    }
    // Issue 42: every assumption, by flag or stated by a file, in summary.json and on the page.
    let assumed: Vec<&str> = s["assumptions"].as_array().unwrap().iter().map(|x| x.as_str().unwrap()).collect();
    for want in [
        "V_s30 = 360 m/s at every bridge (the inventory has no vs30_m_s column)",
        "taxonomy `asbuilt` for every bridge",
        "retrofit_cost is illustrative: 20 % of the bridge's replacement_cost (US dollars) (stated by retrofit_pre1971.csv)",
        "ds2 and ds3 = column drift past 1.5 and 2.5 % or overturning",
    ] {
        assert!(assumed.iter().any(|a| a.contains(want)), "{want} not in {assumed:?}");
    }
    assert!(s["retrofit"]["cost"].as_f64().unwrap() > 1e8, "{}", s["retrofit"]["cost"]);
    assert_eq!(s["inputs"]["retrofit"], "retrofit_pre1971.csv");
    assert!(s["field"].as_str().unwrap().contains("one realisation of the ground motion at every bridge"));
    let files: Vec<&str> = s["files"].as_array().unwrap().iter().map(|x| x.as_str().unwrap()).collect();
    let page = std::fs::read_to_string(one.join("report.html")).unwrap();
    for f in &files {
        assert!(one.join(f).exists(), "summary.json lists {f}, which is not there");
        assert!(page.contains(&format!("<a href=\"{f}\">")), "the page does not link {f}");
    }
    assert!(files.contains(&"comparison.csv") && files.contains(&"retrofit/map.svg"), "{files:?}");
    for want in ["What this run assumes", "Damage states", "unit of the inventory&#39;s replacement_cost", "costs "] {
        assert!(page.contains(want) || page.contains(&want.replace("&#39;", "'")), "the page lacks {want:?}");
    }
    let svg = std::fs::read_to_string(one.join("map.svg")).unwrap();
    assert!(svg.contains("rupture top edge") && svg.contains(" km</text>") && svg.matches("<circle").count() > 2000);
    // Shards 0/3, 2/3, 1/3 and the merge.
    let sh = d.join("sharded");
    for k in ["0/3", "2/3", "1/3"] {
        let o = Command::new(BIN).args(scenario_args(&sh, &["--shard", k])).output().unwrap();
        ok(&o);
    }
    let o = run(&["portfolio", "merge", sh.to_str().unwrap()]);
    ok(&o);
    for f in ["damage_by_bridge.csv", "damage_by_event.csv", "summary.json", "retrofit/damage_by_event.csv", "map.svg"]
    {
        let (x, y) = (std::fs::read(one.join(f)).unwrap(), std::fs::read(sh.join(f)).unwrap());
        assert!(x == y, "{f} differs between one process and the merged shards");
    }
    // Plans name the request and the merge.
    let pl = d.join("plan");
    let o = Command::new(BIN).args(scenario_args(&pl, &["--plan", "slurm", "--shards", "4"])).output().unwrap();
    ok(&o);
    let sb = std::fs::read_to_string(pl.join("plan/shards.sbatch")).unwrap();
    assert!(
        sb.contains("--array=0-3") && sb.contains("--request") && sb.contains("--shard $SLURM_ARRAY_TASK_ID/4"),
        "{sb}"
    );
    assert!(std::fs::read_to_string(pl.join("plan/merge.sbatch")).unwrap().contains("portfolio merge"));
}

#[test]
fn risk_over_rated_ruptures() {
    let d = tmp("risk");
    let o = run(&[
        "portfolio",
        "risk",
        "--ruptures",
        &ex("ruptures.csv"),
        "--inventory",
        &ex("bayarea_caltrans_state_bridges.csv"),
        "--vs30",
        "360",
        "--taxonomy",
        "asbuilt",
        "--fragility",
        &ex("fig21_fragility.xml"),
        "--retrofit",
        &ex("retrofit_pre1971.csv"),
        "--fields",
        "256",
        "--quiet",
        "--out",
        d.to_str().unwrap(),
    ]);
    ok(&o);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("risk_summary.json")).unwrap()).unwrap();
    let per: Vec<f64> = s["ruptures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["rupture"]["annual_rate"].as_f64().unwrap() * r["mean_at_or_beyond"][0][2].as_f64().unwrap())
        .collect();
    // The expected annual number is the rate-weighted sum of the ruptures' means.
    let total = s["annual_bridges_at_or_beyond"][0]["ds3"].as_f64().unwrap();
    assert!((total - per.iter().sum::<f64>()).abs() < 1e-12 * total, "{total} {per:?}");
    assert!(s["annual_bridges_at_or_beyond"][1]["ds3"].as_f64().unwrap() < total);
    let curve = std::fs::read_to_string(d.join("bridges_exceedance.csv")).unwrap();
    assert!(curve.starts_with("bridges_at_or_beyond_ds3,annual_rate_as_built,annual_rate_retrofit\n"));
    let rates: Vec<f64> = curve.lines().skip(1).map(|l| l.split(',').nth(1).unwrap().parse().unwrap()).collect();
    assert!(rates.windows(2).all(|w| w[1] <= w[0]), "an exceedance curve does not increase");
    assert!(rates[0] <= 0.0051 + 0.0022 + 1e-12);
    assert!(d.join("ruptures/hayward_m7/summary.json").exists() && d.join("bridges_exceedance.svg").exists());
}

#[test]
fn bad_input_is_refused_before_any_work_and_nothing_is_written() {
    let d = tmp("bad");
    let inv = d.join("inv.csv");
    let cases: Vec<(&str, String, Vec<String>, &str)> = vec![
        (
            "taxonomy",
            "id,lon,lat,vs30_m_s,taxonomy\nb0,-122.1,37.7,400,asbuilt\nb1,-122.2,37.8,400,HWB3\n".into(),
            vec![],
            "inv.csv:3",
        ),
        ("vs30", "id,lon,lat,vs30_m_s,taxonomy\nb0,-122.1,37.7,90,asbuilt\n".into(), vec![], "bridge b0"),
        ("empty", "id,lon,lat,vs30_m_s,taxonomy\n".into(), vec![], "no bridges"),
        (
            "fields",
            "id,lon,lat,vs30_m_s,taxonomy\nb0,-122.1,37.7,400,asbuilt\n".into(),
            vec!["--fields".into(), "0".into()],
            "--fields 0",
        ),
        (
            "truncation",
            "id,lon,lat,vs30_m_s,taxonomy\nb0,-122.1,37.7,400,asbuilt\n".into(),
            vec!["--truncation=-1".into()],
            "--truncation",
        ),
    ];
    for (name, text, extra, want) in cases {
        std::fs::write(&inv, text).unwrap();
        let out = d.join(name);
        let mut a = vec![
            "portfolio".to_string(),
            "scenario".into(),
            "--inventory".into(),
            inv.to_string_lossy().to_string(),
            "--rupture".into(),
            ex("hayward_m7.xml"),
            "--fragility".into(),
            ex("fig21_fragility.xml"),
            "--out".into(),
            out.to_string_lossy().to_string(),
            "--quiet".into(),
        ];
        a.extend(extra);
        let o = Command::new(BIN).args(&a).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(want), "{name}: {err}");
        assert!(!out.exists(), "{name}: an output directory was written");
    }
    // A malformed NRML rupture and decreasing medians: file, line and element named.
    std::fs::write(&inv, "id,lon,lat,vs30_m_s,taxonomy\nb0,-122.1,37.7,400,asbuilt\n").unwrap();
    // The scenario's stderr with the example rupture's magnitude written as `magnitude`.
    let with_magnitude = |file: &str, magnitude: &str| {
        let rup = d.join(file);
        let text = std::fs::read_to_string(ex("hayward_m7.xml")).unwrap();
        std::fs::write(
            &rup,
            text.replace("<magnitude>7.0</magnitude>", &format!("<magnitude>{magnitude}</magnitude>")),
        )
        .unwrap();
        let out = d.join(format!("{file}.out"));
        let o = run(&[
            "portfolio",
            "scenario",
            "--inventory",
            inv.to_str().unwrap(),
            "--rupture",
            rup.to_str().unwrap(),
            "--fragility",
            &ex("fig21_fragility.xml"),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(!o.status.success() && !out.exists(), "{file}");
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let err = with_magnitude("r.xml", "seven");
    assert!(err.contains("r.xml:7") && err.contains("<magnitude>"), "{err}");
    // A magnitude outside the model's range is the rupture's error, not a bridge's.
    let err = with_magnitude("m99.xml", "9.9");
    assert!(err.contains("m99.xml: the rupture (magnitude 9.9") && err.contains("3-8.5"), "{err}");
    assert!(!err.contains("bridge b0"), "{err}");
    let frag = d.join("f.xml");
    std::fs::write(
        &frag,
        std::fs::read_to_string(ex("fig21_fragility.xml")).unwrap().replacen(
            "mean=\"145.58090801469604\"",
            "mean=\"50\"",
            1,
        ),
    )
    .unwrap();
    let o = run(&[
        "portfolio",
        "scenario",
        "--inventory",
        inv.to_str().unwrap(),
        "--rupture",
        &ex("hayward_m7.xml"),
        "--fragility",
        frag.to_str().unwrap(),
        "--out",
        d.join("y").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("asbuilt") && err.contains("medians of the limit states decrease"), "{err}");
    assert!(!d.join("x").exists() && !d.join("y").exists());
}
