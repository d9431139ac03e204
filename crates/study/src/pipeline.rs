//! The one entry point of a study: [`Study`] runs the stages of the paper's study into
//! a study directory, all at once ([`Study::run`]) or one at a time, and every way of
//! running a study goes through it: `rockfrag study` (whole, `--motions-only`,
//! `--shard`, `--plan`), `rockfrag merge`, the Python `Study.run`, `cargo xtask
//! reproduce` (through the binary) and the HyperQueue and Slurm plans (through the
//! binary's `--motions-only`, `--shard` and `merge`).
//!
//! Stages and the files they write in the study directory:
//! 0. [`Study::prepare_dir`]: the directory and `study_config.ron`;
//! 1-2. [`Study::inputs`]: population, motion set (stored as `motion_set.bin.gz` when
//!    simulated), design and record IMs; [`Study::write_motions`]: `motions.csv`;
//! 3-4. [`Study::run_cases`] (`cases.csv`) or [`Study::run_shard`] (`shards/K-of-N.csv`
//!    and its metadata), joined by [`Study::merge`];
//! 4b. [`Study::run_decision_cases`]: `decision_cases.csv`, the training cases across
//!    alpha where the decision is made;
//! 5-6. [`Study::analyse`]: learning, bootstrap and every analysis into an [`Analysis`]
//!    (pure: no file read or written);
//! 7. [`Study::publish`]: `models*.ron`, `fragility.csv`, `decision.csv`,
//!    `summary.json`, `timings.json`, and the figures and `report.md` drawn by a
//!    [`Renderer`] (`rockfrag_report::Report`; this crate does not depend on it).
//!
//! ```no_run
//! use rockfrag_study::{NoProgress, Study, StudyConfig};
//! let mut cfg = StudyConfig::default_study();
//! cfg.n_bridges = 40;
//! let study = Study::new(cfg);
//! let out = std::path::Path::new("my-study");
//! study.prepare_dir(out, false)?;
//! let inputs = study.inputs(Some(out))?; // population, motions, design
//! study.write_motions(out, &inputs)?;
//! let failed = study.run_cases(&inputs, out, Default::default(), &NoProgress)?;
//! study.run_decision_cases(&inputs, out, &NoProgress)?; // decision_cases.csv
//! let (analysis, _times) = study.analyse(&inputs, out, failed)?; // no file written
//! println!("{:?}", analysis.results.summary.design_answer);
//! # Ok::<(), rockfrag_study::StudyError>(())
//! ```

use crate::analysis::{self, Analysis, decision::decision_csv};
use crate::config::StudyConfig;
use crate::io::write_atomic;
use crate::progress::Progress;
use crate::run::{self, Inputs, Merged, RunOptions, Shard, StoreOutcome};
use crate::table::{self, Format, Table};
use crate::{Result, StudyError};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Wall times of the stages of a run, s, in the order they ran (`timings.json`).
pub type StageTimes = Vec<(&'static str, f64)>;

/// The last stage: the figures and the report drawn from an analysis. Implemented by
/// `rockfrag_report::Report`; a caller that wants no report passes
/// [`StudyOptions::cases_only`] or a renderer of its own.
pub trait Renderer {
    /// Draws the figures and renders the report of `analysis` (of the study `cfg`) into
    /// `out`; returns the wall time of each of its stages.
    fn render(&self, cfg: &StudyConfig, analysis: &Analysis, out: &Path) -> Result<StageTimes>;
}

/// Options of a whole run ([`Study::run`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct StudyOptions {
    /// Skip the cases already in `cases.partial.csv`.
    pub resume: bool,
    /// Record failed analyses in the cases table and go on.
    pub keep_going: bool,
    /// Stop after the cases table (no learning, no report).
    pub cases_only: bool,
    /// The cases table's format (Parquet beside the CSV needs the `parquet` feature).
    pub format: Format,
}

impl StudyOptions {
    /// The options of the case runs.
    pub fn run_options(&self) -> RunOptions {
        RunOptions { resume: self.resume, keep_going: self.keep_going }
    }
}

