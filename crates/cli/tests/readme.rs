//! The README's shell examples run as written: every `rockfrag ...` line of its `sh`
//! blocks (continuation lines joined, comments dropped) that names no placeholder runs,
//! in order, in a fresh directory that holds the repository's `examples/` and the test
//! records, and must succeed. A placeholder is anything a reader substitutes: an
//! option list in brackets, `...`, alternatives `a|b`, or a name in capitals (`FILE`,
//! `DIR`, `S.ron`). Lines that run a whole study (`rockfrag study` without
//! `--print-default-config` or `--plan`, `rockfrag merge`) are left to the study tests,
//! which run small studies; the default study takes a minute in release.
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

/// The `rockfrag` command lines of the README's `sh` blocks, continuations joined and
/// comments dropped.
fn readme_commands() -> Vec<String> {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md")).unwrap();
    let mut out = Vec::new();
    let mut in_sh = false;
    let mut pending = String::new();
    for line in text.lines() {
        if line.starts_with("```") {
            in_sh = line.trim() == "```sh";
            continue;
        }
        if !in_sh {
            continue;
        }
        // A comment starts at a `#` after white space.
        let code = match line.find(" #") {
            Some(i) => &line[..i],
            None if line.trim_start().starts_with('#') => "",
            None => line,
        };
        let code = code.trim_end();
        if let Some(head) = code.strip_suffix('\\') {
            pending.push_str(head.trim_end());
            pending.push(' ');
            continue;
        }
        pending.push_str(code.trim());
        let cmd = std::mem::take(&mut pending);
        if cmd.starts_with("rockfrag ") {
            out.push(cmd);
        }
    }
    out
}

/// Whether a command names something the reader substitutes.
fn has_placeholder(cmd: &str) -> bool {
    if cmd.contains('[') || cmd.contains("...") || cmd.contains('|') || cmd.contains('>') {
        return true;
    }
    // The README's placeholder names (a single capital letter, or one of these), not a
    // record's name in capitals such as RSN15_KERN_TAF021.AT2.
    const NAMES: [&str; 6] = ["FILE", "DIR", "SECONDS", "COLUMN", "IM", "FROM"];
    cmd.split(|c: char| c.is_whitespace() || c == '=' || c == '/' || c == ',').any(|w| {
        let stem = w.split('.').next().unwrap_or(w);
        (stem.len() == 1 && stem.chars().all(|c| c.is_ascii_uppercase())) || NAMES.contains(&stem)
    })
}

/// Whether a command runs a whole study (left to the study tests).
fn runs_a_study(cmd: &str) -> bool {
    (cmd.starts_with("rockfrag study ") && !cmd.contains("--print-default-config") && !cmd.contains("--plan"))
        || cmd.starts_with("rockfrag merge ")
}

fn link(from: &Path, to: &Path) {
    #[cfg(unix)]
    std::os::unix::fs::symlink(from, to).unwrap();
    #[cfg(not(unix))]
    panic!("the README test links {} to {}", from.display(), to.display());
}

#[test]
fn the_readmes_shell_examples_run_as_written() {
    let commands = readme_commands();
    assert!(commands.len() > 20, "the README's examples were not found: {commands:?}");
    let dir: PathBuf = std::env::temp_dir().join(format!("rockfrag-readme-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap();
    link(&repo.join("examples"), &dir.join("examples"));
    std::fs::create_dir_all(dir.join("crates/motions/tests/data")).unwrap();
    link(&repo.join("crates/motions/tests/data/at2-samples"), &dir.join("crates/motions/tests/data/at2-samples"));
    let mut ran = Vec::new();
    for cmd in commands.iter().filter(|c| !has_placeholder(c) && !runs_a_study(c)) {
        let args: Vec<&str> = cmd.split_whitespace().skip(1).collect();
        let o = Command::new(BIN).args(&args).current_dir(&dir).output().unwrap();
        assert!(o.status.success(), "README example failed: {cmd}\n{}", String::from_utf8_lossy(&o.stderr));
        ran.push(cmd.clone());
    }
    std::fs::remove_dir_all(&dir).ok();
    // The examples that run cover simulation, selection, the models, the dynamics, the
    // sampling and the fragility commands.
    for sub in ["synth", "select", "gmm", "simulate", "pushover", "sample", "fragility", "design", "risk", "ims"] {
        assert!(
            ran.iter().any(|c| c.starts_with(&format!("rockfrag {sub} "))),
            "no runnable `rockfrag {sub}` example: {ran:?}"
        );
    }
}

#[test]
fn placeholders_are_recognised() {
    assert!(has_placeholder("rockfrag spectrum FILE.AT2 [--damping 0.05]"));
    assert!(has_placeholder("rockfrag study --config big.ron --out DIR --shard 0/8"));
    assert!(has_placeholder("rockfrag pushover --section S.ron --height-m 8"));
    assert!(has_placeholder("rockfrag simulate ... --record FILE.AT2"));
    assert!(!has_placeholder("rockfrag gmm --model ask14 --magnitude 6.5 --rrup-km 10 --vs30 400 --csv"));
    assert!(!has_placeholder("rockfrag synth --scenarios examples/scenarios.csv --out mixed"));
    assert!(!has_placeholder("rockfrag ims crates/motions/tests/data/at2-samples/RSN15_KERN_TAF021.AT2 --csv"));
    assert!(runs_a_study("rockfrag study --motions paper-like --out x"));
    assert!(!runs_a_study("rockfrag study --print-default-config"));
}

/// Every `ron` block of the README reads as what it shows (issue 42): a bridge file
/// (its column paths relative to `examples/bridges/`, where such a file would live),
/// or else a study configuration.
#[test]
fn the_readmes_ron_snippets_parse() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(repo.join("README.md")).unwrap();
    let mut blocks = Vec::new();
    let mut cur: Option<String> = None;
    for line in text.lines() {
        match (&mut cur, line.trim()) {
            (None, "```ron") => cur = Some(String::new()),
            (Some(b), "```") => {
                blocks.push(std::mem::take(b));
                cur = None;
            }
            (Some(b), _) => {
                b.push_str(line);
                b.push('\n');
            }
            _ => {}
        }
    }
    assert!(!blocks.is_empty(), "the README shows no bridge file");
    for b in &blocks {
        if b.trim_start().starts_with("BridgeSpec(") {
            let spec =
                rockfrag_study::assess::bridge_file::bridge_from_ron(b, "README", &repo.join("examples/bridges"))
                    .unwrap_or_else(|e| panic!("README's bridge file does not read: {e}\n{b}"));
            let prepared = spec.prepare().unwrap();
            assert!(rockfrag_study::assess::bridge_file::plausibility(&prepared).is_empty(), "{b}");
        } else {
            rockfrag_study::StudyConfig::from_ron(b, "README").unwrap_or_else(|e| panic!("README's RON: {e}\n{b}"));
        }
    }
}
