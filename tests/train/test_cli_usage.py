"""Usage the command line owes its users: errors before any work, help with the defaults."""

import sys

import pytest

from train.__main__ import main


def test_video_without_moviepy_fails_before_the_episodes(monkeypatch, tmp_path, capsys):
    import train.evaluate

    ran = []
    monkeypatch.setattr(train.evaluate, "evaluate", lambda *a, **k: ran.append(a) or ([], []))
    monkeypatch.setitem(sys.modules, "moviepy", None)
    out = tmp_path / "out"
    with pytest.raises(SystemExit) as exc:
        main(["evaluate", "--policy", "pid", "--episodes", "1", "--out", str(out),
              "--video", str(tmp_path / "video")])
    assert exc.value.code == 2  # argparse's usage error
    err = capsys.readouterr().err
    assert "--video" in err and ".[video]" in err and "Traceback" not in err
    assert ran == [] and not out.exists()  # no episode ran, nothing written


def test_help_shows_the_defaults(capsys):
    with pytest.raises(SystemExit):
        main(["evaluate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "seeds per scenario (default: 5)" in text
    assert "first seed; episode k uses seed + k (default: 0)" in text
    assert "(default: None)" not in text and "(default: False)" not in text


def test_main_job_timesteps_default_matches_its_help(capsys):
    from train.main_job import FULL_TIMESTEPS, QUICK_TIMESTEPS

    with pytest.raises(SystemExit):
        main(["--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert f"(default: {FULL_TIMESTEPS:,}; with --quick {QUICK_TIMESTEPS:,})" in text


@pytest.mark.parametrize("argv, quick, limit", [
    ([], False, 18.0), (["--max-minutes", "5"], False, 5.0), (["--quick"], True, None)])
def test_the_main_job_trains_within_its_minutes(monkeypatch, tmp_path, argv, quick, limit):
    # the full job's training stops at FULL_MAX_MINUTES (a slow day's budget in time); --quick
    # has no limit
    import train.main_job as job

    seen = {}

    class Stop(Exception):
        pass

    def fake_train(args, argv):
        seen["args"] = args
        raise Stop

    monkeypatch.setattr(job, "train", fake_train)
    with pytest.raises(Stop):
        main([*argv, "--out", str(tmp_path / "main")])
    assert seen["args"].max_minutes == limit  # 18: README and docs/API.md say so
    assert (seen["args"].timesteps == job.QUICK_TIMESTEPS) is quick


def test_the_main_jobs_minutes_are_checked(capsys):
    with pytest.raises(SystemExit):
        main(["--max-minutes", "0"])
    assert "--max-minutes" in capsys.readouterr().err
