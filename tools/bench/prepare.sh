# Sourced by the benchmark scripts, never run alone: it leaves the script in the workspace root with the
# project's environment installed (tools/scripts/setup.sh), the release `syncfmu` built and the FMUs
# packaged into dist/ (the `cargo syncfmu` alias builds and runs target/release/syncfmu).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
tools/scripts/setup.sh --tests
cargo syncfmu package --out dist >/dev/null
