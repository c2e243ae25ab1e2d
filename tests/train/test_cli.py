"""The command line: evaluate writes valid records; train, save/load and resume work."""

import json
import math
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from train.__main__ import build_parser, main
from train.evaluate import make_env
from train.policies import load_model

API_METRICS = ("success", "termination_reason", "completion_time_s", "max_cross_track_scan_mm",
               "rms_cross_track_scan_mm", "max_tracking_error_mm", "max_abs_heading_scan_rad",
               "mean_adhesion_ref_N", "max_abs_force_error_N", "mean_throttle", "peak_throttle",
               "mean_speed_scan_mps", "coverage", "energy_J")


def test_evaluate_pid_writes_valid_results(tmp_path, capsys):
    main(["evaluate", "--policy", "pid", "--scenario", "paper-sawtooth-ceiling", "--episodes",
          "2", "--seed", "3", "--out", str(tmp_path), "--env", "area_length=0.2"])
    records = json.loads((tmp_path / "results.json").read_text())
    assert [r["seed"] for r in records] == [3, 4]
    for r in records:
        assert r["policy"] == "pid" and r["scenario"] == "paper-sawtooth-ceiling"
        for key in API_METRICS:
            assert key in r["metrics"], key
        assert r["metrics"]["success"] is True
        _check_ceiling_sawtooth_by_hand(r["metrics"])
    out = capsys.readouterr().out
    assert "paper-sawtooth-ceiling" in out and "| max cross-track on scan [mm] |" in out
    assert (tmp_path / "results.csv").read_text().count("\n") == 3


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


def test_evaluate_is_deterministic(tmp_path):
    for d in ("a", "b"):
        main(["evaluate", "--policy", "pid", "--scenario", "paper-pulse-floor", "--episodes", "1",
              "--out", str(tmp_path / d), "--env", "area_length=0.5", "--env", "area_width=0.3"])
    a = json.loads((tmp_path / "a" / "results.json").read_text())
    b = json.loads((tmp_path / "b" / "results.json").read_text())
    assert a == b


def test_bad_arguments_are_named(capsys):
    with pytest.raises(SystemExit):
        main(["evaluate", "--policy", "pid", "--scenario", "paper-sawtooth-celing"])
    assert "paper-sawtooth-ceiling" in capsys.readouterr().err  # the suggestion
    with pytest.raises(SystemExit):
        main(["evaluate", "--policy", "pid", "--episodes", "0"])
    assert "--episodes" in capsys.readouterr().err
    for argv, flag in ((["evaluate", "--policy", "pid", "--seed", "-1"], "--seed=-1"),
                       (["train", "--eval-freq", "-5"], "--eval-freq=-5"),
                       (["train", "--checkpoint-freq", "-1"], "--checkpoint-freq=-1")):
        with pytest.raises(SystemExit):
            main(argv)
        assert f"{flag} is out of range; allowed >= 0" in capsys.readouterr().err
    for argv, text in ((["evaluate", "--policy", "nope.zip"], "'nope.zip': no such model file"),
                       (["compare", "--policies", "pid", "--env", "inclination_deg=500"],
                        "inclination_deg=500 is out of range; allowed [0.0, 180.0]")):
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


@pytest.mark.parametrize("algo", ["ppo", "sac", "residual"])
def test_train_smoke_then_save_load_same_actions(tmp_path, tiny_hp, algo):
    cmd = [sys.executable, "-m", "train", "train", "--algo", algo, "--timesteps", "256",
           "--hyperparams", tiny_hp(algo), "--out", str(tmp_path), "--name", "run",
           "--eval-freq", "0", "--checkpoint-freq", "128", "--no-progress",
           "--scenario", "paper-sawtooth-ceiling"]
    subprocess.run(cmd, check=True, capture_output=True, timeout=300)
    run = tmp_path / "run"
    for name in ("model.zip", "model.vecnormalize.pkl", "model.json", "config.json",
                 "command.txt", "checkpoints/last.zip"):
        assert (run / name).is_file(), name
    record = json.loads((run / "model.json").read_text())
    assert record["timesteps"] >= 256 and record["algo"] == algo
    assert "torch" in record["versions"] and record["versions"]["cpus"] >= 1
    env = make_env("paper-sawtooth-ceiling")
    p1, p2 = load_model(run / "model.zip", env), load_model(run / "model.zip", env)
    obs, _ = env.reset(seed=0)
    a1, _ = p1.predict(obs, episode_start=np.array([True]))
    a2, _ = p2.predict(obs, episode_start=np.array([True]))
    assert np.array_equal(a1, a2) and a1.shape == (2,)


