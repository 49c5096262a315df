"""`syncfmu ssp`: each paper scenario as an SSP 1.0 archive (docs/ssp.md). The references are the SSP 1.0
XML schemas that fmpy ships, fmpy's SSP reader, the scenario's TOML file and gain file (read here, not
through the writer), and the TOML run of the fmpy master."""

import json
import os
import shutil
import tomllib
import zipfile

import numpy as np
import pytest
from fmpy.ssp import ssd as fmpy_ssd
from fmpy.ssp.simulation import simulate_ssp
from lxml import etree

import commands
from conftest import DIST, GAINS, REPO, SCENARIOS
from syncfmu import FIELDS, all_scenarios, load_scenario, run, ssp

SYNCFMU = REPO / "target" / "release" / "syncfmu"
SCHEMAS = os.path.join(os.path.dirname(fmpy_ssd.__file__), "schema")


@pytest.fixture(scope="session")
def archives(tmp_path_factory):
    """Every scenario as an archive, written by the command line from the FMUs under test."""
    if not SYNCFMU.exists():
        pytest.fail(f"{SYNCFMU} is missing: tools/scripts/test.sh builds it with cargo test --release")
    out = tmp_path_factory.mktemp("ssp")
    for name in all_scenarios():
        commands.run([SYNCFMU, "ssp", name, "--fmus", DIST, "--out", out / f"{name}.ssp"])
    return out


def ssd_root(path):
    return etree.fromstring(zipfile.ZipFile(path).read("SystemStructure.ssd"))


def schema_errors(root) -> list[str]:
    """The SSD against the SSP 1.0 schema, and each inline parameter set against the SSV schema (the SSD
    schema lets ssd:ParameterValues hold any element, unchecked: XML Schema 1.0 cannot say more)."""
    errors = []
    ssd_schema = etree.XMLSchema(file=os.path.join(SCHEMAS, "SystemStructureDescription.xsd"))
    if not ssd_schema.validate(etree.ElementTree(root)):
        errors += [str(e) for e in ssd_schema.error_log]
    ssv_schema = etree.XMLSchema(file=os.path.join(SCHEMAS, "SystemStructureParameterValues.xsd"))
    sets = root.findall(".//ssd:ParameterValues/*", ssp.NS)
    for s in sets:
        if s.tag != "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}ParameterSet":
            errors.append(f"not an ssv:ParameterSet: {s.tag}")
        elif not ssv_schema.validate(etree.ElementTree(s)):
            errors += [str(e) for e in ssv_schema.error_log]
    if len(sets) != 4:
        errors.append(f"{len(sets)} parameter sets, not one per component")
    return errors


@pytest.mark.parametrize("name", all_scenarios())
def test_the_system_structure_is_valid_ssp_1_0(archives, name):
    assert schema_errors(ssd_root(archives / f"{name}.ssp")) == []


