"""Build the FMU once and reuse it: a cache keyed by a hash of everything that goes into the FMU.

Tests, benchmarks and the co-simulation master call :func:`cached_fmu` instead of asking the user to
export an FMU. The key covers the C sources, the generated header and XML (so the variable table,
gene layout and start values), the compiler flags and the platform, so a change to any of them builds
a new FMU; stale entries are harmless.
"""
from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path
from typing import Sequence

from tailwalker.controller.interface import ControllerSettings

from .build import CFLAGS, find_compiler, platform_folder
from .sources import FMI_VERSION
from .export import export_fmu, fmu_files

#: Environment variable that overrides the cache folder.
CACHE_ENV = "TAILWALKER_FMU_CACHE"


def cache_dir() -> Path:
    """$TAILWALKER_FMU_CACHE, else a per-user folder in the system temp directory."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    user = os.getuid() if hasattr(os, "getuid") else os.environ.get("USERNAME", "user")
    return Path(tempfile.gettempdir()) / f"tailwalker-fmu-cache-{user}"


def cache_key(fmi_version: int, genes: Sequence[float] | None = None,
              settings: ControllerSettings | None = None) -> str:
    """Hex digest identifying one FMU build."""
    h = hashlib.sha256()
    for name, text in sorted(fmu_files(fmi_version, genes, settings).items()):
        h.update(name.encode() + b"\0" + text.encode() + b"\0")
    h.update(" ".join((find_compiler(), *CFLAGS, platform_folder(fmi_version))).encode())
    return h.hexdigest()[:16]


def cached_fmu(fmi_version: int = FMI_VERSION, genes: Sequence[float] | None = None,
               settings: ControllerSettings | None = None) -> Path:
    """Path of a built FMU for these inputs, exporting it into the cache the first time."""
    folder = cache_dir()
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"tailwalker_ctrnn_fmi{fmi_version}_{cache_key(fmi_version, genes, settings)}.fmu"
    if not path.is_file():
        export_fmu(path, fmi_version, genes, settings)
    return path
