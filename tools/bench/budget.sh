#!/usr/bin/env bash
# The README's two commands on a fresh clone of this checkout's HEAD, timed phase by phase (issue 22's budget:
# tools/scripts/main.sh within 4 minutes, tools/scripts/test.sh within 6 after it, on a fresh machine of
# this kind). Prints the CPU, the load average before and after, each script's total and its phases
# (main.sh and test.sh print them on stderr through tools/scripts/phases.sh); the logs stay in the folder.
# A fresh clone has no target/ and no .venv; this machine's caches (cargo's registry, uv's and pip's
# downloads, installed Debian packages) stay warm, as they would not on a fresh machine: record that beside
# the figures. Usage: tools/bench/budget.sh [FOLDER]  (default: a new folder under /tmp)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
dir=${1:-$(mktemp -d /tmp/syncfmu-budget-XXXXXX)}
mkdir -p "$dir"
git clone --quiet "$root" "$dir/clone"
cd "$dir/clone"
echo "budget: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; clone of $(git log --oneline -1 | cut -c1-60)"
for script in main test; do
    echo "budget: $script.sh starting, load average $(cut -d' ' -f1-3 /proc/loadavg)"
    status=0
    tools/scripts/$script.sh >"$dir/$script.out" 2>"$dir/$script.err" || status=$?
    sed -n '/^'"$script"'.sh phases/,$p' "$dir/$script.err"
    echo "budget: $script.sh exit status $status, logs $dir/$script.out and $dir/$script.err"
    [ "$status" = 0 ] || exit "$status"
done
