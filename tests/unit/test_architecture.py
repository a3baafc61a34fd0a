"""The import graph of ``npmdm_cli``: one-way layers, and the imports left inside functions.

The contracts live in ``pyproject.toml`` (``[tool.importlinter]``); grimp, which import-linter
builds its graph with, sees every import statement, inside functions and under
``TYPE_CHECKING`` too. An import inside a function is allowed only where it is listed in
:data:`LATE_IMPORTS`, with its reason: a heavy dependency loaded late on purpose (numba,
scipy, pandas, matplotlib, dask, the compiled engine), so that ``npmdm --help`` and
``npmdm validate`` stay fast. Any other one fails, and so does an entry that no longer
occurs.

After moving code, regenerate the list (the reasons already written are kept; new entries
get ``REASON?``, which fails until replaced)::

    python tests/unit/test_architecture.py > /tmp/late.py
"""

from __future__ import annotations

import ast
import contextlib
import graphlib
import importlib.util
import io
import re
import sys
from pathlib import Path

import grimp
import pytest
from import_contracts import LINT, ROOT, layers, layers_contract
from importlinter import configuration
from importlinter.application.use_cases import lint_imports

PACKAGE = ROOT / "npmdm_cli"
MISSING = "REASON?"

_NUMBA = "numba (~1 s); the configuration and validate must not load it"
_SCIPY = "scipy (~0.2-2 s); the configuration and validate must not load it"
_PANDAS = "pandas (~0.5 s), only to write or read tables"
_MPL = "matplotlib (~0.5 s), only to draw figures"
_RUN_ONLY = "the record models and metrics (~30 ms): validate needs neither"
_EXECUTORS = "the executors import the engine's numba code; validate and reused runs need none"
_RICH = "rich (~0.1 s), only to draw a table or a live display"
_API = "the library API loads the CLI's machinery on first call: `import npmdm_cli` stays cheap"
_COMMAND = "a command's machinery, imported when the command runs: `npmdm --help` stays light"
_YAML = "PyYAML, only to print `validate --resolved`"
_RUAMEL = "ruamel.yaml (~40 ms) and the report's pages, only when `metrics` writes a report"
_PYDANTIC_ERR = "pydantic's error types, only to format a validation error"
_WITH_MODEL = "the machine models' registry (pandas), only when a run is given --model"
_JUDGED = (
    "the schema (pydantic, the models), only to resolve a catalogue config a manifest is "
    "compared with: a page reused from its stamp needs neither"
)

