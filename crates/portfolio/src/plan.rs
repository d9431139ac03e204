//! `rockfrag portfolio scenario --plan hyperqueue|slurm --shards N`: submission scripts
//! for an existing distributed engine (rockfrag schedules nothing). Each shard runs
//! `rockfrag portfolio scenario --request DIR/portfolio_request.json --shard K/N --out
//! DIR`; then `rockfrag portfolio merge DIR` writes the outputs.

use crate::error::{PortfolioError, Result, invalid};
use crate::output::write_atomic;
use crate::request::{REQUEST_FILE, ScenarioRequest};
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
    let exe = sh(&exe.display().to_string());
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
            let text = format!(
                "#!/usr/bin/env bash\n# rockfrag portfolio: {shards} shards on HyperQueue, then the merge.\nset -euo pipefail\n\
hq submit --wait --array 0-{} --cpus {cpus} -- bash -c {}\n{merge}\n",
                shards - 1,
                sh(&shard("$HQ_TASK_ID"))
            );
            write_atomic(&plan.join("hq_submit.sh"), &text)?;
            Ok(format!("submit with: bash {}/hq_submit.sh", plan.display()))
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
