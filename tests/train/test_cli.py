"""The command line: evaluate writes valid records; train, save/load and resume work."""

import contextlib
import io
import json
import math
import pickle
import subprocess
import sys

import numpy as np
import pytest

from train.__main__ import build_parser, main
from train.evaluate import make_env
from train.policies import load_model

API_METRICS = ("success", "termination_reason", "completion_time_s", "max_cross_track_scan_mm",
               "rms_cross_track_scan_mm", "max_tracking_error_mm", "max_abs_heading_scan_rad",
               "mean_adhesion_ref_N", "max_abs_force_error_N", "mean_throttle", "peak_throttle",
               "mean_speed_scan_mps", "coverage", "energy_J")


@pytest.fixture(scope="module")
def pid_eval(tmp_path_factory):
    """``evaluate --policy pid`` on a small ceiling sawtooth, seeds 3 and 4: (folder, stdout)."""
    out = tmp_path_factory.mktemp("eval")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        main(["evaluate", "--policy", "pid", "--scenario", "paper-sawtooth-ceiling", "--episodes",
              "2", "--seed", "3", "--out", str(out), "--env", "area_length=0.2"])
    return out, printed.getvalue()


@pytest.mark.slow
def test_evaluate_writes_a_record_per_seed_with_the_api_metrics(pid_eval):
    records = json.loads((pid_eval[0] / "results.json").read_text())
    assert [r["seed"] for r in records] == [3, 4]
    for r in records:
        assert r["policy"] == "pid" and r["scenario"] == "paper-sawtooth-ceiling"
        for key in API_METRICS:
            assert key in r["metrics"], key


@pytest.mark.slow
def test_the_pids_metrics_on_the_ceiling_sawtooth_are_those_computed_by_hand(pid_eval):
    for r in json.loads((pid_eval[0] / "results.json").read_text()):
        assert r["metrics"]["success"] is True
        _check_ceiling_sawtooth_by_hand(r["metrics"])


@pytest.mark.slow
def test_evaluate_prints_the_comparison_table(pid_eval):
    assert "paper-sawtooth-ceiling" in pid_eval[1]
    assert "| max cross-track on scan [mm] |" in pid_eval[1]


@pytest.mark.slow
def test_evaluate_writes_a_csv_row_per_episode(pid_eval):
    assert (pid_eval[0] / "results.csv").read_text().count("\n") == 3  # the header and 2 rows


def _check_ceiling_sawtooth_by_hand(m):
    """The metrics of a completed paper-sawtooth-ceiling run on a 0.2 x 0.1 m area (SPEC §5, §7).

    Duration: 2 lines (0.1 / zeta 0.05). Each line A''A'ABB'B'' is 0.30 + 0.15 + 0.2 + 0.15 +
    0.30 m, at l = T_s v = 0.02 * 0.06 = 1.2 mm per step: 250 + 125 + ceil(166.7) = 167 + 125
    + 250 = 917 steps; the backward return B''1 -> A''2 is hypot(1.1, 0.05) = 1.10114 m:
    ceil(917.6) = 918 steps; 8 pauses (A', A'', B', B'' per line) of 1 s / 0.02 s = 50 steps:
    2 * 917 + 918 + 400 = 3152 steps = 63.04 s, after the 1.5 s (75 steps) in which the robot
    is held while the fan spins up: 3227 steps = 64.54 s, completed at the last point."""
    assert m["completion_time_s"] == pytest.approx(64.54, abs=1e-6)
    assert m["steps"] == 3227
    # F_ref from the IMU's angles on the ceiling. Per axis the white noise (2 mrad) and the
    # EDF's vibration (10 mrad at full throttle, 0.648 here) give sigma = sqrt(0.002^2 +
    # 0.00648^2) = 6.78 mrad; Eq. 1's sqrt term is the error vector's length, mean sigma
    # sqrt(pi/2) (Rayleigh), so E[F_ref] = (K + 1) [(m g / mu) sigma sqrt(pi/2) + m g (1 -
    # sigma^2)] = 1.66 * (36.135 * 0.0085 + 21.679) = 36.50 N, the noise-free 35.99 N plus 0.51 N
    sigma, mg = math.hypot(0.002, 0.648 * 0.01), 2.21 * 9.81
    f_ref = 1.66 * (mg / 0.6 * sigma * math.sqrt(math.pi / 2) + mg * (1 - sigma**2))
    assert f_ref == pytest.approx(36.50, abs=0.01)
    assert m["mean_adhesion_ref_N"] == pytest.approx(f_ref, abs=0.05)
    # the adhesion PI holds F_VA at F_ref on average: the steady throttle (F / F_max)^(1/1.5)
    # = (36.50 / 70)^(2/3) = 0.648 (SPEC §7: ~64 %); the EDF power (momentum theory)
    # 350 W (F / 70 N)^1.5 = 350 * 0.3765 = 131.8 W over the 63.04 s after the spin-up: 8308 J,
    # plus the spin-up's ~1.5 s at about that power
    assert m["mean_throttle"] == pytest.approx((f_ref / 70.0) ** (2 / 3), abs=0.003)
    power = 350.0 * (f_ref / 70.0) ** 1.5
    assert 63.04 * power < m["energy_J"] < 64.54 * power * 1.02
    # SPEC §7 (Fig. 7): tracking error on scan < 4 mm, e_F within about +-1 N after the
    # transient; the scan speed is v_ref = 0.06 m/s
    assert m["max_tracking_error_scan_mm"] < 4.0
    assert m["max_cross_track_scan_mm"] < 4.0
    assert m["p95_abs_force_error_N"] < 1.2
    assert m["mean_speed_scan_mps"] == pytest.approx(0.06, rel=0.03)
    assert m["coverage"] == pytest.approx(1.0, abs=0.01)


