"""Which engines this process runs: Exudyn's version and which of its two compiled modules was
loaded, and MuJoCo's version where it is installed.

Exudyn ships two builds of its C++ core. ``exudynCPP`` (the default) runs on any 64-bit CPU and checks
array ranges; ``exudynCPPfast`` has no range checks and uses AVX2. Exudyn loads the fast one when the
environment variable ``EXUDYN_MODULE=fast`` is set before its first import (and the CPU has AVX2).
The two give the same physics but not the same round-off, and the gait is chaotic, so a trajectory,
a fitness and a GA run are reproducible bit for bit only with the same module. Every output records
it (:func:`engine`), and a GA run refuses to resume under another one (evolve/evolution.py). A run in
MuJoCo (``solver.engine = "mujoco"``) replays to the bit with the same ``mujoco`` version, which is
recorded beside Exudyn's.
"""
from __future__ import annotations

import exudyn as exu

#: the environment variable (Exudyn's own) that selects the fast module, and its value
FAST_MODULE_VARIABLE, FAST_MODULE_VALUE = "EXUDYN_MODULE", "fast"


def engine() -> dict[str, str]:
    """``{"exudyn": version, "exudyn_module": compiled module name}`` of the loaded Exudyn, and
    ``"mujoco": version`` where MuJoCo is installed."""
    info = {"exudyn": str(exu.__version__), "exudyn_module": str(getattr(exu, "_compiledModuleName", "unknown"))}
    try:
        import mujoco
    except ImportError:
        return info
    return {**info, "mujoco": str(mujoco.__version__)}
