#!/usr/bin/env bash
# Times one scenario through the Rust master and the whole reproduce. Results: BENCHMARKS.md.
# Extra arguments LABEL=SYNCFMU:FMU_DIR time another build (e.g. an older one) interleaved with this one.
source "$(dirname "${BASH_SOURCE[0]}")/prepare.sh"
.venv/bin/python tools/bench/cosim_rust.py target/release/syncfmu "$@"