@pytest.mark.slow
def test_evaluate_is_deterministic(tmp_path):
    for d in ("a", "b"):
        main(["evaluate", "--policy", "pid", "--scenario", "paper-pulse-floor", "--episodes", "1",
              "--out", str(tmp_path / d), "--env", "area_length=0.5", "--env", "area_width=0.3"])
    a = json.loads((tmp_path / "a" / "results.json").read_text())
    b = json.loads((tmp_path / "b" / "results.json").read_text())
    assert a == b


@pytest.mark.parametrize("argv, text", [
    (["evaluate", "--policy", "pid", "--scenario", "paper-sawtooth-celing"],
     "paper-sawtooth-ceiling"),  # the suggestion
    (["evaluate", "--policy", "pid", "--episodes", "0"], "--episodes"),
    (["evaluate", "--policy", "pid", "--seed", "-1"], "--seed=-1 is out of range; allowed >= 0"),
    (["train", "--eval-freq", "-5"], "--eval-freq=-5 is out of range; allowed >= 0"),
    (["train", "--checkpoint-freq", "-1"], "--checkpoint-freq=-1 is out of range; allowed >= 0"),
    (["evaluate", "--policy", "nope.zip"], "'nope.zip': no such model file"),
    (["compare", "--policies", "pid", "--env", "inclination_deg=500"],
     "inclination_deg=500 is out of range; allowed [0.0, 180.0]"),
    (["evaluate", "--policy", "pid", "--dpi", "100000"],
     "--dpi=100000 is out of range; allowed [10, 1000]"),
])
def test_bad_arguments_are_usage_errors_that_name_them(argv, text, capsys):
    with pytest.raises(SystemExit) as exc:  # a usage error (exit 2), not a traceback
        main(argv)
    assert exc.value.code == 2 and text in capsys.readouterr().err


def test_train_args_validate_the_frequencies_too():  # for use from Python, not only the CLI
    from train.training import TrainArgs

    with pytest.raises(ValueError, match=r"--eval-freq=-1 is out of range"):
        TrainArgs(eval_freq=-1).validate()


@pytest.mark.parametrize("text, value", [("noise=false", False), ("noise=False", False),
                                         ("area_length=0.5", 0.5), ("tether=chain", "chain"),
                                         ("obstacles=[]", []), ("render_mode=None", None)])
def test_env_kwargs_parse_json_and_python_literals(text, value):
    args = build_parser().parse_args(["evaluate", "--policy", "pid", "--env", text])
    assert args.env == [(text.split("=")[0], value)]


@pytest.fixture(scope="module", params=["ppo", "sac", "residual"])
def smoke_run(request, tmp_path_factory, tiny_hp_text):
    """``python -m train train`` in a subprocess, 256 steps of each algorithm: (algo, folder)."""
    algo = request.param
    out = tmp_path_factory.mktemp(f"smoke_{algo}")
    hp = out / "hp.yaml"
    hp.write_text(tiny_hp_text["sac" if algo == "sac" else "ppo"])
    cmd = [sys.executable, "-m", "train", "train", "--algo", algo, "--timesteps", "256",
           "--hyperparams", str(hp), "--out", str(out), "--name", "run",
           "--eval-freq", "0", "--checkpoint-freq", "128", "--no-progress",
           "--scenario", "paper-sawtooth-ceiling"]
    subprocess.run(cmd, check=True, capture_output=True, timeout=300)
    return algo, out / "run"


