"""cached_fmu builds once and reuses the FMU (tailwalker.fmu.cache)."""
import hashlib
import os
import subprocess
import sys

from tailwalker.fmu import cache
from tailwalker.fmu.build import CFLAGS, find_compiler, platform_folder
from tailwalker.fmu.cache import CACHE_ENV, cache_key, cached_fmu
from tailwalker.fmu.export import fmu_files


def test_builds_once_then_reuses(tmp_path, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    first = cached_fmu(2)
    mtime = first.stat().st_mtime_ns
    assert cached_fmu(2) == first and first.stat().st_mtime_ns == mtime
    assert first.parent == tmp_path


def test_key_changes_with_inputs():
    assert cache_key(2) != cache_key(3)
    assert cache_key(2) != cache_key(2, genes=[0.1] * 24)



def test_the_key_is_the_documented_hash_and_the_same_in_another_process():
    """The key is sha256 over the FMU's files (sorted by name, each ``name NUL text NUL``), then the
    compiler, its flags and the platform folder, cut to 16 hex digits (fmu/cache.py's docstring),
    computed here by hand; a fresh interpreter with another hash seed gets the same key, so the
    cache is shared between processes and sessions."""
    genes = [0.25] * 24
    for fmi_version, g in ((2, None), (3, None), (2, genes)):
        h = hashlib.sha256()
        for name in sorted(fmu_files(fmi_version, g)):
            h.update(f"{name}\0{fmu_files(fmi_version, g)[name]}\0".encode())
        h.update(" ".join([find_compiler(), *CFLAGS, platform_folder(fmi_version)]).encode())
        assert cache_key(fmi_version, g) == h.hexdigest()[:16]
    code = "from tailwalker.fmu.cache import cache_key; print(cache_key(2), cache_key(2, genes=[0.25] * 24))"
    other = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                           env={**os.environ, "PYTHONHASHSEED": "12345"})
    assert other.stdout.split() == [cache_key(2), cache_key(2, genes=genes)]


def test_any_change_to_a_file_of_the_fmu_changes_the_key(monkeypatch):
    """One more character in any one of the FMU's files is another key (another build)."""
    real = fmu_files
    before = cache_key(2)
    for changed in real(2):
        monkeypatch.setattr(cache, "fmu_files", lambda *a, _n=changed: {
            name: text + (" " if name == _n else "") for name, text in real(*a).items()})
        assert cache_key(2) != before, changed
