#!/usr/bin/env bash
# Issue 43: every install line of tools/reference installs as written. For each script,
# the first `pip install ...` line of its docstring (continuations joined) runs in a
# fresh virtual environment under $TMPDIR, and the script's own third-party imports
# are then imported there. Run by hand (it downloads the packages: minutes, and the
# OpenQuake engine's stack more): `bash tools/reference/check_installs.sh [SCRIPT ...]`.
# OpenQuake's line needs fiona's wheel first (the script says so) and Debian's libblas3
# and liblapack3 for openseespy.
set -uo pipefail
cd "$(dirname "$0")"
scripts=("$@")
[ ${#scripts[@]} -eq 0 ] && scripts=(*.py)
fail=0
for s in "${scripts[@]}"; do
    s=$(basename "$s")
    # The install commands: every `pip install` line of the docstring, continuations joined.
    cmds=$(python3 - "$s" <<'PY'
import re, sys
text = open(sys.argv[1]).read().replace("\\\n", " ")
for line in text.splitlines():
    m = re.search(r"pip install (.*)", line)
    if m:
        print(re.sub(r"\s+#.*$", "", m.group(1)).strip())
PY
)
    if [ -z "$cmds" ]; then echo "$s: no install line"; fail=1; continue; fi
    venv=$(mktemp -d)/venv
    python3 -m venv "$venv"
    ok=1
    while IFS= read -r args; do
        eval "\"$venv/bin/pip\" install --quiet --disable-pip-version-check $args" || ok=0
    done <<< "$cmds"
    mods=$(python3 - "$s" <<'PY'
import ast, sys
tree = ast.parse(open(sys.argv[1]).read())
std = set(sys.stdlib_module_names) | {"at2", "opensees_column"}
mods = set()
for n in ast.walk(tree):
    if isinstance(n, ast.Import):
        mods |= {a.name for a in n.names}
    elif isinstance(n, ast.ImportFrom) and n.module and n.level == 0:
        mods.add(n.module)
print(" ".join(sorted(m for m in mods if m.split(".")[0] not in std)))
PY
)
    for m in $mods; do "$venv/bin/python" -c "import $m" 2>/dev/null || { echo "$s: cannot import $m"; ok=0; }; done
    if [ $ok = 1 ]; then echo "$s: installs and imports ($mods)"; else fail=1; fi
    rm -rf "$(dirname "$venv")"
done
exit $fail