@pytest.mark.slow
@pytest.mark.parametrize("name", ["model.zip", "model.vecnormalize.pkl", "model.json",
                                  "config.json", "command.txt", "checkpoints/last.zip"])
def test_train_writes_the_run_folder(smoke_run, name):
    assert (smoke_run[1] / name).is_file()


@pytest.mark.slow
def test_the_model_record_says_the_algorithm_steps_and_versions(smoke_run):
    algo, run = smoke_run
    record = json.loads((run / "model.json").read_text())
    assert record["timesteps"] >= 256 and record["algo"] == algo
    assert "torch" in record["versions"] and record["versions"]["cpus"] >= 1


@pytest.mark.slow
def test_a_saved_model_loads_and_acts_the_same_each_time(smoke_run):
    env = make_env("paper-sawtooth-ceiling")
    p1, p2 = (load_model(smoke_run[1] / "model.zip", env) for _ in range(2))
    obs, _ = env.reset(seed=0)
    a1, _ = p1.predict(obs, episode_start=np.array([True]))
    a2, _ = p2.predict(obs, episode_start=np.array([True]))
    assert np.array_equal(a1, a2) and a1.shape == (2,)


@pytest.fixture(scope="module")
def resumed(tmp_path_factory, tiny_hp_text):
    """A PPO run of 128 steps (evaluations and checkpoints every 64), resumed to 256: the run
    folder, the first session's step count and config.json, and the first command line."""
    out = tmp_path_factory.mktemp("resume")
    hp = out / "ppo.yaml"
    hp.write_text(tiny_hp_text["ppo"])
    base = ["train", "--algo", "ppo", "--hyperparams", str(hp), "--out", str(out), "--name",
            "run", "--eval-freq", "64", "--checkpoint-freq", "64", "--no-progress", "--scenario",
            "paper-pulse-floor"]
    run = out / "run"
    main(base + ["--timesteps", "128"])
    first = json.loads((run / "model.json").read_text())["timesteps"]
    config = (run / "config.json").read_text()
    main(["train", "--resume", str(run), "--timesteps", "256", "--no-progress"])
    return run, first, config, base


@pytest.mark.slow
def test_resume_continues_the_timestep_count(resumed):
    run, first, _, _ = resumed
    assert first == 128 and json.loads((run / "model.json").read_text())["timesteps"] == 256


@pytest.mark.slow
def test_resume_extends_the_learning_curve(resumed):
    log = np.load(resumed[0] / "evaluations.npz")
    assert list(log["timesteps"]) == [64, 128, 192, 256]
    assert log["successes"].shape == log["results"].shape  # a completion flag per episode


@pytest.mark.slow
def test_resume_adds_its_command_after_the_runs_own(resumed):
    run = resumed[0]
    commands = (run / "command.txt").read_text().splitlines()
    assert len(commands) == 2 and "--name run" in commands[0] and "--resume" in commands[1]
    record = json.loads((run / "model.json").read_text())
    assert record["command"] == commands[0] and record["resumed_with"] == commands[1:]


@pytest.mark.slow
def test_resume_keeps_the_runs_config(resumed):
    assert (resumed[0] / "config.json").read_text() == resumed[2]


@pytest.mark.slow
def test_a_fresh_run_into_an_existing_run_folder_is_refused(resumed):
    with pytest.raises(SystemExit):  # their files would mix
        main(resumed[3] + ["--timesteps", "64"])


@pytest.mark.slow
def test_checkpoints_have_a_record_and_load_as_what_they_are(tmp_path, tiny_hp):
    main(["train", "--algo", "residual", "--timesteps", "64", "--hyperparams", tiny_hp("ppo"),
          "--out", str(tmp_path), "--name", "res", "--eval-freq", "0", "--checkpoint-freq",
          "64", "--no-progress", "--scenario", "paper-sawtooth-ceiling"])
    record = json.loads((tmp_path / "res" / "checkpoints" / "last.json").read_text())
    assert record["algo"] == "residual" and record["residual"] is True
    policy = load_model(tmp_path / "res" / "checkpoints" / "last.zip",
                        make_env("paper-sawtooth-ceiling"))
    assert policy.residual is not None  # the PID plus the correction, not a bare network