def test_the_schema_check_catches_an_invalid_document(archives):
    root = ssd_root(archives / "s1.ssp")
    system = root.find("ssd:System", ssp.NS)
    system.append(system.find("ssd:Elements", ssp.NS))  # Elements after Annotations: out of order
    root.find(".//ssv:Real", {"ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}).set("value", "x")
    errors = schema_errors(root)
    assert any("Elements" in e for e in errors) and any("'x'" in e for e in errors), errors


OMS = "{https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd}"
SSC = "{http://ssp-standard.org/SSP1/SystemStructureCommon}"
SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"


def oms_information(holder):
    """The oms:SimulationInformation of an element's OMSimulator annotation, or None where OMSimulator would
    warn "Wrong/deprecated content detected": it takes the first ssd:Annotations/ssc:Annotation (an
    ssd:Annotation is the old, deprecated form) and, if of type org.openmodelica, needs oms:Annotations in
    it (Model::importFromSnapshot and Model::getSystemType, src/OMSimulatorLib/Model.cpp of
    OpenModelica/OMSimulator, read there: OMSimulator cannot be installed here)."""
    annotations = holder.find(f"{SSD}Annotations")
    annotation = None if annotations is None else annotations.find(f"{SSC}Annotation")
    if annotation is None or annotation.get("type") != "org.openmodelica":
        return None
    return annotation.find(f"{OMS}Annotations/{OMS}SimulationInformation")


def omsimulator_warnings(root) -> list[str]:
    """Where `oms_importFile` would warn, by OMSimulator's rules for an SSD of version 1.0 (its
    Model::importFromSnapshot, Model::getSystemType, Values::importFromSnapshot and Model::importSignalFilter):
    a DefaultExperiment or a system without its annotation, an inline parameter set outside
    ssd:ParameterValues, a signal filter that names no file (it logs an error) other than ".*"."""
    warnings = []
    if root.get("version") != "1.0":
        warnings.append(f"SSD version {root.get('version')}")
    experiment = root.find(f"{SSD}DefaultExperiment")
    if experiment is None or oms_information(experiment) is None:
        warnings.append("ssd:DefaultExperiment without ssc:Annotation/oms:Annotations/oms:SimulationInformation")
    elif oms_information(experiment).get("signalFilter") != ".*":
        warnings.append(f"signalFilter {oms_information(experiment).get('signalFilter')!r} names no file here")
    if oms_information(root.find(f"{SSD}System")) is None:
        warnings.append("ssd:System without ssc:Annotation/oms:Annotations/oms:SimulationInformation")
    for binding in root.iter(f"{SSD}ParameterBinding"):
        if binding.find("{http://ssp-standard.org/SSP1/SystemStructureParameterValues}ParameterSet") is not None:
            warnings.append("an ssv:ParameterSet directly in ssd:ParameterBinding")
    return warnings


@pytest.mark.parametrize("name", all_scenarios())
def test_omsimulator_reads_the_scenarios_step_and_tolerance_without_a_warning(archives, name):
    root = ssd_root(archives / f"{name}.ssp")
    assert omsimulator_warnings(root) == []
    with open(SCENARIOS / f"{name}.toml", "rb") as f:
        toml = tomllib.load(f)
    from fmpy import read_model_description
    plant = {v.name: v for v in read_model_description(str(DIST / "UnifiedChaoticSystem.fmu")).modelVariables}
    # The system's fixed-step master: the scenario's step, the plant's tolerance (OMSimulator passes it to
    # every fmi2SetupExperiment).
    master = oms_information(root.find(f"{SSD}System")).find(f"{OMS}FixedStepMaster")
    assert master.get("description") == "oms-ma"
    assert float(master.get("stepSize")) == toml["comm_step"]
    assert float(master.get("relativeTolerance")) == float(plant["rel_tol"].start)
    # The default experiment's: a result row at every communication point, in OMSimulator's own
    # <model>_res.mat (the model is named after the SSD), every signal, its default buffer of 10 rows.
    experiment = root.find(f"{SSD}DefaultExperiment")
    assert float(experiment.get("stopTime")) - float(experiment.get("startTime")) == toml["duration"]
    information = oms_information(experiment)
    assert float(information.get("loggingInterval")) == toml["comm_step"]
    assert root.get("name") == name and information.get("resultFile") == f"{name}_res.mat"
    assert information.get("bufferSize") == "10" and information.get("signalFilter") == ".*"


def test_the_omsimulator_check_sees_the_warning_of_issue_21(archives):
    """The archives before issue 21: no annotation in the DefaultExperiment (OMSimulator warned)."""
    root = ssd_root(archives / "s1.ssp")
    experiment = root.find(f"{SSD}DefaultExperiment")
    experiment.remove(experiment.find(f"{SSD}Annotations"))
    assert omsimulator_warnings(root) == [
        "ssd:DefaultExperiment without ssc:Annotation/oms:Annotations/oms:SimulationInformation"]
    assert schema_errors(root) == []  # valid SSP 1.0 all the same


@pytest.mark.parametrize("name", all_scenarios())
def test_fmpy_reads_back_the_scenario_the_gain_and_the_fmus(archives, name):
    path = archives / f"{name}.ssp"
    with open(SCENARIOS / f"{name}.toml", "rb") as f:
        toml = tomllib.load(f)
    k = json.loads((GAINS / f"{toml['gains']}.json").read_text())["k"]
    system = fmpy_ssd.read_ssd(str(path)).system  # fmpy validates against the SSD schema too
    assert [c.name for c in system.elements] == ["law", "master", "slave", "controller"]
    values = ssp.bindings(fmpy_ssd.read_ssd(str(path)), path)
    # Exactly the TOML's values, typed as the TOML has them (an integer law parameter stays an integer).
    assert values["law"] == toml["law"]
    assert all(type(values["law"][p]) is type(v) for p, v in toml["law"].items())
    assert [values["master"][v] for v in ["x0", "y0", "z0"]] == toml["master_ic"]
    assert [values["slave"][v] for v in ["x0", "y0", "z0"]] == toml["slave_ic"]
    assert [values["controller"][v] for v in ["k1", "k2", "k3"]] == k
    # The plants' tolerances: the packaged plant's own defaults, stated explicitly.
    from fmpy import read_model_description
    plant = {v.name: v for v in read_model_description(str(DIST / "UnifiedChaoticSystem.fmu")).modelVariables}
    for role in ["master", "slave"]:
        assert values[role]["rel_tol"] == float(plant["rel_tol"].start)
        assert values[role]["abs_tol"] == float(plant["abs_tol"].start)
    assert ssp.experiment(path) == (toml["duration"], toml["comm_step"])
    # The archive carries the FMUs under test, byte for byte, one file per model.
    with zipfile.ZipFile(path) as archive:
        names = sorted(archive.namelist())
        assert names == sorted(["SystemStructure.ssd"] + [c.source for c in system.elements if c.name != "slave"])
        for c in system.elements:
            assert archive.read(c.source) == (DIST / os.path.basename(c.source)).read_bytes(), c.source


@pytest.mark.parametrize("name", all_scenarios())
def test_the_archive_cosimulates_exactly_as_the_toml_scenario(simulate, archives, name):
    scenario = load_scenario(str(archives / f"{name}.ssp"))
    from_ssp = run(None, scenario)
    toml = load_scenario(name)
    from_toml = simulate(name, toml["gains"], toml["comm_step"])
    assert len(from_ssp) == len(from_toml) == int(round(toml["duration"] / toml["comm_step"])) + 1
    # The same FMUs, the same values, the same step: the same numbers, bit for bit.
    for field in FIELDS:
        assert np.array_equal(from_ssp[field], from_toml[field]), field
    shutil.rmtree(scenario["unzipdir"], ignore_errors=True)


def test_an_archive_wired_otherwise_is_refused_naming_the_connection(archives, tmp_path):
    source = archives / "s1.ssp"
    root = ssd_root(source)
    connections = root.find("ssd:System/ssd:Connections", ssp.NS)
    dropped = [c for c in connections if c.get("endConnector") == "u2"][0]
    connections.remove(dropped)
    broken = tmp_path / "broken.ssp"
    with zipfile.ZipFile(source) as a, zipfile.ZipFile(broken, "w") as b:
        for item in a.namelist():
            data = etree.tostring(root, xml_declaration=True, encoding="UTF-8") if item == "SystemStructure.ssd" \
                else a.read(item)
            b.writestr(item, data)
    with pytest.raises(ssp.SspError, match=r"missing \[\('controller', 'u2', 'slave', 'u2'\)\]"):
        ssp.load(broken, tmp_path / "unzipped")


def test_fmpy_simulate_ssp_runs_the_archive_and_synchronizes(archives):
    """fmpy's own SSP master: it applies no bindings of the SSD itself (they go in as its parameter_set,
    names prefixed with the component) and steps every FMU first and then copies outputs to inputs (Jacobi:
    every input lags one step; the first step sees zeros). So its numbers differ from the project's
    Gauss-Seidel master; what must hold is that it runs the archive to the end and synchronizes."""
    path = archives / "s5_case1.ssp"
    parsed = fmpy_ssd.read_ssd(str(path))
    parameters = fmpy_ssd.ParameterSet(name="bindings")
    for component in parsed.system.elements:
        for p in component.parameterBindings[0].parameterValues[0].parameters:
            parameters.parameters.append(fmpy_ssd.Parameter(name=f"{component.name}.{p.name}", type=p.type,
                                                            value=p.value))
    duration, h = ssp.experiment(path)
    result = simulate_ssp(str(path), stop_time=10.0, step_size=h, parameter_set=parameters)
    # It adds h to a float clock: about 10 s / h steps, one more where the sum falls short of 10.
    assert result["time"][-1] == pytest.approx(10.0, abs=1.5 * h)
    e = np.sqrt(sum((result[f"slave.{s}"] - result[f"master.{s}"]) ** 2 for s in "xyz"))
    assert e[0] > 10 and e[-1] < 1e-6, (e[0], e[-1])
    # The plants started where the bindings say (S5-1: far from the FMU's default 15, 20, 10): after one
    # step of 1 ms the state has moved by less than 1.
    toml = load_scenario("s5_case1")
    for role in ["master", "slave"]:
        assert abs(result[f"{role}.x"][0] - toml[f"{role}_ic"][0]) < 1.0, role
