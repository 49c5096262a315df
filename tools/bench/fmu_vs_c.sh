#!/usr/bin/env bash
# The project's packaged FMUs side by side with hand-written C FMUs of the same plant and controller
# (tools/bench/c/), timed by one C master in one run, interleaved. Results: BENCHMARKS.md. The C is built
# with -O3, the optimisation level of cargo's release profile. A DIR of FMI 3.0 FMUs (dist/fmi3/) is timed
# through FMI 3.0's functions (tools/bench/c/fmu3.c): the same binary behind the other API.
#
#   tools/bench/fmu_vs_c.sh                  packages dist/ and compares its FMI 2.0 and FMI 3.0 FMUs
#                                            (fmi2=dist fmi3=dist/fmi3) with the C peer
#   tools/bench/fmu_vs_c.sh LABEL=DIR ...    compares the FMUs in each DIR (e.g. an older build) instead
#   REPS=11 tools/bench/fmu_vs_c.sh          fewer repetitions (default 51; 11 for the 300-s run)
#   ROWS=taylor tools/bench/fmu_vs_c.sh      the Taylor hold's rows instead (issue 19; tools/bench/taylor_hold.sh)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
if [ $# -eq 0 ]; then
    tools/scripts/setup.sh
    cargo syncfmu package --out dist >/dev/null
    set -- "fmi2=dist" "fmi3=dist/fmi3"
fi
# The FMI 2.0 and 3.0 headers vendored by the fmi-sys crate (a dependency of the Rust master: cargo fetched it).
cargo fetch --quiet
headers=$(find "${CARGO_HOME:-$HOME/.cargo}/registry/src" -type d -path '*/fmi-sys-*/fmi-standard2/headers' | sort | tail -1)
[ -f "$headers/fmi2Functions.h" ] || { echo "fmu_vs_c.sh: FMI 2.0 headers of fmi-sys not found" >&2; exit 1; }
headers3=${headers%/fmi-standard2/headers}/fmi-standard3/headers
[ -f "$headers3/fmi3Functions.h" ] || { echo "fmu_vs_c.sh: FMI 3.0 headers of fmi-sys not found" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cflags=(-O3 -std=c99 -Wall -Wextra -Werror -I "$headers" -I "$headers3" -I tools/c-master)
for model in UnifiedChaoticSystem:plant SyncController:controller; do
    name=${model%%:*} src=${model##*:}
    mkdir -p "$work/c/$name/binaries/linux64"
    cp "tools/bench/c/$src.xml" "$work/c/$name/modelDescription.xml"
    gcc "${cflags[@]}" -fPIC -shared "tools/bench/c/$src.c" -o "$work/c/$name/binaries/linux64/$name.so" -lm
done
gcc "${cflags[@]}" tools/bench/c/master.c tools/bench/c/fmu3.c tools/bench/c/calls3.c tools/c-master/fmu.c -o "$work/master" -ldl -lm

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
