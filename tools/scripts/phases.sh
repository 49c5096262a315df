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
trap report_phases EXIT