def test_resume_continues_the_timestep_count(tmp_path, tiny_hp):
    run = tmp_path / "run"
    base = ["train", "--algo", "ppo", "--hyperparams", tiny_hp("ppo"), "--out", str(tmp_path),
            "--name", "run", "--eval-freq", "64", "--checkpoint-freq",
            "64", "--no-progress", "--scenario", "paper-pulse-floor"]
    main(base + ["--timesteps", "128"])
    first = json.loads((run / "model.json").read_text())["timesteps"]
    config = (run / "config.json").read_text()
    main(["train", "--resume", str(run), "--timesteps", "256", "--no-progress"])
    record = json.loads((run / "model.json").read_text())
    assert first == 128 and record["timesteps"] == 256
    # the learning curve goes on from the first session's points
    assert list(np.load(run / "evaluations.npz")["timesteps"]) == [64, 128, 192, 256]
    # the run's own command and config stay; the resume is added
    commands = (run / "command.txt").read_text().splitlines()
    assert len(commands) == 2 and "--name run" in commands[0] and "--resume" in commands[1]
    assert record["command"] == commands[0] and record["resumed_with"] == commands[1:]
    assert (run / "config.json").read_text() == config
    with pytest.raises(SystemExit):  # a fresh run into it would mix their files
        main(base + ["--timesteps", "64"])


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


def test_env_kwargs_of_training_are_recorded_and_used_by_evaluate(tmp_path, tiny_hp, capsys):
    main(["train", "--algo", "ppo", "--timesteps", "64", "--hyperparams", tiny_hp("ppo"),
          "--out", str(tmp_path), "--name", "run", "--eval-freq", "0", "--no-progress",
          "--scenario", "wall-pulse", "--env", "adhesion=agent"])
    model = tmp_path / "run" / "model.zip"
    record = json.loads((tmp_path / "run" / "model.json").read_text())
    assert record["env_kwargs"] == {"adhesion": "agent"}
    # evaluated without --env: on the adhesion="agent" env it was trained on (3 actions)
    main(["evaluate", "--policy", str(model), "--scenario", "wall-pulse", "--episodes", "1",
          "--out", str(tmp_path / "ev")])
    rec = json.loads((tmp_path / "ev" / "results.json").read_text())
    assert len(rec) == 1 and rec[0]["metrics"]["steps"] > 0
    with pytest.raises(SystemExit):  # an explicit --env overrides it
        main(["evaluate", "--policy", str(model), "--scenario", "wall-pulse", "--episodes", "1",
              "--out", str(tmp_path / "ev2"), "--env", "adhesion=auto"])
    assert "acts with shape (3,), the env expects (2,)" in capsys.readouterr().err


def test_mismatched_model_is_a_clear_error(tmp_path, tiny_hp):
    main(["train", "--algo", "ppo", "--timesteps", "64", "--hyperparams", tiny_hp("ppo"),
          "--out", str(tmp_path), "--name", "run", "--eval-freq", "0", "--no-progress",
          "--scenario", "paper-sawtooth-ceiling"])
    agent_env = make_env("paper-sawtooth-ceiling", adhesion="agent")  # 3 actions, not 2
    with pytest.raises(ValueError, match="acts with shape"):
        load_model(tmp_path / "run" / "model.zip", agent_env)
    bad = tmp_path / "corrupt.zip"
    bad.write_bytes(b"not a zip")
    with pytest.raises(ValueError, match="cannot load model"):
        load_model(bad, make_env("paper-sawtooth-ceiling"))