def test_compare_tells_models_of_the_same_file_name_apart():
    from train.__main__ import policy_names

    names = [n for n, _ in policy_names(["runs/a/model.zip", "runs/b/model.zip", "pid"])]
    assert names == ["a/model", "b/model", "pid"]


def test_render_flag_opens_a_human_window():
    from train.__main__ import _env_kwargs_for, build_parser

    a = build_parser().parse_args(["evaluate", "--policy", "pid", "--render"])
    assert _env_kwargs_for("pid", a)["render_mode"] == "human"


def test_tensorboard_missing_is_a_usage_error(tmp_path, tiny_hp, monkeypatch, capsys):
    import sys

    monkeypatch.setitem(sys.modules, "tensorboard", None)  # import tensorboard -> ImportError
    with pytest.raises(SystemExit):
        main(["train", "--timesteps", "64", "--hyperparams", tiny_hp("ppo"), "--out",
              str(tmp_path), "--name", "tb", "--tensorboard", "--no-progress"])
    assert "pip install tensorboard" in capsys.readouterr().err
    assert not (tmp_path / "tb").exists()  # no half-made run folder


def _train_tiny(out, tiny_hp_text, scenario, *extra):
    """Train PPO for 64 steps on ``scenario`` into ``out/run`` (``extra``: more CLI args)."""
    hp = out / "ppo.yaml"
    hp.write_text(tiny_hp_text["ppo"])
    main(["train", "--algo", "ppo", "--timesteps", "64", "--hyperparams", str(hp), "--out",
          str(out), "--name", "run", "--eval-freq", "0", "--no-progress", "--scenario",
          scenario, *extra])
    return out / "run"


@pytest.fixture(scope="module")
def agent_run(tmp_path_factory, tiny_hp_text):
    """A PPO model trained with ``--env adhesion=agent`` (3 actions) on wall-pulse: its file."""
    run = _train_tiny(tmp_path_factory.mktemp("agent"), tiny_hp_text, "wall-pulse",
                      "--env", "adhesion=agent")
    return run / "model.zip"


@pytest.mark.slow
def test_the_env_kwargs_of_training_are_recorded(agent_run):
    record = json.loads(agent_run.with_suffix(".json").read_text())
    assert record["env_kwargs"] == {"adhesion": "agent"}


@pytest.mark.slow
def test_evaluate_uses_the_env_kwargs_a_model_was_trained_with(agent_run, tmp_path):
    # without --env: on the adhesion="agent" env it was trained on (3 actions)
    main(["evaluate", "--policy", str(agent_run), "--scenario", "wall-pulse", "--episodes", "1",
          "--out", str(tmp_path)])
    rec = json.loads((tmp_path / "results.json").read_text())
    assert len(rec) == 1 and rec[0]["metrics"]["steps"] > 0


@pytest.mark.slow
def test_an_explicit_env_kwarg_overrides_the_trained_one(agent_run, tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["evaluate", "--policy", str(agent_run), "--scenario", "wall-pulse", "--episodes",
              "1", "--out", str(tmp_path), "--env", "adhesion=auto"])
    assert "acts with shape (3,), the env expects (2,)" in capsys.readouterr().err


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory, tiny_hp_text):
    """A PPO model trained for 64 steps on the ceiling sawtooth: its run folder."""
    return _train_tiny(tmp_path_factory.mktemp("tiny"), tiny_hp_text, "paper-sawtooth-ceiling")


@pytest.mark.slow
def test_a_model_for_other_actions_is_a_clear_error(tiny_run):
    agent_env = make_env("paper-sawtooth-ceiling", adhesion="agent")  # 3 actions, not 2
    with pytest.raises(ValueError, match="acts with shape"):
        load_model(tiny_run / "model.zip", agent_env)


def test_a_corrupt_model_file_is_a_clear_error(tmp_path):
    bad = tmp_path / "corrupt.zip"
    bad.write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="cannot load model"):
        load_model(bad, make_env("paper-sawtooth-ceiling"))


