"""The win64 binaries of the packaged FMUs (issue 18; docs/windows.md), run under Wine by the C master of
tools/c-master/ beside the linux64 ones run by the same master source built for Linux. One master process
per platform runs every case (tests/wine.py); the tests compare what the two printed and wrote:

- the binaries' exports and the description each binary carries (the archive's modelDescription.xml, byte
  for byte);
- the four-instance loop of python/src/syncfmu/cosim.py on S1 under both gains and one scenario of each law kind, 30 s at
  1 ms: the same trajectory, bit for bit, on both platforms, and the linux64 run equals fmpy's;
- the bad-input matrix (tools/c-master/probe.c): the same statuses and log lines;
- model exchange: the plant's derivatives and directional derivatives, the controller's, and the law's
  time events;
- 10^4 instantiate / step / free cycles of each FMU without growth of the process's memory."""

import re
import tomllib
import zipfile

import numpy as np
import pytest
from fmpy import supported_platforms
from fmpy.validation import validate_fmu

import wine
from conftest import DIST, REPO
from syncfmu import FIELDS, load_gains, load_scenario

# Skipped only when asked for (SYNCFMU_NO_WIN64=1); a machine that merely lacks Wine or the DLLs fails.
pytestmark = pytest.mark.skipif(wine.opted_out(), reason="SYNCFMU_NO_WIN64 is set: no win64 binaries")
MODELS = ("UnifiedChaoticSystem", "SyncController", "SwitchingLaw")
PLATFORMS = ("linux64", "win64")
# S1 under both gains, and one scenario of each law kind: steps (S1), sine (S2), chirp (S3), seeded random
# (S4), on-off (S6, with the alpha square wave); each with the plant's default solver, Dormand-Prince, and
# with RK4 (solver = 1).
SCENARIOS = [("s1", "default"), ("s1", "paper"), ("s2", "default"), ("s3", "default"), ("s4_ts01", "default"),
             ("s6", "default")]
SOLVERS = {"dopri5": 0, "rk4": 1}
COSIM = [(name, gains, solver) for name, gains in SCENARIOS for solver in SOLVERS]
# The laws whose time events are compared (model exchange): every kind.
EVENTS = ["s1", "s2", "s3", "s4_ts01", "s6"]
CYCLES = 10_000
# Growth allowed over 10^4 cycles, in the bytes the C heap holds (counted by the allocator) and in resident
# pages. An instance holds about 1 KB (its variables, its logger's name, the FMU state's snapshot): a leak of
# any of them every cycle is 10 MB; a leak of 8 bytes every cycle is 80 KB.
HEAP_GROWTH_LIMIT = 4 * 1024
RESIDENT_GROWTH_LIMIT = 64 * 1024


@pytest.fixture(scope="module")
def unpacked(tmp_path_factory):
    """The FMUs of dist/, each unpacked once (both platforms' binaries)."""
    root = tmp_path_factory.mktemp("windows-fmus")
    for m in MODELS:
        path = DIST / f"{m}.fmu"
        if not path.is_file():
            pytest.fail(f"{path} is missing: run `cargo syncfmu package` first")
        with zipfile.ZipFile(path) as z:
            if f"binaries/win64/{m}.dll" not in z.namelist():
                pytest.fail(f"{path} has no win64 binary: package with the win64 toolchain installed "
                            f"(tools/scripts/setup.sh)")
            z.extractall(root / m)
    return root


def script(fmus: str, out: str, sep: str) -> str:
    lines = [f"load {fmus}", "exports"]
    lines += [f"describe {m} {out}{sep}{m}.xml" for m in MODELS]
    for name, gains, solver in COSIM:
        scenario = load_scenario(name)
        n = int(round(scenario["duration"] / scenario["comm_step"]))
        lines.append(f"cosim {out}{sep}{name}-{gains}-{solver}.bin {wine.real(scenario['comm_step'])} {n}")
        lines += [f"set {plant} int solver {SOLVERS[solver]}" for plant in ("master", "slave")]
        lines += wine.settings(scenario, load_gains(gains)["k"])
    lines += ["probe", "me"]
    for name in EVENTS:
        scenario = load_scenario(name)
        lines.append(f"events {wine.real(scenario['duration'])}")
        lines += wine.settings(scenario, load_gains("default")["k"])
    lines += [f"cycles {m} {CYCLES}" for m in MODELS]
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def masters(tmp_path_factory):
    """The C master of each platform, and Wine's environment (its prefix made once)."""
    if (why := wine.missing()) is not None:
        pytest.fail(why)
    build = tmp_path_factory.mktemp("c-master")
    commands = wine.build(build)
    env = wine.environment(build)
    wine.ensure_prefix(env)
    return commands, env


