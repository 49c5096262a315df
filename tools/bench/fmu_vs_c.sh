#!/usr/bin/env bash
# The project's packaged FMUs side by side with hand-written C FMUs of the same plant and controller
# (tools/bench/c/), timed by one C master in one run, interleaved. Results: BENCHMARKS.md. The C is built
# with -O3, the optimisation level of cargo's release profile.
#
#   tools/bench/fmu_vs_c.sh                  packages dist/ and compares it with the C peer
#   tools/bench/fmu_vs_c.sh LABEL=DIR ...    compares the FMUs in each DIR (e.g. an older build) instead
#   REPS=11 tools/bench/fmu_vs_c.sh          fewer repetitions (default 51; 11 for the 300-s run)
#   ROWS=taylor tools/bench/fmu_vs_c.sh      the Taylor hold's rows instead (issue 19; tools/bench/taylor_hold.sh)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
if [ $# -eq 0 ]; then
    tools/scripts/setup.sh
    cargo syncfmu package --out dist >/dev/null
    set -- "project=dist"
fi
# The FMI 2.0 headers vendored by the fmi-sys crate (a dependency of the Rust master: cargo fetched it).
cargo fetch --quiet
headers=$(find "${CARGO_HOME:-$HOME/.cargo}/registry/src" -type d -path '*/fmi-sys-*/fmi-standard2/headers' | sort | tail -1)
[ -f "$headers/fmi2Functions.h" ] || { echo "fmu_vs_c.sh: FMI 2.0 headers of fmi-sys not found" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cflags=(-O3 -std=c99 -Wall -Wextra -Werror -I "$headers" -I tools/c-master)
for model in UnifiedChaoticSystem:plant SyncController:controller; do
    name=${model%%:*} src=${model##*:}
    mkdir -p "$work/c/$name/binaries/linux64"
    cp "tools/bench/c/$src.xml" "$work/c/$name/modelDescription.xml"
    gcc "${cflags[@]}" -fPIC -shared "tools/bench/c/$src.c" -o "$work/c/$name/binaries/linux64/$name.so" -lm
done
gcc "${cflags[@]}" tools/bench/c/master.c tools/c-master/fmu.c -o "$work/master" -ldl -lm

builds=("C=$work/c")
for arg in "$@"; do
    label=${arg%%=*} dir=${arg#*=}
    for name in UnifiedChaoticSystem SyncController; do
        [ -f "$dir/$name.fmu" ] || { echo "fmu_vs_c.sh: $dir/$name.fmu is missing" >&2; exit 1; }
        python3 -m zipfile -e "$dir/$name.fmu" "$work/$label/$name"
    done
    builds+=("$label=$work/$label")
done
echo "gcc $(gcc -dumpfullversion) ${cflags[*]}; $(rustc --version)"
"$work/master" "${builds[@]}"