def test_init_from_starts_a_new_run_from_the_models_weights(tmp_path, tiny_hp):
    from stable_baselines3 import PPO

    base = ["--algo", "ppo", "--hyperparams", tiny_hp("ppo"), "--out", str(tmp_path),
            "--eval-freq", "0", "--checkpoint-freq", "0", "--no-progress"]
    main(["train", *base, "--name", "a", "--timesteps", "128", "--scenario", "paper-pulse-floor"])
    src = tmp_path / "a" / "model.zip"
    # 64 steps (one rollout, one update) on another scenario with another seed: from a's
    # weights (b), and from a fresh initialisation (c)
    other = ["--timesteps", "64", "--scenario", "wall-sawtooth", "--seed", "1"]
    main(["train", *base, *other, "--name", "b", "--init-from", str(src)])
    main(["train", *base, *other, "--name", "c"])
    record = json.loads((tmp_path / "b" / "model.json").read_text())
    assert record["timesteps"] == 64 and record["args"]["init_from"] == str(src)
    weights = {n: PPO.load(tmp_path / n / "model.zip", device="cpu").policy.state_dict()
               for n in "abc"}

    def distance(x: str, y: str) -> float:
        return max(float((weights[x][k] - weights[y][k]).abs().max()) for k in weights[x])

    assert 0.0 < distance("a", "b") < 0.05 < distance("a", "c")
    # the normalisation statistics start from a's: its observation count plus b's 64 steps
    counts = {n: pickle.loads((tmp_path / n / "model.vecnormalize.pkl").read_bytes()).obs_rms.count
              for n in "abc"}
    assert counts["b"] == pytest.approx(counts["a"] + 64, abs=2) and counts["c"] < counts["a"]
    with pytest.raises(SystemExit):
        main(["train", *base, "--name", "d", "--init-from", str(tmp_path / "none.zip")])
    with pytest.raises(SystemExit):
        main(["train", "--resume", str(tmp_path / "a"), "--init-from", str(src)])


def test_critic_warmup_trains_only_the_value_function_for_its_steps(tmp_path, tiny_hp):
    from stable_baselines3 import PPO

    base = ["--algo", "ppo", "--out", str(tmp_path), "--eval-freq", "0", "--checkpoint-freq",
            "0", "--no-progress", "--scenario", "paper-pulse-floor"]
    main(["train", *base, "--hyperparams", tiny_hp("ppo"), "--name", "a", "--timesteps", "64"])
    src = tmp_path / "a" / "model.zip"
    warm = tmp_path / "warm.yaml"
    for steps in (128, 64):  # two updates inside the warm-up; then one inside, one after
        warm.write_text(Path(tiny_hp("ppo")).read_text() + f"  critic_warmup_steps: {steps}\n")
        main(["train", *base, "--hyperparams", str(warm), "--name", f"w{steps}",
              "--timesteps", "128", "--init-from", str(src)])
    w = {n: PPO.load(tmp_path / n / "model.zip", device="cpu").policy.state_dict()
         for n in ("a", "w128", "w64")}

    def moved(run: str, prefix: str) -> float:
        return max(float((w[run][k] - w["a"][k]).abs().max()) for k in w["a"]
                   if k.startswith(prefix))

    for actor in ("mlp_extractor.policy_net", "action_net", "log_std"):
        assert moved("w128", actor) == 0.0, actor  # frozen for the whole run
        assert moved("w64", actor) > 0.0, actor  # released after 64 steps
    for critic in ("mlp_extractor.value_net", "value_net"):
        assert moved("w128", critic) > 0.0, critic
    # freeze_obs_normalization: the observation statistics stay the model's, bit for bit (a
    # precise imitation does not survive its inputs' scaling drifting); the return ones update
    warm.write_text(Path(tiny_hp("ppo")).read_text() + "  freeze_obs_normalization: true\n")
    main(["train", *base, "--hyperparams", str(warm), "--name", "f", "--timesteps", "128",
          "--init-from", str(src), "--checkpoint-freq", "64"])
    norm = {n: pickle.loads((tmp_path / n / "model.vecnormalize.pkl").read_bytes())
            for n in ("a", "w64", "f")}
    ckpt = pickle.loads((tmp_path / "f" / "checkpoints" / "last.vecnormalize.pkl").read_bytes())
    for other in (norm["f"], ckpt):
        assert np.array_equal(other.obs_rms.mean, norm["a"].obs_rms.mean)
        assert np.array_equal(other.obs_rms.var, norm["a"].obs_rms.var)
        assert other.obs_rms.count == norm["a"].obs_rms.count
    assert norm["f"].ret_rms.count > norm["a"].ret_rms.count
    assert not np.array_equal(norm["w64"].obs_rms.mean, norm["a"].obs_rms.mean)  # unfrozen
    bad = tmp_path / "bad.yaml"
    bad.write_text(Path(tiny_hp("sac")).read_text() + "  critic_warmup_steps: 64\n")
    with pytest.raises(SystemExit):  # SAC has no such phase
        main(["train", "--algo", "sac", "--hyperparams", str(bad), "--out", str(tmp_path)])
    bad.write_text(Path(tiny_hp("ppo")).read_text() + "  critic_warmup_steps: 0\n")
    with pytest.raises(SystemExit):
        main(["train", *base, "--hyperparams", str(bad), "--name", "z"])


