#!/usr/bin/env bash
# Sets up this checkout on a fresh Debian 12 machine (as root) or checks that it is set up: the Debian
# packages the build needs, the Rust toolchain, and the pinned Python environment in .venv (the main
# command's packages; with --tests, the test suite's as well). Safe to run again: it installs only what is
# missing.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"

say() { printf 'setup: %s\n' "$*" >&2; }

# Debian packages the project builds against: a C toolchain, BLAS/LAPACK for clarabel's SDP solver
# (Debian's OpenBLAS, linked by tools/build.rs), libzstd for the zip reader of the fmi crate (zstd-sys finds
# it with pkg-config instead of compiling zstd), and libclang for the bindgen run of fmi-sys (the Rust
# co-simulation master's importer); binutils for objdump (the glibc check of the packaged binaries); with
# --tests, chromium, the browser tests/test_report_pages.py renders the report pages in (headless, driven by
# the playwright Python package, which then downloads no browser of its own). The glibc 2.17 linker
# (cargo-zigbuild and zig) comes as Python packages into .venv.
apt_packages=(gcc pkg-config libopenblas-dev libzstd-dev libclang-dev binutils)
with_tests=$([ "${1:-}" = "--tests" ] && echo yes || true)
[ -n "$with_tests" ] && apt_packages+=(chromium)
python=${PYTHON:-python3}
# Debian's own Python needs its venv module as a package; a pyenv or source build has it.
if ! "$python" -c 'import ensurepip, venv' >/dev/null 2>&1; then
    apt_packages+=("python3-venv")
fi
# --- win64 (docs/windows.md): the FMUs' Windows DLLs are built here and tested under Wine. Debian's
# rustc-web and cargo-web build Rust's standard library for x86_64-pc-windows-gnu from rust-web-src,
# MinGW-w64 links, wine64 runs the tests. rustc-web conflicts with Debian's own rustc package (not with
# rustup's toolchain): where that is installed, or with SYNCFMU_NO_WIN64=1, the FMUs carry linux64 only.
if [ -n "${SYNCFMU_NO_WIN64:-}" ]; then
    say "SYNCFMU_NO_WIN64 is set: no win64 toolchain (the FMUs get linux64 binaries only)"
elif dpkg-query -W -f='${Status}' rustc 2>/dev/null | grep -q "install ok installed"; then
    say "Debian's rustc package is installed and conflicts with rustc-web: no win64 toolchain"
else
    apt_packages+=(rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64-win32 wine64)
fi
# --- end of win64

missing=()
for p in "${apt_packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
    say "installing Debian packages: ${missing[*]}"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if ! command -v cargo >/dev/null 2>&1; then
    [ -x "$HOME/.cargo/bin/cargo" ] && export PATH="$HOME/.cargo/bin:$PATH"
fi
command -v cargo >/dev/null 2>&1 || { say "error: cargo not found; install Rust with rustup first"; exit 1; }
# The test script checks formatting and lints: rustup's rustfmt and clippy components.
for component in rustfmt clippy; do
    tool=$([ "$component" = rustfmt ] && echo fmt || echo clippy)
    if ! cargo "$tool" --version >/dev/null 2>&1; then
        say "installing the Rust component $component"
        rustup component add "$component"
    fi
done

# --- The Python environment (.venv): the main command's packages (tools/requirements.txt: the campaign's Dask
# and the glibc 2.17 linker), and with --tests the test suite's too (tests/requirements.txt, which includes
# them): main.sh does without numba, pytest, ruff, mypy, playwright and the rest. A set is installed when missing;
# when an installed set's file changes, .venv is made anew. Each installed file is kept in .venv as its stamp.
# uv installs them (pinned in tools/requirements.txt, itself installed by pip): on a loaded 2-core machine the
# main set took pip 41 s of CPU (15 min of wall time) and uv 4 s (19 s, its cache empty).
sets=(tools/requirements.txt)
[ -n "$with_tests" ] && sets+=(tests/requirements.txt)
stamp_of() { echo "$root/.venv/.installed-$(echo "$1" | tr / -)"; }
for set in tools/requirements.txt tests/requirements.txt; do
    if [ -e "$(stamp_of "$set")" ] && ! cmp -s "$root/$set" "$(stamp_of "$set")"; then
        say "$set changed: making .venv anew"
        rm -rf "$root/.venv"
    fi
done
if [ ! -x "$root/.venv/bin/python" ] || [ ! -e "$(stamp_of tools/requirements.txt)" ]; then
    rm -rf "$root/.venv"
    "$python" -m venv "$root/.venv"
    "$root/.venv/bin/python" -m pip install --quiet --disable-pip-version-check \
        "$(grep -m1 '^uv==' "$root/tools/requirements.txt")"
fi
for set in "${sets[@]}"; do
    if [ ! -e "$(stamp_of "$set")" ]; then
        say "installing the pinned packages of $set into .venv"
        "$root/.venv/bin/uv" pip install --quiet --python "$root/.venv/bin/python" -r "$root/$set"
        cp "$root/$set" "$(stamp_of "$set")"
    fi
done
# --- end of the Python environment

# The syncfmu package (python/), editable: the tests, the campaigns and their Dask workers import it. Again
# when it points at another checkout or the workspace version changes (Cargo.toml: the package's version).
if ! "$root/.venv/bin/python" - "$root" <<'EOF'; then
import importlib.metadata, importlib.util, pathlib, sys, tomllib
root, spec = pathlib.Path(sys.argv[1]), importlib.util.find_spec("syncfmu")
version = tomllib.loads((root / "Cargo.toml").read_text())["workspace"]["package"]["version"]
sys.exit(spec is None or spec.origin != str(root / "python/src/syncfmu/__init__.py")
         or importlib.metadata.version("syncfmu") != version)
EOF
    say "installing the syncfmu package (python/) editable into .venv"
    "$root/.venv/bin/python" -m pip install --quiet --no-deps --no-build-isolation -e "$root/python"
fi
