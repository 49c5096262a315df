#!/usr/bin/env bash
# Times one 30-s scenario through fmpy (four FMUs, h = 1 ms). Results: BENCHMARKS.md.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
tools/scripts/setup.sh
cargo syncfmu package --out dist >/dev/null
.venv/bin/python tools/bench/cosim_fmpy.py
