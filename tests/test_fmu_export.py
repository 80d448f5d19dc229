"""export_fmu: zip layout, genome start values, and fmpy.simulate_fmu (tailwalker.fmu.export)."""
import math

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from tailwalker.controller import ControllerSettings, GenomeError, Integrator, ReferenceController, random_genome
from tailwalker.fmu.export import binary_path, export_fmu

VERSIONS = (2, 3)


@pytest.mark.parametrize("version", VERSIONS)
def test_exported_genome_is_the_start_and_simulate_fmu_runs_it(tmp_path, version):
    genes = random_genome(np.random.default_rng(8))
    settings = ControllerSettings(Integrator.RK4, 1e-3)
    path = export_fmu(tmp_path / "best.fmu", version, genes, settings)
    md = read_model_description(str(path))
    starts = {v.name: v.start for v in md.modelVariables}
    assert [float(starts[f"gene[{i}]"]) for i in range(1, 25)] == list(genes)

    dt = 0.01
    steps = 500  # 5 s of the staircase, slope 0 then 2 degrees from 2.5 s

    def slope(t):
        return 0.0 if t < 2.5 - 1e-9 else math.radians(2)

    signal = np.array([(n * dt, slope(n * dt)) for n in range(steps + 1)], dtype=[("time", float), ("slope", float)])
    result = simulate_fmu(str(path), stop_time=steps * dt, output_interval=dt, step_size=dt, input=signal,
                          output=["f", "K", "theta0", "b"], fmi_type="CoSimulation")
    ref = ReferenceController(settings)
    expected = [ref.reset(genes)] + [ref.step(slope(n * dt), dt) for n in range(steps)]
    got = np.array([[row[k] for k in ("f", "K", "theta0", "b")] for row in result])
    assert got.shape == (steps + 1, 4)
    assert np.abs(got - np.array(expected)).max() <= 1e-12


def test_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match="must end in .fmu"):
        export_fmu(tmp_path / "x.zip")
    with pytest.raises(FileNotFoundError, match="does not exist"):
        export_fmu(tmp_path / "missing" / "x.fmu")
    with pytest.raises(ValueError, match="FMI version 4"):
        export_fmu(tmp_path / "x.fmu", 4)
    with pytest.raises(GenomeError, match="gene 1"):
        export_fmu(tmp_path / "x.fmu", 2, [1.5] + [0.5] * 23)
    assert not list(tmp_path.iterdir())


def test_binary_path_follows_fmpy_platform_names():
    import fmpy

    assert binary_path(2) == f"binaries/{fmpy.platform}/tailwalker_ctrnn{fmpy.sharedLibraryExtension}"
    assert binary_path(3) == f"binaries/{fmpy.platform_tuple}/tailwalker_ctrnn{fmpy.sharedLibraryExtension}"


@pytest.mark.skipif(__import__("shutil").which("cmake") is None, reason="fmpy rebuilds with CMake")
@pytest.mark.parametrize("version", VERSIONS)
def test_fmpy_rebuilds_the_binary_from_the_sources(tmp_path, version):
    """What another platform does: drop the binary, let fmpy build it from sources/, run it."""
    import shutil

    import fmpy
    from fmpy.build import build_platform_binary

    from tailwalker.fmu.cache import cached_fmu
    from tailwalker.fmu.slave import FmuController

    unzipped = tmp_path / "fmu"
    fmpy.extract(str(cached_fmu(version)), str(unzipped))
    shutil.rmtree(unzipped / "binaries")
    (tmp_path / "build").mkdir()
    build_platform_binary(str(unzipped), build_dir=str(tmp_path / "build"))
    assert (unzipped / binary_path(version)).is_file()
    rebuilt = tmp_path / "rebuilt.fmu"
    shutil.make_archive(str(rebuilt.with_suffix("")), "zip", unzipped)
    rebuilt.with_suffix(".zip").rename(rebuilt)
    genes = random_genome(np.random.default_rng(12))
    ref = ReferenceController()
    with FmuController(rebuilt) as ctrl:
        assert ctrl.reset(genes) == ref.reset(genes)
        for _ in range(100):
            a, b = ctrl.step(0.05, 0.01), ref.step(0.05, 0.01)
        assert np.abs(np.subtract(a, b)).max() <= 1e-12


def test_each_genome_and_setting_gets_its_own_guid_and_a_generation_time(tmp_path):
    """The GUID (FMI 3: instantiation token) follows every start value, so no two controllers share one;
    generationDateAndTime is written at export (not into the build cache's key)."""
    from tailwalker.fmu.cache import cache_key

    guids = set()
    for name, genes, settings in (("a", [0.25] * 24, None), ("b", [0.26] + [0.25] * 23, None),
                                  ("c", [0.25] * 24, ControllerSettings(slope_unit="deg"))):
        md = read_model_description(str(export_fmu(tmp_path / f"{name}.fmu", 2, genes, settings)))
        guids.add(md.guid)
        assert md.generationDateAndTime and md.generationDateAndTime.endswith("Z")
    assert len(guids) == 3
    assert cache_key(2, [0.25] * 24) == cache_key(2, [0.25] * 24)
