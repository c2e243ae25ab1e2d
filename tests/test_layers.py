"""The layers stay apart: physics never imports gymnasium; controllers never import pymunk; the
planners (paths) import neither.

``import vortex_env`` (the package's ``__init__``) registers the env ids with gymnasium, so
importing any ``vortex_env`` submodule loads gymnasium too; the rule is about each layer's own
code: no physics, paths or control module uses gymnasium, so each can be lifted out as it is.
"""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _imports(folder: Path) -> set[tuple[str, str]]:
    """(file, top-level module) for every absolute import statement below ``folder``."""
    found = set()
    for src in folder.rglob("*.py"):
        for node in ast.walk(ast.parse(src.read_text())):
            if isinstance(node, ast.Import):
                found |= {(src.name, a.name.split(".")[0]) for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                found.add((src.name, node.module.split(".")[0]))
    return found


@pytest.mark.parametrize("folder, banned", [
    ("vortex_env/physics", "gymnasium"),
    ("vortex_env/paths", "gymnasium"),
    ("vortex_env/paths", "pymunk"),
    ("vortex_env/control", "gymnasium"),
    ("vortex_env/control", "pymunk"),
    ("baselines", "pymunk"),
])
def test_no_module_imports_the_banned_library(folder, banned):
    bad = {f for f, mod in _imports(ROOT / folder) if mod == banned}
    assert not bad, f"{folder}: {sorted(bad)} import {banned}"


def test_the_controllers_load_without_pymunk():
    # not only no import statement: nothing they import pulls pymunk in either
    code = "import sys, baselines, vortex_env.control; print('pymunk' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=ROOT)
    assert out.stdout.strip() == "False"