def test_best_model_of_the_periodic_evaluation_loads_like_the_final_one(tmp_path, tiny_hp):
    from train.training import TrainArgs, train

    run = train(TrainArgs(algo="residual", timesteps=192, scenarios=("paper-sawtooth-ceiling",),
                          hyperparams=tiny_hp("residual"), out=str(tmp_path), name="run",
                          eval_freq=64, checkpoint_freq=0, progress_bar=False,
                          env_kwargs={"area_length": 0.1}))
    evaluations = np.load(run / "evaluations.npz")
    best = json.loads((run / "best_model.json").read_text())
    means = evaluations["results"].mean(axis=1)
    assert len(means) == 3  # at 64, 128, 192 steps
    # the saved best is the first evaluation with the highest mean return
    assert best["timesteps"] == int(evaluations["timesteps"][int(np.argmax(means))])
    assert best["best_mean_reward"] == pytest.approx(float(means.max()))
    assert best["residual"] is True and (run / "best_model.vecnormalize.pkl").is_file()
    policy = load_model(run / "best_model.zip", make_env("paper-sawtooth-ceiling"))
    assert policy.residual is not None and policy.obs_rms is not None


def test_pursuit_is_a_named_policy(tmp_path):
    main(["evaluate", "--policy", "pursuit", "--scenario", "wall-pulse", "--episodes", "1",
          "--out", str(tmp_path)])
    rec = json.loads((tmp_path / "results.json").read_text())
    assert rec[0]["policy"] == "pursuit" and rec[0]["metrics"]["success"] is True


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


def test_evaluation_arguments_are_checked_before_any_episode(tmp_path, capsys):
    afile = tmp_path / "afile"
    afile.write_text("")
    for argv, text in ((["compare", "--policies", "pid", str(tmp_path / "nope.zip")],
                        "nope.zip'"),
                       (["evaluate", "--policy", "pid", "--out", str(afile)], "is a file"),
                       (["evaluate", "--policy", "pid", "--env", "scenario=wall-pulse"],
                        "give the preset with --scenario")):
        with pytest.raises(SystemExit):
            main(argv + ["--episodes", "1"])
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


def test_corrupt_sidecar_files_are_named(tmp_path, tiny_hp, capsys):
    import shutil

    main(["train", "--algo", "ppo", "--timesteps", "64", "--hyperparams", tiny_hp("ppo"),
          "--out", str(tmp_path), "--name", "run", "--eval-freq", "0", "--no-progress",
          "--scenario", "paper-sawtooth-ceiling"])
    env = make_env("paper-sawtooth-ceiling")
    for suffix, text, match in ((".json", "{not json", "run record .* is not valid JSON"),
                                (".json", '{"env_kwargs": "x"}', "expected an object"),
                                (".vecnormalize.pkl", "garbage", "cannot read the normalis")):
        model = tmp_path / f"m{len(suffix)}{len(text)}.zip"
        shutil.copy(tmp_path / "run" / "model.zip", model)
        model.with_suffix("").with_name(model.stem + suffix).write_text(text)
        with pytest.raises(ValueError, match=match):
            load_model(model, env)
    with pytest.raises(SystemExit):
        main(["evaluate", "--policy", "pid", "--dpi", "100000"])
    assert "--dpi=100000 is out of range; allowed [10, 1000]" in capsys.readouterr().err
