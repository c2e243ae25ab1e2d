"""``tune-pid`` and ``ablation`` are subcommands of ``python -m train``; ``python -m
train.tune_pid`` and ``python -m train.ablation`` are aliases of them."""

import pytest

from train.__main__ import build_parser, main


@pytest.fixture
def ran(monkeypatch):
    """The arguments each command was called with (the commands themselves do not run)."""
    import train.ablation
    import train.tune_pid

    calls = {}
    monkeypatch.setattr(train.tune_pid, "tune_pid", lambda a: calls.setdefault("tune-pid", a))
    monkeypatch.setattr(train.ablation, "ablation", lambda a: calls.setdefault("ablation", a))
    return calls


def test_tune_pid_is_a_subcommand_with_its_dataclass_defaults(ran):
    from train.tune_pid import TunePidArgs

    main(["tune-pid"])
    assert ran["tune-pid"] == TunePidArgs()


def test_the_tune_pid_module_is_an_alias_of_the_subcommand(ran):
    import train.tune_pid

    train.tune_pid.main(["--seeds", "3", "--classes", "wall", "--write"])
    assert (ran["tune-pid"].seeds, ran["tune-pid"].classes, ran["tune-pid"].write) == (
        3, ("wall",), True)


def test_ablation_is_a_subcommand_with_its_dataclass_defaults(ran):
    from train.ablation import AblationArgs

    main(["ablation"])
    assert ran["ablation"] == AblationArgs()


def test_the_ablation_module_is_an_alias_of_the_subcommand(ran, tmp_path):
    import train.ablation

    train.ablation.main(["--episodes", "1", "--seed", "4", "--out", str(tmp_path)])
    assert ran["ablation"] == train.ablation.AblationArgs(episodes=1, seed=4, out=str(tmp_path))


@pytest.mark.parametrize("argv, flag", [(["tune-pid", "--seeds", "0"], "--seeds=0"),
                                        (["ablation", "--episodes", "0"], "--episodes=0")])
def test_bad_counts_are_usage_errors_naming_the_flag(argv, flag, capsys):
    with pytest.raises(SystemExit) as exc:
        build_parser().parse_args(argv)
    assert exc.value.code == 2 and f"{flag} is out of range" in capsys.readouterr().err


def test_tune_pid_write_keeps_every_switch_and_the_docstring(tmp_path):
    """A rewrite of tuned.py changes the two gain sets and nothing else: the shipped switches
    (hold radius, lag control, LOS integral band, ...) and the file's docstring survive."""
    import importlib.util
    from dataclasses import replace

    from baselines.tuned import TUNED
    from train.tune_pid import write_tuned

    path = tmp_path / "tuned.py"
    path.write_text('"""Where these values come from."""\n')
    floor = replace(TUNED.floor_gains, heading_kp=7.0)
    wall = replace(TUNED.wall_gains, los_ki=0.25)
    write_tuned(floor, wall, path)
    spec = importlib.util.spec_from_file_location("tuned_copy", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.TUNED == replace(TUNED, floor_gains=floor, wall_gains=wall)
    assert module.__doc__ == "Where these values come from."
