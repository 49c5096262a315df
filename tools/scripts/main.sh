#!/usr/bin/env bash
# The main job: package the FMUs into dist/ and run a short demonstration with fmpy.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
tools/scripts/setup.sh
export PATH="$HOME/.cargo/bin:$PATH"

cargo syncfmu package --out dist
.venv/bin/python tools/scripts/demo.py dist