/// What [`Study::run`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyOutcome {
    /// Cases in the table.
    pub cases: usize,
    /// Analyses that failed (recorded in the status column with `keep_going`).
    pub failures: usize,
    /// Wall time, s.
    pub wall_s: f64,
    /// What became of the stored motion set.
    pub motion_store: Option<StoreOutcome>,
    /// Wall time of the motion set, population and design stage, s.
    pub prepare_s: f64,
    /// Wall time of the motion set alone (built, or read from the store), s.
    pub motion_set_s: f64,
    /// The study's answer (None with `cases_only`).
    pub answer: Option<crate::analysis::answer::StudyAnswer>,
}

/// What [`Study::run_shard`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardOutcome {
    /// Cases of the shard.
    pub cases: usize,
    /// Analyses that failed.
    pub failures: usize,
    /// The shard's table (`shards/K-of-N.csv`).
    pub csv_path: PathBuf,
}

/// A study of one configuration.
#[derive(Debug, Clone)]
pub struct Study {
    cfg: StudyConfig,
    overwrite: bool,
}

impl Study {
    /// The study of `cfg`.
    pub fn new(cfg: StudyConfig) -> Study {
        Study { cfg, overwrite: false }
    }

    /// Whether a whole run may replace a study of another configuration in its
    /// directory (`--overwrite`; refused by default, naming the differing keys).
    pub fn overwrite(mut self, overwrite: bool) -> Study {
        self.overwrite = overwrite;
        self
    }

    /// Its configuration.
    pub fn config(&self) -> &StudyConfig {
        &self.cfg
    }

    /// Stage 0: checks the configuration's input files, then creates `out` and writes
    /// the resolved configuration there. A directory of another configuration is
    /// refused for a shard (`shard = true`), and for a whole run unless
    /// [`Study::overwrite`]. Returns the configuration hash.
    pub fn prepare_dir(&self, out: &Path, shard: bool) -> Result<String> {
        run::prepare_dir(&self.cfg, out, shard, self.overwrite)
    }

    /// Stages 1-2: population, motion set, design and record IMs; with a study
    /// directory, a simulated motion set is read from (or stored in) it.
    pub fn inputs(&self, out: Option<&Path>) -> Result<Inputs> {
        run::prepare_in(&self.cfg, out)
    }

    /// `motions.csv` of the inputs.
    pub fn write_motions(&self, out: &Path, inp: &Inputs) -> Result<()> {
        run::write_motions(out, inp)
    }

    /// Stages 0-2 alone, as the distributed plans run them once before their shards:
    /// the directory (as a shard: another configuration's is refused), the stored
    /// motion set and `motions.csv`.
    pub fn build_motions(&self, out: &Path) -> Result<Inputs> {
        self.prepare_dir(out, true)?;
        let inp = self.inputs(Some(out))?;
        self.write_motions(out, &inp)?;
        Ok(inp)
    }

    /// Stages 3-4: every case into `out/cases.csv`. Returns the failed analyses.
    pub fn run_cases(&self, inp: &Inputs, out: &Path, opts: RunOptions, progress: &dyn Progress) -> Result<usize> {
        run::run_cases(&self.cfg, inp, &out.join("cases.csv"), Shard::ALL, opts, progress)
    }

    /// Stages 0-4 of one shard: the directory (refusing another configuration's), the
    /// inputs, and the shard's cases into `out/shards/K-of-N.csv` with its metadata.
    pub fn run_shard(
        &self,
        out: &Path,
        shard: Shard,
        opts: RunOptions,
        progress: &dyn Progress,
    ) -> Result<ShardOutcome> {
        let hash = self.prepare_dir(out, true)?;
        let inp = self.inputs(Some(out))?;
        let (failures, csv_path) = run::run_shard(&self.cfg, &inp, out, shard, &hash, opts, progress)?;
        Ok(ShardOutcome { cases: shard.len_of(inp.cases.len()), failures, csv_path })
    }

    /// The submission scripts of a distributed run into `out/plan` (after stage 0);
    /// returns the lines that say how to submit them.
    pub fn plan(&self, out: &Path, plan: &crate::plan::PlanOptions) -> Result<String> {
        self.prepare_dir(out, false)?;
        let lines = crate::plan::write(out, plan)?;
        // The plan is a run of its own: recorded, so that another configuration's
        // --overwrite removes exactly its files (the shards and the merge add theirs).
        rockfrag_outdir::complete(out)?;
        Ok(lines)
    }

