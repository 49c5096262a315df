#!/usr/bin/env bash
# The long fuzz runs of issues 14 and 23 (docs/reliability.md): 10^7 random FMI calls through the packaged
# FMUs for each interface (co-simulation, then model exchange), in batches of 50000 calls, one child process
# each, and the corrupted-state campaign. The test suite runs 10^5 co-simulation and 3 10^4 model exchange
# calls (tests/test_reliability.py, tests/test_fuzz_model_exchange.py; `pytest -m long`: 10^6 model
# exchange calls). Usage: tools/bench/fuzz.sh [CALLS] [SEED] [INTERFACES, default "cs me"]; the reports go
# to out/fuzz-*.json and the figures into docs/reliability.md by hand. A finding names its batch seed:
# `tests/fmi_fuzz.py --fmus dist --minimise SEED --interfaces me` reduces it to the actions that give it.
source "$(dirname "${BASH_SOURCE[0]}")/prepare.sh"
mkdir -p out
.venv/bin/python tests/fmi_fuzz.py --fmus dist --campaign --json out/fuzz-campaign.json >/dev/null
for interface in ${3:-cs me}; do
    .venv/bin/python tests/fmi_fuzz.py --fmus dist --calls "${1:-1e7}" --seed "${2:-1}" --batch 50000 \
        --interfaces "$interface" --json "out/fuzz-$interface.json" >/dev/null
done
.venv/bin/python - <<'PY'
import glob, json
for name in sorted(glob.glob("out/fuzz-*.json")):
    r = json.load(open(name))
    print(name, {k: r.get(k) for k in ("calls", "batches", "seconds", "findings", "statuses", "slowest_call_s",
                                       "slowest_call", "blobs", "accepted", "accepted_invalid", "refused_valid")})
PY
