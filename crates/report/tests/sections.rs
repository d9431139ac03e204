//! Each section template rendered from the results of a small real study (40 bridges on
//! the FEMA P695 records), and from results changed by hand to reach the branches a
//! default study does not (no weights, a failed lognormal solve, stripes, one rule):
//! every check compares the text with numbers taken from the results, formatted here.
use rockfrag_report::render::render;
use rockfrag_sampling::ScaleGroup;
use rockfrag_study::analysis::{self, Analysis, Redrawn, StudyResults};
use rockfrag_study::motion_set::MotionSource;
use rockfrag_study::run::{self, RunOptions, Shard};
use rockfrag_study::table::Table;
use rockfrag_study::{NoProgress, StudyConfig};
use std::sync::OnceLock;

/// The analysis of the small study (its results and what the figures are drawn from).
fn analysis() -> &'static (StudyConfig, Analysis) {
    static A: OnceLock<(StudyConfig, Analysis)> = OnceLock::new();
    A.get_or_init(|| {
        let mut cfg = StudyConfig::default_study();
        cfg.n_bridges = 40;
        cfg.scale_groups =
            vec![ScaleGroup { count: 60, low: 0.8, high: 1.5 }, ScaleGroup { count: 20, low: 1.5, high: 3.0 }];
        cfg.motions = MotionSource::FemaP695;
        cfg.bootstrap = 40;
        cfg.mc_samples = 20_000;
        cfg.pgv_levels = 12;
        cfg.rocking_tail_s = 8.0;
        cfg.decision_cases = Some(rockfrag_study::config::DecisionCases {
            bridges: 8,
            records: 1,
            stripes: "pgv:0.3:2.0:3".into(),
            alphas: "pi/20:pi/8:3".into(),
            seed: 3,
        });
        let dir = std::env::temp_dir().join(format!("rockfrag-report-sections-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let inp = run::prepare(&cfg).unwrap();
        let csv = dir.join("cases.csv");
        let failures = run::run_cases(&cfg, &inp, &csv, Shard::ALL, RunOptions::default(), &NoProgress).unwrap();
        run::decision::run_decision_cases(&cfg, &inp, &dir, &NoProgress).unwrap();
        let decision = Table::read_for_analysis(&dir.join(run::decision::DECISION_CASES_FILE)).unwrap();
        let (a, _) =
            analysis::analyse(&cfg, &inp, Table::read_for_analysis(&csv).unwrap(), Some(decision), failures).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        (cfg, a)
    })
}

fn results() -> &'static StudyResults {
    &analysis().1.results
}

/// Every figure of the study drawn into a directory, with the report (markdown and
/// HTML) rendered beside them.
fn drawn() -> &'static std::path::PathBuf {
    static D: OnceLock<std::path::PathBuf> = OnceLock::new();
    D.get_or_init(|| {
        let (cfg, a) = analysis();
        let dir = std::env::temp_dir().join(format!("rockfrag-report-figures-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let figs = rockfrag_report::draw_figures(&dir, a, cfg).unwrap();
        rockfrag_report::write_report(&a.results, &figs, &dir).unwrap();
        dir
    })
}

#[test]
fn every_text_of_every_figure_lies_inside_its_picture() {
    let dir = drawn();
    let mut svgs: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "svg"))
        .collect();
    svgs.sort();
    assert!(svgs.len() >= 30, "{} figures", svgs.len());
    for f in &svgs {
        let outside = rockfrag_report::layout::texts_outside(&std::fs::read_to_string(f).unwrap());
        assert!(outside.is_empty(), "{}: {outside:?}", f.display());
    }
    // The bands say what they are.
    let fig21 = std::fs::read_to_string(dir.join("fig21_study_paper_form_overturn.svg")).unwrap();
    assert!(fig21.contains(rockfrag_report::figures::BOOTSTRAP_BAND), "Fig. 21's band is labelled");
}

