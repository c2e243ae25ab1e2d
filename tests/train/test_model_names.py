"""The shipped models by name, from any folder: ``--policy ppo_default``, ``train.load_policy``."""

import json
from pathlib import Path

import gymnasium as gym
import pytest

import train
from train import policies
from train.__main__ import main
from train.imitation import ImitateArgs
from train.training import TrainArgs

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ["distilled_pid_ppo", "imitation_wall_pulse", "ppo_default",
           "ppo_from_distilled", "ppo_staged_ideal", "residual_default", "sac_wall_pulse"]
SMALL = ["--scenario", "paper-sawtooth-ceiling", "--episodes", "1", "--env", "area_length=0.3"]


def test_in_a_clone_the_names_are_the_files_of_models():
    assert list(train.shipped_models()) == SHIPPED
    assert policies.shipped_model_dir() == ROOT / "models"
    assert policies.find_model("ppo_default") == ROOT / "models" / "ppo_default.zip"


def test_in_a_wheel_the_names_are_the_package_data(tmp_path, monkeypatch):
    # an installed wheel: train/models/ holds the models, and no pyproject.toml is beside train/
    package = tmp_path / "site-packages" / "train"
    (package / "models").mkdir(parents=True)
    (package / "models" / "ppo_default.zip").write_bytes(b"PK")
    monkeypatch.setattr(policies, "_PACKAGE", package)
    assert policies.shipped_model_dir() == package / "models"
    assert policies.find_model("ppo_default") == package / "models" / "ppo_default.zip"
    assert policies.find_model("residual_default") is None  # not in this "wheel"
    (package / "models" / "ppo_default.zip").unlink()
    (package / "models").rmdir()  # a broken install: an empty list, not the clone's folder
    assert policies.shipped_models() == {}
    with pytest.raises(ValueError, match=r"shipped models: none found"):
        policies.resolve_model("ppo_default")


@pytest.mark.slow
def test_a_name_works_from_any_folder_as_the_path_does_in_the_clone(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)  # the path, relative, inside the clone: as before
    main(["evaluate", "--policy", "models/ppo_default.zip", *SMALL, "--out", str(tmp_path / "p")])
    monkeypatch.chdir(tmp_path)  # the name, from a folder with no models/
    assert not Path("models").exists()
    main(["evaluate", "--policy", "ppo_default", *SMALL, "--out", "n"])
    by_path = json.loads((tmp_path / "p" / "results.json").read_text())
    by_name = json.loads((tmp_path / "n" / "results.json").read_text())
    assert by_name == by_path and by_name[0]["policy"] == "ppo_default"
    assert by_name[0]["metrics"]["success"] is True


@pytest.mark.slow
def test_compare_takes_names_beside_the_named_policies(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    main(["compare", "--policies", "pid", "residual_default", *SMALL, "--out", "c"])
    records = json.loads((tmp_path / "c" / "results.json").read_text())
    assert [r["policy"] for r in records] == ["pid", "residual_default"]
    # the residual policy is the PID plus a bounded correction: close to it, not equal
    pid, res = (r["metrics"]["rms_cross_track_scan_mm"] for r in records)
    assert pid != res


def test_load_policy_by_name_reads_the_sidecars(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    env = gym.make("vortex_env:VortexSawtooth-v0")
    residual = train.load_policy("residual_default", env)
    record = json.loads((ROOT / "models" / "residual_default.json").read_text())
    assert residual.residual is not None and residual.residual.scale == record["residual_scale"]
    assert residual.obs_rms is not None  # residual_default.vecnormalize.pkl, beside the zip
    assert type(train.load_policy("pid", env)).__name__ == "PIDPolicy"
    env.close()


@pytest.mark.parametrize("call", [
    lambda: train.load_policy("ppo_defualt", None),
    lambda: policies.make_policy_factory("ppo_defualt")[1](None),
    lambda: TrainArgs(init_from="ppo_defualt").validate(),
    lambda: ImitateArgs(expert="ppo_defualt").validate(),
])
def test_an_unknown_name_lists_the_shipped_ones(call):
    with pytest.raises(ValueError) as err:
        call()
    text = str(err.value)
    assert "'ppo_defualt': no such model file, nor a shipped model's name" in text
    assert all(name in text for name in SHIPPED) and "pid-paper" in text
    assert text.endswith("did you mean 'ppo_default'?")


def test_an_unknown_name_on_the_command_line_is_a_usage_error(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        main(["compare", "--policies", "pid", "nope", "--episodes", "1"])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "--policies 'nope': no such model file" in err
    assert "shipped models: " + ", ".join(SHIPPED) in err
    assert not (tmp_path / "runs").exists()  # checked before any episode ran


@pytest.mark.slow
def test_init_from_a_shipped_name_starts_from_its_weights(tmp_path, monkeypatch):
    from stable_baselines3 import PPO

    monkeypatch.chdir(tmp_path)
    hp = tmp_path / "hp.yaml"  # the shipped model's network; one tiny update at a tiny rate
    hp.write_text("default:\n  n_envs: 1\n  n_steps: 64\n  batch_size: 64\n  n_epochs: 1\n"
                  "  learning_rate: 1.0e-9\n  net_arch: [64, 64]\n")
    main(["train", "--algo", "ppo", "--timesteps", "64", "--hyperparams", str(hp), "--out",
          "runs", "--name", "i", "--eval-freq", "0", "--checkpoint-freq", "0", "--no-progress",
          "--init-from", "ppo_default"])
    run = tmp_path / "runs" / "i"
    assert json.loads((run / "config.json").read_text())["args"]["init_from"] == "ppo_default"
    shipped = PPO.load(ROOT / "models" / "ppo_default.zip", device="cpu").policy.state_dict()
    tuned = PPO.load(run / "model.zip", device="cpu").policy.state_dict()
    assert max(float((shipped[k] - tuned[k]).abs().max()) for k in shipped) < 1e-6
