"""Export the CTRNN controller as an FMI 2.0 or 3.0 co-simulation FMU (zip with sources and binary)."""
from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Sequence

from tailwalker.controller.interface import ControllerSettings

from .build import compile_library, library_extension, platform_folder
from .sources import FMI_VERSION
from .codegen import generate_header
from .model_description import build_description, generation_time, model_description_fmi2, model_description_fmi3
from .packaging import check_output_path, write_zip
from .sources import (C_DIR, COMMON_HEADERS, GENERATED_HEADER, check_fmi_version, instantiation_token,
                      source_files)
from .variables import MODEL_IDENTIFIER, model_variables

GENERATION_TOOL = "tailwalker.fmu.export"


def fmu_files(fmi_version: int, genes: Sequence[float] | None = None,
              settings: ControllerSettings | None = None, generated: str | None = None,
              y0: Sequence[float] = (0.0, 0.0)) -> dict[str, str]:
    """Every text file of the FMU (path inside the zip -> content): XML and sources, not the binary.

    ``generated`` is the generationDateAndTime to write (none when the files only identify a build)."""
    version = check_fmi_version(fmi_version)
    variables = model_variables(genes, settings, y0)
    token = instantiation_token(version, variables)
    sources = source_files(version)
    files = {f"sources/{name}": (C_DIR / name).read_text() for name in sources + COMMON_HEADERS}
    files[f"sources/{GENERATED_HEADER}"] = generate_header(variables, token)
    if version == 2:
        files["modelDescription.xml"] = model_description_fmi2(variables, token, sources, GENERATION_TOOL, generated)
    else:
        files["modelDescription.xml"] = model_description_fmi3(variables, token, GENERATION_TOOL, generated)
        files["sources/buildDescription.xml"] = build_description(sources)
    return files


def binary_path(fmi_version: int) -> str:
    """Path of the binary inside the FMU, e.g. ``binaries/linux64/tailwalker_ctrnn.so``."""
    return f"binaries/{platform_folder(fmi_version)}/{MODEL_IDENTIFIER}{library_extension()}"


def export_fmu(path: str | Path, fmi_version: int = FMI_VERSION, genes: Sequence[float] | None = None,
               settings: ControllerSettings | None = None, y0: Sequence[float] = (0.0, 0.0)) -> Path:
    """Build the FMU and write it to ``path``; returns the path.

    ``genes`` (checked, GenomeError if invalid) become the start values of gene[1]..gene[24];
    ``settings`` give the start values of the integrator, time-constant map, internal step, output ranges and slope scale;
    ``y0`` the start values of the state y (0: the paper's start; a settled network's state otherwise).
    """
    path = check_output_path(path, ".fmu", "FMU")
    files = fmu_files(fmi_version, genes, settings, generated=generation_time(), y0=y0)
    with tempfile.TemporaryDirectory(prefix="tailwalker-fmu-") as tmp:
        root = Path(tmp)
        for name, text in files.items():
            (root / name).parent.mkdir(parents=True, exist_ok=True)
            (root / name).write_text(text)
        sources = source_files(fmi_version)
        compile_library(root / "sources", sources, root / binary_path(fmi_version))
        members = {file.relative_to(root).as_posix(): file.read_bytes() for file in root.rglob("*") if file.is_file()}
    return write_zip(path, members)
