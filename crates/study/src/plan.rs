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

use crate::{Context, Result, bail};
use std::fmt::Write as _;
use std::path::Path;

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

/// Writes the plan into `dir/plan` for the rockfrag executable `exe`; returns how to
/// submit it (lines for the user).
/// With `cases_only` the merge stops after `cases.csv`.
pub fn write(
    exe: &Path,
    engine: Engine,
    dir: &Path,
    shards: usize,
    cpus: usize,
    keep_going: bool,
    cases_only: bool,
) -> Result<String> {
    if shards == 0 {
        bail!("--shards must be at least 1");
    }
    if cpus == 0 {
        bail!("--cpus-per-task must be at least 1");
    }
    let exe = exe.to_string_lossy().to_string();
    let dir_abs = std::fs::canonicalize(dir).with_context(|| format!("resolving {}", dir.display()))?;
    let d = dir_abs.to_string_lossy().to_string();
    let cwd = std::env::current_dir()?.to_string_lossy().to_string();
    let cfg = format!("{d}/{}", crate::CONFIG_FILE);
    let kg = if keep_going { " --keep-going" } else { "" };
    let co = if cases_only { " --cases-only" } else { "" };
    let plan = dir_abs.join("plan");
    std::fs::create_dir_all(&plan)?;
    // The motion-set step every plan runs once before its shards.
    let motions_step =
        format!("{} study --quiet --motions-only --config {} --out {}", sh_quote(&exe), sh_quote(&cfg), sh_quote(&d));
    // A Slurm batch script's head: the job's name, extra #SBATCH lines, its CPUs, its
    // log file, and the working directory.
    let sbatch = |name: &str, extra: &[String], log: &str| {
        let mut h = format!("#!/usr/bin/env bash\n#SBATCH --job-name=rockfrag-{name}\n");
        for e in extra {
            let _ = writeln!(h, "#SBATCH {e}");
        }
        let _ = writeln!(h, "#SBATCH --cpus-per-task={cpus}\n#SBATCH --output={d}/plan/{log}");
        let _ = writeln!(h, "set -euo pipefail\ncd {}", sh_quote(&cwd));
        h
    };
    let mut msg = String::new();
    match engine {
        Engine::Hyperqueue => {
            let py = hq_python(&exe, &cwd, &cfg, &d, shards, cpus, keep_going, cases_only);
            crate::run::write_atomic(&plan.join("hq_submit.py"), &py)?;
            let mut shs = String::new();
            let _ = writeln!(
                shs,
                "#!/usr/bin/env bash\n# rockfrag study on a running HyperQueue server with the hq binary."
            );
            let _ = writeln!(shs, "set -euo pipefail\ncd {}", sh_quote(&cwd));
            let _ = writeln!(shs, "hq submit --cpus {cpus} --wait -- {motions_step}");
            let _ = writeln!(
                shs,
                "hq submit --array 0-{} --cpus {cpus} --crash-limit 3 --wait -- bash -c {}",
                shards - 1,
                sh_quote(&format!(
                    "RAYON_NUM_THREADS={cpus} {} study --quiet{kg} --resume --config {} --out {} --shard $HQ_TASK_ID/{shards}",
                    sh_quote(&exe),
                    sh_quote(&cfg),
                    sh_quote(&d)
                ))
            );
            let _ = writeln!(shs, "{} merge{co} {}", sh_quote(&exe), sh_quote(&d));
            crate::run::write_atomic(&plan.join("hq_submit.sh"), &shs)?;
            let _ = writeln!(msg, "HyperQueue plan for {shards} shards written to {}:", plan.display());
            let _ = writeln!(
                msg,
                "  python3 {}/hq_submit.py                 # a local cluster of 2 workers (pip install hyperqueue)",
                plan.display()
            );
            let _ = writeln!(msg, "  python3 {}/hq_submit.py --server-dir D  # a running server", plan.display());
            let _ = writeln!(msg, "  bash {}/hq_submit.sh                    # with the hq binary", plan.display());
        }
        Engine::Slurm => {
            let mut a = sbatch("shards", &[format!("--array=0-{}", shards - 1), "--requeue".into()], "slurm-%A_%a.out");
            let _ = writeln!(a, "export RAYON_NUM_THREADS=${{SLURM_CPUS_PER_TASK:-{cpus}}}");
            let _ = writeln!(
                a,
                "{} study --quiet{kg} --resume --config {} --out {} --shard ${{SLURM_ARRAY_TASK_ID}}/{shards}",
                sh_quote(&exe),
                sh_quote(&cfg),
                sh_quote(&d)
            );
            crate::run::write_atomic(&plan.join("shards.sbatch"), &a)?;
            let mut ms = sbatch("motions", &[], "slurm-motions-%j.out");
            let _ = writeln!(ms, "export RAYON_NUM_THREADS=${{SLURM_CPUS_PER_TASK:-{cpus}}}\n{motions_step}");
            crate::run::write_atomic(&plan.join("motions.sbatch"), &ms)?;
            let mut m = sbatch("merge", &[], "slurm-merge-%j.out");
            let _ = writeln!(m, "{} merge{co} {}", sh_quote(&exe), sh_quote(&d));
            crate::run::write_atomic(&plan.join("merge.sbatch"), &m)?;
            let mut s = String::new();
            let _ = writeln!(
                s,
                "#!/usr/bin/env bash\n# Submits the motion set, the shard array after it, then the merge once every shard succeeded."
            );
            let _ = writeln!(s, "set -euo pipefail");
            let _ = writeln!(s, "mid=$(sbatch --parsable {}/motions.sbatch)", sh_quote(&format!("{d}/plan")));
            let _ = writeln!(
                s,
                "jid=$(sbatch --parsable --dependency=afterok:${{mid}} {}/shards.sbatch)",
                sh_quote(&format!("{d}/plan"))
            );
            let _ = writeln!(s, "sbatch --dependency=afterok:${{jid}} {}/merge.sbatch", sh_quote(&format!("{d}/plan")));
            let _ = writeln!(s, "echo \"submitted shards as job ${{jid}} and the merge after it\"");
            crate::run::write_atomic(&plan.join("submit.sh"), &s)?;
            let _ = writeln!(msg, "Slurm plan for {shards} shards written to {}:", plan.display());
            let _ = writeln!(msg, "  bash {}/submit.sh", plan.display());
        }
    }
    Ok(msg)
}

