#!/usr/bin/env bash
# Times `syncfmu design` against the same LMI written with cvxpy (CLARABEL, SCS). Results: BENCHMARKS.md.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
tools/scripts/setup.sh
cargo build --quiet --release -p syncfmu
.venv/bin/python -m pip install --quiet --disable-pip-version-check -c tests/requirements.txt -r tools/bench/requirements-cvxpy.txt
.venv/bin/python tools/bench/design_vs_cvxpy.py target/release/syncfmu
