#!/usr/bin/env bash
# Every test: Rust (release mode: the numerics are heavy), the golden model descriptions, then the FMUs
# packaged and co-simulated by fmpy against scipy references.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
tools/scripts/setup.sh --tests
export PATH="$HOME/.cargo/bin:$PATH"

# Formatting and lints first: they are the cheapest to fail. --all-features compiles each model's exported
# C symbols (feature fmi-export), which plain builds leave out.
cargo fmt --all -- --check
# The Python package (python/) and examples/: ruff and mypy, pinned in tests/requirements.txt, configured in
# python/pyproject.toml.
.venv/bin/ruff check --config python/pyproject.toml python examples
.venv/bin/mypy --config-file python/pyproject.toml
cargo clippy --workspace --all-targets --all-features -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet
cargo test --release --workspace
# The C boundary under AddressSanitizer (issue 24, docs/reliability.md): the nightly toolchain's build of the
# runtime and models in target/sanitize, the runtime's threaded and bad-input tests and a fuzzer slice.
tools/scripts/sanitize.sh
cargo syncfmu describe --check
cargo syncfmu package --out dist
.venv/bin/python -m pytest tests
