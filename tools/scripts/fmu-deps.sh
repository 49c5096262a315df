#!/usr/bin/env bash
# The packaged binaries' dependencies, built ahead of the packager, where it will look for them: for linux64
# (cargo-zigbuild, glibc 2.17) and win64 (tools/scripts/win64-cargo, with Rust's standard library built from
# source) the runtime and its crates, into the target directories `syncfmu package` builds in. The models
# themselves are left to the packager (their gain and declared derivative order are its to choose).
#
# main.sh runs this beside the tools' release build at the lowest CPU priority: that build leaves one core
# idle for most of its last minute (syncfmu's own crate compiles on one), and this work would otherwise
# come after it, in reproduce's packaging (BENCHMARKS.md, issue 22). Nothing here is needed: should it fail,
# the packager builds the same crates itself and reports any error.
#
#   tools/scripts/fmu-deps.sh
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
export PATH="$root/.venv/bin:$HOME/.cargo/bin:$PATH"

# The linux64 target as the packager names it (one source: tools/src/platform.rs).
glibc_target=$(sed -n 's/^const LINUX_GLIBC_TARGET: &str = "\(.*\)";$/\1/p' tools/src/platform.rs)
if [ -z "$glibc_target" ]; then
    echo "fmu-deps: no LINUX_GLIBC_TARGET in tools/src/platform.rs" >&2
    exit 1
fi
status=0
if command -v cargo-zigbuild >/dev/null; then
    cargo-zigbuild build --quiet --release --lib -p fmu-runtime --target "$glibc_target" &
    linux=$!
else
    echo "fmu-deps: no cargo-zigbuild (tools/scripts/setup.sh installs it): linux64 left to the packager" >&2
    linux=
fi
if [ -z "${SYNCFMU_NO_WIN64:-}" ] && tools/scripts/win64-cargo --missing >/dev/null; then
    tools/scripts/win64-cargo build --quiet --release --lib -p fmu-runtime || status=$?
fi
if [ -n "$linux" ]; then
    wait "$linux" || status=$?
fi
exit "$status"
