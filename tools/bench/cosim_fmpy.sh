#!/usr/bin/env bash
# Times one 30-s scenario through fmpy (four FMUs, h = 1 ms). Results: BENCHMARKS.md.
source "$(dirname "${BASH_SOURCE[0]}")/prepare.sh"
.venv/bin/python tools/bench/cosim_fmpy.py
