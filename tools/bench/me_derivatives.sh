#!/usr/bin/env bash
# The cost of the plant's model exchange right-hand side through the packaged binary, beside a co-simulation
# step of the same binary (tools/bench/me_derivatives.c). Results: BENCHMARKS.md.
source "$(dirname "${BASH_SOURCE[0]}")/prepare.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
unzip -q dist/UnifiedChaoticSystem.fmu -d "$work/fmu"
guid=$(sed -n 's/.* guid="\([^"]*\)".*/\1/p' "$work/fmu/modelDescription.xml" | head -1)
cc -O2 -std=gnu11 -o "$work/bench" tools/bench/me_derivatives.c -ldl
"$work/bench" "$work/fmu/binaries/linux64/UnifiedChaoticSystem.so" "$guid"