@pytest.fixture(scope="module")
def init_from(tmp_path_factory, tiny_hp_text):
    """Model ``a`` (128 steps on the floor pulse), then 64 steps (one rollout, one update) on
    another scenario with another seed: from a's weights (``b``) and from a fresh
    initialisation (``c``). Returns the parent folder and the common arguments."""
    out = tmp_path_factory.mktemp("init_from")
    hp = out / "ppo.yaml"
    hp.write_text(tiny_hp_text["ppo"])
    base = ["--algo", "ppo", "--hyperparams", str(hp), "--out", str(out), "--eval-freq", "0",
            "--checkpoint-freq", "0", "--no-progress"]
    main(["train", *base, "--name", "a", "--timesteps", "128", "--scenario", "paper-pulse-floor"])
    other = ["--timesteps", "64", "--scenario", "wall-sawtooth", "--seed", "1"]
    main(["train", *base, *other, "--name", "b", "--init-from", str(out / "a" / "model.zip")])
    main(["train", *base, *other, "--name", "c"])
    return out, base


@pytest.mark.slow
def test_init_from_starts_a_new_run_from_the_models_weights(init_from):
    from stable_baselines3 import PPO

    out = init_from[0]
    weights = {n: PPO.load(out / n / "model.zip", device="cpu").policy.state_dict()
               for n in "abc"}

    def distance(x: str, y: str) -> float:
        return max(float((weights[x][k] - weights[y][k]).abs().max()) for k in weights[x])

    assert 0.0 < distance("a", "b") < 0.05 < distance("a", "c")


@pytest.mark.slow
def test_init_from_is_a_new_run_that_records_its_model(init_from):
    out = init_from[0]
    record = json.loads((out / "b" / "model.json").read_text())
    assert record["timesteps"] == 64
    assert record["args"]["init_from"] == str(out / "a" / "model.zip")


@pytest.mark.slow
def test_init_from_continues_the_models_normalisation_statistics(init_from):
    out = init_from[0]
    counts = {n: pickle.loads((out / n / "model.vecnormalize.pkl").read_bytes()).obs_rms.count
              for n in "abc"}
    # a's observation count plus b's 64 steps; c starts its own
    assert counts["b"] == pytest.approx(counts["a"] + 64, abs=2) and counts["c"] < counts["a"]


@pytest.mark.slow
def test_init_from_a_missing_model_is_a_usage_error(init_from):
    out, base = init_from
    with pytest.raises(SystemExit):
        main(["train", *base, "--name", "d", "--init-from", str(out / "none.zip")])
    assert not (out / "d").exists()


@pytest.mark.slow
def test_init_from_and_resume_exclude_each_other(init_from):
    out = init_from[0]
    with pytest.raises(SystemExit):
        main(["train", "--resume", str(out / "a"), "--init-from", str(out / "a" / "model.zip")])


@pytest.fixture(scope="module")
def best_run(tmp_path_factory, tiny_hp_text):
    """A residual run of 192 steps with a periodic evaluation every 64: its folder."""
    from train.training import TrainArgs, train

    out = tmp_path_factory.mktemp("best")
    hp = out / "residual.yaml"
    hp.write_text(tiny_hp_text["ppo"])
    return train(TrainArgs(algo="residual", timesteps=192, scenarios=("paper-sawtooth-ceiling",),
                           hyperparams=str(hp), out=str(out), name="run", eval_freq=64,
                           checkpoint_freq=0, progress_bar=False,
                           env_kwargs={"area_length": 0.1}))


@pytest.mark.slow
def test_the_best_model_is_the_first_evaluation_with_the_highest_mean_return(best_run):
    evaluations = np.load(best_run / "evaluations.npz")
    best = json.loads((best_run / "best_model.json").read_text())
    means = evaluations["results"].mean(axis=1)
    assert len(means) == 3  # at 64, 128, 192 steps
    assert best["timesteps"] == int(evaluations["timesteps"][int(np.argmax(means))])
    assert best["best_mean_reward"] == pytest.approx(float(means.max()))


