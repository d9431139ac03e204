//! `rockfrag assess --site` as a user runs it: a small site assessment on the Hayward
//! rupture of `examples/portfolio` (its files, stripes, hazard curve and web page), and
//! bad input refused with the value named, before any analysis and with nothing written.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/portfolio").join(name).display().to_string()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rockfrag-site-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A small site assessment; `extra` pairs (flag, value) replace the defaults' flags.
fn site(out: &Path, extra: &[&str]) -> Output {
    let (rup, rates) = (example("hayward_m7.xml"), example("ruptures.csv"));
    let mut pairs: Vec<(String, String)> = [
        ("--site", "-122.1859,37.7165"),
        ("--rupture", rup.as_str()),
        ("--ruptures", rates.as_str()),
        ("--stripes", "pgv:0.3:1.2:3"),
        ("--per-stripe", "8"),
        ("--alphas", "pi/12:pi/8:2"),
        ("--asbuilt", "sdof"),
        ("--bootstrap", "20"),
        ("--site-compare", "none"),
    ]
    .iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    for kv in extra.chunks(2) {
        match pairs.iter_mut().find(|p| p.0 == kv[0]) {
            Some(p) => p.1 = kv[1].to_string(),
            None => pairs.push((kv[0].to_string(), kv[1].to_string())),
        }
    }
    let mut args: Vec<String> = vec!["assess".into(), "--quiet".into(), "--out".into(), out.display().to_string()];
    args.extend(pairs.into_iter().map(|(k, v)| format!("{k}={v}")));
    Command::new(BIN).args(&args).output().unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// Three stripes of 8 records each, every factor within [0.5, 2] and every record's
/// scaled PGV at its stripe's level; the site's hazard curve from the rated ruptures;
/// the footing comparison and the page.
#[test]
fn a_site_assessment_and_its_files() {
    let d = tmp("near");
    let out = d.join("out");
    let o = site(&out, &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("at the site (R_rup 5."), "{}", text(&o));
    for f in [
        "site.json",
        "stripes.csv",
        "targets.csv",
        "scaling_bias.csv",
        "site_spectra.svg",
        "site_bias.svg",
        "site.md",
        "site.html",
        "decision.json",
        "curves.csv",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("site.json")).unwrap()).unwrap();
    let s = &j["site"];
    assert_eq!(s["selections"].as_array().unwrap().len(), 3);
    assert!(s["hazard_curve"]["im"].as_array().unwrap().len() >= 2);
    assert!((s["hazard"]["distances"]["rrup_km"].as_f64().unwrap() - 5.3).abs() < 0.2);
    assert!(["massless", "block"].contains(&s["other_footing"]["footing"].as_str().unwrap()));
    let csv = std::fs::read_to_string(out.join("stripes.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 24);
    for r in rows {
        let c: Vec<&str> = r.split(',').collect();
        let (level, pgv, f): (f64, f64, f64) = (c[1].parse().unwrap(), c[5].parse().unwrap(), c[6].parse().unwrap());
        assert!((0.5..=2.0).contains(&f), "{r}");
        assert!((pgv * f / level - 1.0).abs() < 1e-9, "{r}");
        // FEMA P695's classification: near-field records 1-14 pulse-like, 15-28 not,
        // far-field never.
        if c[3] == "recorded" {
            let nf: Option<u32> = c[2].strip_prefix("NF").and_then(|x| x[..2].parse().ok());
            assert_eq!(c[4] == "true", nf.is_some_and(|k| k <= 14), "{r}");
        }
    }
    let html = std::fs::read_to_string(out.join("site.html")).unwrap();
    assert!(html.contains("<svg") && html.contains("The answer at the site"));
    std::fs::remove_dir_all(&d).ok();
}

/// Refused before any analysis and with nothing written: the value named.
#[test]
fn bad_site_input_is_refused_before_any_file() {
    let d = tmp("bad");
    let out = d.join("out");
    let bad_xml = d.join("bad.xml");
    std::fs::write(&bad_xml, "<nrml><singlePlaneRupture><magnitude>x</magnitude>").unwrap();
    let bad = bad_xml.display().to_string();
    let rup = example("hayward_m7.xml");
    for (extra, want) in [
        (vec!["--per-stripe", "0"], "--per-stripe 0"),
        (vec!["--site", "-122.1859,37.7165,2500"], "2500"),
        (vec!["--site", "-122.1859"], "LON,LAT"),
        (vec!["--rupture", bad.as_str()], "bad.xml"),
        (vec!["--stripes", "sa1:0.1:1:3"], "levels of PGV"),
        (vec!["--stripes", "pgv:0.5:60:3"], "cannot be filled"),
        (vec!["--motions", "paper-like"], "--site with --motions"),
        (vec!["--site-compare", "nga"], "--site-compare"),
        (vec!["--gmm", "cb14"], "bssa14, ask14"),
    ] {
        let o = site(&out, &extra);
        assert!(!o.status.success(), "{extra:?} accepted");
        assert!(text(&o).contains(want), "{extra:?}: {}", text(&o));
        assert!(!out.exists(), "{extra:?}: wrote {}", out.display());
    }
    let o = Command::new(BIN).args(["assess", "--rupture", &rup, "--out", out.to_str().unwrap()]).output().unwrap();
    assert!(!o.status.success() && text(&o).contains("give --site"), "{}", text(&o));
    let o = Command::new(BIN).args(["assess", "--site=-122.2,37.7", "--out", out.to_str().unwrap()]).output().unwrap();
    assert!(!o.status.success() && text(&o).contains("--rupture FILE"), "{}", text(&o));
    assert!(!out.exists());
    std::fs::remove_dir_all(&d).ok();
}
