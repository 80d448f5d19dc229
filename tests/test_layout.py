"""The package's layout rules: command-line modules are not libraries, and one module chooses
matplotlib's backend."""
import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: the subpackages of tailwalker and their folders (pyproject.toml's package-dir)
SUBPACKAGES = ("model", "controller", "fmu", "trial", "evolve", "studies")


def modules() -> dict[str, ast.Module]:
    """Every module of the package by its dotted name, parsed."""
    found = {}
    for folder in SUBPACKAGES:
        for path in sorted((ROOT / folder).glob("*.py")):
            name = f"tailwalker.{folder}" + ("" if path.stem == "__init__" else f".{path.stem}")
            found[name] = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    return found


def is_cli(module: str) -> bool:
    """A command-line module: ``cli.py`` or ``*_cli.py``."""
    last = module.rsplit(".", 1)[-1]
    return last == "cli" or last.endswith("_cli")


def imported(module: str, tree: ast.Module) -> set[str]:
    """The modules ``module`` imports anywhere (also inside functions), relative imports resolved;
    ``from package import name`` counts as importing ``package.name`` too, since the name may be a module."""
    package = module if module.endswith(tuple(f".{f}" for f in SUBPACKAGES)) else module.rsplit(".", 1)[0]
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parent = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                base = f"{parent}.{base}" if base else parent
            names.add(base)
            names.update(f"{base}.{alias.name}" for alias in node.names)
    return names


def test_only_command_line_modules_import_command_line_modules():
    wrong = sorted(f"{name} imports {target}" for name, tree in modules().items() if not is_cli(name)
                   for target in imported(name, tree) if target.startswith("tailwalker.") and is_cli(target))
    assert not wrong, "move what they take into a library module: " + "; ".join(wrong)


def test_a_command_line_takes_only_register_from_another():
    """Between command lines only a subcommand's registration passes (``fmu`` adds ``export-plant``)."""
    wrong = sorted(f"{name} takes {alias.name} from {node.module}" for name, tree in modules().items() if is_cli(name)
                   for node in ast.walk(tree) if isinstance(node, ast.ImportFrom) and is_cli(node.module or "")
                   for alias in node.names if alias.name != "register")
    assert not wrong, wrong


def calls_matplotlib_use(tree: ast.Module) -> bool:
    """Whether the module calls ``matplotlib.use`` (under any name it imported matplotlib as)."""
    aliases = {alias.asname or alias.name for node in ast.walk(tree) if isinstance(node, ast.Import)
               for alias in node.names if alias.name == "matplotlib"}
    direct = {alias.asname or alias.name for node in ast.walk(tree)
              if isinstance(node, ast.ImportFrom) and node.module == "matplotlib"
              for alias in node.names if alias.name == "use"}
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            if isinstance(f, ast.Attribute) and f.attr == "use" and isinstance(f.value, ast.Name) and f.value.id in aliases:
                return True
            if isinstance(f, ast.Name) and f.id in direct:
                return True
    return False


def test_one_module_chooses_the_matplotlib_backend():
    callers = sorted(name for name, tree in modules().items() if calls_matplotlib_use(tree))
    assert callers == ["tailwalker.model.plotting"], callers


def test_the_walk_finds_the_package():
    """The rules above read every module: the walk sees the command lines and the plotting module."""
    found = modules()
    assert {"tailwalker.model.cli", "tailwalker.studies.cli", "tailwalker.studies.plant_cli", "tailwalker.model.plotting"} <= set(found)
    assert is_cli("tailwalker.studies.plant_cli") and not is_cli("tailwalker.studies.claims")


#: the layers, bottom up: a module imports only from its own layer or the layers below it. The
#: model (the plant and its engines, the slope profiles) at the bottom, the controller (which sets
#: the model's gait command) on it, the FMUs (of the controller and of the plant), the trial (one
#: controller and one plant in closed loop), the evolution, and the studies with the command line
LAYERS: dict[str, int] = {"model": 0, "controller": 1, "fmu": 2, "trial": 3, "evolve": 4, "studies": 5}


def test_every_import_runs_down_the_layers():
    assert set(LAYERS) == set(SUBPACKAGES)
    wrong = []
    for name, tree in modules().items():
        here = LAYERS[name.split(".")[1]]
        for target in imported(name, tree):
            parts = target.split(".")
            if len(parts) > 1 and parts[0] == "tailwalker" and parts[1] in LAYERS and LAYERS[parts[1]] > here:
                wrong.append(f"{name} imports {target}")
    assert not wrong, "an import runs back up the layers: " + "; ".join(sorted(set(wrong)))


def test_the_layer_rule_would_see_an_upward_import():
    """The rule reads real imports: a model module importing the trial is caught."""
    tree = ast.parse("from tailwalker.trial.trial import run_trial\n")
    assert "tailwalker.trial.trial" in imported("tailwalker.model.run", tree)