#[allow(clippy::too_many_arguments)]
fn hq_python(
    exe: &str,
    cwd: &str,
    cfg: &str,
    dir: &str,
    shards: usize,
    cpus: usize,
    keep_going: bool,
    cases_only: bool,
) -> String {
    let kg = if keep_going { "\"--keep-going\", " } else { "" };
    let co = if cases_only { "\"--cases-only\", " } else { "" };
    format!(
        r#"#!/usr/bin/env python3
"""rockfrag study on HyperQueue: the motion set, {shards} shard tasks, then the merge.

Written by `rockfrag study --plan hyperqueue`. Without --server-dir it starts a local
HyperQueue cluster (the `hyperqueue` package from PyPI) with --workers workers of
{cpus} CPU(s). A shard task that fails (its process killed, its node lost) is submitted
again with --resume, which continues it from its complete rows, up to --retries times;
HyperQueue itself reruns tasks of crashed workers (crash_limit). The merge runs only when
every shard succeeded.
"""
import argparse
import subprocess
import sys

from hyperqueue import Client, Job
from hyperqueue.cluster import LocalCluster, WorkerConfig
from hyperqueue.ffi.protocol import ResourceRequest

EXE = {exe}
CWD = {cwd}
CONFIG = {cfg}
OUT = {dir}
SHARDS = {shards}
CPUS = {cpus}


def shard_job(ids):
    job = Job(max_fails=None)
    for k in ids:
        job.program(
            [EXE, "study", "--quiet", {kg}"--resume", "--config", CONFIG, "--out", OUT, "--shard", f"{{k}}/{{SHARDS}}"],
            env={{"RAYON_NUM_THREADS": str(CPUS)}},
            cwd=CWD,
            resources=ResourceRequest(cpus=CPUS),
            crash_limit=3,
            stdout=f"{{OUT}}/plan/hq-shard-{{k}}.out",
            stderr=f"{{OUT}}/plan/hq-shard-{{k}}.err",
        )
    return job


def motion_job():
    job = Job()
    job.program(
        [EXE, "study", "--quiet", "--motions-only", "--config", CONFIG, "--out", OUT],
        env={{"RAYON_NUM_THREADS": str(CPUS)}},
        cwd=CWD,
        resources=ResourceRequest(cpus=CPUS),
        stdout=f"{{OUT}}/plan/hq-motions.out",
        stderr=f"{{OUT}}/plan/hq-motions.err",
    )
    return job


def run(client, retries):
    # The motion set once, on a worker; every shard then reads it.
    submitted = client.submit(motion_job())
    client.wait_for_jobs([submitted])
    todo = list(range(SHARDS))
    for attempt in range(retries + 1):
        job = shard_job(todo)
        submitted = client.submit(job)
        client.wait_for_jobs([submitted], raise_on_error=False)
        failed = client.get_failed_tasks(submitted)
        # Task ids follow the order of `todo`.
        todo = [todo[t] for t in sorted(failed)]
        if not todo:
            break
        print(f"attempt {{attempt + 1}}: shards {{todo}} failed; resubmitting with --resume", file=sys.stderr)
    if todo:
        sys.exit(f"shards {{todo}} still failed after {{retries}} retries")
    subprocess.run([EXE, "merge", {co}OUT], cwd=CWD, check=True)


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--server-dir", help="the server directory of a running HyperQueue server")
    p.add_argument("--workers", type=int, default=2, help="workers of the local cluster")
    p.add_argument("--retries", type=int, default=2, help="resubmissions of failed shards")
    a = p.parse_args()
    if a.server_dir:
        run(Client(a.server_dir), a.retries)
        return
    with LocalCluster() as cluster:
        for _ in range(a.workers):
            cluster.start_worker(WorkerConfig(cores=CPUS))
        run(cluster.client(), a.retries)


if __name__ == "__main__":
    main()
"#,
        exe = py_quote(exe),
        cwd = py_quote(cwd),
        cfg = py_quote(cfg),
        dir = py_quote(dir),
    )
}