#[test]
fn the_report_states_its_answer_first_and_glues_no_sentences() {
    let dir = drawn();
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    // The summary comes before every other section and names the answer.
    let summary = md.find("## Summary").expect("a summary");
    assert!(summary < md.find("## Set-up").unwrap() && md[..summary].matches("\n## ").count() == 0);
    let d = &results().decision;
    let main = d.sets.first().unwrap();
    assert!(md[summary..].starts_with("## Summary\n\n- **The answer.**"), "{}", &md[summary..summary + 200]);
    if main.decision.admissible.is_none() {
        assert!(
            md[summary..].starts_with("## Summary\n\n- **The answer.**") && md[summary..].contains("**none**"),
            "the summary says none"
        );
    }
    // No sentence runs into the next ("compared.With").
    let glued: Vec<&str> = md
        .lines()
        .filter(|l| !l.starts_with("![") && !l.contains('`'))
        .filter(|l| {
            l.as_bytes().windows(3).any(|w| w[0].is_ascii_lowercase() && w[1] == b'.' && w[2].is_ascii_uppercase())
        })
        .collect();
    assert!(glued.is_empty(), "{glued:?}");
    // The alphas the explanation cites are rows of the table above it.
    let cite = |a: f64| format!("| pi/{:.1} |", std::f64::consts::PI / a);
    for a in [main.tightest_overturn.alpha_rad, main.tightest_column.alpha_rad] {
        assert!(md.contains(&cite(a)), "pi/{:.1} is cited but not in the table", std::f64::consts::PI / a);
    }
    // The web page beside it has every figure inline and the summary first.
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let n_images = md.matches("![").count();
    assert!(html.matches("<figure><svg").count() >= 30 && html.matches("<figure><svg").count() <= n_images);
    assert!(html.find("id=\"summary\"").unwrap() < html.find("id=\"set-up\"").unwrap());
    // Issue 42: the figures section shows Figs. 10-20 in the order of their numbers.
    let figures = md.split("## Figures").nth(1).unwrap().split("\n## ").next().unwrap();
    let numbers: Vec<u32> = figures
        .lines()
        .filter_map(|l| l.split("](fig").nth(1))
        .filter_map(|f| f.get(..2).and_then(|n| n.parse().ok()))
        .collect();
    assert!(numbers.len() >= 10 && numbers.windows(2).all(|w| w[0] <= w[1]), "{numbers:?}");
    // Figs. 10 and 12 stop at the cases' largest PGV and show the cases as binned shares.
    let f10 = std::fs::read_to_string(dir.join("fig10_p_uplift.svg")).unwrap();
    assert!(f10.contains("share uplifted per PGV bin") && !f10.contains(">5</text>"));
}

fn figs() -> serde_json::Value {
    serde_json::json!({
        "fig7": "fig07.svg",
        "ordered": [{"title": "Fig. 10", "file": "fig10.svg"}, {"title": "Fig. 13: t", "file": "fig13.svg"}],
        "fig21": [{"label": "study paper form", "overturn": "o.svg", "column": "c.svg"}],
        "fig22": ["g0.svg", "g1.svg", "g2.svg", "g3.svg", "g4.svg", "g5.svg", "g6.svg"],
        "decision": {"margins": "d1.svg", "rates": "d2.svg"},
    })
}

fn section(name: &str, r: &StudyResults) -> String {
    render(name, r, &figs()).unwrap()
}

#[test]
fn the_class_table_has_one_row_per_rule() {
    let r = results();
    let md = section("classes.md.j2", r);
    assert!(md.contains("| paper | 178 | 386 | 76 |"));
    for x in &r.classes.rules {
        let c = &x.classes;
        let row =
            format!("| this study, impact rule `{}` | {} | {} | {} |", x.rule, c.full_contact, c.rocking, c.overturned);
        assert!(md.contains(&row), "{row}\n{md}");
    }
    // The FEMA set is not the paper-like one: no paper-expected row.
    assert!(!md.contains("paper-implied PGV lognormal"));
}