@pytest.fixture(scope="module")
def runs(unpacked, masters, tmp_path_factory):
    """Every case on both platforms: {platform: (stdout, output folder)}."""
    commands, env = masters
    results = {}
    for platform in PLATFORMS:
        out = tmp_path_factory.mktemp(f"out-{platform}")
        if platform == "win64":
            text = script(wine.windows_path(unpacked), wine.windows_path(out), "\\")
        else:
            text = script(str(unpacked), str(out), "/")
        done = wine.run(commands[platform], input=text.encode(), env=env, timeout=600)
        results[platform] = (done.stdout.decode(), out)
    return results


def sections(stdout: str, start: str, end: str) -> str:
    """The transcript from the line starting with `start` to the one starting with `end`."""
    lines = stdout.splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith(start))
    last = next(i for i, line in enumerate(lines) if i > first and line.startswith(end))
    return "\n".join(lines[first:last])


def test_the_fmus_carry_both_platforms_and_pass_fmpys_validation():
    for m in MODELS:
        path = str(DIST / f"{m}.fmu")
        assert supported_platforms(path) == ["linux64", "win64"] or sorted(supported_platforms(path)) == [
            "linux64", "win64"], (m, supported_platforms(path))
        assert validate_fmu(path) == [], m


def test_the_dlls_import_only_windows_system_libraries(unpacked):
    # Nothing to ship beside the DLL: every import is a DLL of Windows itself (bcryptprimitives.dll: Windows
    # 10 and later; the api-ms-win-* names are the system's API sets).
    system = {"kernel32.dll", "msvcrt.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll", "bcryptprimitives.dll"}
    for m in MODELS:
        dll = unpacked / m / "binaries" / "win64" / f"{m}.dll"
        headers = wine.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], text=True).stdout
        imports = {name.lower() for name in re.findall(r"DLL Name: (\S+)", headers)}
        assert "kernel32.dll" in imports, imports
        others = {i for i in imports if i not in system and not i.startswith("api-ms-win-core-")}
        assert not others, f"{m}.dll needs {sorted(others)}"


def test_every_standard_function_is_exported_on_both_platforms(runs):
    for platform, (stdout, _) in runs.items():
        lines = [line for line in stdout.splitlines() if line.startswith("exports ")]
        assert len(lines) == 3, stdout[:2000]
        for line in lines:
            # The 44 functions of FMI 2.0 (both interfaces) resolve, the types platform is the standard's.
            assert "missing [] syncfmu [description documentation] types platform default version 2.0" in line, (
                platform, line)


def test_the_dll_describes_itself_as_the_archive_does(runs):
    for platform, (_, out) in runs.items():
        for m in MODELS:
            with zipfile.ZipFile(DIST / f"{m}.fmu") as z:
                archived = z.read("modelDescription.xml")
            assert (out / f"{m}.xml").read_bytes() == archived, (platform, m)


def trajectory(out, name, gains, solver="dopri5"):
    rows = np.fromfile(out / f"{name}-{gains}-{solver}.bin", dtype=np.float64)
    return rows.reshape(-1, len(FIELDS))


@pytest.mark.parametrize("name,gains,solver", COSIM)
def test_win64_under_wine_runs_the_loop_as_linux64(runs, name, gains, solver):
    # RK4 calls no function of the C library (sin comes from the libm crate, compiled into the binaries, the
    # arithmetic is IEEE 754 double on both): its runs agree bit for bit. Dormand-Prince sizes its steps with
    # the platform's pow, glibc's on linux64 and msvcrt's on win64 (Wine's own under Wine), which round
    # differently now and then (docs/windows.md §3): its runs agree bit for bit up to the first communication
    # point where the two pows differed, there within 1e-12 of the states' magnitude (a step size moved by an
    # ulp), and later rows are that difference carried along by a chaotic system.
    linux = trajectory(runs["linux64"][1], name, gains, solver)
    windows = trajectory(runs["win64"][1], name, gains, solver)
    scenario = load_scenario(name)
    assert len(linux) == int(round(scenario["duration"] / scenario["comm_step"])) + 1
    assert linux.shape == windows.shape
    differ = np.flatnonzero((linux.view(np.uint64) != windows.view(np.uint64)).any(axis=1))
    if solver == "rk4" or differ.size == 0:
        assert differ.size == 0, (f"{differ.size} rows differ, the first at t = {linux[differ[0], 0]}:\n"
                                  f"linux64 {linux[differ[0]].tolist()}\nwin64   {windows[differ[0]].tolist()}")
        return
    first = differ[0]
    states = slice(FIELDS.index("xm"), FIELDS.index("zs") + 1)
    scale = max(np.abs(linux[first, states]).max(), 1.0)
    assert np.abs(linux[first] - windows[first]).max() <= 1e-12 * scale, (
        f"t = {linux[first, 0]}:\nlinux64 {linux[first].tolist()}\nwin64   {windows[first].tolist()}")


