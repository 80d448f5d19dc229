"""The loaded Exudyn is recorded as it is: its version and which compiled module EXUDYN_MODULE chose."""
import json
import os
import subprocess
import sys

import pytest

from tailwalker.model.engine import FAST_MODULE_VALUE, FAST_MODULE_VARIABLE, engine


def _engine_in_child(value):
    env = {k: v for k, v in os.environ.items() if k != FAST_MODULE_VARIABLE}
    if value is not None:
        env[FAST_MODULE_VARIABLE] = value
    code = ("import json, exudyn; from tailwalker.model.engine import engine; "
            "print(json.dumps({**engine(), 'attempts': exudyn._importAttempts}))")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])  # Exudyn prints a note of its own when it loads the fast one


def test_engine_names_the_loaded_module():
    """The record names the compiled extension actually loaded (the shared library behind it, as the
    import system holds it) and the installed distributions' versions (as pip recorded them)."""
    import importlib.metadata as md
    import pathlib

    info = engine()
    loaded = [m for name, m in sys.modules.items() if name.startswith("exudyn.exudynCPP")
              and getattr(m, "__file__", "").endswith(".so")]
    assert len(loaded) == 1
    assert pathlib.Path(loaded[0].__file__).name.split(".")[0] == info["exudyn_module"]
    assert info["exudyn"] == md.version("exudyn") and info["mujoco"] == md.version("mujoco")


def test_the_environment_variable_chooses_the_module_and_the_record_follows():
    assert _engine_in_child(None)["exudyn_module"] == "exudynCPP"
    fast = _engine_in_child(FAST_MODULE_VALUE)
    if any("AVX2" in outcome for _, outcome in fast["attempts"]):
        pytest.skip("this CPU has no AVX2: Exudyn loads exudynCPP whatever the variable says")
    assert fast["exudyn_module"] == "exudynCPPfast"
