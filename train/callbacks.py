"""The SB3 callbacks of a training run (``train.training``): checkpoints, the best model's
sidecar files, and progress lines for a run whose output is not a terminal (the critic warm-up
and frozen observation statistics of ``--init-from``: ``train.experiments.fine_tune``).

Imports stable-baselines3, so ``train.training`` imports this module only when a run starts
(``python -m train --help`` stays fast).
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, TextIO

from stable_baselines3.common.callbacks import BaseCallback, EvalCallback

from train.run_folder import BEST_NAME, save_model_files


class AtomicCheckpoint(BaseCallback):
    """Calls ``save(model)`` every ``freq`` steps (0: never); ``stop_requested`` (set by the
    SIGINT handler) ends training after the current step."""

    def __init__(self, freq: int, save: Callable[[Any], None]) -> None:
        super().__init__()
        self.freq, self.save = freq, save
        self.stop_requested = False

    def _on_step(self) -> bool:
        if self.freq and self.num_timesteps % self.freq < self.training_env.num_envs:
            self.save(self.model)
        return not self.stop_requested


class YawJitterSchedule(BaseCallback):
    """A lean curriculum: at each rollout's start, the training envs' drawn starts get the
    heading jitter [rad] ``start + (end - start) * min(1, t / steps)``, ``t`` the run's
    decisions so far (``num_timesteps``: a resumed run picks up where it was), through
    ``ScenarioMix.set_start_yaw_jitter`` (``train.recipes.yaw_jitter_schedule``)."""

    def __init__(self, start: float, end: float, steps: int) -> None:
        super().__init__()
        self.start, self.end, self.steps = float(start), float(end), int(steps)

    def value(self, t: int) -> float:
        """The jitter [rad] after ``t`` decisions."""
        return self.start + (self.end - self.start) * min(1.0, t / self.steps)

    def _on_rollout_start(self) -> None:
        self.training_env.env_method("set_start_yaw_jitter", self.value(self.num_timesteps))

    def _on_step(self) -> bool:
        return True


class WallClockLimit(BaseCallback):
    """Ends training once ``seconds`` of wall-clock time have passed since training started
    (``--max-minutes``: the same budget for algorithms of different speeds); ``reached`` says
    whether it did."""

    def __init__(self, seconds: float, clock: Callable[[], float] = time.monotonic) -> None:
        super().__init__()
        self.seconds, self.clock = float(seconds), clock
        self.reached = False
        self._t0 = 0.0  # set when training starts

    def _on_training_start(self) -> None:
        self._t0 = self.clock()

    def _on_step(self) -> bool:
        self.reached = self.clock() - self._t0 >= self.seconds
        return not self.reached


class SaveBestSidecars(BaseCallback):
    """On a new best evaluation (after ``EvalCallback`` wrote ``<stem>.zip``): its VecNormalize
    statistics and a record (``record(model)`` plus the best mean return, and with ``--best-by
    success`` the best success rate), so that the best model loads like the final one."""

    def __init__(self, stem: Path, record: Callable[[Any], dict[str, Any]]) -> None:
        super().__init__()
        self.stem, self.record = stem, record

    def _on_step(self) -> bool:
        record = {**self.record(self.model),
                  "best_mean_reward": float(self.parent.best_mean_reward)}
        if isinstance(self.parent, SuccessFirstEval):
            record["best_success_rate"] = float(self.parent.best_success_rate)
        save_model_files(self.stem, None, self.model.get_env(), record)
        return True


class SuccessFirstEval(EvalCallback):
    """SB3's ``EvalCallback`` whose best model is the evaluation with the highest success rate
    (``info["is_success"]``: the episode ended ``completed``), ties broken by the mean return
    (``--best-by success``). SB3's own picks the highest mean return alone, which on the wall
    pulse can be a model that completes nothing (docs/WALL_PULSE.md). ``best_success_rate`` is
    the best model's rate (-inf before the first evaluation); ``best_mean_reward`` its return.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.best_success_rate = -math.inf

    def _on_step(self) -> bool:
        if not (self.eval_freq > 0 and self.n_calls % self.eval_freq == 0):
            return super()._on_step()  # no evaluation at this step
        best = self.best_mean_reward
        self.best_mean_reward = math.inf  # SB3's test for a new best fails: this one decides
        try:
            go = super()._on_step()
        finally:
            self.best_mean_reward = best
        done = self._is_success_buffer  # this evaluation's flags (empty: no is_success key)
        rate = sum(done) / len(done) if done else 0.0
        if (rate, self.last_mean_reward) > (self.best_success_rate, self.best_mean_reward):
            self.best_success_rate, self.best_mean_reward = rate, self.last_mean_reward
            if self.best_model_save_path is not None:
                self.model.save(str(Path(self.best_model_save_path) / BEST_NAME))
            if self.callback_on_new_best is not None:
                go = self.callback_on_new_best.on_step() and go
        return go


