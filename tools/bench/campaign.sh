#!/usr/bin/env bash
# Campaign throughput: the batch mode and Dask against the Rust master's per-run cost. Results: BENCHMARKS.md.
source "$(dirname "${BASH_SOURCE[0]}")/prepare.sh"
.venv/bin/python tools/bench/campaign.py