#: ``(importing module, imported module) -> why it is imported inside a function``.
LATE_IMPORTS: dict[tuple[str, str], str] = {
    ("npmdm_cli.fingerprint", "importlib.metadata"): (
        "importlib.metadata (~20 ms), only for the library versions of a manifest or stamp: "
        "every start-up imports fingerprint"
    ),
    ("npmdm_cli.util.jit", "numba.core.event"): _NUMBA,
    ("npmdm_cli", "npmdm_cli.api"): _API,
    ("npmdm_cli.analysis.fast", "scipy.fft"): _SCIPY,
    ("npmdm_cli.analysis.fast", "scipy.fft._pocketfft.pypocketfft"): _SCIPY,
    ("npmdm_cli.analysis.fast", "scipy.signal"): _SCIPY,
    ("npmdm_cli.api", "npmdm_cli.calibration.registry"): _API,
    ("npmdm_cli.api", "npmdm_cli.calibration.run_setup"): _API,
    ("npmdm_cli.api", "npmdm_cli.cli.api_terms"): _API,
    ("npmdm_cli.api", "npmdm_cli.cli.app"): _API,
    ("npmdm_cli.api", "npmdm_cli.cli.presets"): _API,
    ("npmdm_cli.api", "npmdm_cli.report.pages"): _API,
    ("npmdm_cli.api", "npmdm_cli.study.executors.base"): _API,
    ("npmdm_cli.api", "npmdm_cli.study.experiment"): _API,
    ("npmdm_cli.api", "npmdm_cli.study.records"): _API,
    ("npmdm_cli.api", "npmdm_cli.thesis.reproduce"): _API,
    ("npmdm_cli.api", "npmdm_cli.tuning.config"): _API,
    ("npmdm_cli.api", "npmdm_cli.tuning.paths"): _API,
    ("npmdm_cli.api", "npmdm_cli.tuning.session"): _API,
    ("npmdm_cli.api", "npmdm_cli.thesis.runs"): _API,
    ("npmdm_cli.api", "pandas"): _PANDAS,
    ("npmdm_cli.calibration.output", "matplotlib"): _MPL,
    ("npmdm_cli.calibration.output", "matplotlib.pyplot"): _MPL,
    ("npmdm_cli.calibration.run_setup", "npmdm_cli.calibration.output"): _WITH_MODEL,
    ("npmdm_cli.calibration.run_setup", "npmdm_cli.calibration.registry"): _WITH_MODEL,
    ("npmdm_cli.calibration.session", "rich.console"): _RICH,
    ("npmdm_cli.calibration.session", "rich.live"): _RICH,
    ("npmdm_cli.cli.app", "npmdm_cli.study.executors.base"): _COMMAND,
    ("npmdm_cli.cli.app", "npmdm_cli.study.records"): _COMMAND,
    ("npmdm_cli.cli.app", "npmdm_cli.study.rows"): _COMMAND,
    ("npmdm_cli.cli.bench", "npmdm_cli.bench"): _COMMAND,
    ("npmdm_cli.cli.calibrate", "npmdm_cli.calibration.cv_claims"): _COMMAND,
    ("npmdm_cli.cli.calibrate", "npmdm_cli.calibration.folds"): _COMMAND,
    ("npmdm_cli.cli.calibrate", "npmdm_cli.calibration.output"): _COMMAND,
    ("npmdm_cli.cli.calibrate", "npmdm_cli.calibration.session"): _COMMAND,
    ("npmdm_cli.cli.calibrate", "npmdm_cli.published.bands"): _COMMAND,
    ("npmdm_cli.cli.configs", "npmdm_cli.control.design"): _COMMAND,
    ("npmdm_cli.cli.configs", "npmdm_cli.study.designs"): _COMMAND,
    ("npmdm_cli.cli.configs", "npmdm_cli.study.experiment"): _COMMAND,
    ("npmdm_cli.cli.configs", "npmdm_cli.study.matrix"): _COMMAND,
    ("npmdm_cli.cli.configs", "numpy"): _COMMAND,
    ("npmdm_cli.cli.configs", "yaml"): _YAML,
    ("npmdm_cli.cli.experiments", "npmdm_cli.config.controller_overlay"): _COMMAND,
    ("npmdm_cli.cli.tune", "npmdm_cli.calibration.session"): _COMMAND,
    ("npmdm_cli.cli.tune", "npmdm_cli.tuning.session"): _COMMAND,
    ("npmdm_cli.cli.tune", "npmdm_cli.tuning.check"): _COMMAND,
    ("npmdm_cli.cli.experiments", "npmdm_cli.calibration.registry"): _COMMAND,
    ("npmdm_cli.cli.experiments", "npmdm_cli.calibration.run_setup"): _COMMAND,
    ("npmdm_cli.cli.experiments", "npmdm_cli.cli.ensemble"): _COMMAND,
    ("npmdm_cli.cli.experiments", "npmdm_cli.published.bands"): _COMMAND,
    ("npmdm_cli.cli.experiments", "npmdm_cli.thesis.bands"): _COMMAND,
    ("npmdm_cli.cli.experiments", "npmdm_cli.study.experiment"): _COMMAND,
    ("npmdm_cli.cli.experiments", "npmdm_cli.thesis.reproduce"): _COMMAND,
    ("npmdm_cli.cli.experiments", "npmdm_cli.thesis.runs"): _COMMAND,
    ("npmdm_cli.cli.logs", "npmdm_cli.logs.commands"): _COMMAND,
    ("npmdm_cli.cli.models", "npmdm_cli.calibration.output"): _COMMAND,
    ("npmdm_cli.cli.models", "npmdm_cli.calibration.protocol"): _COMMAND,
    ("npmdm_cli.cli.models", "npmdm_cli.calibration.registry"): _COMMAND,
    ("npmdm_cli.cli.presets", "npmdm_cli.config.sections"): _COMMAND,
    ("npmdm_cli.cli.presets", "npmdm_cli.control.laws"): _COMMAND,
    ("npmdm_cli.cli.presets", "npmdm_cli.control.laws.options"): _COMMAND,
    ("npmdm_cli.cli.tables", "rich.box"): _RICH,
    ("npmdm_cli.cli.tables", "rich.console"): _RICH,
    ("npmdm_cli.cli.tables", "rich.table"): _RICH,
    ("npmdm_cli.cli.report", "npmdm_cli.report.pages"): _COMMAND,
    ("npmdm_cli.cli.report", "npmdm_cli.thesis.runs"): _COMMAND,
    ("npmdm_cli.published.judged", "pydantic"): _JUDGED,
    ("npmdm_cli.published.judged", "npmdm_cli.config.schema"): _JUDGED,
    ("npmdm_cli.published.judged", "npmdm_cli.config.overrides"): _JUDGED,
    ("npmdm_cli.published.judged", "npmdm_cli.config.yaml"): _JUDGED,
    ("npmdm_cli.published.judged", "npmdm_cli.study.experiment"): _JUDGED,
    ("npmdm_cli.config.errors", "pydantic"): _PYDANTIC_ERR,
    ("npmdm_cli.config.sections", "npmdm_cli.models.extended_plant"): _NUMBA,
    ("npmdm_cli.control.design", "scipy.linalg"): _SCIPY,
    ("npmdm_cli.control.observer", "scipy.signal"): _SCIPY,
    ("npmdm_cli.logs.commands", "npmdm_cli.identification.report"): _MPL,
    ("npmdm_cli.logs.commands", "npmdm_cli.identification.segments"): _SCIPY,
    ("npmdm_cli.logs.commands", "npmdm_cli.identification.stribeck"): _SCIPY,
    ("npmdm_cli.logs.commands", "npmdm_cli.report.pages"): _RUAMEL,
    ("npmdm_cli.models.estimators", "scipy.signal"): _SCIPY,
    (
        "npmdm_cli.models.sensor",
        "scipy.signal",
    ): "scipy.signal (~0.35-2 s), only for coloured noise",
    ("npmdm_cli.progress", "rich.progress"): "rich.progress (~0.1-0.4 s), only when a bar is shown",
    ("npmdm_cli.published.cell_source", "pandas"): _PANDAS,
    ("npmdm_cli.published.claims", "pandas"): _PANDAS,
    ("npmdm_cli.published.compare", "pandas"): _PANDAS,
    ("npmdm_cli.published.evaluation", "pandas"): _PANDAS,
    ("npmdm_cli.published.tables", "pandas"): _PANDAS,
    ("npmdm_cli.published.verdicts", "pandas"): _PANDAS,
    ("npmdm_cli.report.axes", "matplotlib.ticker"): _MPL,
    ("npmdm_cli.report.background", "npmdm_cli.report.plots"): _PANDAS,
    ("npmdm_cli.report.background", "npmdm_cli.report.traces"): _MPL,
    ("npmdm_cli.report.experiment_page", "npmdm_cli.report.traces"): _MPL,
    ("npmdm_cli.report.experiment_page", "pandas"): _PANDAS,
    ("npmdm_cli.report.index_page", "npmdm_cli.report.traces"): _MPL,
    ("npmdm_cli.report.index_page", "pandas"): _PANDAS,
    ("npmdm_cli.report.model_pages", "npmdm_cli.report.figures.common"): _MPL,
    ("npmdm_cli.report.pages", "npmdm_cli.report.model_pages"): _PANDAS,
    ("npmdm_cli.report.pages", "npmdm_cli.report.plots"): _PANDAS,
    ("npmdm_cli.report.pages", "npmdm_cli.report.traces"): _MPL,
    ("npmdm_cli.report.pages", "pandas"): _PANDAS,
    ("npmdm_cli.report.plots", "matplotlib"): _MPL,
    ("npmdm_cli.report.plots", "matplotlib.pyplot"): _MPL,
    ("npmdm_cli.report.plots", "npmdm_cli.report.figures.common"): _MPL,
    ("npmdm_cli.report.tables", "pandas"): _PANDAS,
    (
        "npmdm_cli.study.designs",
        "npmdm_cli.control.observer",
    ): "control.observer imports scipy.linalg; validate solves no observer design",
    (
        "npmdm_cli.study.executors.dask_cluster",
        "dask.distributed",
    ): "dask (~1 s, an optional extra), only with --scheduler",
    (
        "npmdm_cli.study.executors.dask_cluster",
        "distributed.deploy.spec",
    ): "dask (an optional extra), only when an interrupted LocalCluster is abandoned",
    (
        "npmdm_cli.study.executors.dask_cluster",
        "psutil",
    ): "installed with the optional dask[distributed], only when a LocalCluster stops",
    ("npmdm_cli.study.experiment", "npmdm_cli.study.records"): _RUN_ONLY,
    ("npmdm_cli.study.experiment", "npmdm_cli.study.runner"): _RUN_ONLY,
    ("npmdm_cli.study.packing", "scipy.signal"): _SCIPY,
    ("npmdm_cli.study.records", "pandas"): _PANDAS,
    ("npmdm_cli.study.runner", "npmdm_cli.study.executors.dask_cluster"): _EXECUTORS,
    ("npmdm_cli.study.runner", "npmdm_cli.study.executors.local"): _EXECUTORS,
    ("npmdm_cli.study.runner", "npmdm_cli.study.executors.pool"): _EXECUTORS,
    ("npmdm_cli.thesis.runs", "pandas"): _PANDAS,
    ("npmdm_cli.thesis.reproduce", "npmdm_cli.calibration.registry"): _PANDAS,
    ("npmdm_cli.thesis.reproduce", "npmdm_cli.thesis.calibrated"): _PANDAS,
    ("npmdm_cli.thesis.reproduce", "npmdm_cli.thesis.check"): _PANDAS,
    ("npmdm_cli.thesis.reproduction", "pandas"): _PANDAS,
    (
        "npmdm_cli.util.jit",
        "numba",
    ): "numba (~1 s): the registry records kernel functions without it; the engine compiles",
}


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_module(name: str) -> bool:
    """Whether ``name`` is a module (not a function or class inside one), found on disk
    without importing anything."""
    top, *rest = name.split(".")
    if top == PACKAGE.name:
        roots = [ROOT / top]
    else:
        spec = importlib.util.find_spec(top)
        roots = [Path(p) for p in (spec.submodule_search_locations or [])] if spec else []
    for base in roots:
        path = base.joinpath(*rest)
        if (path / "__init__.py").is_file() or path.with_suffix(".py").is_file():
            return True
        if rest and any(path.parent.glob(path.name + ".*.so")):
            return True
    return False


