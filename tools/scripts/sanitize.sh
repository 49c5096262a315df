#!/usr/bin/env bash
# The C boundary under AddressSanitizer (issue 24, docs/reliability.md "The C boundary"): the runtime's
# tests (the threaded ones, the boundary cases of both FMI versions, the bad-input matrices) and a slice of
# each fuzzer (tests/fmi_fuzz.py for FMI 2.0, tests/fmi3_fuzz.py for FMI 3.0) driving the three models' FMI
# binaries, all built by the nightly toolchain with
# -Zsanitizer=address, must pass with zero reports (an ASan report aborts the process, so it fails the
# test or counts as a crash of the fuzzer).
#
#   tools/scripts/sanitize.sh                 the suite's run (tools/scripts/test.sh)
#   FUZZ_CALLS=1000000 tools/scripts/sanitize.sh   a longer fuzzer run (docs/reliability.md)
#   SANITIZER_TOOLCHAIN=nightly-2026-05-15 ...      another nightly than rustup's `nightly`
#
# Without -Zbuild-std (the nightly has no rust-src here): the project's code and its crates are
# instrumented, the standard library is not (its own memory errors go unseen; every allocation is still
# the sanitizer's). Debug assertions on, so the standard library's checks of unsafe preconditions run too;
# opt-level 1 keeps the instrumented fuzzer fast enough for its per-call time limit. Its own target dir,
# so the normal builds are untouched.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
export PATH="$HOME/.cargo/bin:$PATH"
say() { printf 'sanitize: %s\n' "$*" >&2; }

toolchain=${SANITIZER_TOOLCHAIN:-nightly}
if ! nightly=$(cargo "+$toolchain" --version 2>&1); then
    say "error: the Rust toolchain '$toolchain' is missing, and AddressSanitizer needs a nightly one:"
    say "$nightly"
    say "install it with: rustup toolchain install nightly --profile minimal"
    # A machine of this kind fetches no toolchain but its one stable; where it has no nightly, the README's
    # test command goes on without this step, saying so. CI (.ci/run) runs on a machine with a nightly and
    # requires the step.
    if [[ "${SYNCFMU_REQUIRE_SANITIZER:-0}" == 1 ]]; then exit 1; fi
    say "skipped: the C boundary was NOT checked under AddressSanitizer (SYNCFMU_REQUIRE_SANITIZER=1 makes this an error)"
    exit 0
fi
target=$(rustc -vV | sed -n 's/^host: //p')
export CARGO_TARGET_DIR="$root/target/sanitize"
export CARGO_PROFILE_DEV_OPT_LEVEL=1
# --target keeps the flags off build scripts and proc macros, which run on the host uninstrumented.
export RUSTFLAGS="-Zsanitizer=address"
export RUSTDOCFLAGS="-Zsanitizer=address"
# Leaks are reported too; every report ends the process with this exit code.
export ASAN_OPTIONS="detect_leaks=1:exitcode=86:abort_on_error=0"
start=$SECONDS
say "$nightly, target $target"

# The runtime's tests: its three test binaries (fmu-runtime/Cargo.toml), all but tests/panic_strategy.rs, a
# compile check with the host's rustc, which cannot read a sanitized build.
cargo "+$toolchain" test --quiet -p fmu-runtime --target "$target" --lib --test threads --test fmi3_boundary --test all \
    -- --skip panic_strategy::

say "runtime tests: $((SECONDS - start)) s"
# The models' FMI binaries, as the packager builds them (cdylib with the exports), instrumented.
fmus="$CARGO_TARGET_DIR/fmus"
rm -rf "$fmus"
for spec in fmu-plant:UnifiedChaoticSystem fmu-controller:SyncController fmu-switching:SwitchingLaw; do
    package=${spec%%:*} model=${spec##*:}
    # The runtime as the test build above built it (the same features), used again.
    cargo "+$toolchain" rustc --quiet -p "$package" --lib --crate-type cdylib --features fmi-export \
        --target "$target"
    mkdir -p "$fmus/$model/binaries/linux64" "$fmus/fmi3/$model/binaries/x86_64-linux"
    cp "$CARGO_TARGET_DIR/$target/debug/lib${package//-/_}.so" "$fmus/$model/binaries/linux64/$model.so"
    # The same binary under FMI 3.0's platform folder, for the FMI 3.0 fuzzer (docs/fmi3.md).
    cp "$CARGO_TARGET_DIR/$target/debug/lib${package//-/_}.so" "$fmus/fmi3/$model/binaries/x86_64-linux/$model.so"
done

say "FMI binaries: $((SECONDS - start)) s"
# Python is not instrumented: the sanitizer's runtime is preloaded into it (gcc's libasan, which the
# instrumentation of rustc's LLVM links against as well: same interface version). Python's own
# allocations at exit are no concern of ours: no leak check there.
libasan=$(gcc -print-file-name=libasan.so)
[ -f "$libasan" ] || { say "error: gcc's libasan.so not found (Debian's gcc package ships it)"; exit 1; }
export LD_PRELOAD="$libasan" ASAN_OPTIONS="detect_leaks=0:exitcode=86"
python=python3
# Each binary describes itself (as for the packager), in either version: the fuzzers read the variables from it.
"$python" - "$fmus" <<'PY'
import ctypes, pathlib, sys
for pattern, symbol in (("*/binaries/linux64/*.so", "syncfmuModelDescription"),
                        ("fmi3/*/binaries/x86_64-linux/*.so", "syncfmuModelDescription3")):
    for so in pathlib.Path(sys.argv[1]).glob(pattern):
        describe = getattr(ctypes.CDLL(str(so)), symbol)
        describe.restype = ctypes.c_char_p
        (so.parents[2] / "modelDescription.xml").write_bytes(describe())
PY
calls=${FUZZ_CALLS:-20000}
fuzz() {
    local script=$1 dir=$2 report=$3
    shift 3
    if ! "$python" "$script" --fmus "$dir" --seed 24 --time-limit 20 --json "$report" "$@" >/dev/null; then
        say "error: the fuzzer found something under AddressSanitizer ($report):"
        "$python" -c 'import json, sys; r = json.load(open(sys.argv[1])); print(r["findings"]); print("\n".join(r["examples"]))' "$report" >&2
        exit 1
    fi
}
fuzz tests/fmi_fuzz.py "$fmus" "$CARGO_TARGET_DIR/fuzz.json" --calls "$calls" --batch 10000
say "fuzzer: $((SECONDS - start)) s"
fuzz tests/fmi_fuzz.py "$fmus" "$CARGO_TARGET_DIR/campaign.json" --campaign
fuzz tests/fmi3_fuzz.py "$fmus/fmi3" "$CARGO_TARGET_DIR/fuzz3.json" --calls "$calls" --batch 10000
fuzz tests/fmi3_fuzz.py "$fmus/fmi3" "$CARGO_TARGET_DIR/campaign3.json" --campaign
say "no report from AddressSanitizer: runtime tests, $calls fuzzed calls and the corrupted-state campaign of each FMI version ($((SECONDS - start)) s)"
