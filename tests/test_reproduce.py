"""The main job: `syncfmu reproduce` writes one self-contained report with every scenario and both gains."""

import io
import os
import pathlib
import re
import signal
import uuid
import zipfile

import pytest

import commands
from conftest import REPO
from syncfmu import all_scenarios, paper_runs


def test_reproduce_writes_a_complete_self_contained_report(reproduced):
    tmp_path, stdout = reproduced
    # Every scenario under each run of tests/runs.toml: three co-simulated, one continuous (model exchange).
    n = len(all_scenarios()) * (len(paper_runs("cs")) + len(paper_runs("me")))
    assert n == 64
    assert f"{n} runs ({n} synchronized to 1e-8), 18 sweep points" in stdout, stdout
    html = (tmp_path / "report.html").read_text()
    for name in all_scenarios():
        assert f'id="{name}"' in html, name
    # Both gains with their certificates, every run in the summary, the sweep, the figures.
    assert html.count("<b>paper</b>") >= 1 and html.count("<b>default</b>") >= 1
    assert html.count("held at every communication point") >= 30
    assert html.count("paper, continuous (model exchange, rows every 1 ms)") >= len(all_scenarios())
    assert "diverged" in html, "the sweep shows each gain's limit"
    # The sweep's figure and five per scenario, each an SVG in a <figure> (its legend keys are small SVGs).
    assert len(re.findall(r"<figure class=fig><svg role=\"img\"", html)) == 1 + 5 * len(all_scenarios())
    verdict_states_the_limits(tmp_path, html)
    # Self-contained: nothing is fetched from elsewhere.
    assert not re.search(r'(src|href)="(https?:)?//', html)
    # The small Monte-Carlo campaign ran with this run's FMUs, and the report links its page.
    assert '<a href="campaign/report.html">' in html
    assert re.search(r"campaign small: 360 cases, P\(sync\) default \(fixed\) 0\.\d+, paper \(fixed\) 0\.\d+", html)
    assert (tmp_path / "campaign" / "report.html").exists() and (tmp_path / "campaign" / "p_sync.png").exists()
    for name in ["paper", "default"]:
        assert (tmp_path / "gains" / f"{name}.json").exists()
    for fmu in ["UnifiedChaoticSystem", "SyncController", "SwitchingLaw"]:
        assert (tmp_path / "fmus" / f"{fmu}.fmu").exists()
        # Both platforms (tools/scripts/setup.sh installs the win64 toolchain unless SYNCFMU_NO_WIN64 is set),
        # in the FMU and in the FMU an SSP archive carries.
        inner = zipfile.ZipFile(tmp_path / "ssp" / "s1.ssp").read(f"resources/{fmu}.fmu")
        platforms = ["linux64"] + ([] if os.environ.get("SYNCFMU_NO_WIN64") else ["win64"])
        for names in (zipfile.ZipFile(tmp_path / "fmus" / f"{fmu}.fmu").namelist(),
                      zipfile.ZipFile(io.BytesIO(inner)).namelist()):
            binaries = {n.split("/")[1] for n in names if n.startswith("binaries/")}
            assert binaries == set(platforms), names
    # One SSP archive per scenario, valid SSP 1.0 (test_ssp.py checks the archives in depth).
    from test_ssp import schema_errors, ssd_root
    for name in all_scenarios():
        assert schema_errors(ssd_root(tmp_path / "ssp" / f"{name}.ssp")) == [], name


