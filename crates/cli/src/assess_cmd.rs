//! `rockfrag assess`: direct multiple-stripe analysis of one bridge across slenderness
//! (`rockfrag_study::assess`), its files and report (`rockfrag_report::assess`).
use anyhow::Result;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rockfrag_study::assess::request::AssessRequest;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `rockfrag assess`: the request (`AssessRequest`, whose fields are the
/// flags) and what the terminal and the output directory need.
#[derive(Debug, clap::Args)]
pub struct AssessArgs {
    #[command(flatten)]
    req: AssessRequest,
    /// Output directory.
    #[arg(long, default_value = "rockfrag-assess")]
    out: PathBuf,
    /// Replace another run's results in --out (refused otherwise, naming the options
    /// that differ); the earlier run's files are removed first.
    #[arg(long)]
    overwrite: bool,
    /// Print decision.json.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Print the Fig. 21 bridge as a bridge file to start from, and exit.
    #[arg(long)]
    print_default_bridge: bool,
}

pub fn assess_cmd(a: AssessArgs) -> Result<ExitCode> {
    if a.print_default_bridge {
        print!("{}", rockfrag_study::assess::bridge_file::default_bridge_ron()?);
        return Ok(ExitCode::SUCCESS);
    }
    let req = a.req;
    // Everything is checked before any analysis or file.
    let p = req.prepare()?;
    for w in &p.warnings {
        eprintln!("rockfrag: warning: {w}");
    }
    let tasks = match &p.site {
        Some((_, s)) => s.tasks.len() as u64,
        None => (p.records.len() * p.options.stripes.levels.len()) as u64,
    };
    let pb = if a.quiet {
        ProgressBar::hidden()
    } else {
        let pb = ProgressBar::with_draw_target(Some(tasks), ProgressDrawTarget::stderr());
        pb.set_style(ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} records x levels, {eta} left")?);
        pb.set_message(format!("assess {}", p.bridge.spec.name));
        pb
    };
    let tick = || pb.inc(1);
    let run = req.run_into(p, &a.out, a.overwrite, &tick, &rockfrag_report::assess::write)?;
    pb.finish_and_clear();
    let (res, files) = (&run.assessment, &run.files);
    if let Some(note) = run.claim.note(&a.out).filter(|_| !a.quiet) {
        eprintln!("rockfrag: {note}");
    }
    if a.json {
        print!("{}", std::fs::read_to_string(a.out.join("decision.json"))?);
    } else {
        eprintln!(
            "rockfrag: {} rocking and {} as-built analyses in {:.1} s; {} written to {}",
            res.analyses.0,
            res.analyses.1,
            res.analyses_s,
            files.join(", "),
            a.out.display()
        );
        let d = &res.decisions[0];
        eprintln!("rockfrag: admissible alpha: {}", rockfrag_report::assess::range_text(&d.admissible));
        if let Some((s, cmp)) = &run.site {
            let o = &s.other_footing;
            eprintln!(
                "rockfrag: at the site (R_rup {:.1} km): {} with the {} footing; {} on the same records with the {} footing",
                s.hazard.distances.rrup_km,
                rockfrag_site::output::range_text(&d.admissible),
                if o.footing == "massless" { "block" } else { "massless" },
                rockfrag_site::output::range_text(&o.decision.admissible),
                o.footing
            );
            for c in cmp {
                eprintln!(
                    "rockfrag: {} scaled to every stripe (factors {}-{}): {}",
                    c.motions,
                    c.scale_caps.0,
                    c.scale_caps.1,
                    rockfrag_site::output::range_text(&c.decision.admissible)
                );
            }
            eprintln!(
                "rockfrag: pool and selection {:.1} s, analyses {:.1} s, other footing {:.1} s, scaling bias {:.1} s",
                s.times_s[0], s.times_s[1], s.times_s[2], s.times_s[3]
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Wrap {
        #[command(flatten)]
        a: AssessArgs,
    }

    /// The flags' defaults are `AssessRequest::default()` (what Python's
    /// `rockfrag.assess` starts from): one request, whichever door it comes in by.
    #[test]
    fn flag_defaults_are_the_request_defaults() {
        let parsed = Wrap::try_parse_from(["assess"]).unwrap().a.req;
        let want = serde_json::to_value(AssessRequest::default()).unwrap();
        assert_eq!(serde_json::to_value(parsed).unwrap(), want);
    }
}
