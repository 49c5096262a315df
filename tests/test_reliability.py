"""Reliability of the packaged FMUs under a hostile importer (issue 14, docs/reliability.md): the random
call-sequence fuzzer of co-simulation, the corrupted-state campaign of both interfaces and eight threads
against one, all through the real shared libraries loaded by ctypes (tests/fmi_fuzz.py; model exchange's
random calls: test_fuzz_model_exchange.py)."""

import ctypes as C
import math
import struct
import threading

import pytest

import fmi_fuzz
from conftest import DIST

# The short run of the test suite; tools/bench/fuzz.sh runs 10^7.
CALLS = 100_000
BATCH = 25_000
# A call slower than this is a hang: the slowest legitimate call (a step at the substep limit) takes
# about 0.05 s here.
TIME_LIMIT = 5.0


@pytest.fixture(scope="module")
def fmu_dir(tmp_path_factory):
    for m in fmi_fuzz.MODELS:
        if not (DIST / f"{m}.fmu").is_file():
            pytest.fail(f"{DIST / m}.fmu is missing: run `cargo syncfmu package` first")
    return fmi_fuzz.extract(DIST, tmp_path_factory.mktemp("fuzz"))


@pytest.fixture(scope="module")
def models(fmu_dir):
    return {m: fmi_fuzz.load_model(fmu_dir / m) for m in fmi_fuzz.MODELS}


def test_random_calls_find_no_crash_hang_silent_status_or_bad_output(fmu_dir):
    report = fmi_fuzz.fuzz(fmu_dir, CALLS, BATCH, seed=14, time_limit=TIME_LIMIT)
    assert report["findings"] == {}, "\n".join(report["examples"])
    assert report["calls"] >= CALLS
    # The run reached every function and every outcome a hostile importer can provoke (model exchange's
    # own functions too, refused on a co-simulation instance).
    every = set(fmi_fuzz.CO_SIMULATION_API) | set(fmi_fuzz.MODEL_EXCHANGE_ONLY)
    assert set(report["per_function"]) == every, sorted(every - set(report["per_function"]))
    for status in ("fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error"):
        assert report["statuses"][status] > 0, report["statuses"]
    assert report["slowest_call_s"] < TIME_LIMIT


def test_every_corrupted_state_is_refused_or_valid(fmu_dir):
    report = fmi_fuzz.run_batch(fmu_dir, 14, 0, TIME_LIMIT, ("--campaign",))
    assert report["findings"] == {}, "\n".join(report["examples"])
    assert report["accepted_invalid"] == 0
    # Every truncation and bit flip of four blobs per model (two per interface: before initialization, and
    # stepped or past the stop time), every field rewritten: over 40000 blobs; the ones accepted are those
    # whose rewritten field still holds a value a setter allows.
    assert report["blobs"] > 40_000
    assert 0 < report["accepted"] < report["blobs"] / 5
    assert report["refused_valid"] == 0


def test_the_restated_rules_see_a_bad_blob(models):
    # The campaign's own reference (blob_error) must be able to fail: a blob with a NaN time, an
    # out-of-range alpha, and the Error state code.
    model = models["UnifiedChaoticSystem"]
    guid = model.guid.encode()
    values = [v.start if v.start is not None else 0.0 for v in model.variables]
    # Format version 2: the values, then the input derivatives' count (none here), then the checksum.
    body = b"SYNCFMU\0" + struct.pack("<II", 2, len(guid)) + guid + bytes([3, 0, 0])  # StepComplete
    body += struct.pack("<3d", 1.0, 0.0, 0.0) + struct.pack(f"<I{len(values)}d", len(values), *values)
    body += struct.pack("<I", 0)
    good = fmi_fuzz.reseal(body + bytes(4))
    assert fmi_fuzz.blob_error(model, good) is None
    at = fmi_fuzz.layout(good)
    bad_time = bytearray(good)
    struct.pack_into("<d", bad_time, at["times"], math.nan)
    assert "time nan" in fmi_fuzz.blob_error(model, fmi_fuzz.reseal(bytes(bad_time)))
    bad_alpha = bytearray(good)
    struct.pack_into("<d", bad_alpha, at["values"], 1.5)
    assert "alpha = 1.5" in fmi_fuzz.blob_error(model, fmi_fuzz.reseal(bytes(bad_alpha)))
    error_state = bytearray(good)
    error_state[at["flags"]] = 6
    assert fmi_fuzz.blob_error(model, fmi_fuzz.reseal(bytes(error_state))) == "state code 6"
    # Past a stop time of 1: impossible after a step (StepComplete), possible in continuous-time mode (9).
    past_stop = bytearray(good)
    past_stop[at["flags"] + 2] = 1
    struct.pack_into("<3d", past_stop, at["times"], 2.0, 0.0, 1.0)
    assert "past stop" in fmi_fuzz.blob_error(model, fmi_fuzz.reseal(bytes(past_stop)))
    past_stop[at["flags"]] = 9
    assert fmi_fuzz.blob_error(model, fmi_fuzz.reseal(bytes(past_stop))) is None


