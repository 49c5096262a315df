"""Serialized FMU states: their layout (format version 2, README "FMU states": version 1 and the input
derivatives set for the next step), the ways the fuzzer damages
them, the rules a blob the FMU accepts must keep (restated from the standard, the modelDescription.xml and
the README), and the corrupted-state campaign."""

from __future__ import annotations

import ctypes as C
import math
import random
import struct
import zlib

from .fmus import CO_SIMULATION, MODEL_EXCHANGE, OK, Model, value_error


def layout(blob: bytes) -> dict:
    """Offsets of the serialized FMU state's fields."""
    guid = struct.unpack_from("<I", blob, 12)[0]
    flags = 16 + guid
    at = {"flags": flags, "times": flags + 3, "count": flags + 27, "values": flags + 31}
    # The input derivatives (issue 19) follow the values, their count first.
    n = struct.unpack_from("<I", blob, at["count"])[0] if len(blob) >= at["values"] else 0
    at["derivative_count"] = at["values"] + 8 * n
    at["derivatives"] = at["derivative_count"] + 4
    return at


def fields(blob: bytes) -> list[int]:
    """The offsets of the blob's f64 fields: the times, the values and the input derivatives."""
    at = layout(blob)
    n = struct.unpack_from("<I", blob, at["count"])[0]
    d = struct.unpack_from("<I", blob, at["derivative_count"])[0]
    return ([at["times"] + 8 * i for i in range(3)] + [at["values"] + 8 * i for i in range(n)]
            + [at["derivatives"] + 8 * i for i in range(d)])


def state_and_time(blob: bytes) -> tuple[int, float]:
    """The state code and the time a well-formed blob holds."""
    at = layout(blob)
    return blob[at["flags"]], struct.unpack_from("<d", blob, at["times"])[0]


def corrupt(rng: random.Random, blob: bytes) -> bytes:
    """A blob damaged one of the ways the campaign uses (truncated, a bit flipped, a field rewritten with
    the checksum made valid again, random bytes), or the blob itself."""
    r = rng.random()
    # Too short for its own layout (the fuzzers' placeholder before any blob was written): as it is.
    if r < 0.2 or len(blob) < 48 or len(blob) < layout(blob)["derivatives"] + 4:
        return blob
    if r < 0.35:
        return blob[:rng.randrange(len(blob))]
    if r < 0.5:
        i = rng.randrange(len(blob) * 8)
        return flip(blob, i)
    if r < 0.9:
        return reseal(craft(rng, blob))
    return bytes(rng.randrange(256) for _ in range(rng.randint(0, 64)))