#[test]
fn the_setup_names_the_motion_set_and_the_rules() {
    let r = results();
    let md = section("setup.md.j2", r);
    let s = &r.setup;
    assert!(md.starts_with("# rockfrag study report\n\n"));
    assert!(md.contains(&format!("- Bridges: {} Latin-hypercube samples (seed {})", s.n_bridges, s.population_seed)));
    assert!(md.contains(&format!("scale groups [({}, 0.8, 1.5), ({}, 1.5, 3)]", 60, 20)), "{md}");
    assert!(md.contains("(repeated under `rigid` and `udot`)"), "{md}");
    assert!(md.contains(&format!("at most {:.2e} ({})", s.mc_check.max_difference, s.mc_check.at)));
    // Redrawn bridges are named only when there are some.
    assert!(!md.contains("Redrawn bridges"));
    let mut r2 = r.clone();
    r2.setup.redrawn = vec![Redrawn { bridge: 63, redraws: 51 }, Redrawn { bridge: 887, redraws: 51 }];
    let md = section("setup.md.j2", &r2);
    assert!(
        md.contains("after.\n- Redrawn bridges: 2 first draws could not carry their decks and were redrawn within their Latin-hypercube strata (bridge (redraws): 63 (51), 887 (51)).\n- Motions:"),
        "{md}"
    );
}

#[test]
fn equations_show_the_refit_beside_the_printed_coefficients() {
    let r = results();
    let md = section("models.md.j2", r);
    for e in &r.equations {
        assert!(
            md.contains(&format!("### {} `{}`\n\n| term | this study |", e.equation, e.report.key)),
            "{}",
            e.equation
        );
    }
    // Each refit's printed intercept stands in the paper column of its first row (Eq.
    // (10)'s is 8.51); a model the small study cannot fit (on these 40 bridges nearly
    // every case uplifts) is listed as not fitted instead.
    match r.equations.iter().find(|e| e.report.key == "p_uplift") {
        Some(e10) => {
            assert_eq!(e10.paper_coefficients, vec![8.51, 3.33]);
            assert!(md.contains(" | 8.51 |\n"), "{md}");
        }
        None => assert!(r.not_fitted.iter().any(|n| n.model == "p_uplift"), "{:?}", r.not_fitted),
    }
    let e = r.equations.iter().find(|e| !e.paper_coefficients.is_empty()).expect("a refit equation");
    assert!(md.contains(&format!(" | {} |\n", e.paper_coefficients[0])), "{md}");
    match &r.weights {
        Some(w) => assert!(md.contains(&format!("Balance point: factor {:.2}", w.balance.factor))),
        None => assert!(md.contains("Not available: P(O|U) could not be fitted.")),
    }
    // Without weights the table gives way to the sentence.
    let mut r2 = r.clone();
    r2.weights = None;
    let md = section("models.md.j2", &r2);
    assert!(md.contains("## Weight sensitivity of P(O|U) (Fig. 11)\n\nNot available: P(O|U) could not be fitted.\n"));
}

#[test]
fn the_design_section_lists_every_model_set() {
    let r = results();
    let md = section("design.md.j2", r);
    for d in &r.designs {
        let range = match d.admissible {
            Some((a, b)) => format!(
                "{a:.4} to {b:.4} rad (pi/{:.1} to pi/{:.1})",
                std::f64::consts::PI / a,
                std::f64::consts::PI / b
            ),
            None => "none in pi/30 to pi/8".into(),
        };
        assert!(md.contains(&format!("| {} | {range} |", d.label)), "{}", d.label);
    }
    let b = &r.bootstrap;
    assert!(md.contains(&format!("B = {} resamples", b.replicates)));
    for x in &r.risk {
        assert!(md.contains(&format!("| {} | {:.3e} |", x.state, x.rate)), "{}", x.state);
    }
}

#[test]
fn stripes_render_when_present() {
    let r = results();
    assert!(section("stripes.md.j2", r).trim().is_empty(), "no stripes, no section");
    let text = "stripe,status,class,drift_ratio,theta_ratio,asbuilt_drift_ratio\n0,ok,full_contact,0.001,0,0.001\n1,ok,rocking,0.02,0.3,0.016\n1,out_of_range: s,,,,\n";
    let t = Table::from_reader(text.as_bytes(), "t").unwrap();
    let st = rockfrag_study::config::Stripes::parse("pgv:0.1:1.0:2").unwrap();
    let mut r2 = r.clone();
    r2.stripes = Some(analysis::stripes::stripe_results(&st, &t).unwrap());
    let md = section("stripes.md.j2", &r2);
    assert!(md.contains("## Multiple-stripe analysis (Baker 2015)"));
    assert!(md.contains("| 0 | 0.1000 | 1 | 0 | 0 | 1 | 0 | 0 | 0.000 | 0.000 |"), "{md}");
    assert!(md.contains("| 1 | 1.0000 | 1 | 1 | 0 | 0 | 1 | 0 | 1.000 | 0.000 |"), "{md}");
    assert!(md.contains("Out of the caps: 1 cases in all."));
    assert!(md.contains("| 1 | 1 | 1 | 1 | 1 | 0 | 0 |"), "damage counts of stripe 1\n{md}");
}