    /// Joins the shards of the study in `dir` into `dir/cases.csv` (the study is read
    /// from `dir/study_config.ron`).
    pub fn merge(dir: &Path, format: Format) -> Result<Merged> {
        run::merge(dir, format)
    }

    /// Stage 4b: the training cases where the decision is made
    /// (`cfg.decision_cases`, [`run::decision`]) into `out/decision_cases.csv`; returns
    /// their rows (0, and nothing written, without them).
    pub fn run_decision_cases(&self, inp: &Inputs, out: &Path, progress: &dyn Progress) -> Result<usize> {
        run::decision::run_decision_cases(&self.cfg, inp, out, progress)
    }

    /// Stages 5-6 on `out/cases.csv` (and `out/decision_cases.csv` when the
    /// configuration has decision cases): learning, bootstrap and every analysis.
    pub fn analyse(&self, inp: &Inputs, out: &Path, failures: usize) -> Result<(Analysis, StageTimes)> {
        let table = Table::read_for_analysis(&out.join("cases.csv"))?;
        let decision = match &self.cfg.decision_cases {
            None => None,
            Some(_) => {
                let p = out.join(run::decision::DECISION_CASES_FILE);
                if !p.exists() {
                    return Err(StudyError::Invalid(format!(
                        "{}: the configuration has decision_cases but this file is missing (run Study::run_decision_cases first)",
                        p.display()
                    )));
                }
                Some(Table::read_for_analysis(&p)?)
            }
        };
        analysis::analyse(&self.cfg, inp, table, decision, failures)
    }

    /// Stage 6b: the Fig. 21 bridge by direct multiple-stripe simulation on the study's
    /// own motion set (`cfg.direct`; nothing when it is None), beside the study's own
    /// paper-form models: into `a.direct`, `a.results.direct` and `summary.json`'s
    /// `design_answer_direct`.
    pub fn direct(&self, inp: &Inputs, a: &mut Analysis, progress: &dyn Progress) -> Result<()> {
        if let Some((asm, s)) = crate::assess::direct::direct_check(&self.cfg, inp, &a.learned.paper_form, progress)? {
            let pair = |r: Option<crate::assess::direct::Range>| r.map(|r| [r.from_rad, r.to_rad]);
            a.results.summary.design_answer_direct = Some(crate::analysis::AnswerSummary {
                admissible: pair(s.admissible),
                paper_reading: pair(s.paper_reading),
                risk_optimal_alpha: s.risk_optimal_alpha,
            });
            a.results.direct = Some(s);
            a.direct = Some(asm);
        }
        Ok(())
    }

    /// The study's one answer from the analysis, the direct check and the validation
    /// (`analysis::answer`): into `a.results.answer` and `summary.json`'s `answer`.
    pub fn answer(a: &mut Analysis) {
        let r = &a.results;
        let Some(main) = r.decision.sets.first() else { return };
        let share = (r.bootstrap.replicates > 0).then_some(r.bootstrap.nonempty_share);
        let v = r.validation.as_ref().map(|v| (v.trusted.route.as_str(), v.trusted.why.as_str()));
        let ans = crate::analysis::answer::study_answer(main, share, r.direct.as_ref(), v);
        a.results.summary.answer = Some(ans.clone());
        a.results.answer = Some(ans);
    }