def flip(blob: bytes, bit: int) -> bytes:
    b = bytearray(blob)
    b[bit // 8] ^= 1 << (bit % 8)
    return bytes(b)


def reseal(body_and_crc: bytes) -> bytes:
    body = body_and_crc[:-4]
    return body + struct.pack("<I", zlib.crc32(body))


NASTY = [math.nan, math.inf, -math.inf, 1e300, -1e300, -1.0, 0.5, 2.0, 5.0, 7.0, 1e9, 1e-9, 0.0, 1.0, -0.0, 3e9]


def craft(rng: random.Random, blob: bytes) -> bytes:
    """The blob with one to three fields rewritten (not yet resealed)."""
    b = bytearray(blob)
    at = layout(blob)
    others = fields(blob)[3:]
    for _ in range(rng.randint(1, 3)):
        which = rng.random()
        if which < 0.2:
            b[at["flags"] + rng.randrange(3)] = rng.choice([0, 1, 2, 4, 8, 9, 16, 32, 64, 255, rng.randrange(256)])
        elif which < 0.45:
            struct.pack_into("<d", b, at["times"] + 8 * rng.randrange(3), rng.choice(NASTY + [1e15, 10.0, 11.0]))
        elif others:
            struct.pack_into("<d", b, rng.choice(others), rng.choice(NASTY))
    return bytes(b)


# Instantiated 1, InitializationMode 2, StepComplete 3, StepFailed 4, Terminated 5, EventMode 8,
# ContinuousTimeMode 9; no call leads to Error (6), Fatal (7) cannot be restored.
STATES = (1, 2, 3, 4, 5, 8, 9)
# The states of a co-simulation step: no fmi2DoStep ends past the stop time. Model exchange's fmi2SetTime
# is not held to it (an integrator evaluates past the end), so its states, and Terminated, may be past it.
STEPPED = (3, 4)


def blob_error(model: Model, blob: bytes) -> str | None:
    """Why a well-formed blob holds a state the FMU could not have reached through its own calls, if it
    does."""
    at = layout(blob)
    state, terminated, stop_defined = blob[at["flags"]: at["flags"] + 3]
    time_, start, stop = struct.unpack_from("<3d", blob, at["times"])
    if state not in STATES:
        return f"state code {state}"
    if terminated not in (0, 1) or stop_defined not in (0, 1):
        return "a flag neither 0 nor 1"
    if bool(terminated) != (state == 4) and state != 5:
        return f"terminated {terminated} in state {state}"
    if not (math.isfinite(time_) and math.isfinite(start)) or time_ < start:
        return f"time {time_} start {start}"
    if stop_defined and not (math.isfinite(stop) and stop >= start):
        return f"stop {stop} with start {start}"
    if stop_defined and state in STEPPED and time_ > stop + 1e-9 * abs(stop):
        return f"time {time_} past stop {stop} after a step"
    if state in (1, 2) and time_ != start:
        return f"time {time_} != start {start} before initialization"
    n, = struct.unpack_from("<I", blob, at["count"])
    if n != len(model.variables):
        return f"{n} values for {len(model.variables)} variables"
    values = struct.unpack_from(f"<{len(model.variables)}d", blob, at["values"])
    for v in model.variables:
        why = value_error(v, values[v.vr])
        if why:
            return f"{v.name} = {values[v.vr]!r}: {why}"
    d, = struct.unpack_from("<I", blob, at["derivative_count"])
    if at["derivatives"] + 8 * d + 4 != len(blob):
        return f"{d} input derivatives in a blob of {len(blob)} bytes"
    # As fmi2SetRealInputDerivatives takes them: finite numbers.
    derivatives = struct.unpack_from(f"<{d}d", blob, at["derivatives"])
    if not all(map(math.isfinite, derivatives)):
        return f"input derivatives {derivatives}: not all finite"
    return None


def valid_blobs(fz, live, interface: str) -> list[bytes]:
    """Blobs the FMU writes: before initialization, and after it (three steps, or model exchange past its
    stop time in continuous-time mode)."""
    lib, c = live.lib, live.component
    out = []
    for after in (False, True):
        if after:
            fz.call(live, "fmi2SetupExperiment", lib.fmi2SetupExperiment, c, 0, 0.0, 0.0, 1, 30.0)
            fz.call(live, "fmi2EnterInitializationMode", lib.fmi2EnterInitializationMode, c)
            live.phase = "init"
            fz.call(live, "fmi2ExitInitializationMode", lib.fmi2ExitInitializationMode, c)
            live.phase = "stepping" if interface == "cs" else "event"
            if interface == "cs":
                for k in range(3):
                    fz.call(live, "fmi2DoStep", lib.fmi2DoStep, c, k * 1e-3, 1e-3, 0)
            else:
                fz.call(live, "fmi2EnterContinuousTimeMode", lib.fmi2EnterContinuousTimeMode, c)
                live.phase = "continuous"
                fz.call(live, "fmi2SetTime", lib.fmi2SetTime, c, 31.0)
        state = C.c_void_p()
        fz.call(live, "fmi2GetFMUstate", lib.fmi2GetFMUstate, c, C.byref(state))
        fz.call(live, "fmi2SerializedFMUstateSize", lib.fmi2SerializedFMUstateSize, c, state, C.byref(fz.size))
        buffer = (C.c_char * fz.size.value)()
        fz.call(live, "fmi2SerializeFMUstate", lib.fmi2SerializeFMUstate, c, state, buffer, fz.size.value)
        fz.call(live, "fmi2FreeFMUstate", lib.fmi2FreeFMUstate, c, C.byref(state))
        out.append(bytes(buffer))
    return out


def campaign(fz, seed: int, random_crafts: int = 400) -> dict:
    """Every truncation and every single-bit flip of a valid serialized state of each model and interface
    (before initialization, and after it: three steps, or model exchange past its stop time), fields
    rewritten with a valid checksum (every field with each of NASTY, every state code) and random
    multi-field crafts. Each blob must be refused, or restore a state blob_error finds nothing wrong with;
    restored states are then read, with the fuzzer's checks on every call. A blob is restored into an
    instance of the interface whose states it holds (either for 1, 2 and 5)."""
    tally = {"blobs": 0, "refused": 0, "accepted": 0, "accepted_invalid": 0, "refused_valid": 0}
    for model in fz.models:
        lib = fz.libs[model.identifier]
        fz.callbacks.componentEnvironment = 0
        instances = {}
        for interface, code in (("cs", CO_SIMULATION), ("me", MODEL_EXCHANGE)):
            c = lib.fmi2Instantiate(b"campaign", code, model.guid.encode(), b"", C.byref(fz.callbacks), 0, 0)
            instances[interface] = fz.live_of(model, lib, c, 0, interface)
        rng = random.Random(seed)
        valid = [blob for interface, live in instances.items() for blob in valid_blobs(fz, live, interface)]
        blobs = []
        for blob in valid:
            assert blob_error(model, blob) is None, blob_error(model, blob)
            blobs += variants(rng, model, blob, random_crafts)
        reference = valid[0]
        for blob in blobs:
            tally["blobs"] += 1
            well_formed = len(blob) >= 48 and zlib.crc32(blob[:-4]) == struct.unpack("<I", blob[-4:])[0] and \
                blob[:8] == reference[:8] and len(blob) == len(reference)
            why = blob_error(model, blob) if well_formed else "malformed"
            code = state_and_time(blob)[0] if well_formed else 0
            live = instances["me" if code in (8, 9) else "cs"]
            if not restores(fz, live, blob):
                tally["refused"] += 1
                tally["refused_valid"] += why is None
                continue
            tally["accepted"] += 1
            if why is not None:
                tally["accepted_invalid"] += 1
                fz.finding("accepted-invalid", f"{model.identifier} accepted a blob with {why}")
            fz.read_everything(live)
        for live in instances.values():
            lib.fmi2FreeInstance(live.component)
    return tally


def variants(rng: random.Random, model: Model, blob: bytes, random_crafts: int) -> list[bytes]:
    out = [blob[:k] for k in range(len(blob))]
    out += [flip(blob, bit) for bit in range(8 * len(blob))]
    at = layout(blob)
    for offset in fields(blob):
        for x in NASTY:
            b = bytearray(blob)
            struct.pack_into("<d", b, offset, x)
            out.append(reseal(bytes(b)))
    for i in range(3):
        for code in range(256):
            b = bytearray(blob)
            b[at["flags"] + i] = code
            out.append(reseal(bytes(b)))
    return out + [reseal(craft(rng, blob)) for _ in range(random_crafts)]


def restores(fz, live, blob: bytes) -> bool:
    """Deserializes the blob and restores it (the restored FMU state freed): whether both succeeded."""
    lib, c = live.lib, live.component
    restored = C.c_void_p()
    status = fz.call(live, "fmi2DeSerializeFMUstate", lib.fmi2DeSerializeFMUstate, c, blob, len(blob),
                     C.byref(restored))
    if status != OK:
        return False
    status = fz.call(live, "fmi2SetFMUstate", lib.fmi2SetFMUstate, c, restored)
    if status == OK:
        fz.adopt(live, blob)
    fz.call(live, "fmi2FreeFMUstate", lib.fmi2FreeFMUstate, c, C.byref(restored))
    return status == OK
