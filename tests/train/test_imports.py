"""Every module of ``train`` imports on its own, and no two import each other (not even inside a
function): the modules form layers, e.g. ``train.run_folder`` under ``train.training`` and
``train.callbacks``."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

TRAIN = Path(__file__).resolve().parents[2] / "train"


def _module_name(path: Path) -> str:
    parts = path.relative_to(TRAIN.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in sorted(TRAIN.rglob("*.py"))}


def _imports(name: str) -> set[str]:
    """The ``train`` modules that module ``name`` imports, anywhere in it."""
    found = set()
    for node in ast.walk(ast.parse(MODULES[name].read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            found |= {f"{node.module}.{a.name}" for a in node.names}
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
    return {m for m in found if m in MODULES and m != name}


def _cycle() -> list[str] | None:
    """One cycle of the import graph of ``train``'s modules, None if there is none."""
    graph = {m: _imports(m) for m in MODULES}
    state: dict[str, int] = {}  # 1: on the current path, 2: done

    def visit(m: str, path: list[str]) -> list[str] | None:
        state[m] = 1
        for n in sorted(graph[m]):
            if state.get(n) == 1:
                return [*path[path.index(n):], n] if n in path else [*path, m, n]
            if n not in state and (found := visit(n, [*path, n])):
                return found
        state[m] = 2
        return None

    for m in MODULES:
        if m not in state and (found := visit(m, [m])):
            return found
    return None


def test_no_train_module_imports_one_that_imports_it_back():
    assert _cycle() is None, " -> ".join(_cycle())


@pytest.mark.parametrize("name", [m for m in MODULES if not m.endswith("__main__")])
def test_each_module_imports_alone_in_a_fresh_interpreter(name):
    proc = subprocess.run([sys.executable, "-c", f"import {name}"], capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