    /// Stage 6c: every model set against direct simulation on held-out bridges
    /// (`cfg.validation`; nothing when it is None), the held-out cloud's files in
    /// `out/validation/`: into `a.results.validation` and `summary.json`'s `validation`.
    pub fn validate(&self, inp: &Inputs, out: &Path, a: &mut Analysis, progress: &dyn Progress) -> Result<()> {
        if self.cfg.validation.is_none() {
            return Ok(());
        }
        let (paper, corrected) =
            (rockfrag_fragility::ModelSet::paper(), rockfrag_fragility::ModelSet::paper_corrected());
        let l = &a.learned;
        let mut sets: Vec<(String, &rockfrag_fragility::ModelSet)> =
            vec![(analysis::paper_form_label(None), &l.paper_form), ("study, stepwise".into(), &l.stepwise)];
        sets.push((crate::analysis::HELD_OUT_LABEL.into(), &l.held_out));
        if let Some(w) = &l.paper_weighting {
            sets.push(("study, paper form, paper weighting".into(), &w.weighted));
            sets.push(("study, paper form, paper weighting prior-corrected".into(), &w.corrected));
        }
        sets.push(("paper (as printed)".into(), &paper));
        sets.push(("paper_corrected".into(), &corrected));
        let v = crate::validation::validate(&self.cfg, inp, &sets, &out.join("validation"), progress)?;
        a.results.summary.validation = Some(crate::analysis::summary::ValidationSummary {
            bridges: v.config.bridges,
            trusted_route: v.trusted.route.clone(),
            sets: crate::analysis::OrderedMap(
                v.verdicts
                    .iter()
                    .map(|s| {
                        (
                            s.set.clone(),
                            crate::analysis::summary::SetSummary {
                                bridges_passing: s.bridges_passing,
                                worst_mean: s.worst_mean,
                                worst_max: s.worst_max,
                                worst_bin_gap: s.worst_bin_gap,
                                passes: s.passes,
                            },
                        )
                    })
                    .collect(),
            ),
        });
        a.results.validation = Some(v);
        Ok(())
    }

    /// Stage 6d: the rocking column's sensitivity rows (`cfg.column_sensitivity`,
    /// [`crate::sensitivity`]; nothing when it is empty), the study's own row first:
    /// into `summary.json`'s `rocking_columns`, the rows' cases in
    /// `out/rocking_columns/`.
    pub fn column_sensitivity(
        &self,
        inp: &Inputs,
        out: &Path,
        a: &mut Analysis,
        progress: &dyn Progress,
    ) -> Result<()> {
        if self.cfg.column_sensitivity.is_empty() {
            return Ok(());
        }
        let mut rows = vec![crate::sensitivity::row_of(&self.cfg, inp, a, a.results.direct.as_ref(), true)];
        rows.extend(crate::sensitivity::column_rows(&self.cfg, out, progress)?);
        a.results.summary.rocking_columns = rows;
        Ok(())
    }