def progress_bar_draws() -> bool:
    """Whether SB3's progress bar would draw: it is rich's, on stdout, which draws on a terminal
    (or in Jupyter) only; elsewhere (a file, a pipe) it shows nothing until the run ends."""
    from rich.console import Console

    console = Console()
    return console.is_terminal or console.is_jupyter


def _duration(seconds: float) -> str:
    """``42 s``, ``6 min 38 s``, ``2 h 05 min``."""
    s = max(0, round(seconds))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {s % 3600 // 60:02d} min"


class ProgressLines(BaseCallback):
    """One line to ``stream`` (default: stderr) each time the run passes another ``every``
    fraction of its steps, or ``interval`` seconds after the last line, and one at the end:
    steps done of the total, fps and time of this session, and the latest periodic evaluation of
    ``evaluation`` (an ``EvalCallback``; None: none is reported). For runs whose output goes
    to a file or a pipe, where SB3's progress bar does not draw. ``clock`` is for tests.
    """

    def __init__(self, evaluation: Any = None, every: float = 0.05, interval: float = 60.0,
                 clock: Callable[[], float] = time.monotonic, stream: TextIO | None = None,
                 label: str = "train") -> None:
        super().__init__()
        if not 0.0 < every <= 1.0:
            raise ValueError(f"every={every!r} is out of range; allowed (0, 1]")
        if not interval > 0.0:
            raise ValueError(f"interval={interval!r} is out of range; allowed > 0 (seconds)")
        self.evaluation, self.every, self.interval = evaluation, every, interval
        self.clock, self.stream, self.label = clock, stream, label

    def _on_training_start(self) -> None:
        self.start_steps = self.model.num_timesteps
        self.total = int(self.locals["total_timesteps"])  # SB3's: includes earlier sessions
        self.t0 = self.last_time = self.clock()
        self.next_fraction = self.every

    def _fraction(self) -> float:
        """The fraction of this session's steps done."""
        return (self.num_timesteps - self.start_steps) / max(1, self.total - self.start_steps)

    def _on_step(self) -> bool:
        now = self.clock()
        fraction = self._fraction()
        # past the total (PPO ends its last rollout): the final line says the rest
        if fraction < 1.0 and (fraction >= self.next_fraction
                               or now - self.last_time >= self.interval):
            self._write(now, fraction)
        return True

    def _on_training_end(self) -> None:
        self._write(self.clock(), self._fraction(), final=True)

    def _evaluation_text(self) -> str:
        ev = self.evaluation
        if ev is None:
            return ""
        if not ev.evaluations_timesteps:
            return "; no evaluation yet"
        done = getattr(ev, "evaluations_successes", None)  # with info["is_success"]
        completed = (f", completed {sum(done[-1])}/{len(done[-1])}"
                     if done and len(done) == len(ev.evaluations_timesteps) else "")
        return (f"; evaluation at {ev.evaluations_timesteps[-1]:,} steps: mean return "
                f"{float(sum(ev.evaluations_results[-1]) / len(ev.evaluations_results[-1])):.1f}"
                f" (best {ev.best_mean_reward:.1f}){completed}")

    def _write(self, now: float, fraction: float, final: bool = False) -> None:
        elapsed = now - self.t0
        done = self.num_timesteps - self.start_steps
        fps = done / elapsed if elapsed > 0 else 0.0
        left = (f", ~{_duration((self.total - self.num_timesteps) / fps)} left"
                if fps > 0 and not final else "")
        line = (f"{self.label}: {self.num_timesteps:,} / {self.total:,} steps "
                f"({100 * self.num_timesteps / max(1, self.total):.0f} %), {fps:,.0f} fps, "
                f"{_duration(elapsed)}{' in all' if final else ' elapsed'}{left}"
                f"{self._evaluation_text()}")
        print(line, file=self.stream or sys.stderr, flush=True)
        self.last_time = now
        self.next_fraction = (math.floor(fraction / self.every + 1e-9) + 1) * self.every
