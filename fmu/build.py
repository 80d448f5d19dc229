"""Compile the FMU's binary with the system C compiler, into the platform folder fmpy expects."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Sequence

from .sources import check_fmi_version, fmi_header_dir

#: Flags for every build. -ffp-contract=off keeps the compiler from fusing a*b+c into one rounding
#: (FMA), so the binary rounds exactly like the Python reference.
CFLAGS = ("-O2", "-fPIC", "-ffp-contract=off")


class BuildError(RuntimeError):
    """The C compiler failed or is missing; carries the compiler's output."""


def platform_folder(fmi_version: int) -> str:
    """binaries/<folder> name: FMI 2 uses e.g. ``linux64``, FMI 3 a tuple such as ``x86_64-linux``."""
    import fmpy

    return fmpy.platform if check_fmi_version(fmi_version) == 2 else fmpy.platform_tuple


def library_extension() -> str:
    """Shared library file extension of this platform (fmpy's convention)."""
    import fmpy

    return fmpy.sharedLibraryExtension


def find_compiler() -> str:
    """The C compiler: $CC if set, else the first of cc, gcc, clang on PATH."""
    candidates = [os.environ["CC"]] if os.environ.get("CC") else ["cc", "gcc", "clang"]
    for name in candidates:
        path = shutil.which(name)
        if path:
            return path
    raise BuildError(f"no C compiler found (tried {', '.join(candidates)}); install gcc or set CC")


def compile_library(source_dir: Path, sources: Sequence[str], output: Path) -> None:
    """Compile ``sources`` (file names in ``source_dir``) into the shared library ``output``."""
    link = "-dynamiclib" if sys.platform == "darwin" else "-shared"
    cmd = [
        find_compiler(), link, *CFLAGS,
        f"-I{source_dir}", f"-I{fmi_header_dir()}",
        *(str(source_dir / s) for s in sources),
        "-o", str(output), "-lm",
    ]
    output.parent.mkdir(parents=True, exist_ok=True)
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        raise BuildError(f"C compiler failed ({' '.join(cmd)}):\n{result.stderr}")