def _targets(node: ast.Import | ast.ImportFrom, module: str, is_package: bool) -> list[str]:
    """The modules one import statement imports (``from a import b``: ``a.b`` if a module)."""
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names]
    if node.level:  # relative: resolved against the importing package
        base = module.split(".")
        base = base[: len(base) - node.level + (1 if is_package else 0)]
        source = ".".join(base + ([node.module] if node.module else []))
    else:
        source = node.module or ""
    out = []
    for alias in node.names:
        sub = f"{source}.{alias.name}"
        out.append(sub if _is_module(sub) else source)
    return out


def _walk(node: ast.AST, in_function: bool):
    """Every import statement under ``node``, with whether it is inside a function."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, ast.Import | ast.ImportFrom):
            yield child, in_function
        inner = isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda)
        yield from _walk(child, in_function or inner)


def scan() -> tuple[dict[tuple[str, str], list[int]], dict[str, set[str]]]:
    """Every import of the package: ``(late, top)``.

    ``late`` maps ``(module, imported)`` to the lines of the imports inside functions;
    ``top`` maps each module to what it imports outside functions (module level, class
    bodies, ``TYPE_CHECKING`` blocks).
    """
    late: dict[tuple[str, str], list[int]] = {}
    top: dict[str, set[str]] = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        module = _module_name(path)
        top[module] = set()
        tree = ast.parse(path.read_text(), filename=str(path))
        for node, in_function in _walk(tree, False):
            for target in _targets(node, module, path.name == "__init__.py"):
                if in_function:
                    late.setdefault((module, target), []).append(node.lineno)
                else:
                    top[module].add(target)
    return late, top


@pytest.fixture(scope="module")
def imports() -> tuple[dict[tuple[str, str], list[int]], dict[str, set[str]]]:
    return scan()


def test_imports_inside_functions_are_the_listed_ones(imports) -> None:
    late, _ = imports
    unlisted = [
        f"{m}:{lines[0]} imports {t}" for (m, t), lines in sorted(late.items())
        if (m, t) not in LATE_IMPORTS
    ]  # fmt: skip
    gone = [f"{m} -> {t}" for m, t in sorted(LATE_IMPORTS) if (m, t) not in late]
    assert not unlisted, (
        "imports inside functions that are not in LATE_IMPORTS (move them to the module "
        "top, or list them with the heavy dependency they defer):\n" + "\n".join(unlisted)
    )
    assert not gone, "LATE_IMPORTS entries no longer inside a function:\n" + "\n".join(gone)


def test_every_late_import_has_a_reason() -> None:
    missing = [
        f"{m} -> {t}" for (m, t), why in sorted(LATE_IMPORTS.items())
        if why == MISSING
    ]  # fmt: skip
    assert not missing, "LATE_IMPORTS without a reason:\n" + "\n".join(missing)


def _ignored_imports() -> list[tuple[str, str]]:
    pairs = []
    for contract in LINT["contracts"]:
        for expr in contract.get("ignored_imports", []):
            importer, imported = (s.strip() for s in expr.split("->"))
            pairs.append((importer, imported))
    return pairs


@pytest.mark.parametrize("importer,imported", _ignored_imports())
def test_an_ignored_import_of_a_contract_is_a_late_import(imports, importer, imported) -> None:
    """A contract may ignore only an import made inside a function, never at module top."""
    late, top = imports

    def covers(target: str) -> bool:
        return target == imported or target.startswith(imported + ".")

    assert any(m == importer and covers(t) for m, t in late), f"{importer} -> {imported}"
    assert not any(covers(t) for t in top[importer]), f"{importer} imports {imported} at the top"


@pytest.fixture(scope="module")
def graph() -> grimp.ImportGraph:
    """The graph import-linter checks, with the options of ``[tool.importlinter]``."""
    return grimp.build_graph(
        LINT["root_package"],
        include_external_packages=LINT.get("include_external_packages", False),
        exclude_type_checking_imports=LINT.get("exclude_type_checking_imports", False),
        cache_dir=None,
    )


def test_the_graph_sees_imports_inside_functions_and_type_checking(graph) -> None:
    """The contracts would miss a circle closed inside a function, were grimp blind to it."""
    assert graph.direct_import_exists(importer="npmdm_cli.util.jit", imported="numba")
    # study.designs names config.schema only under TYPE_CHECKING
    assert graph.direct_import_exists(
        importer="npmdm_cli.study.designs", imported="npmdm_cli.config.schema"
    )


#: Direct imports against the layers that are known and waiting to be moved (none).
PENDING_LAYER_BREAKS: set[tuple[str, str]] = set()


def test_no_direct_import_runs_up_the_layers(graph) -> None:
    """Each direct import between two packages goes down the layers (or between ``:``
    siblings); the same check as the layers contract, edge by edge, with the pending list."""
    # what the contract leaves out of its layers (``__main__``) sits above them all
    level = {name: (-1, False) for name in layers_contract().get("exhaustive_ignores", [])}
    for i, (names, independent) in enumerate(layers()):
        for name in names:
            level[name] = (i, independent)
    root = LINT["root_package"]
    breaks = set()
    for importer in graph.modules:
        if not importer.startswith(root + "."):
            continue
        for imported in graph.find_modules_directly_imported_by(importer):
            a, b = importer.split(".")[1], imported.split(".")
            if b[0] != root or len(b) < 2 or a == b[1]:
                continue
            assert a in level and b[1] in level, f"{importer} -> {imported}: not in the layers"
            (ia, indep), (ib, _) = level[a], level[b[1]]
            if ia > ib or (ia == ib and indep):
                breaks.add((importer, imported))
    assert not breaks - PENDING_LAYER_BREAKS, sorted(breaks - PENDING_LAYER_BREAKS)
    assert not PENDING_LAYER_BREAKS - breaks, (
        f"fixed, remove from PENDING_LAYER_BREAKS: {sorted(PENDING_LAYER_BREAKS - breaks)}"
    )


@pytest.fixture(scope="module")
def lint() -> tuple[bool, str]:
    """``lint-imports`` as CI runs it: ``(every contract kept, the report)``."""
    configuration.configure()
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        ok = lint_imports(
            config_filename=str(ROOT / "pyproject.toml"), cache_dir=None, no_logo=True
        )
    return ok, out.getvalue()


def test_import_linter_checks_every_contract(lint) -> None:
    """The contracts are read and checked (a configuration error would fail them all)."""
    _, report = lint
    counts = re.search(r"Contracts: (\d+) kept, (\d+) broken", report)
    assert counts, report
    assert sum(map(int, counts.groups())) == len(LINT["contracts"]), report


def test_import_linter_contracts_hold(lint) -> None:
    ok, report = lint
    assert ok, report


def _regenerate() -> str:
    """:data:`LATE_IMPORTS` for the tree as it is, keeping the reasons already written."""
    late, _ = scan()
    names = {
        v: k
        for k, v in globals().items()
        if k[:2] != "__" and k[1:].isupper() and isinstance(v, str)
    }
    lines = ["LATE_IMPORTS: dict[tuple[str, str], str] = {"]
    for key in sorted(late):
        why = LATE_IMPORTS.get(key, MISSING)
        lines.append(f"    {key!r}: {names.get(why, repr(why))},")
    lines.append("}")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    print(_regenerate())


def test_no_import_circle_between_modules(graph) -> None:
    """No module reaches itself through imports, counting those inside functions and under
    ``TYPE_CHECKING``, and a package's ``__init__`` and its submodules too (stdlib graphlib
    finds a cycle, if there is one)."""
    root = LINT["root_package"]
    edges = {
        module: {m for m in graph.find_modules_directly_imported_by(module) if m.startswith(root)}
        for module in graph.modules
        if module == root or module.startswith(root + ".")
    }
    try:
        graphlib.TopologicalSorter(edges).prepare()
    except graphlib.CycleError as exc:
        pytest.fail(f"import circle: {' -> '.join(exc.args[1])}")
