"""Monte-Carlo campaigns on Dask (syncfmu.campaign, docs/campaign.md).

- A tiny campaign on a LocalCluster: every row equals its case run alone through `syncfmu simulate` (the
  command the report prints), bit for bit, with the figures recomputed here from the simulate CSV by
  their definitions (first time e_norm < 1e-3 and < 1e-6, final and largest e_norm, steps, diverged and
  when); each case exactly once, and each case's inputs those its seed draws.
- The step policies (fixed, certified, adaptive) through a campaign: every row equals `syncfmu simulate
  --step-policy` of its case, bit for bit; a policy without the gain's h*(c) table is refused by field.
- The fmpy engine: a campaign through syncfmu.cosim's master gives the Rust engine's rows, every column but
  the wall time, diverged and failed-step runs included.
- Resume: a worker process killed mid-campaign, and the whole run interrupted and run again: the dataset
  holds every case once.
- Bad campaign files name the field.
- A real `dask scheduler` and `dask worker` as separate processes on 127.0.0.1.
Kept small (2 cores): a few dozen cases of 1-8 s of S1 each."""

import contextlib
import html
import json
import math
import os
import pathlib
import shutil
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pyarrow.csv
import pytest

import commands
from conftest import DIST, GAINS, REPO
from syncfmu.campaign import report, spec
from syncfmu.campaign import run as running

SYNCFMU = REPO / "target" / "release" / "syncfmu"

TINY = """
name = "tiny"
scenario = "s1"
duration = 8.0
batch_size = 3
[cases]
per_cell = 3
first_seed = 5
[axes]
gains = ["default", "paper"]
comm_step = [0.002, 0.02]
radius = [5, 300]
law = ["scenario", "random", "constant"]
[law.random]
sample_period = 0.25
"""


def need_binaries():
    if not SYNCFMU.exists():
        pytest.fail(f"{SYNCFMU} is missing: tools/scripts/test.sh builds it with cargo test --release")
    for name in ("UnifiedChaoticSystem", "SyncController", "SwitchingLaw"):
        if not (DIST / f"{name}.fmu").is_file():
            pytest.fail(f"{DIST}/{name}.fmu is missing: run `cargo syncfmu package` first")