def test_the_c_master_runs_the_loop_as_fmpy_does(runs, simulate):
    # The C master is the loop of python/src/syncfmu/cosim.py: on linux64 its S1 equals fmpy's bit for bit.
    ours = trajectory(runs["linux64"][1], "s1", "default", "dopri5")
    fmpy_run = simulate("s1", "default", 0.001)
    theirs = fmpy_run.view(np.float64).reshape(len(fmpy_run), len(FIELDS))
    assert ours.shape == theirs.shape
    assert np.array_equal(ours.view(np.uint64), theirs.view(np.uint64))


def probe_transcript(stdout: str) -> str:
    return sections(stdout, "== instantiation", "point 0")


# The one number of the matrix that depends on pow: where a Dormand-Prince step of 10^6 s reaches its
# substep limit (docs/windows.md §3). Both platforms must reach it, somewhere.
LIMIT_REACHED = re.compile(r"(substeps per communication step was reached at t = )([0-9.e+-]+)")


def test_bad_input_gets_the_same_statuses_and_log_lines_on_both_platforms(runs):
    linux, windows = (probe_transcript(runs[p][0]) for p in PLATFORMS)
    assert linux.count("\n") > 150, linux
    assert len(linux.splitlines()) == len(windows.splitlines())
    for a, b in zip(linux.splitlines(), windows.splitlines()):
        reached = [LIMIT_REACHED.search(line) for line in (a, b)]
        if all(reached):
            assert all(0 < float(m.group(2)) < 1e6 for m in reached), (a, b)
            a, b = (LIMIT_REACHED.sub(r"\1T", line) for line in (a, b))
        assert a == b, f"linux64: {a}\nwin64:   {b}"


def test_the_matrix_sees_every_kind_of_refusal_and_each_is_logged(runs):
    # Restated from FMI 2.0 §2.1.3 and docs/reliability.md, not from the runtime: a status other than OK comes
    # with a log message of that status, except where there is no logger to call (no instance, or callbacks
    # without one).
    transcript = probe_transcript(runs["linux64"][0])
    statuses = re.findall(r" -> (\w+)$", transcript, re.M)
    for status in ("OK", "Warning", "Discard", "Error"):
        assert status in statuses, status
    pending: list[str] = []
    for line in transcript.splitlines():
        if line.startswith("  "):  # a log line, a value, or the logger's own call into the FMU
            pending.append(line)
            continue
        call = re.match(r"(.*) -> (Warning|Discard|Error|Fatal)$", line)
        if call and "(NULL" not in call.group(1) and "NO_LOGGER" not in call.group(1):
            assert any(log.startswith("  log ") and f"] {call.group(2)} " in log for log in pending), line
        pending = []
    assert "format not" not in transcript
    assert "checked outputs: after the failed step x y z are those before it" in transcript
    assert "after the refusals: x y z unchanged" in transcript
    assert "restored: x y z as when taken" in transcript and "deserialized: x y z as when taken" in transcript
    # The overlap guard refused the logger's call into the busy instance.
    assert re.search(r"\(from inside the logger\).* -> Error", transcript)


def test_model_exchange_gives_the_same_derivatives_and_events(runs):
    linux, windows = (sections(runs[p][0], "point 0", "cycles ") for p in PLATFORMS)
    assert linux == windows
    assert linux.count("event ") > 500


