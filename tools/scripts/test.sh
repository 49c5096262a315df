#!/usr/bin/env bash
# Every test: Rust (release mode: the numerics are heavy), the golden model descriptions, then the FMUs
# packaged and co-simulated by fmpy against scipy references. Each phase's time is printed on stderr at the end.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
source tools/scripts/phases.sh

phase "setup (apt, rustup, .venv)" tools/scripts/setup.sh --tests
export PATH="$HOME/.cargo/bin:$PATH"

# Formatting and lints first: they are the cheapest to fail. --all-features compiles each model's exported
# C symbols (feature fmi-export), which plain builds leave out.
phase "cargo fmt --check" cargo fmt --all -- --check
# The Python package (python/) and examples/: ruff and mypy, pinned in tests/requirements.txt, configured in
# python/pyproject.toml.
phase "ruff" .venv/bin/ruff check --config python/pyproject.toml python examples
phase "mypy" .venv/bin/mypy --config-file python/pyproject.toml
# Clippy and rustdoc in the release profile: their build scripts and proc-macros (syn, serde_derive, bindgen
# ...) are then the release build's, built once (clippy 108 s -> 58 s after main.sh, BENCHMARKS.md).
phase "cargo clippy" cargo clippy --release --workspace --all-targets --all-features -- -D warnings
phase "cargo doc" env RUSTDOCFLAGS="-D warnings" cargo doc --release --workspace --no-deps --quiet
phase "cargo test --release" cargo test --release --workspace
# The C boundary under AddressSanitizer (issue 24, docs/reliability.md): the nightly toolchain's build of the
# runtime and models in target/sanitize, the runtime's threaded and bad-input tests and a fuzzer slice.
phase "sanitize (ASan)" tools/scripts/sanitize.sh
phase "describe --check" cargo syncfmu describe --check
phase "package (zig, glibc 2.17)" cargo syncfmu package --out dist
# The fmpy suite on every core (pytest-xdist): each file's tests on one worker (tests/conftest.py groups
# them), the slowest tests and each file's time listed at the end.
phase "pytest (every core)" .venv/bin/python -m pytest tests -n auto --dist loadgroup --durations=15
