"""The framework's structure: layers that import downwards only, config as data, a declared contract.

docs/explanation/architecture.md explains the layers; this file holds them:

- every module of ``optim/`` and of the models (``optim.problems``) is in one layer (:data:`LAYERS`), and
  imports only from its own layer and the layers below it that :data:`MAY_IMPORT` names — every import,
  deferred ones too;
- the architecture page's table lists exactly these modules in these layers, with these rules;
- ``optim/config.py`` reads YAML into settings and imports neither the registry nor the solvers;
  the models and the Problem contract take their schema types from the leaf ``optim.schema``;
- no import cycle among the modules of ``optim/``;
- capabilities are declared, never discovered: no ``hasattr`` on a problem in ``optim/``;
- a model module imports no ``_private`` name of the framework;
- no module of the framework or the models is longer than 600 lines.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FRAMEWORK = ROOT / "optim"
MODELS = ROOT / "problems"
ARCHITECTURE_PAGE = ROOT / "docs" / "explanation" / "architecture.md"
#: longest module: past it, a module holds more than one concept and is split (no exemption)
MAX_LINES = 600

#: every module's layer, from the top; ``package.*`` is the package and every module below it
LAYERS: dict[str, tuple[str, ...]] = {
    "face": ("optim", "optim.__main__", "optim.api", "optim.api_studies", "optim.api_uncertainty", "optim.api_values",
             "optim.cli", "optim.cli_parser", "optim.config_schema", "optim.describe", "optim.scaffold"),
    "reports": ("optim.mechanism_figure", "optim.report", "optim.report_findings", "optim.report_robust",
                "optim.run_figures"),
    "studies": ("optim.bench", "optim.bench_processes", "optim.compare", "optim.peer", "optim.pick",
                "optim.robust_compare", "optim.sensitivity", "optim.sweep",
                "optim.sweep_case", "optim.tolerance", "optim.workers"),
    "assembly": ("optim.assembly", "optim.registry", "optim.runner"),
    "results": ("optim.results", "optim.run_directory"),
    "solvers": ("optim.checkpoint", "optim.solvers", "optim.solvers.base", "optim.solvers.compiled_derivatives",
                "optim.solvers.generation_hypervolume", "optim.solvers.hybrid", "optim.solvers.mixed_integer",
                "optim.solvers.arrays", "optim.solvers.moea", "optim.solvers.moead",
                "optim.solvers.nlp", "optim.solvers.nsga2_arrays", "optim.solvers.population_checkpoint",
                "optim.solvers.survival"),
    "config": ("optim.config", "optim.examples", "optim.solver_settings", "optim.tolerance_spec"),
    "problems": ("optim.problems.*",),
    "contract and evaluation": ("optim.batch", "optim.inputs", "optim.jit_cache", "optim.model_check", "optim.ops",
                                "optim.problem", "optim.problem.base", "optim.problem.catalogue",
                                "optim.problem.evaluation",
                                "optim.problem.geometry",
                                "optim.problem.mistakes", "optim.problem.mixed_encoding", "optim.problem.model",
                                "optim.problem.named",
                                "optim.problem.robust", "optim.problem.selection", "optim.problem.specs",
                                "optim.problem.terms",
                                "optim.problem.uncertain", "optim.problem.margins", "optim.problem.worst_cases",
                                "optim.pymoo_problem"),
    "leaves": ("optim.atomic", "optim.blas_threads", "optim.csv_writer", "optim.designs", "optim.errors",
               "optim.indicators", "optim.interrupts", "optim.native_output",
               "optim.os_errors", "optim.pareto", "optim.plotting", "optim.sampling", "optim.schema",
               "optim.statistics", "optim.tables", "optim.timing", "optim.yaml_reader"),
}
#: the layers a layer's modules may import besides their own: the solvers and the results know the contract, never
#: a model; the config is data (it builds no problem and runs no solver); the models know the contract and leaves
MAY_IMPORT: dict[str, tuple[str, ...]] = {
    "face": ("reports", "studies", "assembly", "results", "solvers", "config", "problems", "contract and evaluation",
             "leaves"),
    "reports": ("studies", "assembly", "results", "solvers", "config", "problems", "contract and evaluation",
                "leaves"),
    "studies": ("assembly", "results", "solvers", "config", "problems", "contract and evaluation", "leaves"),
    "assembly": ("results", "solvers", "config", "problems", "contract and evaluation", "leaves"),
    "results": ("solvers", "config", "contract and evaluation", "leaves"),
    "solvers": ("config", "contract and evaluation", "leaves"),
    "config": ("leaves",),
    "problems": ("contract and evaluation", "leaves"),
    "contract and evaluation": ("leaves",),
    "leaves": (),
}


def modules(folder: Path, package: str) -> dict[str, Path]:
    out = {}
    for path in sorted(folder.rglob("*.py")):
        parts = list(path.relative_to(folder).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join([package, *parts])] = path
    return out


def every_module() -> dict[str, Path]:
    """The modules of the framework and of the models, by the name they are imported as."""
    return {**modules(FRAMEWORK, "optim"), **modules(MODELS, "optim.problems")}


def imported(path: Path, name: str = "") -> list[tuple[str, list[str], int]]:
    """(module, names, line) of every import in the file that runs, at any depth (not ``if TYPE_CHECKING:``).

    A relative import is resolved against ``name``, the file's own module (ignored without it)."""
    found = []
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and ast.unparse(node.test) == "TYPE_CHECKING":
            node.body = []  # type-only imports: never executed
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.extend((alias.name, [], node.lineno) for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.module, [alias.name for alias in node.names], node.lineno))
        elif isinstance(node, ast.ImportFrom) and node.level > 0 and name:
            base = package[:len(package) - (node.level - 1)]
            module = ".".join([*base, *([node.module] if node.module else [])])
            found.append((module, [alias.name for alias in node.names], node.lineno))
    return found


