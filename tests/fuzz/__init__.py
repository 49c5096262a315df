"""The random FMI 2.0 call-sequence fuzzer of both interfaces (issues 14 and 23; docs/reliability.md), driven
by tests/fmi_fuzz.py. One file per subject:

| file | holds |
|---|---|
| fmus.py | the FMUs from their modelDescription.xml, both APIs through ctypes |
| rules.py | what the FMUs are held to: both state tables, the set rules (restated from FMI 2.0 and the docs) |
| base.py | one call and its oracles, the hostile values, the calls both interfaces share, the run loop |
| states.py | FMU states: taken, restored, serialized and read back, corrupted |
| cosim.py, model_exchange.py | each interface's life cycle and own calls |
| blobs.py | serialized FMU states: layout, corruption, the rules an accepted blob keeps, the campaign |
"""

from .base import Base, Live
from .cosim import CoSimulation
from .model_exchange import ModelExchange
from .states import FmuStates, Handle


class Fuzzer(CoSimulation, ModelExchange, FmuStates, Base):
    """Instances of the given interfaces ("cs", "me"), each driven by its interface's actions."""
