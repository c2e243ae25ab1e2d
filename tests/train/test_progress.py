"""Training's progress where SB3's progress bar does not draw (output to a file or a pipe):
lines on stderr with the steps, fps and the latest evaluation."""

import contextlib
import io
import math
import re
from types import SimpleNamespace

import numpy as np
import pytest

from train.callbacks import ProgressLines
from train.training import TrainArgs, train


class FakeClock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def test_a_line_every_fraction_or_interval_with_the_latest_evaluation():
    clock, out = FakeClock(), io.StringIO()
    evaluation = SimpleNamespace(evaluations_timesteps=[], evaluations_results=[],
                                 best_mean_reward=-math.inf)
    cb = ProgressLines(evaluation, every=0.5, interval=60.0, clock=clock, stream=out)
    model = SimpleNamespace(num_timesteps=0)
    cb.init_callback(model)
    cb.on_training_start({"total_timesteps": 1000}, {})
    for k in range(1, 101):  # 10 steps every 2 s: 5 fps, 200 s in all
        model.num_timesteps, clock.t = 10 * k, 2.0 * k
        if k == 50:  # the periodic evaluation at 500 steps, before this step's callbacks
            evaluation.evaluations_timesteps.append(500)
            evaluation.evaluations_results.append([10.0, 20.0])
            evaluation.best_mean_reward = 15.0
        cb.on_step()
    cb.on_training_end()
    ev = "; evaluation at 500 steps: mean return 15.0 (best 15.0)"
    assert out.getvalue().splitlines() == [
        # 60 s without a line, before 50 %
        "train: 300 / 1,000 steps (30 %), 5 fps, 1 min 00 s elapsed, ~2 min 20 s left; "
        "no evaluation yet",
        "train: 500 / 1,000 steps (50 %), 5 fps, 1 min 40 s elapsed, ~1 min 40 s left" + ev,
        "train: 800 / 1,000 steps (80 %), 5 fps, 2 min 40 s elapsed, ~40 s left" + ev,  # 60 s
        "train: 1,000 / 1,000 steps (100 %), 5 fps, 3 min 20 s in all" + ev,  # the end
    ]


def test_the_evaluations_completions_follow_its_return():
    out = io.StringIO()
    evaluation = SimpleNamespace(evaluations_timesteps=[500], evaluations_results=[[10.0, 20.0]],
                                 best_mean_reward=15.0,
                                 evaluations_successes=[[True, False, True]])
    cb = ProgressLines(evaluation, every=1.0, clock=FakeClock(), stream=out)
    assert cb._evaluation_text() == ("; evaluation at 500 steps: mean return 15.0 (best 15.0), "
                                     "completed 2/3")


def test_a_resumed_session_counts_its_own_steps_and_time():
    clock, out = FakeClock(), io.StringIO()
    cb = ProgressLines(every=0.5, clock=clock, stream=out)  # no evaluation: none reported
    model = SimpleNamespace(num_timesteps=600)  # the earlier sessions' steps
    cb.init_callback(model)
    cb.on_training_start({"total_timesteps": 1000}, {})
    model.num_timesteps, clock.t = 800, 10.0  # half of this session's 400 steps, 20 fps
    cb.on_step()
    assert out.getvalue() == "train: 800 / 1,000 steps (80 %), 20 fps, 10 s elapsed, ~10 s left\n"


@pytest.mark.parametrize("kwargs, words", [({"every": 0.0}, "every=0.0 is out of range"),
                                           ({"every": 2}, "allowed (0, 1]"),
                                           ({"interval": -1}, "interval=-1 is out of range")])
def test_bad_settings_are_named(kwargs, words):
    with pytest.raises(ValueError, match=re.escape(words)):
        ProgressLines(**kwargs)


@pytest.fixture(scope="module")
def not_a_terminal(tmp_path_factory, tiny_hp_text):
    """A 640-step PPO run (evaluations at 320 and 640) whose output is not a terminal: the
    run folder, its ``train: `` lines on stderr, and what it wrote to stdout."""
    tmp = tmp_path_factory.mktemp("progress")
    hp = tmp / "ppo.yaml"
    hp.write_text(tiny_hp_text["ppo"])
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        run = train(TrainArgs(algo="ppo", timesteps=640, scenarios=("paper-sawtooth-ceiling",),
                              hyperparams=str(hp), out=str(tmp), name="p", eval_freq=320,
                              checkpoint_freq=0))
    lines = [s for s in err.getvalue().splitlines() if s.startswith("train: ")]
    return run, lines, out.getvalue()


@pytest.mark.slow
def test_a_run_not_on_a_terminal_writes_lines_of_its_steps_to_stderr(not_a_terminal):
    _, lines, _ = not_a_terminal
    steps = [int(re.match(r"train: ([\d,]+) / 640 steps", s)[1].replace(",", "")) for s in lines]
    assert len(lines) >= 10 and steps == sorted(steps) and steps[-1] == 640
    assert all(" fps, " in s for s in lines) and "in all" in lines[-1]


@pytest.mark.slow
def test_the_last_line_reports_the_last_and_best_evaluation(not_a_terminal):
    run, lines, _ = not_a_terminal
    log = np.load(run / "evaluations.npz")  # the periodic evaluations at 320 and 640 steps
    assert list(log["timesteps"]) == [320, 640]
    done = log["successes"][-1]  # info["is_success"] of each evaluation episode
    assert lines[-1].endswith(f"; evaluation at 640 steps: mean return "
                              f"{log['results'][-1].mean():.1f} (best "
                              f"{log['results'].mean(axis=1).max():.1f}), completed "
                              f"{int(done.sum())}/{len(done)}")


@pytest.mark.slow
def test_the_line_at_an_evaluations_step_reports_it(not_a_terminal):
    assert any(s.startswith("train: 320 / 640 steps") and "evaluation at 320 steps" in s
               for s in not_a_terminal[1])


@pytest.mark.slow
def test_sb3s_progress_bar_is_not_drawn(not_a_terminal):
    assert "━" not in not_a_terminal[2]


@pytest.mark.slow
def test_no_progress_writes_no_lines(tmp_path, tiny_hp, capsys):
    train(TrainArgs(algo="ppo", timesteps=128, scenarios=("paper-sawtooth-ceiling",),
                    hyperparams=tiny_hp("ppo"), out=str(tmp_path), name="q", eval_freq=0,
                    checkpoint_freq=0, progress_bar=False))
    assert "train: " not in capsys.readouterr().err