def synchronize(models, libs, alpha: float, slave0: tuple, steps: int) -> bytes:
    """A master, a slave and the controller for `steps` steps of 1 ms with ctypes calls only (the GIL is
    released in every FMU call); every output of every step, as bytes."""
    plant, controller = models["UnifiedChaoticSystem"], models["SyncController"]
    p_lib, c_lib = libs["UnifiedChaoticSystem"], libs["SyncController"]
    vr = {m: {v.name: v.vr for v in models[m].variables} for m in models}
    callbacks = fmi_fuzz.Callbacks(fmi_fuzz.LOGGER(lambda *a: None), None, None, None, 0)

    def make(lib, model, name, start):
        c = lib.fmi2Instantiate(name, 1, model.guid.encode(), b"", C.byref(callbacks), 0, 0)
        assert c
        assert lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == 0
        assert lib.fmi2EnterInitializationMode(c) == 0
        names = list(start)
        refs = (C.c_uint * len(names))(*[vr[model.identifier][n] for n in names])
        vals = (C.c_double * len(names))(*[start[n] for n in names])
        assert lib.fmi2SetReal(c, refs, len(names), vals) == 0
        assert lib.fmi2ExitInitializationMode(c) == 0
        return c

    master = make(p_lib, plant, b"master", {"alpha": alpha})
    slave = make(p_lib, plant, b"slave", {"alpha": alpha, "x0": slave0[0], "y0": slave0[1], "z0": slave0[2]})
    ctrl = make(c_lib, controller, b"controller", {})
    xyz = (C.c_uint * 3)(*[vr["UnifiedChaoticSystem"][n] for n in ("x", "y", "z")])
    u_in = (C.c_uint * 3)(*[vr["UnifiedChaoticSystem"][n] for n in ("u1", "u2", "u3")])
    states_in = (C.c_uint * 6)(*[vr["SyncController"][n] for n in ("xm", "ym", "zm", "xs", "ys", "zs")])
    u_out = (C.c_uint * 4)(*[vr["SyncController"][n] for n in ("u1", "u2", "u3", "e_norm")])
    m, s, both, u = (C.c_double * 3)(), (C.c_double * 3)(), (C.c_double * 6)(), (C.c_double * 4)()
    record = bytearray()
    for k in range(steps):
        assert p_lib.fmi2GetReal(master, xyz, 3, m) == 0 and p_lib.fmi2GetReal(slave, xyz, 3, s) == 0
        both[:] = list(m) + list(s)
        assert c_lib.fmi2SetReal(ctrl, states_in, 6, both) == 0
        assert c_lib.fmi2GetReal(ctrl, u_out, 4, u) == 0
        assert p_lib.fmi2SetReal(slave, u_in, 3, u) == 0
        t = k * 1e-3
        for lib, c in ((p_lib, master), (p_lib, slave), (c_lib, ctrl)):
            assert lib.fmi2DoStep(c, t, 1e-3, 1) == 0
        record += bytes(m) + bytes(s) + bytes(u)
    for lib, c in ((p_lib, master), (p_lib, slave), (c_lib, ctrl)):
        lib.fmi2FreeInstance(c)
    return bytes(record)


def test_eight_threads_give_what_one_gives_bit_for_bit(models):
    libs = {m: fmi_fuzz.bind(models[m].library) for m in models}
    cases = [(0.1 * i, (25.0 - i, -5.0 + i, 15.0)) for i in range(8)]
    one = [synchronize(models, libs, alpha, slave0, 1500) for alpha, slave0 in cases]
    results = [None] * len(cases)

    def work(i):
        results[i] = synchronize(models, libs, *cases[i], 1500)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(cases))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(set(one)) == len(cases), "the cases differ from each other"
    for i, (a, b) in enumerate(zip(one, results)):
        assert a == b, f"thread {i} differs from the single-threaded run"
