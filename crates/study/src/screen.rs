//! The one-screen summary of a finished study (`rockfrag summary DIR`, which `cargo
//! xtask reproduce` prints): classes, rules, the refits against the paper's
//! coefficients, the balance point, the admissible ranges and answers, the held-out
//! validation, the answer, the as-built models and the stage times, from `summary.json`
//! and `timings.json`.

use crate::analysis::Summary;
use serde_json::Value;
use std::fmt::Write;
use std::path::Path;

/// Reads `summary.json` and `timings.json` of `dir` and returns the screen.
pub fn screen_of(dir: &Path, motions: &str) -> crate::Result<String> {
    let read = |f: &str| -> crate::Result<String> {
        let p = dir.join(f);
        std::fs::read_to_string(&p).map_err(|e| crate::StudyError::Io(e).context(format!("reading {}", p.display())))
    };
    let s: Summary = serde_json::from_str(&read("summary.json")?)?;
    let t: Value = serde_json::from_str(&read("timings.json")?)?;
    Ok(summary_screen(&s, &t, dir, motions))
}

/// The one-screen summary of a run: classes, rules, refits, the balance point, the
/// admissible ranges and answers, the as-built models, and the stage times.
pub fn summary_screen(s: &Summary, t: &Value, out: &Path, motions: &str) -> String {
    let mut o = String::new();
    let c = &s.classes;
    let _ = writeln!(o, "rockfrag reproduce: {} (motions: {motions})", out.display());
    let _ = writeln!(
        o,
        "classes (full contact / rocking / overturned): {} / {} / {}   paper: 178 / 386 / 76",
        c.full_contact, c.rocking, c.overturned
    );
    let _ = writeln!(o, "impact rules (main: {}):", s.impact_rule);
    for (k, v) in &s.impact_rules.0 {
        let c = &v.classes;
        let _ = writeln!(
            o,
            "  {k:8} classes {} / {} / {}, impacts {}, truncated sequences {}",
            c.full_contact, c.rocking, c.overturned, v.impacts, v.truncated_sequences
        );
    }
    let _ = writeln!(o, "paper-form refits (this study | paper):");
    let paper = rockfrag_fragility::ModelSet::paper();
    let f2 = |v: &Option<f64>| format!("{:.2}", v.unwrap_or(f64::NAN));
    for (key, eq, _, _) in crate::analysis::PAPER_PERFORMANCE {
        let Some(m) = s.paper_form.get(key) else {
            let _ = writeln!(o, "  {eq:9} {key:24} not fitted");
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
        let _ = writeln!(o, "  {eq:9} [{}] | [{}]  {perf}", coef.join(", "), pp.join(", "));
    }
    if let Some(b) = &s.balance {
        let _ = writeln!(
            o,
            "P(O|U) balance point: {} n0/n1, accuracy {:.3}, recall {:.3}   paper: 0.9, 0.81",
            f2(&b.factor),
            b.accuracy.unwrap_or(f64::NAN),
            b.recall.unwrap_or(f64::NAN)
        );
    }
    let _ = writeln!(o, "admissible alpha (paper: pi/15 to pi/10):");
    for (k, v) in &s.admissible_alpha.0 {
        match v {
            Some([a, b]) => {
                let _ =
                    writeln!(o, "  {k:40} pi/{:.1} to pi/{:.1}", std::f64::consts::PI / a, std::f64::consts::PI / b);
            }
            None => {
                let _ = writeln!(o, "  {k:40} none");
            }
        }
    }
    let pi_of = |x: f64| format!("pi/{:.1}", std::f64::consts::PI / x);
    let range = |r: &Option<[f64; 2]>| match r {
        Some([a, b]) => format!("{} to {}", pi_of(*a), pi_of(*b)),
        None => "none".to_string(),
    };
    let _ = writeln!(o, "design answer (admissible | the paper's reading | risk-optimal alpha):");
    for (k, v) in &s.design_answer.0 {
        let _ = writeln!(
            o,
            "  {k:40} {} | {} | {}",
            range(&v.admissible),
            range(&v.paper_reading),
            v.risk_optimal_alpha.map(pi_of).unwrap_or_else(|| "none".into())
        );
    }
    if let Some(v) = &s.design_answer_direct {
        let _ = writeln!(
            o,
            "  {:40} {} | {} | {}",
            "Fig. 21 bridge by direct simulation",
            range(&v.admissible),
            range(&v.paper_reading),
            v.risk_optimal_alpha.map(pi_of).unwrap_or_else(|| "none".into())
        );
    }
    if let Some(v) = &s.validation {
        let _ = writeln!(
            o,
            "held-out validation on {} bridges (largest mean | largest |surrogate - direct|, P_O / P_C / DS4):",
            v.bridges
        );
        let f = |x: &[Option<f64>; 3]| x.map(|v| v.map(|v| format!("{v:.3}")).unwrap_or("-".into())).join(" / ");
        for (k, m) in &v.sets.0 {
            let _ = writeln!(
                o,
                "  {k:52} {:2} of {} bridges within | {} | {} | {}",
                m.bridges_passing,
                v.bridges,
                f(&m.worst_mean),
                f(&m.worst_max),
                if m.passes { "passes" } else { "fails" }
            );
        }
        let _ = writeln!(o, "  the study's answer comes from: {}", v.trusted_route);
    }
    if let Some(a) = &s.answer {
        let _ = writeln!(o, "THE ANSWER: {}", a.line());
        let _ = writeln!(o, "  why this route: {}", a.why);
    }
    if let Some([p10, p50, p90]) = s.full_contact_drift_ratio {
        let _ = writeln!(
            o,
            "rocking / as-built column drift in full contact: median {p50:.3} (10-90 %: {p10:.2}-{p90:.2})"
        );
    }
    if let Some([p10, p50, p90]) = s.full_contact_drift_ratio_sdof {
        let _ = writeln!(
            o,
            "rocking / as-built SDOF column drift in full contact: median {p50:.6} (10-90 %: {p10:.6}-{p90:.6})"
        );
    }
    for a in &s.asbuilt {
        let _ = writeln!(o, "as-built {}: cases past DS1-DS4 {:?}, collapsed {}", a.model, a.past_ds, a.collapsed);
    }
    if let Some(m) = t["stage_seconds"].as_object() {
        for (k, v) in m {
            let _ = writeln!(o, "  {k:50} {:6.2} s", v.as_f64().unwrap_or(f64::NAN));
        }
    }
    let _ = writeln!(
        o,
        "study wall time {:.2} s ({} threads)",
        t["wall_seconds"].as_f64().unwrap_or(f64::NAN),
        t["threads"]
    );
    o
}

#[cfg(test)]
mod tests {
    /// The committed expectations of `cargo xtask reproduce --check` read as summaries
    /// (a renamed or retyped field fails here) and render their screen.
    #[test]
    fn the_committed_expectations_are_summaries() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../xtask");
        for f in ["expected_summary.json", "expected_summary_fema_p695.json"] {
            let text = std::fs::read_to_string(dir.join(f)).unwrap();
            let s: crate::analysis::Summary = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{f}: {e}"));
            let t = serde_json::json!({"stage_seconds": {}, "wall_seconds": 1.0, "threads": 2});
            let screen = super::summary_screen(&s, &t, std::path::Path::new("x"), "m");
            assert!(screen.contains("THE ANSWER: admissible footing slenderness"), "{screen}");
        }
    }
}
