"""Import hygiene of the library, read from the source with ``ast`` (nothing is imported).

The layers (docs/architecture.md): design -> vehicle -> models (linear, sim, road) -> analyses
(ride) -> studies (study, paper) and controllers (active) -> report / CLI. These tests check
that imports only point down that list:

* nothing outside ``commands/`` and ``cli.py`` imports the CLI;
* the graph of module-level imports between tracksusp modules has no cycle (an import of
  ``tracksusp.a.b`` also runs ``tracksusp/a/__init__.py``, so it counts as importing both);
* no function-level import of a tracksusp module anywhere (such imports hide cycles), and
  function-level imports of third-party packages only for the optional heavy ones in
  :data:`LAZY_THIRD_PARTY` (the standard library is not checked);
* the model and analysis packages (linear, sim, road, ride) import no study, report, paper
  or controller code.
"""

from __future__ import annotations

import ast
import functools
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "tracksusp"

#: Third-party packages a function may import lazily, each optional or heavy and needed on one
#: path only: ``distributed`` (the Dask executor), ``tqdm`` (the progress bar), ``casadi`` (the
#: MPC's CasADi QP solvers), ``pandas`` (``Trajectory.to_pandas``, kept out of the simulator's
#: import). tracksusp's own modules are never imported lazily.
LAZY_THIRD_PARTY = frozenset({"distributed", "tqdm", "casadi", "pandas"})

#: Layers that must not import the higher layers listed with them.
LOWER_LAYERS = ("linear", "sim", "road", "ride")
HIGHER_LAYERS = ("study", "report", "paper", "active", "export", "commands", "cli")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


MODULES = {_module_name(p): p for p in sorted(SRC.rglob("*.py"))}


def _resolve(name: str) -> str | None:
    """The tracksusp module that ``import name`` loads (``from a import b``: a or a.b)."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _imports(path: Path):
    """``(names, lineno, top_level)`` of every import in the file (TYPE_CHECKING blocks out)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = []

    def visit(node, top):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.Import):
                out.append(([a.name for a in child.names], child.lineno, top))
            elif isinstance(child, ast.ImportFrom):
                if child.level:
                    raise AssertionError(f"{path}:{child.lineno}: relative import")
                base = child.module or ""
                names = [base] + [f"{base}.{a.name}" for a in child.names]
                out.append((names, child.lineno, top))
            elif isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda):
                visit(child, False)
            elif (
                isinstance(child, ast.If)
                and isinstance(child.test, ast.Name)
                and child.test.id == "TYPE_CHECKING"
            ):
                continue
            else:
                visit(child, top)

    visit(tree, True)
    return out


@functools.cache
def _graph() -> dict[str, set[str]]:
    """Module -> the tracksusp modules its module-level imports execute."""
    graph: dict[str, set[str]] = {m: set() for m in MODULES}
    for mod, path in MODULES.items():
        for names, _, top in _imports(path):
            if not top:
                continue
            for name in names:
                if not name.startswith("tracksusp"):
                    continue
                target = _resolve(name)
                if target is None:
                    continue
                # importing tracksusp.a.b first runs the packages tracksusp.a (not tracksusp)
                parts = target.split(".")
                chain = [".".join(parts[:k]) for k in range(2, len(parts) + 1)]
                for dep in chain:
                    # a package's own submodules run inside its __init__: no edge back to it
                    if dep != mod and not mod.startswith(dep + "."):
                        graph[mod].add(dep)
    return graph


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of ``graph`` as a list of modules, or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def dfs(v):
        state[v] = 1
        stack.append(v)
        for w in sorted(graph[v]):
            if state.get(w) == 1:
                return stack[stack.index(w) :] + [w]
            if w not in state:
                found = dfs(w)
                if found:
                    return found
        stack.pop()
        state[v] = 2
        return None

    for v in sorted(graph):
        if v not in state:
            found = dfs(v)
            if found:
                return found
    return None


def test_the_cycle_finder_finds_a_cycle():
    """The check below can fail: a three-module loop and a self-contained chain."""
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None


def test_the_package_edges_are_counted():
    """``from tracksusp.study.settings import x`` runs ``tracksusp/study/__init__.py``."""
    graph = _graph()
    assert "tracksusp.study" in graph["tracksusp.design"]
    assert "tracksusp.study.settings" in graph["tracksusp.design"]
    assert "tracksusp.study" not in graph["tracksusp.study.compare"]


def test_library_never_imports_the_cli():
    bad = []
    for mod, path in MODULES.items():
        if mod == "tracksusp.cli" or mod.startswith("tracksusp.commands"):
            continue
        for names, lineno, _ in _imports(path):
            if any(n.startswith(("tracksusp.cli", "tracksusp.commands")) for n in names):
                bad.append(f"{mod}:{lineno}")
    assert not bad, bad


def test_no_import_cycle():
    cycle = _cycle(_graph())
    assert cycle is None, " -> ".join(cycle)


def test_no_function_level_imports():
    bad = []
    for mod, path in MODULES.items():
        for names, lineno, top in _imports(path):
            if top:
                continue
            root = names[0].split(".")[0]
            if root == "tracksusp" or (
                root not in LAZY_THIRD_PARTY and root not in sys.stdlib_module_names
            ):
                bad.append(f"{mod}:{lineno} {names[0]}")
    assert not bad, bad


@pytest.mark.parametrize("layer", LOWER_LAYERS)
def test_models_and_analyses_import_no_higher_layer(layer):
    bad = []
    for mod in MODULES:
        if not (mod == f"tracksusp.{layer}" or mod.startswith(f"tracksusp.{layer}.")):
            continue
        for node in _graph()[mod]:
            if node.split(".")[1] in HIGHER_LAYERS:
                bad.append(f"{mod} -> {node}")
    assert not bad, bad


def test_active_holds_controllers_only():
    """Comparisons and ride-limited speed searches are studies; controllers never import them."""
    assert "tracksusp.study.compare" in MODULES and "tracksusp.study.active_speed" in MODULES
    for mod in MODULES:
        if mod.startswith("tracksusp.active"):
            assert not any(d.startswith("tracksusp.study") for d in _graph()[mod]), mod
    for gone in ("bands", "modal", "road_phasor", "active.base", "active.compare"):
        assert f"tracksusp.{gone}" not in MODULES, gone


def test_export_sits_between_controllers_and_cli():
    """The C exporter reads controllers (active) and writes files; no study, report or CLI."""
    assert "tracksusp.export" in MODULES
    for mod in MODULES:
        if mod.startswith("tracksusp.export"):
            bad = [
                d
                for d in _graph()[mod]
                if d.split(".")[1] in ("study", "report", "commands", "cli")
            ]
            assert not bad, (mod, bad)
    for mod in MODULES:
        if mod.startswith(("tracksusp.active", "tracksusp.sim", "tracksusp.linear")):
            assert not any(d.startswith("tracksusp.export") for d in _graph()[mod]), mod
