"""``History``: what a frame draws from the past of the episode, recorded every control step.

An env with a ``render_mode`` records one sample per control step (after ``reset`` and every
``step``), whether or not ``render()`` is called, so that a frame drawn at any time has the whole
trail and full strip charts: a single ``render()`` at the end of an episode shows all of it.
Pure numpy (no pygame): an env that is never drawn pays a few microseconds per step.
"""

from __future__ import annotations

import numpy as np

from vortex_env.envs.render.layout import HISTORY_LEN

#: the columns of a sample
TIME, F_VA, F_REF, SPEED, V_REF, X, Y = range(7)


class History:
    """Samples (time [s], F_VA [N], F_ref [N], |v| [m/s], v_ref [m/s], robot x, y [m]) of one
    episode, in order; the buffer grows as needed (56 bytes a sample)."""

    def __init__(self) -> None:
        self.hist = np.zeros((HISTORY_LEN, 7))
        self.n_hist = 0

    def clear(self) -> None:
        """Forget the episode (at reset)."""
        self.n_hist = 0

    @property
    def samples(self) -> np.ndarray:
        """The recorded samples, ``(n, 7)`` (a view: read only)."""
        return self.hist[: self.n_hist]

    def record(self, env) -> None:
        """Append the env's current sample; a second call at the same simulated time is ignored
        (human mode renders after a step that already recorded)."""
        world, task = env.world, env.task
        t = float(world.time)
        n = self.n_hist
        if n and self.hist[n - 1, TIME] == t:
            return
        if n == len(self.hist):
            self.hist = np.concatenate([self.hist, np.zeros_like(self.hist)])
        robot = world.robot
        x, y = robot.position
        self.hist[n] = (t, float(world.edf.force), float(env.f_ref),
                        abs(float(robot.forward_speed())), float(task.v_ref[task.idx]),
                        float(x), float(y))
        self.n_hist = n + 1