def import_edges(name: str, path: Path, mods: dict[str, Path]) -> list[tuple[str, int]]:
    """(module, line) of every module of ``mods`` that the module ``name`` imports, itself excepted."""
    edges = []
    for module, names, line in imported(path, name):
        # `from optim import indicators` imports the module optim.indicators, not the package's own code
        submodules = [f"{module}.{n}" for n in names if f"{module}.{n}" in mods]
        candidates = submodules if names and len(submodules) == len(names) else [module, *submodules]
        edges.extend((target, line) for target in candidates if target in mods and target != name)
    return edges


def layer_of(module: str) -> str | None:
    """The layer :data:`LAYERS` puts ``module`` in (None: in none)."""
    for layer, entries in LAYERS.items():
        for entry in entries:
            if module == entry or (entry.endswith(".*") and (module == entry[:-2] or module.startswith(entry[:-1]))):
                return layer
    return None


def test_every_module_is_in_one_layer():
    mods = every_module()
    unassigned = [name for name in mods if layer_of(name) is None]
    assert unassigned == [], (
        f"modules in no layer: {', '.join(unassigned)}; assign each to the layer of what it does (LAYERS in "
        "tests/test_architecture.py and the table of docs/explanation/architecture.md)")
    entries = [entry for layer in LAYERS.values() for entry in layer]
    assert len(entries) == len(set(entries)), "a module is in two layers"
    gone = [entry for entry in entries if entry.removesuffix(".*") not in mods]
    assert gone == [], f"LAYERS names modules that do not exist: {gone}"
    assert set(MAY_IMPORT) == set(LAYERS) and all(set(below) <= set(LAYERS) for below in MAY_IMPORT.values())


def test_a_module_imports_only_its_own_layer_and_the_layers_below_it():
    mods = every_module()
    upward = []
    for name, path in mods.items():
        layer = layer_of(name)
        for target, line in import_edges(name, path, mods):
            if layer_of(target) not in (layer, *MAY_IMPORT[layer]):
                upward.append(f"{path.relative_to(ROOT)}:{line}: {name} ({layer}) imports {target} "
                              f"({layer_of(target)})")
    assert upward == [], "imports against the layers (move the function to the layer it belongs to):\n" + "\n".join(
        upward)


