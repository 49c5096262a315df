#!/usr/bin/env bash
# The main job: the paper reproduced end to end. Designs both gains, packages the FMUs, co-simulates every
# scenario under both gains with the Rust master, sweeps the communication step, runs the small Monte-Carlo
# campaign (out/campaign/), and writes out/report.html. Each phase's time is printed on stderr at the end.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
source tools/scripts/phases.sh
phase "setup (apt, rustup, .venv)" tools/scripts/setup.sh
export PATH="$HOME/.cargo/bin:$PATH"

phase "cargo build --release syncfmu" cargo build --release -p syncfmu
phase "syncfmu reproduce" cargo syncfmu reproduce --out out "$@"
