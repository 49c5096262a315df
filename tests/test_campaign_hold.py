"""The hold of u as a campaign axis (tools/campaign/spec.py `axes.hold_order`, docs/campaign.md): every row
reruns alone through `syncfmu simulate --hold-order` bit for bit, the fmpy engine gives the Rust engine's rows
at every order, a campaign without the axis keeps its fingerprint, and bad values name the field."""

import pandas as pd
import pytest

from conftest import DIST
from syncfmu.campaign import run as running
from syncfmu.campaign import spec
from test_campaign import SYNCFMU, assert_each_row_reruns_alone, need_binaries, write_campaign

HOLDS = """
name = "holds"
scenario = "s1"
duration = 2.0
batch_size = 2
[cases]
per_cell = 2
first_seed = 3
[axes]
gains = ["default"]
comm_step = [0.02]
radius = [300]
law = ["random"]
hold_order = [0, 2, 6, "omsimulator"]
"""


def test_hold_orders_through_the_campaign_rerun_alone_with_their_hold(tmp_path):
    need_binaries()
    campaign = spec.load(write_campaign(tmp_path, HOLDS))
    counts = running.run(campaign, tmp_path / "dataset", workers=2, fmus_dir=DIST, syncfmu=SYNCFMU, progress=False)
    assert counts["rows"] == campaign.n_cases == 4 * 2
    rows = pd.read_parquet(tmp_path / "dataset")
    # Each cell's hold reached the master: the order passed (the declared one for OMSimulator's) and alone.
    by_cell = {c.index: c.hold_order for c in campaign.cells()}
    for row in rows.to_dict("records"):
        hold = by_cell[row["cell"]]
        assert row["hold_alone"] == (hold == "omsimulator")
        assert row["hold_order"] == (6 if hold == "omsimulator" else hold)
    # The orders give other runs of the same starts.
    finals = rows.pivot_table(index="seed", columns="cell", values="final_e_norm")
    assert finals.nunique(axis=1).min() == len(campaign.cells())
    assert_each_row_reruns_alone(rows, tmp_path)


def test_the_fmpy_engine_gives_the_rust_engines_rows_at_every_order(tmp_path):
    need_binaries()
    text = HOLDS.replace('hold_order = [0, 2, 6, "omsimulator"]', "hold_order = [0, 3]")
    rows = {}
    for engine in ("rust", "fmpy"):
        campaign = spec.load(write_campaign(tmp_path, text.replace('scenario = "s1"',
                                                                   f'scenario = "s1"\nengine = "{engine}"')))
        running.run(campaign, tmp_path / engine, workers=2, fmus_dir=DIST, syncfmu=SYNCFMU, progress=False)
        rows[engine] = pd.read_parquet(tmp_path / engine).sort_values("id").reset_index(drop=True)
    rust, fmpy = rows["rust"], rows["fmpy"]
    assert sorted(rust.hold_order.unique()) == [0, 3]
    for column in rust.columns:
        if column != "wall_time_s":
            assert rust[column].equals(fmpy[column]), column


def test_a_campaign_without_the_axis_keeps_its_fingerprint(tmp_path):
    without = HOLDS.replace('hold_order = [0, 2, 6, "omsimulator"]\n', "")
    plain = spec.load(write_campaign(tmp_path, without, "plain.toml"))
    zero = spec.load(write_campaign(tmp_path, without + "hold_order = [0]\n", "zero.toml"))
    held = spec.load(write_campaign(tmp_path, HOLDS, "held.toml"))
    assert "hold_order" not in plain.identity()["axes"]
    assert plain.fingerprint() == zero.fingerprint() != held.fingerprint()
    assert [c.hold_order for c in held.cells()] == [0, 2, 6, "omsimulator"]
    assert "hold_order" not in plain.case(plain.cells()[0], 3)
    assert held.case(held.cells()[3], 3)["hold_order"] == "omsimulator"


@pytest.mark.parametrize("value,message", [
    ("[-1]", 'field "axes.hold_order[0]" = -1: an order (0, 1, ...)'),
    ('[1, "fast"]', "field \"axes.hold_order[1]\" = 'fast'"),
    ("[1, 1]", 'field "axes.hold_order": repeated values'),
    ("[]", 'field "axes.hold_order": a non-empty list'),
    ("[true]", 'field "axes.hold_order[0]" = True'),
])
def test_bad_hold_orders_name_the_field(tmp_path, value, message):
    text = HOLDS.replace('[0, 2, 6, "omsimulator"]', value)
    with pytest.raises(spec.CampaignError, match=None) as e:
        spec.load(write_campaign(tmp_path, text))
    assert message in str(e.value), str(e.value)


def test_the_fmpy_engine_refuses_omsimulators_hold_by_field(tmp_path):
    text = HOLDS.replace('scenario = "s1"', 'scenario = "s1"\nengine = "fmpy"')
    with pytest.raises(spec.CampaignError) as e:
        spec.load(write_campaign(tmp_path, text))
    assert 'field "axes.hold_order"' in str(e.value) and "imitation of OMSimulator" in str(e.value)
