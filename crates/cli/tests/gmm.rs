//! `rockfrag gmm` and `rockfrag select --target-scenario` end to end: the CSV against
//! pygmm 0.8.0 (`tests/data/gmm_pygmm.json`), the conditional-spectrum selection
//! against the independent CMS of `tests/data/cms_reference.json` (pygmm + numpy), and
//! bad input refused before any output.
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

fn run(args: &[&str]) -> std::process::Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn reference(name: &str) -> serde_json::Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data").join(name);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The second scenario of the pygmm reference (M 6.5, 10 km, 760 m/s, strike-slip) at
/// three tabulated periods: every row of the CSV within 1e-9 of pygmm.
#[test]
fn gmm_csv_matches_pygmm() {
    let r = reference("gmm_pygmm.json");
    let sc = &r["scenarios"][1];
    assert_eq!(
        (sc["magnitude"].as_f64(), sc["rrup_km"].as_f64(), sc["vs30_m_s"].as_f64()),
        (Some(6.5), Some(10.0), Some(760.0))
    );
    for model in ["BSSA14", "ASK14"] {
        let m = &sc["models"][model];
        let out = run(&[
            "gmm",
            "--model",
            &model.to_lowercase(),
            "--magnitude",
            "6.5",
            "--rrup-km",
            "10",
            "--vs30",
            "760",
            "--periods",
            "0.2,1,3",
            "--csv",
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8(out.stdout).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "im,period_s,median,ln_std");
        assert_eq!(lines.len(), 6, "pga, pgv and three sa rows: {text}");
        let cells = |l: &str| -> Vec<String> { l.split(',').map(str::to_string).collect() };
        let close = |got: &str, want: f64| {
            let g: f64 = got.parse().unwrap();
            assert!((g - want).abs() <= 1e-9 * want.abs(), "{model}: {g} vs pygmm {want}");
        };
        let pga = cells(lines[1]);
        assert_eq!((pga[0].as_str(), pga[1].as_str()), ("pga", ""));
        close(&pga[2], m["pga_g"].as_f64().unwrap());
        close(&pga[3], m["ln_std_pga"].as_f64().unwrap());
        let pgv = cells(lines[2]);
        assert_eq!(pgv[0], "pgv");
        close(&pgv[2], m["pgv_m_s"].as_f64().unwrap());
        close(&pgv[3], m["ln_std_pgv"].as_f64().unwrap());
        let periods: Vec<f64> = m["periods_s"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        for (line, t) in lines[3..].iter().zip([0.2, 1.0, 3.0]) {
            let c = cells(line);
            assert_eq!(c[0], "sa");
            assert_eq!(c[1].parse::<f64>().unwrap(), t);
            let k = periods.iter().position(|p| *p == t).unwrap();
            close(&c[2], m["psa_g"][k].as_f64().unwrap());
            close(&c[3], m["ln_std_psa"][k].as_f64().unwrap());
        }
    }
}

#[test]
fn gmm_refuses_bad_input_with_the_value_and_prints_nothing() {
    for (args, says) in [
        (vec!["--model", "cb14", "--magnitude", "7", "--rrup-km", "20", "--vs30", "760"], "known are bssa14, ask14"),
        (vec!["--model", "ask14", "--magnitude", "9", "--rrup-km", "20", "--vs30", "760"], "magnitude = 9"),
        (vec!["--model", "ask14", "--magnitude", "7", "--rrup-km", "20", "--vs30", "1200"], "180-1000 m/s"),
        (
            vec!["--model", "bssa14", "--magnitude", "7", "--rrup-km", "20", "--vs30", "760", "--periods", "0.2,15"],
            "15 s is outside",
        ),
        (
            vec!["--model", "bssa14", "--magnitude", "7", "--rrup-km", "20", "--vs30", "760", "--fault", "thrust"],
            "unknown fault",
        ),
        (
            vec!["--model", "bssa14", "--magnitude", "7", "--rrup-km", "20", "--vs30", "760", "--rjb-km", "25"],
            "cannot exceed",
        ),
        (vec!["--model", "bssa14", "--magnitude", "NaN", "--rrup-km", "20", "--vs30", "760"], "finite"),
    ] {
        let out = run(&[&["gmm"], &args[..]].concat());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} accepted");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?} printed {}", String::from_utf8_lossy(&out.stdout));
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// A conditional-spectrum selection of 20 FEMA P695 records for the reference scenario
/// (BSSA14, M 7, 15 km, 600 m/s, T* = 1 s, epsilon = 1.5): the set's ln Sa mean and
/// standard deviation, recomputed here from the scaled Sa the design file lists, against
/// the CMS that pygmm and numpy computed. Every record is scaled to Sa(T*), so at T* the
/// set is exact; elsewhere mean and deviation are within 0.1 (the measured worst for
/// seed 1: 0.063 in the mean at 3 s, 0.037 in the deviation at 2 s).
#[test]
fn select_to_a_conditional_spectrum() {
    let r = reference("cms_reference.json");
    let periods: Vec<f64> = r["periods_s"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let mean: Vec<f64> = r["mean_ln_sa_g"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let sd: Vec<f64> = r["sd_ln_sa"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let plist = periods.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(",");
    let out = run(&[
        "select",
        "--pool",
        "fema-p695",
        "--target-scenario",
        "7,15,600",
        "--conditioning-period",
        "1",
        "--epsilon",
        "1.5",
        "--gmm",
        "bssa14",
        "--periods",
        &plist,
        "--n",
        "20",
        "--scale-min",
        "0.25",
        "--scale-max",
        "4",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = rdr.headers().unwrap().iter().map(str::to_string).collect();
    assert_eq!(header.len(), 2 + periods.len());
    let rows: Vec<Vec<f64>> =
        rdr.records().map(|r| r.unwrap().iter().skip(1).map(|c| c.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 20);
    assert!(rows.iter().all(|r| (0.25..=4.0).contains(&r[0])), "scale factors within bounds");
    let k_star = periods.iter().position(|p| *p == 1.0).unwrap();
    for (k, t) in periods.iter().enumerate() {
        let ln: Vec<f64> = rows.iter().map(|r| r[1 + k].ln()).collect();
        let m = ln.iter().sum::<f64>() / 20.0;
        let s = (ln.iter().map(|v| (v - m).powi(2)).sum::<f64>() / 19.0).sqrt();
        if k == k_star {
            assert!((m - mean[k]).abs() < 1e-9 && s < 1e-9, "at T*: mean {m} vs {}, sd {s}", mean[k]);
        } else {
            assert!((m - mean[k]).abs() < 0.1, "T = {t} s: mean ln Sa {m} vs CMS {}", mean[k]);
            assert!((s - sd[k]).abs() < 0.1, "T = {t} s: sd {s} vs {}", sd[k]);
        }
    }
    // A scenario option without its conditioning period is refused by the parser.
    let out = run(&["select", "--pool", "fema-p695", "--target-scenario", "7,15,600", "--n", "5"]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("--conditioning-period"));
    let out =
        run(&["select", "--pool", "fema-p695", "--target-scenario", "7,15", "--conditioning-period", "1", "--n", "5"]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("three numbers"));
}
