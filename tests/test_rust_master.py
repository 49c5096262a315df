"""The Rust master (`syncfmu simulate`) on bad scenario values that only the loaded FMUs' types reveal."""


import commands
from conftest import DIST, REPO

SYNCFMU = REPO / "target" / "release" / "syncfmu"


def test_an_integer_too_large_for_fmi_is_refused_by_name(tmp_path):
    # FMI 2.0 Integers are 32 bits: 2^40 must not be truncated silently into another seed.
    scenario = (REPO / "tests/scenarios/s4_ts01.toml").read_text()
    assert "seed = " in scenario
    lines = [("seed = 1099511627776" if line.startswith("seed = ") else line) for line in scenario.splitlines()]
    path = tmp_path / "big_seed.toml"
    path.write_text("\n".join(lines) + "\n")
    done = commands.run([SYNCFMU, "simulate", path, "--fmus", DIST, "--out", tmp_path], expect=1)
    assert "seed = 1099511627776 does not fit an FMI 2.0 Integer (32 bits)" in done.stderr, done.stderr