def test_the_derivatives_are_the_unified_systems(runs):
    # An independent restatement of the plant (docs/math.md): dx = (25a + 10)(y - x) + u1,
    # dy = (28 - 35a) x - x z + (29a - 1) y + u2, dz = x y - (a + 8)/3 z + u3; at each point of me.c.
    points = [(1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 0.0), (15.0, 20.0, 10.0, 0.8, 0.1, -0.2, 0.3),
              (-8.5, 3.25, 27.0, 1.0, -1e3, 5e2, 7.5), (1e3, -1e3, 5e2, 0.37, 0.0, 1e-9, -2.0)]
    found = re.findall(r"  derivatives: (.*)", runs["win64"][0])
    for (x, y, z, a, u1, u2, u3), line in zip(points, found):
        got = [float(v) for v in re.findall(r"\(([^)]*)\)", line)]
        want = [(25 * a + 10) * (y - x) + u1, (28 - 35 * a) * x - x * z + (29 * a - 1) * y + u2,
                x * y - (a + 8) / 3 * z + u3]
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-9)


def test_the_law_announces_its_time_events(runs):
    # S1: steps at 10 s and 20 s; S6: alpha's square wave (period 20, delay 5, duty 0.5) and the enable's
    # (period 10, delay 5, duty 0.5) switch at 5, 10, 15, 20, 25 s.
    transcript = sections(runs["win64"][0], "event 0", "cycles ")
    laws = re.split(r"^event 0 ", transcript, flags=re.M)[1:]
    assert len(laws) == len(EVENTS)
    times = [[float(t) for t in re.findall(r"t \w+ \(([^)]*)\)", "event 0 " + law)] for law in laws]
    assert times[0][1:] == [10.0, 20.0]
    assert times[4][1:6] == [5.0, 10.0, 15.0, 20.0, 25.0]


def test_ten_thousand_instances_leave_no_memory_behind(runs):
    for platform, (stdout, _) in runs.items():
        found = re.findall(r"cycles (\w+) (\d+): heap in use before (\d+) after (\d+) bytes, "
                           r"resident before (\d+) after (\d+) bytes", stdout)
        assert len(found) == 3, stdout[-2000:]
        for model, n, *numbers in found:
            heap_before, heap_after, resident_before, resident_after = map(int, numbers)
            assert int(n) == CYCLES
            assert heap_before > 0 and resident_before > 0, "the counters read nothing"
            assert heap_after - heap_before <= HEAP_GROWTH_LIMIT, (platform, model, heap_after - heap_before)
            assert resident_after - resident_before <= RESIDENT_GROWTH_LIMIT, (
                platform, model, resident_after - resident_before)


def test_the_runtimes_own_tests_pass_on_windows(masters):
    # fmu-runtime's tests (the state machines, the overlap guard, bounded steps, checked outputs, restored
    # states, and a panic turned into fmi2Fatal with the host alive, its text at the logger and nothing on
    # stderr) compiled for x86_64-pc-windows-gnu and run under Wine: the panic's unwinding is Windows' (SEH).
    _, env = masters
    # Wine's own errors on stderr here (the other tests compare outputs and keep them off): once, under
    # load, this binary printed nothing and exited 1, with nothing to say why.
    env = dict(env, WINEDEBUG="err+all")
    command = [str(REPO / "tools" / "scripts" / "win64-cargo"), "test", "--release", "-p", "fmu-runtime", "--lib",
               "--tests"]
    for attempt in (1, 2):
        try:
            done = wine.run(command, env=env, text=True, timeout=1800)
            break
        except AssertionError as failure:
            # Wine's own channel to its server broke ("wine client error:0: recvmsg: Connection reset by
            # peer", once under load, as one test binary started while the server exited after the one
            # before): no finding of the tests, which run once more (built: seconds). Any other failure, or
            # that one twice, fails the test.
            if attempt == 2 or "wine client error" not in str(failure):
                raise
    results = re.findall(r"test result: ok\. (\d+) passed; (\d+) failed", done.stdout)
    # One result per test binary: the library's unit tests and each [[test]] target of the crate (--lib
    # --tests: no doc-tests, which cargo runs for another target too since 1.89).
    binaries = 1 + len(tomllib.loads((REPO / "fmu-runtime" / "Cargo.toml").read_text())["test"])
    assert len(results) == binaries and all(failed == "0" for _, failed in results), done.stdout[-3000:]
    # Each test under its file's module in tests/all.rs (runtime::..., panic_hook::...).
    for name in ("panic_becomes_fatal_not_abort", "a_panic_goes_to_the_logger_and_not_to_stderr"):
        assert re.search(rf"^test (\w+::)*{name} \.\.\. ok$", done.stdout, re.M), name
