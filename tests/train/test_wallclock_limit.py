"""``--max-minutes``: training stops once its wall-clock budget is spent, and the record says
so; the flag's range is checked."""

import json

import pytest

from train.__main__ import main
from train.callbacks import WallClockLimit
from train.training import MAX_MINUTES, TrainArgs


def test_limit_ends_training_when_the_budget_is_spent():
    now = [100.0]
    limit = WallClockLimit(60.0, clock=lambda: now[0])
    limit._on_training_start()
    now[0] = 159.9  # 59.9 s in
    assert limit._on_step() and not limit.reached
    now[0] = 160.0  # 60 s in: stop
    assert not limit._on_step() and limit.reached


@pytest.mark.parametrize("minutes", [0.0, -1.0, MAX_MINUTES * 2])
def test_max_minutes_out_of_range_is_refused(minutes):
    with pytest.raises(ValueError, match=r"--max-minutes=.* is out of range; allowed \(0, "):
        TrainArgs(max_minutes=minutes).validate()


def test_cli_refuses_a_non_positive_budget(capsys):
    with pytest.raises(SystemExit):
        main(["train", "--max-minutes", "0"])
    assert "--max-minutes=0 is out of range; allowed (0, 10080]" in capsys.readouterr().err


@pytest.mark.slow
def test_a_run_stopped_by_its_budget_says_so(tmp_path, tiny_hp):
    main(["train", "--timesteps", "10000000", "--max-minutes", "0.02", "--hyperparams",
          tiny_hp("ppo"), "--out", str(tmp_path), "--name", "t", "--eval-freq", "0",
          "--checkpoint-freq", "0", "--no-progress", "--scenario", "paper-pulse-floor"])
    record = json.loads((tmp_path / "t" / "model.json").read_text())
    assert record["time_limited"] is True
    assert 0 < record["timesteps"] < 10_000_000
    assert record["wall_time_s"] < 60.0  # 1.2 s of budget, plus the update it ends in
