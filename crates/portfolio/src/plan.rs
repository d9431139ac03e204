//! `rockfrag portfolio scenario --plan hyperqueue|slurm --shards N`: submission scripts
//! (HyperQueue: `hq_submit.py` on its Python API and `hq_submit.sh`; Slurm: a job array
//! and a merge job that depends on it)
//! for an existing distributed engine (rockfrag schedules nothing). Each shard runs
//! `rockfrag portfolio scenario --request DIR/portfolio_request.json --shard K/N --out
//! DIR`; then `rockfrag portfolio merge DIR` writes the outputs.

use crate::error::{PortfolioError, Result, invalid};
use crate::request::{REQUEST_FILE, ScenarioRequest};
use crate::text::write_atomic;
use std::path::Path;

fn sh(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// Writes the request and the plan's scripts into `out` and `out/plan`; returns how to
/// submit it.
pub fn write_plan(
    req: &ScenarioRequest,
    out: &Path,
    engine: &str,
    shards: usize,
    cpus: usize,
    exe: &Path,
) -> Result<String> {
    if shards == 0 || cpus == 0 {
        return Err(invalid!("--shards and --cpus-per-task must be at least 1"));
    }
    let abs = req.anchored()?;
    std::fs::create_dir_all(out).map_err(|source| PortfolioError::Io { path: out.to_path_buf(), source })?;
    let dir = std::fs::canonicalize(out).map_err(|source| PortfolioError::Io { path: out.to_path_buf(), source })?;
    let d = dir.display().to_string();
    write_atomic(&dir.join(REQUEST_FILE), &(serde_json::to_string_pretty(&abs).map_err(|e| invalid!("{e}"))? + "\n"))?;
    let exe_path = exe.display().to_string();
    let exe = sh(&exe_path);
    let request = sh(&format!("{d}/{REQUEST_FILE}"));
    let shard = |k: &str| {
        format!(
            "RAYON_NUM_THREADS={cpus} {exe} portfolio scenario --quiet --request {request} --out {} --shard {k}/{shards}",
            sh(&d)
        )
    };
    let merge = format!("{exe} portfolio merge {}", sh(&d));
    let plan = dir.join("plan");
    match engine {
        "hyperqueue" => {
            let py = |x: &str| format!("{x:?}");
            let script = format!(
                r#"#!/usr/bin/env python3
"""rockfrag portfolio on HyperQueue: {shards} shard tasks, then the merge.

Written by `rockfrag portfolio scenario --plan hyperqueue`. Without --server-dir it
starts a local HyperQueue cluster (the `hyperqueue` package from PyPI) with --workers
workers of {cpus} CPU(s). A shard is idempotent (a rerun replaces its file): a failed one
is submitted again, up to --retries times. The merge runs when every shard succeeded.
"""
import argparse
import subprocess
import sys

from hyperqueue import Client, Job
from hyperqueue.cluster import LocalCluster, WorkerConfig
from hyperqueue.ffi.protocol import ResourceRequest

EXE = {exe_py}
REQUEST = {request_py}
OUT = {out_py}
SHARDS = {shards}
CPUS = {cpus}


def shard_job(ids):
    job = Job(max_fails=None)
    for k in ids:
        job.program(
            [EXE, "portfolio", "scenario", "--quiet", "--request", REQUEST, "--out", OUT, "--shard", f"{{k}}/{{SHARDS}}"],
            env={{"RAYON_NUM_THREADS": str(CPUS)}},
            resources=ResourceRequest(cpus=CPUS),
            crash_limit=3,
            stdout=f"{{OUT}}/plan/hq-shard-{{k}}.out",
            stderr=f"{{OUT}}/plan/hq-shard-{{k}}.err",
        )
    return job


def run(client, retries):
    todo = list(range(SHARDS))
    for attempt in range(retries + 1):
        submitted = client.submit(shard_job(todo))
        client.wait_for_jobs([submitted], raise_on_error=False)
        failed = client.get_failed_tasks(submitted)
        todo = [todo[t] for t in sorted(failed)]
        if not todo:
            break
        print(f"attempt {{attempt + 1}}: shards {{todo}} failed; resubmitting", file=sys.stderr)
    if todo:
        sys.exit(f"shards {{todo}} still failed after {{retries}} retries")
    subprocess.run([EXE, "portfolio", "merge", OUT], check=True)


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
                exe_py = py(&exe_path),
                request_py = py(&format!("{d}/{REQUEST_FILE}")),
                out_py = py(&d),
            );
            write_atomic(&plan.join("hq_submit.py"), &script)?;
            let text = format!(
                "#!/usr/bin/env bash\n# rockfrag portfolio: {shards} shards on HyperQueue, then the merge.\nset -euo pipefail\n\
hq submit --wait --array 0-{} --cpus {cpus} -- bash -c {}\n{merge}\n",
                shards - 1,
                sh(&shard("$HQ_TASK_ID"))
            );
            write_atomic(&plan.join("hq_submit.sh"), &text)?;
            Ok(format!(
                "submit with: python3 {p}/hq_submit.py (a local cluster, or --server-dir DIR) or bash {p}/hq_submit.sh (a running server)",
                p = plan.display()
            ))
        }
        "slurm" => {
            let shards_sb = format!(
                "#!/usr/bin/env bash\n#SBATCH --job-name=rockfrag-portfolio\n#SBATCH --array=0-{}\n#SBATCH --cpus-per-task={cpus}\n\
#SBATCH --output={d}/plan/shard-%a.log\nset -euo pipefail\n{}\n",
                shards - 1,
                shard("$SLURM_ARRAY_TASK_ID")
            );
            let merge_sb = format!(
                "#!/usr/bin/env bash\n#SBATCH --job-name=rockfrag-portfolio-merge\n#SBATCH --output={d}/plan/merge.log\nset -euo pipefail\n{merge}\n"
            );
            let submit = format!(
                "#!/usr/bin/env bash\nset -euo pipefail\njid=$(sbatch --parsable {p}/shards.sbatch)\nsbatch --dependency=afterok:$jid {p}/merge.sbatch\n",
                p = sh(&plan.display().to_string())
            );
            write_atomic(&plan.join("shards.sbatch"), &shards_sb)?;
            write_atomic(&plan.join("merge.sbatch"), &merge_sb)?;
            write_atomic(&plan.join("submit.sh"), &submit)?;
            Ok(format!("submit with: bash {}/submit.sh", plan.display()))
        }
        e => Err(invalid!("--plan {e:?}: the engines are hyperqueue and slurm")),
    }
}
