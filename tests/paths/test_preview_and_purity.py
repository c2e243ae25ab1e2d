"""The preview plot runs headless; the package imports only numpy and the config."""

import ast
from pathlib import Path

import pytest

import vortex_env.paths as paths

ALLOWED_TOP_LEVEL = {"__future__", "collections", "dataclasses", "math", "typing", "numpy",
                     "vortex_env"}


def test_plot_path_smoke():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = paths.sawtooth(0.6, 0.1, 0.05, p_offset=0.15, s_offset=0.3, obstacles=[
        {"type": "circle", "center": (0.3, 0.025), "radius": 0.02},
        {"type": "rect", "center": (0.3, 0.6), "size": (0.1, 0.05)},
    ])
    traj = path.trajectory(0.02, v_scan=0.06)
    ax = paths.plot_path(path, trajectory=traj)
    assert len(ax.lines) >= len(path.kinds)
    assert path.plot(ax=ax) is ax
    plt.close("all")


def test_modules_import_only_numpy_and_stdlib():
    for src in Path(paths.__file__).parent.glob("*.py"):
        tree = ast.parse(src.read_text())
        for node in tree.body:  # module level only: matplotlib is imported inside plot_path
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module]
            for name in names:
                assert name.split(".")[0] in ALLOWED_TOP_LEVEL, f"{src.name} imports {name}"
        text = src.read_text()
        assert "pymunk" not in text and "gymnasium" not in text, src.name