#[test]
fn the_impact_rule_section_follows_the_rules_run() {
    let r = results();
    let md = section("impact_rules.md.j2", r);
    for x in &r.impact_rules.rows {
        assert!(
            md.contains(&format!(
                "| `{}` | {} | {} | {} | {:.0} |",
                x.rule, x.classes.full_contact, x.classes.rocking, x.classes.overturned, x.impacts
            )),
            "{}",
            x.rule
        );
    }
    let mut r2 = r.clone();
    r2.impact_rules.compared = false;
    let md = section("impact_rules.md.j2", &r2);
    assert!(md.contains("The other rules were not run (`compare_impact_rules: false`).\n"));
    assert!(!md.contains("What depends on the rule"));
}

#[test]
fn the_whole_report_renders_every_section_in_order() {
    let r = results();
    let md = section("report.md.j2", r);
    let heads = [
        "## Set-up",
        "## The motion set (section 3.2, Fig. 7)",
        "## Population (Fig. 6) and motions (Fig. 7)",
        "## Response classes (Fig. 8)",
        "## Fitted equations against Eqs. (10)-(15)",
        "## Stepwise selection over the dimensionless candidate pool",
        "## Weight sensitivity of P(O|U) (Fig. 11)",
        "## Figures",
        "## Admissible slenderness (section 5)",
        "## Uncertainty: case-resampling bootstrap",
        "## Risk: mean annual frequency on the example hazard curve",
        "## The slenderness decision, explained",
        "## Fragility straight from the outcomes (maximum likelihood)",
        "## Which IM to condition on (efficiency and sufficiency)",
        "## The impact rule (section 2.1)",
        "## How the building blocks are validated",
        "## Where and why this study differs from the paper",
    ];
    let pos: Vec<usize> = heads.iter().map(|h| md.find(h).unwrap_or_else(|| panic!("{h} missing"))).collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]), "sections out of order");
    assert!(!md.contains("NaN"), "a missing number printed as NaN");
    assert!(md.ends_with(".\n"));
    assert!(
        md.contains(&format!("this study uses {}, so", r.setup.motion_source)),
        "the FEMA set's own records paragraph"
    );
}

#[test]
fn the_decision_section_explains_every_model_set_and_both_as_built_models() {
    let r = results();
    let md = section("decision.md.j2", r);
    let d = &r.decision;
    // Every model set by the PSDM route, and each again with the as-built curves from the
    // outcomes, in the readings table; the study's and the other as-built model compared.
    for s in &d.sets {
        assert!(md.contains(&format!("| {} | {} |", s.label, s.route)), "{} {} missing", s.label, s.route);
    }
    assert_eq!(d.sets.iter().filter(|s| s.route == "PSDM").count(), r.designs.len() + 1, "the as-built sdof set too");
    assert!(md.contains("| fibre (the study's) |") && md.contains("| sdof |"), "{md}");
    // The binding table's rows: every third alpha and the last, 16 of 46, and the two
    // alphas the explanation below it cites.
    let rows: Vec<&str> = md.lines().filter(|l| l.starts_with("| pi/") && l.matches(" at ").count() == 2).collect();
    let s0 = &d.sets[0];
    let alphas = rockfrag_study::analysis::decision::alphas();
    let extra = [s0.tightest_overturn.alpha_rad, s0.tightest_column.alpha_rad]
        .iter()
        .filter_map(|a| alphas.iter().position(|x| x == a))
        .filter(|&k| !(k % 3 == 0 || k == alphas.len() - 1))
        .collect::<std::collections::BTreeSet<_>>()
        .len();
    assert_eq!(rows.len(), 16 + extra, "{rows:?}");
    // The readings agree with the decisions they print.
    let main = &d.sets[0].decision;
    assert_eq!(main.admissible, r.designs[0].admissible, "the same admissible range as section 5");
    assert!(md.contains("Which reading and which equations give pi/15 to pi/10"));
    assert!(!md.contains("NaN"));
}