def architecture_table() -> dict[str, tuple[set[str], set[str]]]:
    """The architecture page's table: layer → (the layers it may import, its modules)."""
    table = {}
    for line in ARCHITECTURE_PAGE.read_text(encoding="utf-8").splitlines():
        cells = [cell.strip() for cell in line.strip().strip("|").split("|")] if line.startswith("|") else []
        if len(cells) == 3 and cells[0].startswith("**"):
            below = {layer.strip() for layer in cells[1].split(",")} - {"—"}
            table[cells[0].strip("*")] = below, set(re.findall(r"`([^`]+)`", cells[2]))
    return table


def test_the_architecture_page_lists_every_module_in_its_layer():
    table = architecture_table()
    assert list(table) == list(LAYERS), "the page's layers, from the top, are those of LAYERS"
    for layer, (below, listed) in table.items():
        assert listed == set(LAYERS[layer]), (
            f"docs/explanation/architecture.md: layer {layer}: lists {sorted(listed - set(LAYERS[layer]))} "
            f"that LAYERS does not put there, lacks {sorted(set(LAYERS[layer]) - listed)}")
        assert below == set(MAY_IMPORT[layer]), f"docs/explanation/architecture.md: layer {layer}: may import"


def test_config_is_data_and_models_use_the_schema_module():
    config = (FRAMEWORK / "config.py").read_text(encoding="utf-8")
    assert "registry" not in config and "solvers" not in config
    for path in [*(FRAMEWORK / "problem").glob("*.py"), *MODELS.rglob("*.py")]:
        assert "optim.config" not in path.read_text(encoding="utf-8"), path
    schema_imports = {module for module, _, _ in imported(FRAMEWORK / "schema.py") if module.startswith("optim")}
    assert schema_imports <= {"optim.errors"}, "optim.schema is a leaf: it imports only optim.errors"


def test_no_import_cycle_in_the_framework():
    mods = modules(FRAMEWORK, "optim")
    graph = {name: {target for target, _ in import_edges(name, path, mods)} for name, path in mods.items()}

    def reaches(start: str, goal: str, seen: set[str]) -> bool:
        for nxt in graph[start]:
            if nxt == goal or (nxt not in seen and (seen.add(nxt) or reaches(nxt, goal, seen))):
                return True
        return False

    cycles = [name for name in graph if reaches(name, name, set())]
    assert cycles == [], f"modules on an import cycle: {cycles}"


def test_capabilities_are_declared_not_discovered():
    offenders = []
    for path in FRAMEWORK.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) in ("hasattr", "getattr"):
                subject = ast.unparse(node.args[0]) if node.args else ""
                if "problem" in subject or "candidate" in subject:
                    offenders.append(f"{path.relative_to(ROOT)}:{node.lineno}: {ast.unparse(node)}")
    assert offenders == []


def test_models_import_no_private_framework_name():
    offenders = []
    for path in MODELS.rglob("*.py"):
        for module, names, line in imported(path):
            if module.startswith("optim") and (any(n.startswith("_") for n in names)
                                               or any(p.startswith("_") for p in module.split("."))):
                offenders.append(f"{path.relative_to(ROOT)}:{line}: {module} {names}")
    assert offenders == []


def test_modules_are_split_by_concept():
    long = []
    for path in [*FRAMEWORK.rglob("*.py"), *MODELS.rglob("*.py")]:
        text = path.read_text(encoding="utf-8")
        lines = text.count("\n")
        if lines > MAX_LINES:
            long.append(f"{path.relative_to(ROOT)}: {lines} lines")
    assert long == [], f"modules over {MAX_LINES} lines (split each by concept): {long}"


def test_nothing_in_the_repository_points_outside_it():
    outside = "../" + "shared"  # the old notes' place beside the checkout (spelt so that this file is clean too)
    for path in [ROOT / "README.md", *ROOT.glob("*.md"), *(ROOT / "docs").glob("*.md"), *(ROOT / "configs").rglob("*"),
                 *FRAMEWORK.rglob("*.py"), *MODELS.rglob("*.py"), *(ROOT / "tests").glob("*.py")]:
        if path.is_file():
            assert outside not in path.read_text(encoding="utf-8"), path
