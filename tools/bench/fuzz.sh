#!/usr/bin/env bash
# The long fuzz runs of issues 14, 20 and 23 (docs/reliability.md): 10^7 random FMI calls through the packaged
# FMUs for each interface of the FMI 2.0 API (co-simulation, then model exchange: fmi_fuzz.py) and for the FMI
# 3.0 API of the same binaries (both interfaces: fmi3_fuzz.py), in batches of 50000 calls, one child process
# each, and the corrupted-state campaigns. The test suite runs 10^5 co-simulation and 3 10^4 model exchange
# calls (tests/test_reliability.py, tests/test_fuzz_model_exchange.py; `pytest -m long`: 10^6 model exchange
# calls) and 10^5 FMI 3.0 calls (tests/test_fmi3_reliability.py). Usage: tools/bench/fuzz.sh [CALLS] [SEED]
# [INTERFACES, default "cs me fmi3"]; the reports go to out/fuzz-*.json and the figures into
# docs/reliability.md by hand. A finding names its batch seed: `tests/fmi_fuzz.py --fmus dist --minimise SEED
# --interfaces me` reduces an FMI 2.0 one to the actions that give it.
source "$(dirname "${BASH_SOURCE[0]}")/prepare.sh"
mkdir -p out
interfaces=${3:-cs me fmi3}
.venv/bin/python tests/fmi_fuzz.py --fmus dist --campaign --json out/fuzz-campaign.json >/dev/null
for interface in $interfaces; do
    if [ "$interface" = fmi3 ]; then
        .venv/bin/python tests/fmi3_fuzz.py --fmus dist --campaign --json out/fuzz-fmi3-campaign.json >/dev/null
        .venv/bin/python tests/fmi3_fuzz.py --fmus dist --calls "${1:-1e7}" --seed "${2:-1}" --batch 50000 \
            --json out/fuzz-fmi3.json >/dev/null
        continue
    fi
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
