#!/usr/bin/env bash
# The Python package of issue 20: `pip install ./crates/python` into a project-local
# virtual environment (never a system-wide install), then its pytest suite against
# the `rockfrag` binary built in the same cargo profile as the wheel (dev, optimised,
# which `cargo test` and `cargo xtask reproduce` have built before in .ci/run).
set -euo pipefail
cd "$(dirname "$0")/../.."
# The motion-set cache beside the build, as for every run cargo starts (.cargo/config.toml).
export ROCKFRAG_CACHE_DIR="$PWD/target/rockfrag-cache"
venv="$PWD/target/py-venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
pip=("$venv/bin/pip" install --quiet --disable-pip-version-check)
# The versions the suite was written against (pyrotd is the spectrum's reference).
"${pip[@]}" "numpy==2.4.6" "pandas==3.1.2" "pytest==9.2.0" "pyrotd==0.6.1" "matplotlib==3.11.2"
"${pip[@]}" --force-reinstall --no-deps ./crates/python
cargo test --workspace --no-run --quiet  # the one build (issue 43): its binary, Fresh after `cargo test`
cd target  # import the installed package, not the source tree
ROCKFRAG_BIN="$PWD/debug/rockfrag" "$venv/bin/python" -m pytest -q ../crates/python/tests
