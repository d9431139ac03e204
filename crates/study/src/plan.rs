//! `rockfrag study --plan hyperqueue|slurm --shards N`: ready submission scripts for an
//! existing distributed engine (rockfrag schedules nothing itself).
//!
//! Every script first runs `rockfrag study --motions-only --config DIR/study_config.ron
//! --out DIR` once (it builds and stores the motion set, `DIR/motion_set.bin.gz`, which
//! every shard then reads instead of simulating it again), then
//! `rockfrag study --config DIR/study_config.ron --out DIR --shard K/N` for K = 0..N-1
//! (the resolved configuration written beside the outputs, so that every shard runs the
//! same study) and then `rockfrag merge DIR`. A shard is idempotent: a
//! rerun replaces it, and `--resume` continues it from its complete rows.

//!
//! The scripts are minijinja templates (`templates/plan/`), rendered from a
//! [`PlanContext`] of named, already-quoted values.

use crate::io::write_atomic;
use crate::{Context, Result, bail};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// A distributed engine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Engine {
    /// HyperQueue (Python API script and `hq submit` lines).
    Hyperqueue,
    /// Slurm (a job array and a dependent merge job).
    Slurm,
}

impl std::str::FromStr for Engine {
    type Err = String;
    /// `hyperqueue` or `slurm`.
    fn from_str(s: &str) -> std::result::Result<Engine, String> {
        match s {
            "hyperqueue" => Ok(Engine::Hyperqueue),
            "slurm" => Ok(Engine::Slurm),
            _ => Err(format!("{s:?}: the engines are hyperqueue and slurm")),
        }
    }
}

fn sh_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn py_quote(s: &str) -> String {
    format!("{s:?}")
}

/// What a plan is for: the engine, the shards and how each runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlanOptions {
    /// The rockfrag executable the scripts run.
    pub exe: PathBuf,
    /// The engine.
    pub engine: Engine,
    /// Number of shards (>= 1).
    pub shards: usize,
    /// CPUs (threads) of each shard task (>= 1).
    pub cpus: usize,
    /// Shards record failed analyses and go on (`--keep-going`).
    pub keep_going: bool,
    /// The merge stops after `cases.csv` (`--cases-only`).
    pub cases_only: bool,
}

/// The values the plan templates read, each quoted for the language of its script
/// (`_sh`: a POSIX shell word, `_py`: a Python string literal).
#[derive(Debug, Clone, Serialize)]
struct PlanContext {
    engine: &'static str,
    shards: usize,
    last_shard: usize,
    cpus: usize,
    /// The study directory, absolute.
    dir: String,
    dir_sh: String,
    dir_py: String,
    plan_dir: String,
    plan_dir_sh: String,
    exe_sh: String,
    exe_py: String,
    cwd_sh: String,
    cwd_py: String,
    cfg_sh: String,
    cfg_py: String,
    keep_going_flag: &'static str,
    keep_going_py: &'static str,
    cases_only_flag: &'static str,
    cases_only_py: &'static str,
    /// The motion-set step every plan runs once before its shards.
    motions_step: String,
    /// The shard command of `hq submit --array` (quoted for `bash -c`).
    hq_shard_command_sh: String,
}

/// The plan templates, by file name.
const TEMPLATES: [(&str, &str); 8] = [
    ("hq_submit.py.j2", include_str!("../templates/plan/hq_submit.py.j2")),
    ("hq_submit.sh.j2", include_str!("../templates/plan/hq_submit.sh.j2")),
    ("sbatch_head.j2", include_str!("../templates/plan/sbatch_head.j2")),
    ("shards.sbatch.j2", include_str!("../templates/plan/shards.sbatch.j2")),
    ("motions.sbatch.j2", include_str!("../templates/plan/motions.sbatch.j2")),
    ("merge.sbatch.j2", include_str!("../templates/plan/merge.sbatch.j2")),
    ("submit.sh.j2", include_str!("../templates/plan/submit.sh.j2")),
    ("message.j2", include_str!("../templates/plan/message.j2")),
];

