"""The package's modules import each other without a cycle; the progress bar is its own
module, which the local and the Dask sweeps both import."""

import ast
from pathlib import Path

import gggv

PACKAGE = Path(gggv.__file__).resolve().parent


def _imports():
    """Module -> the package's modules it imports (at the top or inside functions)."""
    graph = {}
    for path in PACKAGE.glob("*.py"):
        name = path.stem
        found = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                if node.module:
                    found.add(node.module)
                else:
                    found.update(a.name for a in node.names)
        graph[name] = found & {p.stem for p in PACKAGE.glob("*.py")}
    return graph


def test_no_module_imports_one_that_imports_it_back():
    graph = _imports()

    def reach(start):
        seen, todo = set(), [start]
        while todo:
            for m in graph.get(todo.pop(), ()):
                if m not in seen:
                    seen.add(m)
                    todo.append(m)
        return seen

    for name in graph:
        assert name not in reach(name), f"{name} imports itself through {sorted(reach(name))}"


def test_the_bar_lives_in_progress_and_dask_does_not_import_api():
    graph = _imports()
    assert "_progress" in graph["_api"] and "_progress" in graph["_dask"]
    assert "_api" not in graph["_dask"]
    assert gggv._api._Bar is gggv._progress._Bar is gggv._dask._Bar
