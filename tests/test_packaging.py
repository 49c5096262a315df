"""Packaging with a gain file: the controller's binary, its modelDescription.xml and its GUID come from one
compilation (the packager asks the freshly built binary for its own description), so another gain file gives
another description and a binary that starts with that gain."""

import json
import zipfile

import pytest

import commands
from conftest import DIST, REPO, unzipped
from syncfmu import Instance, load_gains

SYNCFMU = REPO / "target" / "release" / "syncfmu"
GAINS = ["k1", "k2", "k3"]


@pytest.fixture(scope="module")
def paper_controller(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper-fmus")
    commands.run([SYNCFMU, "package", "--gains", REPO / "tools/gains/paper.json", "--out", out])
    return unzipped("SyncController", out, path=out / "SyncController.fmu")


def test_the_description_starts_with_the_gain_file_and_names_a_new_guid(paper_controller, controller):
    starts = {v.name: float(v.start) for v in paper_controller.description.modelVariables if v.name in GAINS}
    assert [starts[k] for k in GAINS] == load_gains("paper")["k"]
    assert paper_controller.description.guid != controller.description.guid


def test_the_binary_starts_with_the_same_gain(paper_controller):
    # fmi2Instantiate checks the GUID against the binary's own: it accepts this description's.
    c = Instance(paper_controller, "paper")
    c.initialize()
    assert c.get(*GAINS) == load_gains("paper")["k"]


def test_the_gain_file_travels_with_the_fmu(paper_controller):
    with zipfile.ZipFile(paper_controller.path) as z:
        carried = z.read("documentation/gains.json")
    assert carried == (REPO / "tools/gains/paper.json").read_bytes()
    assert json.loads(carried)["k"] == load_gains("paper")["k"]


def test_the_shipped_fmus_carry_their_binarys_description(fmus):
    # dist/ was packaged with the default gain: its XML is the golden copy, byte for byte.
    for identifier in fmus:
        with zipfile.ZipFile(DIST / f"{identifier}.fmu") as z:
            golden = (REPO / "modelDescription" / f"{identifier}.xml").read_text()
            assert z.read("modelDescription.xml").decode() == golden, identifier
