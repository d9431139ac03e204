//! The README against the committed results (issue 42, "one answer everywhere"): its
//! "The answer" states the route and the admissible range of the committed summary
//! (`xtask/expected_summary.json`, which `cargo xtask reproduce --check` holds to a
//! fresh run), and its figure is the one the reproduction ships for that route.

use super::{read, root};

/// `pi/X` with one decimal, as the README and the report print alpha.
fn pi_of(alpha_rad: f64) -> String {
    format!("pi/{:.1}", std::f64::consts::PI / alpha_rad)
}

/// The `pi/X` tokens of a text, in order.
fn pi_tokens(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("pi/") {
        let tail = &rest[i + 3..];
        let n: String = tail.chars().take_while(|c| c.is_ascii_digit() || *c == '.').collect();
        let n = n.trim_end_matches('.');
        if !n.is_empty() {
            out.push(format!("pi/{n}"));
        }
        rest = tail;
    }
    out
}

#[test]
fn the_readme_states_the_committed_answer() {
    let r = root();
    let readme = read(&r.join("README.md"));
    let summary: serde_json::Value = serde_json::from_str(&read(&r.join("xtask/expected_summary.json"))).unwrap();
    let answer = &summary["answer"];
    assert!(answer.is_object(), "xtask/expected_summary.json has no `answer` (cargo xtask reproduce --bless)");
    let section = readme.split("## The answer").nth(1).expect("README: a section `## The answer`");
    let first = section.split("**").nth(1).expect("README: The answer opens with a bold sentence");
    let route = answer["route"].as_str().unwrap();
    let says_direct = first.contains("directly") || first.contains("direct simulation");
    assert_eq!(
        says_direct,
        route == "direct simulation",
        "README's answer ({first:?}) is not by the committed summary's route ({route})"
    );
    let stated = pi_tokens(first);
    match answer["admissible"].as_object() {
        Some(a) => {
            let want = [pi_of(a["from_rad"].as_f64().unwrap()), pi_of(a["to_rad"].as_f64().unwrap())];
            assert_eq!(
                stated.get(..2),
                Some(&want[..]),
                "README's answer {first:?} is not the committed summary's {} to {}",
                want[0],
                want[1]
            );
        }
        None => assert!(
            first.contains("no admissible") || first.contains("none"),
            "README's answer {first:?}: the summary has none"
        ),
    }
    // The README's figure is the shipped figure of the answer's route.
    let fig = if route == "direct simulation" {
        "docs/fig25_direct_overturn.svg"
    } else {
        "docs/fig21_study_paper_form_overturn.svg"
    };
    assert!(readme.contains(&format!("]({fig})")), "README does not show {fig}, the figure of its answer");
    assert!(r.join(fig).is_file(), "{fig} is missing (cargo xtask reproduce --bless)");
}

#[test]
fn pi_tokens_are_read_as_printed() {
    assert_eq!(pi_tokens("admits pi/13.8 to\npi/8.0** (0.228 rad)."), ["pi/13.8", "pi/8.0"]);
}
