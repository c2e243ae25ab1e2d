"""No module reads another object's private attributes, and pymunk's C layer stays in physics.

The per-step code reads the task through ``CoverageTask.view`` and the robot through its methods
(``Robot.state`` ...); pymunk's cffi bindings and the underscore attributes of pymunk's objects
are named in ``vortex_env/physics/chipmunk.py`` only.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "vortex_env"
#: the adaptor to pymunk's internals (its module docstring says why)
CHIPMUNK = PACKAGE / "physics" / "chipmunk.py"
SOURCES = sorted(PACKAGE.rglob("*.py"))


def _private_reads(src: Path) -> list[str]:
    """``obj._name`` accesses in ``src`` whose object is not ``self`` or ``cls`` (dunders kept)."""
    found = []
    for node in ast.walk(ast.parse(src.read_text())):
        if not isinstance(node, ast.Attribute):
            continue
        name = node.attr
        if not name.startswith("_") or (name.startswith("__") and name.endswith("__")):
            continue
        if isinstance(node.value, ast.Name) and node.value.id in ("self", "cls"):
            continue
        found.append(f"{src.relative_to(PACKAGE.parent)}:{node.lineno}: .{name}")
    return found


@pytest.mark.parametrize("src", [s for s in SOURCES if s != CHIPMUNK],
                         ids=lambda s: str(s.relative_to(PACKAGE)))
def test_no_module_reads_private_attributes_of_other_objects(src):
    assert _private_reads(src) == []


def _imports_cffi(src: Path) -> bool:
    for node in ast.walk(ast.parse(src.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module:
            if "_chipmunk" in node.module or (node.module.endswith("chipmunk")
                                              and any(a.name == "cp" for a in node.names)):
                return True
    return False


def test_pymunk_cffi_is_used_only_inside_physics():
    outside = [str(s.relative_to(PACKAGE)) for s in SOURCES
               if _imports_cffi(s) and (PACKAGE / "physics") not in s.parents]
    assert outside == []


def test_pymunks_private_bindings_are_imported_by_the_chipmunk_module_only():
    users = [s.name for s in SOURCES
             if any(isinstance(n, ast.ImportFrom) and n.module and "_chipmunk" in n.module
                    for n in ast.walk(ast.parse(s.read_text())))]
    assert users == ["chipmunk.py"]
