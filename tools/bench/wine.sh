#!/usr/bin/env bash
# The win64 binaries under Wine beside the linux64 ones, timed by the same master source (tools/bench/c/master.c)
# built for each platform, in one run: the packaged FMUs and the hand-written C peer (tools/bench/c/, built
# for each platform too: it shows what the platform itself costs a C FMU), three rounds in alternating
# order. Both masters time with the wall clock (under Wine a thread's CPU time advances in steps of 10 ms and
# more); the minimum and median over repetitions are taken in each round, and the lowest minimum and the
# median of the medians over the rounds. Results: BENCHMARKS.md.
#
#   tools/bench/wine.sh            REPS=21 tools/bench/wine.sh (fewer repetitions; default 51)
source "$(dirname "${BASH_SOURCE[0]}")/prepare.sh"
headers=$(.venv/bin/python -c 'import fmpy, pathlib; print(pathlib.Path(fmpy.__file__).parent / "c-code")')
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cflags=(-O3 -std=c99 -Wall -Wextra -Werror -I "$headers" -I tools/c-master)
mingw=x86_64-w64-mingw32-gcc
gcc "${cflags[@]}" tools/bench/c/master.c tools/bench/c/fmu3.c tools/bench/c/calls3.c tools/c-master/fmu.c -o "$work/master" -ldl -lm
"$mingw" "${cflags[@]}" -D__USE_MINGW_ANSI_STDIO=1 tools/bench/c/master.c tools/c-master/fmu.c -o "$work/master.exe"
"$mingw" -O2 -shared -o "$work/bcryptprimitives.dll" tools/c-master/bcryptprimitives.{c,def} -lbcrypt
for model in UnifiedChaoticSystem:plant SyncController:controller; do
    name=${model%%:*} src=${model##*:}
    mkdir -p "$work/c/$name/binaries/linux64" "$work/c/$name/binaries/win64"
    cp "tools/bench/c/$src.xml" "$work/c/$name/modelDescription.xml"
    gcc "${cflags[@]}" -fPIC -shared "tools/bench/c/$src.c" -o "$work/c/$name/binaries/linux64/$name.so" -lm
    "$mingw" "${cflags[@]}" -shared "tools/bench/c/$src.c" -o "$work/c/$name/binaries/win64/$name.dll"
    python3 -m zipfile -e "dist/$name.fmu" "$work/project/$name"
done

wine=/usr/lib/wine/wine64
export WINEPREFIX="$root/target/wine-prefix" WINEDEBUG=-all WINEDLLOVERRIDES="mscoree,mshtml="
[ -f "$WINEPREFIX/system.reg" ] || { "$wine" wineboot --init; /usr/lib/wine/wineserver -w; }
windows() { echo "Z:${1//\//\\}"; }

echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores; load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "gcc $(gcc -dumpfullversion), $mingw $($mingw -dumpfullversion) ${cflags[*]}; $(wine64 --version 2>/dev/null || "$wine" --version)"
"$wine" "$work/master.exe" </dev/null >/dev/null 2>&1 || true  # starts the Wine server
start=$(date +%s%N)
"$wine" "$work/master.exe" </dev/null >/dev/null 2>&1 || true
echo "a Wine process that only starts and exits (its usage message): $((($(date +%s%N) - start) / 1000000)) ms"
linux() { CLOCK=wall "$work/master" "C=$work/c" "project=$work/project" >"$work/linux64-$1.md"; }
win() { "$wine" "$work/master.exe" "C=$(windows "$work/c")" "project=$(windows "$work/project")" >"$work/win64-$1.md"; }
for round in 1 2 3; do
    if [ $((round % 2)) = 1 ]; then linux "$round"; win "$round"; else win "$round"; linux "$round"; fi
done
.venv/bin/python - "$work" <<'EOF'
"""One table: each call's minimum (the lowest of the rounds) and median (the median of the rounds' medians), ns,
on both platforms, and win64 / linux64 of each."""
import re, statistics, sys, pathlib
work = pathlib.Path(sys.argv[1])
rows = {}
for path in sorted(work.glob("*-*.md")):
    platform, _ = path.stem.split("-")
    for line in path.read_text().splitlines():
        m = re.match(r"\| (.+?) \| (\w+) \| ([\d.]+) (ns|us) \| ([\d.]+) (ns|us) \|", line)
        if m:
            scale = 1000.0 if m.group(4) == "us" else 1.0
            by = rows.setdefault((m.group(1), m.group(2)), {}).setdefault(platform, [])
            by.append((float(m.group(3)) * scale, float(m.group(5)) * scale))
print("| call | FMU | linux64 min / median (ns) | win64 under Wine min / median (ns) | win64 / linux64, min / median |")
print("|---|---|---|---|---|")
for (call, build), by in rows.items():
    if "linux64" in by and "win64" in by:
        (lmin, lmed), (wmin, wmed) = ((min(v[0] for v in by[p]), statistics.median(v[1] for v in by[p]))
                                      for p in ("linux64", "win64"))
        print(f"| {call} | {build} | {lmin:.1f} / {lmed:.1f} | {wmin:.1f} / {wmed:.1f} | "
              f"{wmin / lmin:.2f} / {wmed / lmed:.2f} |")
EOF
echo
tail -n 3 "$work/linux64-1.md"
tail -n 3 "$work/win64-1.md"
