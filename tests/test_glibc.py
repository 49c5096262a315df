"""The packaged linux64 binaries load on glibc 2.17, the manylinux2014 baseline (RHEL 7 and later, Ubuntu
14.04 and later; docs/ssp.md, "glibc 2.17"): no symbol a binary imports is versioned above GLIBC_2.17, and
it needs no library outside that baseline's system set. The symbol versions are read with objdump -T
(binutils), the needed libraries with objdump -p."""

import re
import zipfile

import pytest

import commands
from conftest import fmu_path

BASELINE = (2, 17)
# manylinux2014's system libraries (PEP 599) that these binaries may need; libgcc_s is one of them.
SYSTEM_LIBRARIES = {"libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2", "librt.so.1", "libgcc_s.so.1",
                    "ld-linux-x86-64.so.2"}


def glibc_versions(objdump_t: str) -> set[tuple[int, ...]]:
    return {tuple(int(p) for p in v.split(".")) for v in re.findall(r"\bGLIBC_([0-9]+(?:\.[0-9]+)+)\b", objdump_t)}


def test_the_version_reader_sees_versions_above_the_baseline():
    line = "0000000000000000      DF *UND*  0000000000000000 (GLIBC_2.34) pthread_key_create\n"
    line += "0000000000000000      DF *UND*  0000000000000000  GLIBC_2.2.5 memcpy\n"
    assert glibc_versions(line) == {(2, 34), (2, 2, 5)}
    assert max(glibc_versions(line)) > BASELINE >= (2, 2, 5)


@pytest.mark.parametrize("identifier", ["UnifiedChaoticSystem", "SyncController", "SwitchingLaw"])
def test_the_binary_needs_at_most_glibc_2_17(identifier, tmp_path):
    with zipfile.ZipFile(fmu_path(identifier)) as fmu:
        name = f"binaries/linux64/{identifier}.so"
        binary = tmp_path / f"{identifier}.so"
        binary.write_bytes(fmu.read(name))
    symbols = commands.run(["objdump", "-T", binary]).stdout
    versions = glibc_versions(symbols)
    assert versions, "no versioned glibc symbol found: the reader is broken"
    above = sorted(v for v in versions if v > BASELINE)
    assert not above, f"{name} needs " + ", ".join("GLIBC_" + ".".join(map(str, v)) for v in above)
    headers = commands.run(["objdump", "-p", binary]).stdout
    needed = set(re.findall(r"^\s*NEEDED\s+(\S+)", headers, re.M))
    assert "libc.so.6" in needed and needed <= SYSTEM_LIBRARIES, needed