fn environment() -> Result<minijinja::Environment<'static>> {
    let mut env = minijinja::Environment::new();
    env.set_syntax(minijinja::syntax::SyntaxConfig::builder().keep_trailing_newline(true).build()?);
    env.set_auto_escape_callback(|_| minijinja::AutoEscape::None);
    env.set_undefined_behavior(minijinja::UndefinedBehavior::Strict);
    for (name, text) in TEMPLATES {
        env.add_template(name, text)?;
    }
    Ok(env)
}

/// Writes the plan into `dir/plan` (the study directory must exist: the scripts name
/// it by its absolute path); returns how to submit it (lines for the user). With
/// `cases_only` the merge stops after `cases.csv`.
pub fn write(dir: &Path, o: &PlanOptions) -> Result<String> {
    if o.shards == 0 {
        bail!("--shards must be at least 1");
    }
    if o.cpus == 0 {
        bail!("--cpus-per-task must be at least 1");
    }
    let exe = o.exe.to_string_lossy().to_string();
    let dir_abs = std::fs::canonicalize(dir).with_context(|| format!("resolving {}", dir.display()))?;
    let d = dir_abs.to_string_lossy().to_string();
    let cwd = std::env::current_dir()?.to_string_lossy().to_string();
    let cfg = format!("{d}/{}", crate::config::CONFIG_FILE);
    let plan = dir_abs.join("plan");
    std::fs::create_dir_all(&plan)?;
    let (cpus, shards) = (o.cpus, o.shards);
    let c = PlanContext {
        engine: match o.engine {
            Engine::Hyperqueue => "hyperqueue",
            Engine::Slurm => "slurm",
        },
        shards,
        last_shard: shards - 1,
        cpus,
        dir_sh: sh_quote(&d),
        dir_py: py_quote(&d),
        plan_dir: plan.display().to_string(),
        plan_dir_sh: sh_quote(&format!("{d}/plan")),
        exe_sh: sh_quote(&exe),
        exe_py: py_quote(&exe),
        cwd_sh: sh_quote(&cwd),
        cwd_py: py_quote(&cwd),
        cfg_sh: sh_quote(&cfg),
        cfg_py: py_quote(&cfg),
        keep_going_flag: if o.keep_going { " --keep-going" } else { "" },
        keep_going_py: if o.keep_going { "\"--keep-going\", " } else { "" },
        cases_only_flag: if o.cases_only { " --cases-only" } else { "" },
        cases_only_py: if o.cases_only { "\"--cases-only\", " } else { "" },
        motions_step: format!(
            "{} study --quiet --motions-only --config {} --out {}",
            sh_quote(&exe),
            sh_quote(&cfg),
            sh_quote(&d)
        ),
        hq_shard_command_sh: sh_quote(&format!(
            "RAYON_NUM_THREADS={cpus} {} study --quiet{} --resume --config {} --out {} --shard $HQ_TASK_ID/{shards}",
            sh_quote(&exe),
            if o.keep_going { " --keep-going" } else { "" },
            sh_quote(&cfg),
            sh_quote(&d)
        )),
        dir: d,
    };
    let env = environment()?;
    let files: &[&str] = match o.engine {
        Engine::Hyperqueue => &["hq_submit.py", "hq_submit.sh"],
        Engine::Slurm => &["shards.sbatch", "motions.sbatch", "merge.sbatch", "submit.sh"],
    };
    for f in files {
        let text = env.get_template(&format!("{f}.j2"))?.render(minijinja::Value::from(minijinja::value::Serde(&c)))?;
        write_atomic(&plan.join(f), text)?;
    }
    Ok(env.get_template("message.j2")?.render(minijinja::Value::from(minijinja::value::Serde(&c)))?)
}
