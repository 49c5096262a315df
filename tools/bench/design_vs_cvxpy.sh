#!/usr/bin/env bash
# Times `syncfmu design` against the same LMI written with cvxpy (CLARABEL, SCS). Results: BENCHMARKS.md.
source "$(dirname "${BASH_SOURCE[0]}")/prepare.sh"
.venv/bin/python -m pip install --quiet --disable-pip-version-check -c tests/requirements.txt -r tools/bench/requirements-cvxpy.txt
.venv/bin/python tools/bench/design_vs_cvxpy.py target/release/syncfmu
