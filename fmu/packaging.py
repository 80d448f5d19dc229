"""Writing the packages (FMU and SSP zips): the output path's check and the atomic zip write."""
from __future__ import annotations

import os
import shutil
import zipfile
from pathlib import Path


def check_output_path(path: str | Path, suffix: str, kind: str) -> Path:
    """``path`` as a Path if it ends in ``suffix`` and its folder exists, else ValueError or
    FileNotFoundError naming it (``kind``: what is written, e.g. "FMU")."""
    path = Path(path)
    if path.suffix.lower() != suffix:
        raise ValueError(f"{kind} path {str(path)!r} must end in {suffix}")
    if not path.parent.is_dir():
        raise FileNotFoundError(f"folder {str(path.parent)!r} of the {kind} path does not exist")
    return path


def write_zip(path: Path, members: dict[str, bytes]) -> Path:
    """Write ``members`` (name inside the zip -> bytes) to ``path`` atomically: readers never see half a file."""
    partial = path.with_name(f"{path.name}.{os.getpid()}.part")
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as zf:
        for name in sorted(members):
            zf.writestr(name, members[name])
    shutil.move(partial, path)  # atomic on one file system
    return path