def verdict_states_the_limits(out, html):
    """The verdict comes first and states each gain's limits as its gain file has them; red marks failures
    only (this run has none); each figure names the paper's figure its scenario file gives."""
    import json
    import tomllib
    from conftest import SCENARIOS
    assert html.index('id="verdict"') < html.index('id="gains"') < html.index('id="runs"')
    verdict = html[html.index('id="verdict"'):html.index('id="gains"')]
    above = False
    for name in ["paper", "default"]:
        gain = json.loads((out / "gains" / f"{name}.json").read_text())
        h_max, h_sync = gain["h_max_s"], gain["predicted_limit"]["h_sync_s"]
        h_star = max(level["h_star_s"] for level in gain["sampled_certificate"]["levels"] if level["h_star_s"])
        for h in [h_max, h_sync, h_star]:
            assert f"<b>{h * 1e3:.4g} ms</b>" in verdict, (name, h)
        above |= h_sync > h_max
    # Every run synchronized (the stdout says so): every scenario at every step of tests/runs.toml.
    assert "<b>1 ms</b> (16 of 16 at 1 ms)" in verdict and "<b>20 ms</b> (16 of 16 at 1 ms, 16 of 16 at 20 ms)" in verdict
    assert ('id="why-h-sync"' in verdict) == above
    # The continuous runs against the co-simulated ones at 1 ms.
    assert "<b>16 of 16</b> synchronize; ||e|| falls below 1e-6 within" in verdict
    assert html.count("class=bad") == 1, "red only in the note that says what red means"
    assert "a finding" in html and "0 (exact)" in html and 'id="exact-zero"' in html
    policies = html[html.index('id="policies"'):html.index('id="campaign"')]
    assert policies.index("20 ms is beyond the paper gain's limit") < policies.index("diverged")
    # Each scenario's figures cite the paper's figures of its [paper] table.
    for name in all_scenarios():
        with open(SCENARIOS / f"{name}.toml", "rb") as f:
            paper = tomllib.load(f)["paper"]
        start = html.index(f'<h3 id="{name}">')
        section = html[start:html.index("</section>", start)]
        for plot in ["law", "error", "states", "phase"]:
            if plot in paper:
                assert f"Reproduces the paper's Fig. {paper[plot]}" in section, (name, plot)
        assert section.count("The paper has no such figure") == sum(p not in paper for p in ["law", "states", "phase"]) \
            + 2 * ("error" not in paper), name


@pytest.mark.parametrize("sigint", [signal.SIG_DFL, signal.SIG_IGN], ids=["foreground", "background"])
def test_a_reproduce_stopped_by_an_error_leaves_no_campaign_running(tmp_path, sigint):
    # reproduce starts the small campaign once the FMUs are packaged, beside its runs; here it stops right
    # after, at the SSP archives (out/ssp is a file). The campaign must stop with it (interrupted as by
    # Ctrl-C, its cluster closed), not go on writing out/campaign/ after reproduce has exited: it takes about
    # 20 s to finish. Every process reproduce started, and theirs (Dask's workers, `syncfmu batch`),
    # inherits the marker in its environment. reproduce started as a shell's foreground command (SIGINT as
    # the default) and as its background job (SIGINT ignored, which its children inherit): once, the suite
    # run in the background saw two of the campaign's processes outlive reproduce (the interrupt ignored,
    # the campaign killed after its grace, its workers orphaned).
    out = tmp_path / "out"
    out.mkdir()
    (out / "ssp").write_text("not a folder")
    marker = f"SYNCFMU_TEST_MARKER={uuid.uuid4()}".encode()
    done = commands.run([REPO / "target" / "release" / "syncfmu", "reproduce", "--out", out], expect=1,
                        env=dict(os.environ, SYNCFMU_TEST_MARKER=marker.decode().split("=", 1)[1]),
                        preexec_fn=lambda: signal.signal(signal.SIGINT, sigint))
    assert f"{out / 'ssp'}" in done.stderr, done.stderr
    # The interrupt stopped it: it was not killed after its grace.
    assert "did not stop within" not in done.stderr, done.stderr

    def left() -> list[str]:
        """The processes alive with the marker: their pids."""
        pids = []
        for environ in pathlib.Path("/proc").glob("[0-9]*/environ"):
            try:
                if marker in environ.read_bytes().split(b"\0"):
                    pids.append(environ.parent.name)
            except OSError:  # gone meanwhile
                pass
        return pids

    # reproduce waits for the interrupted campaign: nothing of it is left to write out/campaign/.
    assert left() == [], "processes of the campaign outlived reproduce"
    assert not (out / "campaign" / "report.html").exists(), "the campaign ran to its end"
