"""FMU states in the fuzzer: taken, restored, freed, serialized and read back, corrupted and deserialized,
with what the fuzzer knows of each (its phase and time) so that a restored instance is still judged by
the state tables, and the oracle of issue 23: an FMU state the FMU wrote, it must read back."""

from __future__ import annotations

import ctypes as C
from dataclasses import dataclass

from . import rules
from .blobs import corrupt, state_and_time
from .fmus import OK


@dataclass
class Handle:
    """What the fuzzer knows of an FMU state it holds: the interface whose instances can be in its state
    (None: either), its phase and time, and the instance that made it (fmi2FreeInstance frees its states:
    docs/reliability.md, "The C boundary")."""
    interface: str | None
    phase: str
    time: float
    owner: object = None


def interface_of(phase: str, interface: str | None) -> str | None:
    """The interface whose instances can be in this phase: either before initialization and after
    termination."""
    return None if phase in ("instantiated", "init", "terminated") else interface


class FmuStates:
    def adopt(self, live, blob: bytes):
        """The phase and time of a blob just restored into `live`."""
        code, t = state_and_time(blob)
        live.phase, live.time = rules.STATE_CODES.get(code, "unknown"), t

    def hold(self, live, pointer: int, handle: Handle):
        handle.owner = live
        self.states[live.model.identifier].append(pointer)
        self.handles[pointer] = handle

    def forget_states_of(self, live):
        """The states `live` made, freed with it: no longer the fuzzer's to restore or free."""
        gone = {p for p, h in self.handles.items() if h.owner is live}
        for p in gone:
            del self.handles[p]
        mine = self.states[live.model.identifier]
        mine[:] = [p for p in mine if p not in gone]

    def fmu_state(self, live):
        """FMU states: taken, restored (an own one of this interface must restore), freed, serialized (and
        the bytes read back at once: what the FMU wrote it must read), corrupted blobs deserialized."""
        lib, c, mine = live.lib, live.component, self.states[live.model.identifier]
        r = self.rng.random()
        if r < 0.3:
            self.ptr.value = None
            if self.call(live, "fmi2GetFMUstate", lib.fmi2GetFMUstate, c, C.byref(self.ptr)) == OK and self.ptr.value:
                self.hold(live, self.ptr.value, Handle(interface_of(live.phase, live.interface), live.phase, live.time))
        elif r < 0.5 and mine:
            p = self.rng.choice(mine)
            handle = self.handles.get(p)
            expect = None
            if handle is not None and handle.phase != "unknown":
                expect = handle.interface in (None, live.interface)
            if self.call(live, "fmi2SetFMUstate", lib.fmi2SetFMUstate, c, C.c_void_p(p), expect=expect,
                         refused="refused-own-state") == OK:
                live.phase, live.time = (handle.phase, handle.time) if handle else ("unknown", live.time)
        elif r < 0.55:
            foreign = [p for k, v in self.states.items() if k != live.model.identifier for p in v]
            if foreign:
                self.call(live, "fmi2SetFMUstate", lib.fmi2SetFMUstate, c, C.c_void_p(self.rng.choice(foreign)),
                          expect=False)
        elif r < 0.65 and mine:
            p = mine.pop(self.rng.randrange(len(mine)))
            self.handles.pop(p, None)
            self.ptr.value = p
            self.call(live, "fmi2FreeFMUstate", lib.fmi2FreeFMUstate, c, C.byref(self.ptr))
        elif r < 0.85 and mine:
            self.serialize(live, C.c_void_p(self.rng.choice(mine)))
        else:
            blobs = self.blobs[live.model.identifier] or [b"SYNCFMU\0" + bytes(40)]
            self.deserialize(live, corrupt(self.rng, self.rng.choice(blobs)), expect=None)
        del mine[:-16]  # (states beyond the last 16 are leaked to the end of the batch, never freed twice)

    def serialize(self, live, p: C.c_void_p):
        lib, c = live.lib, live.component
        if self.call(live, "fmi2SerializedFMUstateSize", lib.fmi2SerializedFMUstateSize, c, p,
                     C.byref(self.size)) != OK:
            return
        right = self.rng.random() < 0.9
        n = self.size.value + (0 if right else self.rng.choice([-1, 1]))
        buffer = (C.c_char * max(n, 1))()
        if self.call(live, "fmi2SerializeFMUstate", lib.fmi2SerializeFMUstate, c, p, buffer, n,
                     expect=None if right else False) == OK:
            blob = bytes(buffer)
            self.blobs[live.model.identifier].append(blob)
            del self.blobs[live.model.identifier][:-8]
            self.deserialize(live, blob, expect=True)

    def deserialize(self, live, blob: bytes, expect):
        lib, c = live.lib, live.component
        self.ptr.value = None
        if self.call(live, "fmi2DeSerializeFMUstate", lib.fmi2DeSerializeFMUstate, c, blob, len(blob),
                     C.byref(self.ptr), expect=expect, refused="refused-own-state") == OK and self.ptr.value:
            code, t = state_and_time(blob)
            phase = rules.STATE_CODES.get(code, "unknown")
            interface = "me" if code in (8, 9) else "cs" if code in (3, 4) else None
            self.hold(live, self.ptr.value, Handle(interface, phase, t))