@pytest.mark.slow
def test_best_by_success_picks_the_most_completions_then_the_return(tmp_path, tiny_hp_text):
    from train.training import TrainArgs, train

    hp = tmp_path / "residual.yaml"
    hp.write_text(tiny_hp_text["ppo"])
    run = train(TrainArgs(algo="residual", timesteps=192, scenarios=("paper-sawtooth-ceiling",),
                          hyperparams=str(hp), out=str(tmp_path), name="run", eval_freq=64,
                          best_by="success", checkpoint_freq=0, progress_bar=False,
                          env_kwargs={"area_length": 0.1}))
    evaluations = np.load(run / "evaluations.npz")
    best = json.loads((run / "best_model.json").read_text())
    rates = evaluations["successes"].mean(axis=1)
    means = evaluations["results"].mean(axis=1)
    keys = list(zip(rates, means, strict=True))
    first = max(range(len(keys)), key=lambda i: (keys[i], -i))  # the first of the best keys
    assert best["timesteps"] == int(evaluations["timesteps"][first])
    assert best["best_success_rate"] == pytest.approx(float(rates[first]))
    assert best["best_mean_reward"] == pytest.approx(float(means[first]))


@pytest.mark.slow
def test_the_best_model_loads_like_the_final_one(best_run):
    best = json.loads((best_run / "best_model.json").read_text())
    assert best["residual"] is True and (best_run / "best_model.vecnormalize.pkl").is_file()
    policy = load_model(best_run / "best_model.zip", make_env("paper-sawtooth-ceiling"))
    assert policy.residual is not None and policy.obs_rms is not None


@pytest.mark.slow
def test_pursuit_is_a_named_policy(tmp_path):
    main(["evaluate", "--policy", "pursuit", "--scenario", "wall-pulse", "--episodes", "1",
          "--out", str(tmp_path)])
    rec = json.loads((tmp_path / "results.json").read_text())
    assert rec[0]["policy"] == "pursuit" and rec[0]["metrics"]["success"] is True


@pytest.mark.slow
def test_sac_resume_keeps_its_normalisation_statistics(tmp_path, tiny_hp):
    run = tmp_path / "sac"
    main(["train", "--algo", "sac", "--timesteps", "100", "--hyperparams", tiny_hp("sac"),
          "--out", str(tmp_path), "--name", "sac", "--eval-freq", "0", "--checkpoint-freq", "100",
          "--no-progress", "--scenario", "paper-sawtooth-ceiling"])
    count = pickle.loads((run / "model.vecnormalize.pkl").read_bytes()).obs_rms.count
    main(["train", "--resume", str(run), "--timesteps", "150", "--no-progress"])
    after = pickle.loads((run / "model.vecnormalize.pkl").read_bytes()).obs_rms.count
    # 50 more steps and the new session's first observation; restarted statistics would be at 51
    assert after == pytest.approx(count + 51) and count > 100


@pytest.mark.parametrize("argv, text", [
    (["compare", "--policies", "pid", "nope.zip"], "nope.zip'"),
    (["evaluate", "--policy", "pid", "--out", "AFILE"], "is a file"),
    (["evaluate", "--policy", "pid", "--env", "scenario=wall-pulse"],
     "give the preset with --scenario"),
])
def test_evaluation_arguments_are_checked_before_any_episode(tmp_path, capsys, argv, text):
    afile = tmp_path / "afile"
    afile.write_text("")
    with pytest.raises(SystemExit):
        main([str(afile) if a == "AFILE" else a for a in argv] + ["--episodes", "1"])
    err = capsys.readouterr().err
    assert text in err and "evaluated" not in err  # no episode was run first


def test_a_run_that_fails_while_setting_up_leaves_no_folder(tmp_path, tiny_hp, capsys):
    argv = ["train", "--timesteps", "64", "--hyperparams", tiny_hp("ppo"), "--out",
            str(tmp_path), "--name", "eu", "--env", "foo=1", "--no-progress"]
    for _ in range(2):  # the second attempt fails the same way, not on "run folder exists"
        with pytest.raises((SystemExit, ValueError)):
            main(argv)
        assert not (tmp_path / "eu").exists()
    assert "exists" not in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.parametrize("suffix, text, match", [
    (".json", "{not json", "run record .* is not valid JSON"),
    (".json", '{"env_kwargs": "x"}', "expected an object"),
    (".json", '{"algo": "a2c", "env_kwargs": {}}', "run record .*'a2c' is not one of"),
    (".vecnormalize.pkl", "garbage", "cannot read the normalis"),
])
def test_corrupt_sidecar_files_are_named(tiny_run, tmp_path, suffix, text, match):
    import shutil

    model = tmp_path / "m.zip"
    shutil.copy(tiny_run / "model.zip", model)
    model.with_name(model.stem + suffix).write_text(text)
    with pytest.raises(ValueError, match=match):
        load_model(model, make_env("paper-sawtooth-ceiling"))
