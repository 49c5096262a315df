#!/usr/bin/env bash
# The long fuzz run of issue 14 (docs/reliability.md): 10^7 random FMI calls through the packaged FMUs,
# in batches of 50000 calls, one child process each, and the corrupted-state campaign. The test suite runs
# 10^5 calls (tests/test_reliability.py). Usage: tools/bench/fuzz.sh [CALLS] [SEED]; the report goes to
# out/fuzz.json and the figures into docs/reliability.md by hand.
source "$(dirname "${BASH_SOURCE[0]}")/prepare.sh"
mkdir -p out
.venv/bin/python tests/fmi_fuzz.py --fmus dist --campaign --json out/fuzz-campaign.json >/dev/null
.venv/bin/python tests/fmi_fuzz.py --fmus dist --calls "${1:-1e7}" --seed "${2:-1}" --batch 50000 --json out/fuzz.json >/dev/null
.venv/bin/python - <<'PY'
import json
for name in ("out/fuzz-campaign.json", "out/fuzz.json"):
    r = json.load(open(name))
    print(name, {k: r.get(k) for k in ("calls", "batches", "seconds", "findings", "statuses", "slowest_call_s",
                                       "slowest_call", "blobs", "accepted", "accepted_invalid")})
PY
