"""The preview plot runs headless; the package imports only numpy and the config."""

import ast
from pathlib import Path

import numpy as np
import pytest

import vortex_env.paths as paths

ALLOWED_TOP_LEVEL = {"__future__", "collections", "dataclasses", "math", "typing", "numpy",
                     "vortex_env"}


def test_plot_path_draws_each_segment_waypoint_and_point():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = paths.sawtooth(0.6, 0.1, 0.05, p_offset=0.15, s_offset=0.3, obstacles=[
        {"type": "circle", "center": (0.3, 0.025), "radius": 0.02},
        {"type": "rect", "center": (0.3, 0.6), "size": (0.1, 0.05)},
    ])
    traj = path.trajectory(0.02, v_scan=0.06)
    ax = paths.plot_path(path, trajectory=traj)
    # lines: the area outline, one per segment (its two waypoints), then the waypoint dots
    segs = ax.lines[1 : 1 + len(path.kinds)]
    assert len(segs) == len(path.kinds)
    for i, line in enumerate(segs):
        np.testing.assert_array_equal(np.column_stack(line.get_data()), path.waypoints[i : i + 2])
        assert line.get_linestyle() == (":" if path.detour[i] else "-")
    assert any(path.detour) and not all(path.detour)  # both styles were checked
    np.testing.assert_array_equal(np.column_stack(ax.lines[-1].get_data()), path.waypoints)
    named = {t.get_text() for t in ax.texts}
    assert {"A1", "B1", "A1'"} <= named and not any("~" in n for n in named)  # detours unnamed
    assert len(ax.collections[-1].get_offsets()) == len(traj.points)  # the trajectory's dots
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