def write_campaign(tmp_path, text, name="campaign.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """The tiny campaign run once on the default LocalCluster (2 workers here)."""
    need_binaries()
    tmp = tmp_path_factory.mktemp("tiny")
    campaign = spec.load(write_campaign(tmp, TINY))
    environ = dict(os.environ)
    counts = running.run(campaign, tmp / "dataset", workers=2, fmus_dir=DIST, syncfmu=SYNCFMU, progress=False)
    # Dask's nanny sets OPENBLAS_NUM_THREADS=1 and others in this process to spawn its workers; the campaign
    # restores them, so what runs here later (a gain design's BLAS) is not changed by having run a campaign.
    assert dict(os.environ) == environ
    return campaign, tmp / "dataset", counts


def figures_from_csv(csv, stopped_early):
    """The batch mode's figures of one run, from the definitions (docs/campaign.md) applied to its CSV."""
    t, e = csv["time"].to_numpy(), csv["e_norm"].to_numpy()

    def first_below(level):
        hits = np.flatnonzero(e < level)
        return float(t[hits[0]]) if len(hits) else None

    diverged = stopped_early or math.isnan(e[-1])
    return {"first_below_1e3": first_below(1e-3), "first_below_1e6": first_below(1e-6),
            "final_e_norm": float(e[-1]), "max_e_norm": float(np.nanmax(e)), "steps": len(t) - 1,
            "diverged": diverged, "diverged_at": float(t[-1]) if diverged else None,
            "synchronized": (not diverged) and e[-1] < 1e-6}


def same(a, b) -> bool:
    """Equal, bit for bit; None and NaN both mean 'no value'."""
    none = lambda x: x is None or (isinstance(x, float) and math.isnan(x))  # noqa: E731
    if none(a) or none(b):
        return none(a) and none(b)
    return a == b


def read_csv(path) -> pd.DataFrame:
    """A simulate CSV, every float read back exactly (shortest round-trip text; pyarrow parses with
    fast_float, correctly rounded)."""
    return pyarrow.csv.read_csv(path).to_pandas()


def assert_each_row_reruns_alone(rows: pd.DataFrame, tmp_path):
    """Every row equals its case run alone through `syncfmu simulate` with the command the report prints
    (step policy included), bit for bit: the figures recomputed from the simulate CSV by their definitions."""
    for row in rows.to_dict("records"):
        out = tmp_path / f"case{row['id']}"
        done = commands.run([SYNCFMU, *report.rerun_args(row), "--out", out, "--fmus", DIST])
        (csv_path,) = out.glob("*.csv")
        csv = read_csv(csv_path)
        if row["step_policy"] == "fixed":
            stopped_early = len(csv) < round(row["duration"] / row["comm_step"]) + 1
        else:  # variable steps end at the duration (tools/src/cosim/master.rs: run_with)
            stopped_early = csv["time"].iloc[-1] < row["duration"] * (1 - 1e-12)
        figures = figures_from_csv(csv, stopped_early=stopped_early)
        for name, value in figures.items():
            assert same(value, row[name]), (row["id"], name, value, row[name], report.rerun_command(row))
        envelope = done.stdout.split("certified envelope: ")[1].split()[0]
        expected = {True: "held", False: "exceeded", None: "not"}[row["envelope_held"]]
        assert envelope == expected, (row["id"], done.stdout)
        policy = done.stdout.split("step policy ")[1].split(":")[0]
        assert policy == row["step_policy"], (row["id"], done.stdout)


def test_tiny_campaign_rows_equal_simulate_case_by_case(tiny, tmp_path):
    campaign, dataset, counts = tiny
    rows = pd.read_parquet(dataset)
    n = 2 * 2 * 2 * 3 * 3
    assert campaign.n_cases == n and counts["rows"] == n and counts["ran"] == counts["batches"] == n // 3
    # Each case exactly once, with the inputs its cell and seed draw.
    assert sorted(rows.id) == list(range(n))
    assert not rows.duplicated(["cell", "seed"]).any()
    for cell in campaign.cells():
        for seed in range(5, 8):
            case = campaign.case(cell, seed)
            row = rows[rows.id == case["id"]].iloc[0]
            assert (row.gains, row.comm_step, row.radius, row.law_kind, row.seed) == (
                cell.gains, cell.comm_step, cell.radius, cell.law, seed)
            assert [row.slave_x0, row.slave_y0, row.slave_z0] == case["slave_ic"]
            r = math.dist([row.slave_x0, row.slave_y0, row.slave_z0], [row.master_x0, row.master_y0, row.master_z0])
            assert abs(r - cell.radius) <= 1e-12 * cell.radius
    # Every outcome occurs: synchronized, diverged (the paper's gain at 20 ms), and neither.
    assert rows.synchronized.any() and rows.diverged.any()
    assert_each_row_reruns_alone(rows, tmp_path)


# The step policies on a short S1 (1 s at h = 3 ms): R = 80 starts the error above the h*(c) table's
# attractor scale (50), where adaptive steps as certified does, R = 2 below it, where adaptive is fixed.
POLICIES = """
name = "policies"
scenario = "s1"
duration = 1.0
batch_size = 2
[cases]
per_cell = 2
first_seed = 3
[axes]
gains = ["default", "paper"]
step_policy = ["fixed", "certified", "adaptive"]
comm_step = [0.003]
radius = [2, 80]
law = ["random"]
"""


def test_step_policies_through_the_campaign_equal_simulate_with_the_step_policy(tmp_path):
    need_binaries()
    campaign = spec.load(write_campaign(tmp_path, POLICIES))
    counts = running.run(campaign, tmp_path / "dataset", workers=2, fmus_dir=DIST, syncfmu=SYNCFMU, progress=False)
    assert counts["rows"] == campaign.n_cases == 2 * 3 * 2 * 2
    rows = pd.read_parquet(tmp_path / "dataset")
    assert sorted(rows.step_policy.unique()) == ["adaptive", "certified", "fixed"]
    # The policy reached the master: the certified steps (h*(c) <= 2.4 ms) are shorter than 3 ms, so a
    # certified run takes more steps than the fixed run of the same case; adaptive does where R > 50.
    steps = rows.pivot_table(index=["gains", "radius", "seed"], columns="step_policy", values="steps")
    assert (steps.certified > steps.fixed).all()
    far = steps.xs(80.0, level="radius")
    assert (far.adaptive > far.fixed).all()
    assert_each_row_reruns_alone(rows, tmp_path)
    # The report: a heat map per gain and policy, and each pair's P(sync) and median steps from the rows.
    text = report.write(tmp_path / "dataset", tmp_path / "report").read_text()
    for (g, policy), part in rows.groupby(["gains", "step_policy"]):
        assert (f"<td>{g}</td><td>{policy}</td><td>{len(part)}</td><td>{part.synchronized.mean():.3f}</td>"
                f"<td>{part.diverged.mean():.3f}</td><td>{part.steps.median():,.0f}</td>") in text, (g, policy)


def test_the_report_shows_p_sync_and_the_worst_cases_with_their_rerun_command(tiny, tmp_path):
    campaign, dataset, _ = tiny
    page = report.write(dataset, tmp_path / "report", back="../report.html")
    text = page.read_text()
    # A title, a link back, the dataset named relative to the page, the cases' duration.
    assert "<title>Campaign tiny: how often S1 synchronizes</title>" in text and "href='../report.html'" in text
    assert str(dataset.resolve()) not in text
    assert f"<code>{os.path.relpath(dataset.resolve(), (tmp_path / 'report').resolve())}</code>" in text
    assert "Each case runs 8 s of scenario S1" in text
    for png in ("p_sync.png", "sync_times.png"):
        assert (tmp_path / "report" / png).stat().st_size > 1000 and f"src='{png}'" in text
    rows = pd.read_parquet(dataset)
    # P(sync) per gain, from the rows themselves.
    for g in ("default", "paper"):
        p = rows[rows.gains == g].synchronized.mean()
        assert f"<td>{g}</td><td>fixed</td><td>36</td><td>{p:.3f}</td>" in text, g
    # Every case that neither synchronized nor diverged is counted.
    unsettled = rows[~rows.synchronized & ~rows.diverged]
    assert f"<p>{len(unsettled)} of {len(rows)} cases ran to the end" in text
    # The nearest divergence of each group is listed with the command that reruns it.
    failed = rows[rows.diverged].sort_values(["radius", "comm_step", "id"])
    first = failed.groupby(["gains", "step_policy", "law_kind"]).head(1)
    for row in first.to_dict("records"):
        assert html.escape(report.rerun_command(row)) in text, row["id"]


def test_the_report_command_writes_beside_the_dataset_which_stays_readable(tiny, tmp_path):
    # `syncfmu-campaign report DATASET` without --out: the page goes to DATASET-report, and the dataset
    # still reads as one with pandas (a report folder inside it made read_parquet fail).
    _, dataset, _ = tiny
    copy = tmp_path / "dataset"
    shutil.copytree(dataset, copy)
    rows = len(pd.read_parquet(copy))
    script = pathlib.Path(sys.executable).parent / "syncfmu-campaign"
    done = commands.run([script, "report", copy], cwd=tmp_path)
    assert (tmp_path / "dataset-report" / "report.html").is_file(), done.stdout
    assert len(pd.read_parquet(copy)) == rows


def test_a_finished_campaign_runs_nothing_again(tiny):
    campaign, dataset, _ = tiny
    before = {p.name: p.stat().st_mtime_ns for p in dataset.glob("part-*.parquet")}
    counts = running.run(campaign, dataset, workers=1, fmus_dir=DIST, syncfmu=SYNCFMU, progress=False)
    assert counts["ran"] == 0 and counts["already_done"] == counts["batches"] and counts["rows"] == campaign.n_cases
    assert {p.name: p.stat().st_mtime_ns for p in dataset.glob("part-*.parquet")} == before


def test_a_dataset_refuses_another_campaign(tiny, tmp_path):
    _, dataset, _ = tiny
    other = spec.load(write_campaign(tmp_path, TINY.replace("first_seed = 5", "first_seed = 6")))
    with pytest.raises(running.DatasetError, match="holds another campaign"):
        running.run(other, dataset, workers=1, fmus_dir=DIST, syncfmu=SYNCFMU, progress=False)
    # The same cases through the other master: one dataset holds one engine's rows.
    other = spec.load(write_campaign(tmp_path, TINY.replace('name = "tiny"', 'name = "tiny"\nengine = "fmpy"')))
    with pytest.raises(running.DatasetError, match="holds another campaign"):
        running.run(other, dataset, workers=1, fmus_dir=DIST, syncfmu=SYNCFMU, progress=False)


# Enough batches of ~0.2 s each that a worker can be killed, and the run interrupted, while some are left.
# Long enough that the work left after the third part takes seconds: the workers compute ahead of the
# client, and a campaign of a few short batches could finish between the third part and the signal.
RESUMABLE = TINY.replace('name = "tiny"', 'name = "resumable"').replace("duration = 8.0", "duration = 10.0").replace(
    'law = ["scenario", "random", "constant"]', 'law = ["random"]').replace("per_cell = 3", "per_cell = 36")


def start_campaign(path, dataset):
    return subprocess.Popen([sys.executable, "-m", "syncfmu.campaign", "run", str(path), "--out", str(dataset), "--workers",
                             "2", "--fmus", str(DIST), "--syncfmu", str(SYNCFMU), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            # A shell runs background jobs with SIGINT ignored, and the child would inherit
                            # that (CI may run the suite so): Ctrl-C must reach the campaign as it would a user's.
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def wait_for_parts(dataset, count, process, timeout=120):
    deadline = time.monotonic() + timeout
    while len(list(dataset.glob("part-*.parquet"))) < count:
        assert process.poll() is None, commands.explain(process.args, process.returncode, *process.communicate())
        assert time.monotonic() < deadline, "the campaign made no progress"
        time.sleep(0.05)


def stop(process):
    """Kills the campaign if it still runs; its streams go to the test's output (shown if the test fails)."""
    if process.poll() is None:
        process.kill()
    out, err = process.communicate(timeout=30)
    print(commands.explain(process.args, process.returncode, out, err))


@contextlib.contextmanager
def campaign_under_way(tmp_path, parts):
    """The resumable campaign started as a user starts it, once `parts` of its batches are written: (the
    campaign, its dataset folder, the process); the process is killed if the test leaves it running."""
    need_binaries()
    path = write_campaign(tmp_path, RESUMABLE)
    dataset = tmp_path / "dataset"
    process = start_campaign(path, dataset)
    try:
        wait_for_parts(dataset, parts, process)
        yield spec.load(path), dataset, process
    finally:
        stop(process)


def test_killing_a_worker_mid_campaign_loses_no_case_and_runs_none_twice(tmp_path):
    import psutil
    with campaign_under_way(tmp_path, 2) as (campaign, dataset, process):
        workers = [c for c in psutil.Process(process.pid).children()
                   if "multiprocessing" in " ".join(c.cmdline()) and "resource_tracker" not in " ".join(c.cmdline())]
        assert workers, "no worker process found"
        workers[0].kill()
        assert len(list(dataset.glob("part-*.parquet"))) < len(campaign.batches()), "killed mid-campaign"
        commands.finish(process, timeout=300)
    left = len(campaign.batches()) - len(list(dataset.glob("part-*.parquet")))
    assert left == 0
    rows = pd.read_parquet(dataset)
    assert sorted(rows.id) == list(range(campaign.n_cases))


def test_an_interrupted_campaign_resumes_where_it_stopped(tmp_path):
    with campaign_under_way(tmp_path, 3) as (campaign, dataset, process):
        process.send_signal(signal.SIGINT)
        out, err = commands.finish(process, expect=130, timeout=60)
    assert "run the same command again to resume" in err
    done = len(list(dataset.glob("part-*.parquet")))
    total = len(campaign.batches())
    assert 3 <= done < total
    assert not list(dataset.glob(".*.tmp")), "no half-written file is left behind"
    counts = running.run(campaign, dataset, workers=2, fmus_dir=DIST, syncfmu=SYNCFMU, progress=False)
    assert counts["already_done"] == done and counts["ran"] == total - done
    rows = pd.read_parquet(dataset)
    assert sorted(rows.id) == list(range(campaign.n_cases))


@pytest.mark.parametrize("edit,field", [
    (("[axes]", "[axes]\nspeed = [1, 2]"), 'field "axes.speed": unknown axis'),
    (("radius = [5, 300]", "radius = [5, -300]"), 'field "axes.radius[1]" = -300 must be a positive number'),
    (("radius = [5, 300]", "radius = []"), 'field "axes.radius": the list is empty'),
    (("radius = [5, 300]", "radius = {from = 100, to = 10, count = 3}"), 'field "axes.radius": the range is empty'),
    (("radius = [5, 300]", "radius = {from = 10, to = 100, count = 0}"), 'field "axes.radius.count" = 0: the range is empty'),
    (("comm_step = [0.002, 0.02]", "comm_step = [0.0, 0.02]"), 'field "axes.comm_step[0]" = 0.0 must be a positive'),
    (("per_cell = 3", "per_cell = 0"), 'field "cases.per_cell" = 0: the seed range is empty'),
    (('law = ["scenario", "random", "constant"]', 'law = ["sine"]'), 'field "axes.law[0]" = \'sine\' is not known'),
    (('gains = ["default", "paper"]', 'gains = ["default", "nonesuch"]'), 'field "axes.gains[1]" = \'nonesuch\''),
    (('name = "tiny"', 'name = "tiny"\nstep_policy = ["fixed"]'), 'field "step_policy": unknown'),
    (("per_cell = 3", "per_cell = 3\nseeds = 4"), 'field "cases.seeds": unknown'),
    (('[axes]', '[axes]\nstep_policy = ["largest"]'), 'field "axes.step_policy[0]" = \'largest\' is not known'),
    (('name = "tiny"', 'name = "tiny"\nengine = "julia"'), 'field "engine" = \'julia\': one of rust, fmpy'),
    (('scenario = "s1"', 'scenario = "s99"'), 'field "scenario" = \'s99\': no such scenario'),
    (("sample_period = 0.25", "sample_period = -1"), 'field "law.random.sample_period" = -1 must be'),
])
def test_bad_campaign_files_name_the_field(tmp_path, edit, field):
    old, new = edit
    assert old in TINY
    path = write_campaign(tmp_path, TINY.replace(old, new, 1))
    with pytest.raises(spec.CampaignError) as e:
        spec.load(path)
    assert str(e.value).startswith(f"campaign {path}: ") and field in str(e.value), str(e.value)


# Both engines on a small campaign: both gains and step policies, S1 for 6 s from R = 3 (certified steps
# are many and the fmpy master is ~30x slower per step than the Rust one), synchronized and diverged runs.
ENGINES = """
name = "engines"
scenario = "s1"
duration = 6.0
batch_size = 4
[cases]
per_cell = 2
first_seed = 5
[axes]
gains = ["default", "paper"]
step_policy = ["fixed", "certified"]
comm_step = [0.002, 0.02]
radius = [3]
law = ["random", "constant"]
"""


# Runs that end in a failed step: the slave started 1e5 and 1e6 away, no divergence limit, until the plant
# refuses a step (fmi2Discard).
FAILING = """
name = "failing"
scenario = "s1"
duration = 12.0
stop_above = 1e300
[cases]
per_cell = 1
[axes]
gains = ["default", "paper"]
comm_step = [0.02, 0.04]
radius = [1e5, 1e6]
"""


@pytest.mark.parametrize("text", [ENGINES, FAILING], ids=["engines", "failing"])
def test_the_fmpy_engine_gives_the_rust_engines_rows(tmp_path, text):
    """The fmpy master (syncfmu.cosim, run in the workers) and the Rust master (syncfmu batch) agree bit for
    bit, so every column of every row is equal but the case's wall time, which is each master's own; why a
    run stopped is written in the same words."""
    need_binaries()
    rows = {}
    for engine in ("rust", "fmpy"):
        campaign = spec.load(write_campaign(tmp_path, text.replace('scenario = "s1"',
                                                                   f'scenario = "s1"\nengine = "{engine}"')))
        assert campaign.engine == engine
        dataset = tmp_path / engine
        counts = running.run(campaign, dataset, workers=2, fmus_dir=DIST, syncfmu=SYNCFMU, progress=False)
        assert counts["rows"] == campaign.n_cases
        assert json.loads((dataset / running.MANIFEST).read_text())["campaign"].get("engine", "rust") == engine
        rows[engine] = pd.read_parquet(dataset).sort_values("id").reset_index(drop=True)
    rust, fmpy = rows["rust"], rows["fmpy"]
    assert list(rust.columns) == list(fmpy.columns)
    if text is ENGINES:
        assert len(rust) == 32 and rust.synchronized.any() and (rust.step_policy == "certified").any()
        assert rust.stopped.str.endswith(": diverged").any()
    else:
        assert rust.stopped.str.contains(r"^slave: fmi2DoStep at t = [0-9.]+ failed: Discard$").all()
    for column in rust.columns:
        if column == "wall_time_s":
            continue
        for i, (a, b) in enumerate(zip(rust[column], fmpy[column])):
            assert same(a, b), (column, int(rust.id[i]), a, b)
    assert (rust.wall_time_s != fmpy.wall_time_s).any()


def test_a_step_policy_needs_every_gains_h_star_table_and_names_the_field(tmp_path):
    """certified and adaptive step by the gain file's sampled_certificate; a gain without one is named."""
    gain = json.loads((GAINS / "default.json").read_text())
    del gain["sampled_certificate"]
    uncertified = tmp_path / "uncertified.json"
    uncertified.write_text(json.dumps(gain))
    text = TINY.replace('gains = ["default", "paper"]', f'gains = ["paper", "{uncertified}"]')
    spec.load(write_campaign(tmp_path, text))  # the fixed policy needs no table
    for policy in ("certified", "adaptive"):
        path = write_campaign(tmp_path, text.replace("[axes]", f'[axes]\nstep_policy = ["fixed", "{policy}"]'))
        with pytest.raises(spec.CampaignError) as e:
            spec.load(path)
        assert (f'field "axes.step_policy[1]" = \'{policy}\' needs the h*(c) table of every gain, and '
                f'axes.gains[1] = \'{uncertified}\' has none: gain file {uncertified} has no field '
                '"sampled_certificate"') in str(e.value), str(e.value)


def test_the_command_line_names_the_file_and_field_and_exits_non_zero(tmp_path):
    path = write_campaign(tmp_path, TINY.replace("radius = [5, 300]", "radius = [-5]"))
    done = commands.run([sys.executable, "-m", "syncfmu.campaign", "run", path, "--out", tmp_path / "d"], expect=1)
    assert f"campaign: error: campaign {path}: field \"axes.radius[0]\" = -5 must be a positive number" in done.stderr
    assert not (tmp_path / "d").exists()


def test_the_built_in_campaigns_by_name_and_the_console_script(tmp_path):
    for name in ["small", "roa", "policies"]:
        by_name = spec.load(name)
        assert by_name.path == spec.EXAMPLES / f"{name}.toml" and by_name.name == name
        assert by_name.fingerprint() == spec.load(spec.EXAMPLES / f"{name}.toml").fingerprint()
    assert spec.load("roa").n_cases == 11200  # README: the standing campaign's runs
    # A name that is neither a file nor a built-in campaign is refused by name, by the console script too.
    with pytest.raises(spec.CampaignError, match="campaign nothing: No such file"):
        spec.load("nothing")
    script = pathlib.Path(sys.executable).parent / "syncfmu-campaign"
    done = commands.run([script, "run", "nothing"], cwd=tmp_path, expect=1)
    assert "campaign: error: campaign nothing: No such file" in done.stderr, done.stderr


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_real_scheduler_and_worker_as_separate_processes(tmp_path):
    """`dask scheduler` and `dask worker` on 127.0.0.1, as on a cluster; the FMUs travel with the campaign."""
    from distributed import Client
    need_binaries()
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    logs = open(tmp_path / "dask.log", "w")
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", str(port), "--no-dashboard"], stdout=logs, stderr=logs)
    worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--host", "127.0.0.1",
                               "--nworkers", "1", "--nthreads", "1", "--no-dashboard"], stdout=logs, stderr=logs)
    try:
        with Client(address, timeout=60) as client:
            client.wait_for_workers(1, timeout=60)
        path = write_campaign(tmp_path, TINY.replace('law = ["scenario", "random", "constant"]', 'law = ["random"]'))
        campaign = spec.load(path)
        counts = running.run(campaign, tmp_path / "dataset", scheduler=address, fmus_dir=DIST, syncfmu=SYNCFMU,
                             progress=False)
        assert counts["ran"] == counts["batches"] and counts["rows"] == campaign.n_cases
        rows = pd.read_parquet(tmp_path / "dataset")
        assert sorted(rows.id) == list(range(campaign.n_cases))
        assert rows.steps.min() > 0
        # The fmpy engine on the same worker process (it imports the installed syncfmu there).
        campaign.engine = "fmpy"
        running.run(campaign, tmp_path / "fmpy", scheduler=address, fmus_dir=DIST, syncfmu=SYNCFMU, progress=False)
        fmpy = pd.read_parquet(tmp_path / "fmpy").sort_values("id").reset_index(drop=True)
        rows = rows.sort_values("id").reset_index(drop=True)
        for column in ("steps", "final_e_norm", "max_e_norm", "first_below_1e6", "diverged_at", "stopped"):
            assert all(same(a, b) for a, b in zip(rows[column], fmpy[column])), column
    finally:
        for p in (worker, scheduler):
            p.terminate()
        for p in (worker, scheduler):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        logs.close()
        # The scheduler's and the worker's messages, shown if the test fails.
        print((tmp_path / "dask.log").read_text())


def test_a_failing_batch_stops_the_campaign_naming_the_batch_and_writes_nothing(tmp_path):
    need_binaries()
    campaign = spec.load(write_campaign(tmp_path, TINY.replace("per_cell = 3", "per_cell = 1")))
    with pytest.raises(running.DatasetError, match=r"batch c\d{5}-s5-6 \(gains=\w+ .*\) failed: syncfmu batch failed "
                                                    r"\(exit 1\)"):
        running.run(campaign, tmp_path / "dataset", workers=1, fmus_dir=DIST, syncfmu="/bin/false", progress=False)
    assert not list((tmp_path / "dataset").glob("*part-*"))