    /// Stage 7: the model files, `fragility.csv`, `decision.csv`, the figures and
    /// `report.md` (by `renderer`), `summary.json` and `timings.json` (`times`: the
    /// earlier stages' wall times, written there only, so that the report and the
    /// summary are byte-identical on any number of threads).
    pub fn publish(
        &self,
        a: &Analysis,
        out: &Path,
        renderer: &dyn Renderer,
        mut times: StageTimes,
        t_all: Instant,
        progress: &dyn Progress,
    ) -> Result<()> {
        progress.start("figures and report", 0);
        write_atomic(&out.join("models.ron"), a.learned.stepwise.to_ron())?;
        write_atomic(&out.join("models_paper_form.ron"), a.learned.paper_form.to_ron())?;
        write_atomic(&out.join("models_held_out.ron"), a.learned.held_out.to_ron())?;
        for (r, al) in &a.others {
            write_atomic(&out.join(format!("models_paper_form_{}.ron", r.as_str())), al.paper_form.to_ron())?;
        }
        write_atomic(&out.join("fragility.csv"), &a.fragility_csv)?;
        write_atomic(&out.join("decision.csv"), decision_csv(&a.results.decision))?;
        if let Some(w) = &a.learned.paper_weighting {
            write_atomic(&out.join("models_paper_weighting.ron"), w.weighted.to_ron())?;
            write_atomic(&out.join("models_paper_weighting_prior_corrected.ron"), w.corrected.to_ron())?;
        }
        if let Some(v) = &a.results.validation {
            write_atomic(&out.join("validation.csv"), crate::validation::validation_csv(v))?;
            write_atomic(&out.join("validation_reliability.csv"), crate::validation::reliability_csv(v))?;
        }
        times.extend(renderer.render(&self.cfg, a, out)?);
        progress.finish();
        write_atomic(&out.join("summary.json"), serde_json::to_string_pretty(&a.results.summary)?)?;
        let timings = serde_json::json!({
            "stage_seconds": times.iter().map(|(k, v)| (k.to_string(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>(),
            "wall_seconds": t_all.elapsed().as_secs_f64(),
            "threads": rayon::current_num_threads(),
        });
        write_atomic(&out.join("timings.json"), serde_json::to_string_pretty(&timings)?)?;
        run::record_run(&self.cfg, out)
    }

    /// Stages 5-7 on a complete cases table: [`Study::analyse`] then [`Study::publish`],
    /// each stage reported to `progress`. Returns the study's answer.
    #[allow(clippy::too_many_arguments, reason = "the stages' inputs, the renderer, the clock and the progress")]
    pub fn finish(
        &self,
        inp: &Inputs,
        out: &Path,
        failures: usize,
        renderer: &dyn Renderer,
        mut times: StageTimes,
        t_all: Instant,
        progress: &dyn Progress,
    ) -> Result<Option<crate::analysis::answer::StudyAnswer>> {
        let t = Instant::now();
        if self.run_decision_cases(inp, out, progress)? > 0 {
            times.push(("training cases across alpha (decision cases)", t.elapsed().as_secs_f64()));
        }
        progress.start(&format!("learning, {} bootstrap replicates and the analyses", self.cfg.bootstrap), 0);
        let analysed = self.analyse(inp, out, failures);
        progress.finish();
        let (mut a, stage_times) = analysed?;
        times.extend(stage_times);
        let t = Instant::now();
        self.direct(inp, &mut a, progress)?;
        times.push(("the Fig. 21 bridge by direct simulation", t.elapsed().as_secs_f64()));
        let t = Instant::now();
        self.validate(inp, out, &mut a, progress)?;
        if self.cfg.validation.is_some() {
            times.push(("the surrogates against direct simulation on held-out bridges", t.elapsed().as_secs_f64()));
        }
        let t = Instant::now();
        self.column_sensitivity(inp, out, &mut a, progress)?;
        if !a.results.summary.rocking_columns.is_empty() {
            times.push(("the rocking column's sensitivity rows", t.elapsed().as_secs_f64()));
        }
        Study::answer(&mut a);
        self.publish(&a, out, renderer, times, t_all, progress)?;
        Ok(a.results.answer.clone())
    }

    /// The whole study into `out`, not sharded: stages 0-4 and, unless
    /// `opts.cases_only`, stages 5-7.
    pub fn run(
        &self,
        out: &Path,
        opts: StudyOptions,
        renderer: &dyn Renderer,
        progress: &dyn Progress,
    ) -> Result<StudyOutcome> {
        let t_all = Instant::now();
        if opts.format == Format::Parquet {
            table::parquet::ensure_available()?;
        }
        self.prepare_dir(out, false)?;
        let mut times: StageTimes = Vec::new();
        let t = Instant::now();
        progress.start("population, motion set, design and record IMs", 0);
        let inp = self.inputs(Some(out));
        progress.finish();
        let inp = inp?;
        self.write_motions(out, &inp)?;
        let prepare_s = t.elapsed().as_secs_f64();
        times.push(("population, motion set, design, record IMs", prepare_s));
        let t = Instant::now();
        let failures = self.run_cases(&inp, out, opts.run_options(), progress)?;
        times.push(("time-history analyses (rocking under each rule, as-built)", t.elapsed().as_secs_f64()));
        if opts.format == Format::Parquet {
            table::parquet::write(&out.join("cases.csv"), &out.join("cases.parquet"))?;
        }
        let answer =
            if opts.cases_only { None } else { self.finish(&inp, out, failures, renderer, times, t_all, progress)? };
        Ok(StudyOutcome {
            answer,
            cases: inp.cases.len(),
            failures,
            wall_s: t_all.elapsed().as_secs_f64(),
            motion_store: inp.motion_store.clone(),
            prepare_s,
            motion_set_s: inp.motion_set_s,
        })
    }
}

/// A renderer's own error as a study error (its message kept, its source chain too).
pub fn render_error(e: impl std::error::Error + Send + Sync + 'static) -> StudyError {
    StudyError::Render(Box::new(e))
}
