"""What the test extra installs (pyproject.toml, ``pip install -e ".[test]"``) is imported plainly by
the tests that need it: a missing package is a failure, never a skip that hides the tests it guards."""
import ast
import importlib
import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: a distribution's import name where it differs from the distribution's name
IMPORT_NAMES = {"dask[distributed]": "dask.distributed"}


def extra_imports() -> list[str]:
    """The import names of the test extra's packages (``dask[distributed]`` -> ``dask.distributed``)."""
    extra = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]["test"]
    names = []
    for requirement in extra:
        name = re.match(r"[A-Za-z0-9_.\-]+(\[[^\]]*\])?", requirement).group(0)
        names.append(IMPORT_NAMES.get(name, re.sub(r"\[.*", "", name).replace("-", "_")))
    return names


def skipped_imports(tree: ast.Module) -> list[tuple[int, str]]:
    """The line and module of every ``pytest.importorskip("module")`` in a test file."""
    found = []
    for node in ast.walk(tree):
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "importorskip"
                and node.args and isinstance(node.args[0], ast.Constant)):
            found.append((node.lineno, node.args[0].value))
    return found


def test_the_test_extra_is_installed():
    """Every package of the test extra imports here (they are the suite's, so the suite needs them)."""
    names = extra_imports()
    assert "dask.distributed" in names and "libcosimpy" in names
    for name in names:
        importlib.import_module(name)


def test_no_test_skips_on_a_package_of_the_test_extra():
    """``pytest.importorskip`` of a package the test extra installs would turn its absence into a
    skip: the Dask tests of test_evolution.py and test_calibration.py import Dask instead."""
    extra = {name.split(".")[0] for name in extra_imports()}
    offending = []
    for path in sorted((ROOT / "tests").glob("*.py")):
        for line, module in skipped_imports(ast.parse(path.read_text(encoding="utf-8"))):
            if module.split(".")[0] in extra:
                offending.append(f"{path.name}:{line}: importorskip({module!r})")
    assert offending == []