/// "One column, two systems" and "Fig. 21 by direct simulation" rendered from a small
/// direct check (6 FEMA P695 records, 3 stripes, 2 alphas, SDOF as-built) beside the
/// built-in study models: the direct answer and the surrogate's as the results hold them.
#[test]
fn the_direct_section_renders_the_direct_check() {
    let mut cfg = StudyConfig::default_study();
    cfg.n_bridges = 10;
    cfg.scale_groups =
        vec![ScaleGroup { count: 15, low: 0.8, high: 1.5 }, ScaleGroup { count: 5, low: 1.5, high: 3.0 }];
    cfg.motions = MotionSource::FemaP695;
    cfg.asbuilt = rockfrag_study::config::AsBuiltModel::Sdof;
    cfg.rocking_tail_s = 8.0;
    cfg.direct = Some(rockfrag_study::config::DirectCheck {
        records: 6,
        stripes: "pgv:0.2:1.5:3".into(),
        alphas: "pi/20:pi/10:2".into(),
        bootstrap: 10,
        seed: 3,
    });
    let inp = run::prepare(&cfg).unwrap();
    let (asm, s) = rockfrag_study::assess::direct::direct_check(
        &cfg,
        &inp,
        &rockfrag_fragility::ModelSet::study(),
        &rockfrag_study::NoProgress,
    )
    .unwrap()
    .unwrap();
    assert_eq!((s.records, s.levels, s.rows.len()), (6, 3, 2));
    assert_eq!(s.rocking_analyses, asm.analyses.0);
    let cm = serde_json::json!({"rocking_column": "hysteretic", "cases": 111, "p10": 0.71, "p50": 0.945, "p90": 1.06,
        "sdof": {"cases": 111, "p10": 1.0, "p50": 1.0, "p90": 1.0}});
    let md = rockfrag_report::render::render_value(
        "direct.md.j2",
        &serde_json::json!({"column_match": cm, "direct": s}),
        &serde_json::json!({"direct": [{"file": "fig25_direct_margins.svg", "caption": "margins"}]}),
    )
    .unwrap();
    assert!(md.contains("## One column, two systems"), "{md}");
    assert!(md.contains("has median **0.945** (10-90 %: 0.71-1.06)"), "{md}");
    assert!(md.contains("and **1.000000** (1.000000-1.000000, 111 cases) against the calibrated SDOF"), "{md}");
    assert!(md.contains("## Fig. 21 by direct simulation"), "{md}");
    let direct = match s.admissible {
        Some(r) => format!("admissible {:.4} to {:.4} rad", r.from_rad, r.to_rad),
        None => "admissible none in pi/30 to pi/8".into(),
    };
    assert!(md.contains(&format!("- **Direct answer:** {direct}")), "{md}");
    assert!(md.contains(if s.surrogate_stands { "answer stands" } else { "answer does not stand" }), "{md}");
    assert!(md.contains("![margins](fig25_direct_margins.svg)"), "{md}");
}

/// The decision cases' section gives the design as configured and the counts of the
/// table (8 bridges x 3 stripes x 1 record = 24 motions, x 3 alphas = 72 rocking
/// analyses, whose classes add up), and says which model sets learn from them.
#[test]
fn the_decision_cases_section_counts_the_design() {
    let d = results().decision_cases.as_ref().expect("the small study has decision cases");
    assert_eq!((d.bridges, d.alpha_count), (8, 3));
    assert!(d.motions <= 24 && d.motions > 0, "{}", d.motions);
    assert_eq!(d.cases, 3 * d.motions);
    assert_eq!(d.classes.full_contact + d.classes.rocking + d.classes.overturned, d.cases);
    let md = std::fs::read_to_string(drawn().join("report.md")).unwrap();
    assert!(md.contains("## Training cases where the decision is made"), "no section");
    assert!(md.contains(&format!(
        "That is {} motions, each one as-built analysis, and {} rocking analyses",
        d.motions, d.cases
    )));
    assert!(md.contains("the paper's forms, the class counts and the paper's cross-validation keep the cloud alone"));
}
