"""cached_fmu builds once and reuses the FMU (tailwalker.fmu.cache)."""
from tailwalker.fmu.cache import CACHE_ENV, cache_key, cached_fmu


def test_builds_once_then_reuses(tmp_path, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    first = cached_fmu(2)
    mtime = first.stat().st_mtime_ns
    assert cached_fmu(2) == first and first.stat().st_mtime_ns == mtime
    assert first.parent == tmp_path


def test_key_changes_with_inputs():
    assert cache_key(2) != cache_key(3)
    assert cache_key(2) != cache_key(2, genes=[0.1] * 24)
    assert cache_key(2) == cache_key(2)
