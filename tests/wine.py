"""The win64 binaries run under Wine (docs/windows.md): Debian's wine64 8.0, headless, in one prefix made once
(target/wine-prefix), and the C master of tools/c-master/ built twice from one source, for Linux with gcc and
for Windows with MinGW-w64. A master process reads its cases from stdin (tools/c-master/master.c) and one
process runs them all, so Wine starts once per platform and run."""

from __future__ import annotations

import os
import pathlib
import shutil
import struct
import subprocess

import fmpy

REPO = pathlib.Path(__file__).resolve().parent.parent
C_MASTER = REPO / "tools" / "c-master"
PREFIX = REPO / "target" / "wine-prefix"
# Debian installs wine64 under /usr/lib/wine/ and puts only the `wine` wrapper (of the 32-bit package, not
# installed here) on PATH.
WINE_CANDIDATES = ("/usr/lib/wine/wine64", "wine64", "wine")
MINGW = "x86_64-w64-mingw32-gcc"
CFLAGS = ["-O2", "-std=c99", "-Wall", "-Wextra", "-Werror", "-I", str(pathlib.Path(fmpy.__file__).parent / "c-code")]
SOURCES = [C_MASTER / f for f in ("master.c", "fmu.c", "probe.c", "me.c")]


def opted_out() -> bool:
    """SYNCFMU_NO_WIN64=1: no win64 toolchain, no win64 binaries (tools/scripts/setup.sh), no Windows tests."""
    return bool(os.environ.get("SYNCFMU_NO_WIN64"))


def wine() -> str | None:
    for candidate in WINE_CANDIDATES:
        found = shutil.which(candidate)
        if found:
            return found
    return None


def missing() -> str | None:
    """What this machine lacks to run the win64 binaries, or None."""
    lacking = [what for what, there in (("wine64", wine()), (MINGW, shutil.which(MINGW))) if not there]
    return f"{', '.join(lacking)} not installed (tools/scripts/setup.sh installs them)" if lacking else None


def run(command: list[str], **kwargs) -> subprocess.CompletedProcess:
    """A command whose stderr is shown if it fails."""
    result = subprocess.run(command, capture_output=True, **kwargs)
    if result.returncode != 0:
        text = [o if isinstance(o, str) else o.decode(errors="replace") for o in (result.stdout, result.stderr)]
        raise AssertionError(f"{' '.join(map(str, command))} exited with {result.returncode}:\n"
                             f"stdout (its end): {text[0][-3000:]}\nstderr: {text[1]}")
    return result


def environment(stub_dir: pathlib.Path) -> dict:
    """Wine's environment: the project's prefix, no debug channels, no Mono or Gecko installer (no dialog
    waits for a display), and the folder of the bcryptprimitives.dll stand-in on its DLL search path."""
    env = dict(os.environ)
    env.update(WINEPREFIX=str(PREFIX), WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree,mshtml=",
               WINEPATH=windows_path(stub_dir))
    env.pop("DISPLAY", None)
    return env


def ensure_prefix(env: dict) -> None:
    """Creates the Wine prefix the first time (about 15 s and 700 MB: Wine copies its builtin DLLs)."""
    if not (PREFIX / "system.reg").is_file():
        PREFIX.parent.mkdir(parents=True, exist_ok=True)
        run([wine(), "wineboot", "--init"], env=env, timeout=300)
        # wineboot returns before the prefix's registry is written; the server writes it when it exits.
        run([shutil.which("wineserver", path=str(pathlib.Path(wine()).parent)) or "wineserver", "-w"], env=env,
            timeout=300)


def windows_path(path: pathlib.Path) -> str:
    """The path as a program under Wine sees it: Wine maps drive Z: to /."""
    return "Z:" + str(path).replace("/", "\\")


def build(out: pathlib.Path) -> dict[str, list[str]]:
    """The C master for both platforms and the bcryptprimitives stand-in; the command that runs each."""
    out.mkdir(parents=True, exist_ok=True)
    linux, windows = out / "master", out / "master.exe"
    run(["gcc", *CFLAGS, "-D_POSIX_C_SOURCE=200809L", *map(str, SOURCES), "-o", str(linux), "-ldl", "-lm"])
    # MinGW's own printf (C99 conversions, correctly rounded %.17g) instead of msvcrt's.
    run([MINGW, *CFLAGS, "-D__USE_MINGW_ANSI_STDIO=1", *map(str, SOURCES), "-o", str(windows), "-lpsapi"])
    run([MINGW, "-O2", "-shared", "-o", str(out / "bcryptprimitives.dll"), str(C_MASTER / "bcryptprimitives.c"),
         str(C_MASTER / "bcryptprimitives.def"), "-lbcrypt"])
    return {"linux64": [str(linux)], "win64": [wine(), str(windows)]}


def real(x: float) -> str:
    """A double as the master reads it: its 64 bits in hexadecimal."""
    return struct.pack(">d", float(x)).hex()


def settings(scenario: dict, k) -> list[str]:
    """The start values python/src/syncfmu/cosim.py gives the four instances of a scenario, as the master's lines."""
    lines = []

    def put(who: str, name: str, value):
        if isinstance(value, bool):
            lines.append(f"set {who} bool {name} {int(value)}")
        elif isinstance(value, int):
            lines.append(f"set {who} int {name} {value}")
        else:
            lines.append(f"set {who} real {name} {real(value)}")

    for name, value in scenario["law"].items():
        put("law", name, value)
    for who in ("master", "slave"):
        values = dict(zip(["x0", "y0", "z0"], map(float, scenario[f"{who}_ic"]))) | scenario.get(f"{who}_parameters", {})
        for name, value in values.items():
            put(who, name, value)
    for name, value in zip(["k1", "k2", "k3"], k):
        put("controller", name, float(value))
    return lines + ["end"]
