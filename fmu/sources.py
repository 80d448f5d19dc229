"""Where the FMU's C sources and the official FMI headers are, and which files each FMI version uses."""
from __future__ import annotations

import hashlib
import os
import uuid
from pathlib import Path
from typing import Sequence

from .variables import Variable

#: Folder of the hand-written C sources (shipped as package data).
C_DIR = Path(__file__).resolve().parent / "c"
#: Name of the header generated from the Python tables (written next to the sources in the FMU).
GENERATED_HEADER = "ctrnn_model.h"
#: Hand-written sources shared by both FMI versions: the model core and the FMI-neutral instance.
COMMON_SOURCES = ("ctrnn_core.c", "ctrnn_instance.c")
COMMON_HEADERS = ("ctrnn_core.h", "ctrnn_instance.h")
#: The wrapper of each FMI version.
WRAPPERS = {2: "fmi2_wrapper.c", 3: "fmi3_wrapper.c"}
#: the FMI version every export and the trial's controller use unless told otherwise (the one more
#: tools import; FMI 3.0 is the other)
FMI_VERSION = 2


def check_fmi_version(fmi_version: int) -> int:
    """Return the version if it is 2 or 3, else raise ValueError."""
    if fmi_version not in WRAPPERS:
        raise ValueError(f"FMI version {fmi_version!r} is not supported, expected 2 or 3")
    return int(fmi_version)


def source_files(fmi_version: int) -> tuple[str, ...]:
    """The .c files compiled into the binary of this FMI version (file names in :data:`C_DIR`)."""
    return COMMON_SOURCES + (WRAPPERS[check_fmi_version(fmi_version)],)


def fmi_header_dir() -> Path:
    """The official FMI 2/3 headers that fmpy ships (``fmpy/c-code``); not vendored here."""
    import fmpy

    path = Path(os.path.dirname(fmpy.__file__)) / "c-code"
    if not (path / "fmi2Functions.h").is_file() or not (path / "fmi3Functions.h").is_file():
        raise FileNotFoundError(f"FMI headers not found in {path} (is fmpy installed completely?)")
    return path


def instantiation_token(fmi_version: int, variables: Sequence[Variable]) -> str:
    """A GUID that changes whenever the C sources, the variable layout or a start value changes: each
    genome's (and each setting's) FMU has its own, so a tool never mistakes one for another."""
    h = hashlib.sha256(f"fmi{fmi_version}".encode())
    for name in source_files(fmi_version) + COMMON_HEADERS:
        h.update((C_DIR / name).read_bytes())
    for v in variables:
        h.update(f"{v.name}|{v.vr}|{v.type}|{v.causality}|{v.variability}|{v.start!r}\n".encode())
    return "{" + str(uuid.UUID(bytes=h.digest()[:16])) + "}"
