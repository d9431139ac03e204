#!/usr/bin/env bash
# The HyperQueue test of issue 13: a project-local virtual environment with the
# hyperqueue package (never a system-wide install), then tools/hq/test_hq.py.
set -euo pipefail
cd "$(dirname "$0")/../.."
# The motion-set cache beside the build, as for every run cargo starts (.cargo/config.toml).
export ROCKFRAG_CACHE_DIR="$PWD/target/rockfrag-cache"
venv=target/hq-venv
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check "hyperqueue==0.27.0"
cargo test --workspace --no-run --quiet  # the one build (issue 43): its binary, Fresh after `cargo test`
"$venv/bin/python" tools/hq/test_hq.py target/debug/rockfrag
