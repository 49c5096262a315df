# Sourced by main.sh and test.sh: each phase's wall time, printed on stderr when the script ends (passed or
# not), the split BENCHMARKS.md records for the README's commands (tools/bench/budget.sh times them on a
# fresh clone). `phase NAME COMMAND...` runs and times one phase.
phases=()
phases_start=${EPOCHREALTIME//[.,]/}
phase_seconds() {
    local us=$((${EPOCHREALTIME//[.,]/} - $1))
    printf '%d.%01d s' $((us / 1000000)) $((us % 1000000 / 100000))
}
phase() {
    local name=$1 start=${EPOCHREALTIME//[.,]/}
    shift
    "$@"
    phases+=("$(printf '%-32s %10s' "$name" "$(phase_seconds "$start")")")
}
report_phases() {
    {
        printf '%s phases (load average at the end: %s):\n' "$(basename "$0")" "$(cut -d' ' -f1-3 /proc/loadavg)"
        ((${#phases[@]})) && printf '  %s\n' "${phases[@]}"
        printf '  %-32s %10s\n' "all" "$(phase_seconds "$phases_start")"
    } >&2
}
trap 'stop_fmu_deps; report_phases' EXIT

# The FMU binaries' dependencies (win64's standard library among them) built beside the script's first
# builds at the lowest CPU priority: they take the core those builds leave idle, and the packager finds them
# built (tools/scripts/fmu-deps.sh). In a session of their own, so that an early exit stops all of it.
fmu_deps=
start_fmu_deps() {
    mkdir -p target
    setsid -w nice -n 19 tools/scripts/fmu-deps.sh >target/fmu-deps.log 2>&1 &
    fmu_deps=$!
}
wait_fmu_deps() {
    [ -n "$fmu_deps" ] || return 0
    wait "$fmu_deps" || echo "$(basename "$0"): warning: tools/scripts/fmu-deps.sh failed (target/fmu-deps.log): the packager builds it all" >&2
    fmu_deps=
}
stop_fmu_deps() {
    if [ -n "$fmu_deps" ]; then kill -- -"$fmu_deps" 2>/dev/null || true; fi
}
