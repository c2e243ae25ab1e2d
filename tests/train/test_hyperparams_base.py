"""Hyperparameter files that inherit from a base file (``base: ppo.yaml``)."""

import pytest

from train.recipes import HYPERPARAMS_DIR, load_hyperparams, read_hyperparams_file

PPO = load_hyperparams("ppo", path=HYPERPARAMS_DIR / "ppo_every_step.yaml")


def _write(folder, name: str, text: str):
    path = folder / name
    path.write_text(text)
    return path


def test_a_file_with_a_base_is_the_bases_keys_with_its_own_over_them(tmp_path):
    _write(tmp_path, "base.yaml", "default:\n  n_steps: 64\n  batch_size: 64\n")
    child = _write(tmp_path, "child.yaml", "base: base.yaml\ndefault:\n  n_steps: 128\n")
    assert load_hyperparams("ppo", path=child) == {"n_steps": 128, "batch_size": 64}


def test_mappings_merge_key_by_key(tmp_path):
    _write(tmp_path, "base.yaml", "default:\n  train_env:\n    reward:\n      cross_track: 2.0\n"
           "      tracking: 0.2\n")
    child = _write(tmp_path, "child.yaml", "base: base.yaml\ndefault:\n  train_env:\n"
                   "    reward:\n      cross_track: 4.0\n")
    hp = load_hyperparams("ppo", path=child)
    assert hp["train_env"] == {"reward": {"cross_track": 4.0, "tracking": 0.2}}


def test_a_base_may_have_a_base(tmp_path):
    _write(tmp_path, "a.yaml", "default:\n  n_steps: 64\n  n_epochs: 3\n")
    _write(tmp_path, "b.yaml", "base: a.yaml\ndefault:\n  n_steps: 128\n")
    c = _write(tmp_path, "c.yaml", "base: b.yaml\ndefault:\n  n_epochs: 5\n")
    assert load_hyperparams("ppo", path=c) == {"n_steps": 128, "n_epochs": 5}


def test_env_id_sections_are_inherited_too(tmp_path):
    _write(tmp_path, "base.yaml", "default:\n  n_steps: 64\nVortexPulse-v0:\n  n_steps: 32\n")
    child = _write(tmp_path, "child.yaml", "base: base.yaml\ndefault:\n  n_epochs: 2\n")
    assert load_hyperparams("ppo", "VortexPulse-v0", child) == {"n_steps": 32, "n_epochs": 2}


def test_the_base_is_found_beside_the_file_not_in_the_working_folder(tmp_path, monkeypatch):
    sub = tmp_path / "hp"
    sub.mkdir()
    _write(sub, "base.yaml", "default:\n  n_steps: 64\n")
    child = _write(sub, "child.yaml", "base: base.yaml\n")
    monkeypatch.chdir(tmp_path)
    assert load_hyperparams("ppo", path=child) == {"n_steps": 64}


def test_a_missing_base_is_named_with_the_file_that_names_it(tmp_path):
    child = _write(tmp_path, "child.yaml", "base: nope.yaml\ndefault:\n  n_steps: 64\n")
    with pytest.raises(ValueError, match=r"child.yaml: base 'nope.yaml': no such file"):
        load_hyperparams("ppo", path=child)


def test_a_cycle_of_bases_is_an_error_that_shows_the_cycle(tmp_path):
    _write(tmp_path, "a.yaml", "base: b.yaml\n")
    b = _write(tmp_path, "b.yaml", "base: a.yaml\n")
    with pytest.raises(ValueError, match=r"cycle \(b.yaml -> a.yaml -> b.yaml\)"):
        load_hyperparams("ppo", path=b)


def test_a_file_that_is_its_own_base_is_a_cycle(tmp_path):
    a = _write(tmp_path, "a.yaml", "base: a.yaml\n")
    with pytest.raises(ValueError, match="cycle"):
        read_hyperparams_file(a)


@pytest.mark.parametrize("value", ["[ppo.yaml]", "3", "''"])
def test_a_base_that_is_not_a_file_name_is_named(tmp_path, value):
    child = _write(tmp_path, "child.yaml", f"base: {value}\n")
    with pytest.raises(ValueError, match="must be a file name"):
        load_hyperparams("ppo", path=child)


def test_a_bad_key_inherited_from_the_base_is_still_an_error(tmp_path):
    _write(tmp_path, "base.yaml", "default:\n  n_stepz: 64\n")
    child = _write(tmp_path, "child.yaml", "base: base.yaml\n")
    with pytest.raises(ValueError, match="n_stepz"):
        load_hyperparams("ppo", path=child)


@pytest.mark.parametrize("name, changed", [
    ("ppo_rsi.yaml", {"rsi_prob": 0.8, "rsi_start": "random"}),
    ("ppo_precise.yaml", {"learning_rate": 1e-4, "train_env": {
        "reward": {"cross_track": 2.0, "cross_track_scale": 0.002}}}),
    ("ppo_precise_1mm.yaml", {"learning_rate": 5e-5, "train_env": {
        "reward": {"cross_track": 4.0, "cross_track_scale": 0.001}}}),
    ("ppo_precise_gamma098.yaml", {"learning_rate": 5e-5, "gamma": 0.98, "train_env": {
        "reward": {"cross_track": 4.0, "cross_track_scale": 0.001}}}),
])
def test_the_shipped_stage_files_are_the_every_step_file_with_their_own_keys(name, changed):
    assert load_hyperparams("ppo", path=HYPERPARAMS_DIR / name) == {**PPO, **changed}


def test_the_main_recipe_is_the_every_step_file_with_action_repeat_and_corner_starts():
    # ppo.yaml: a decision per 4 control steps, gamma 0.995^4 per decision, a third of the
    # training resets before a turn, 16 envs x 256 decisions per rollout (the same 4096 per
    # update) in two worker processes; nothing else differs
    main = load_hyperparams("ppo")
    assert main == {**PPO, "action_repeat": 4, "gamma": 0.98, "rsi_prob": 0.3,
                    "rsi_start": "corner", "vec_env": "grouped", "n_envs": 16, "n_steps": 256}
    assert main["n_envs"] * main["n_steps"] == PPO["n_envs"] * PPO["n_steps"]
    before = {"rsi_prob": 0.0, "n_envs": 8, "n_steps": 512}  # the main recipe of 2026-12-23
    no_corner = load_hyperparams("ppo", path=HYPERPARAMS_DIR / "ppo_no_corner.yaml")
    assert no_corner == {**main, **before}
    wall = load_hyperparams("ppo", path=HYPERPARAMS_DIR / "ppo_wall_pulse.yaml")
    assert wall == {**main, **before, "rsi_prob": 0.5}
    for lever, key in (("ppo_prev_actions.yaml", "memory_prev_actions"),
                       ("ppo_ct_integral.yaml", "memory_ct_integral_s"),
                       ("ppo_gsde.yaml", "use_sde"), ("ppo_frame_stack.yaml", "frame_stack"),
                       ("ppo_long_horizon.yaml", "gae_lambda")):  # against ppo_no_corner.yaml
        hp = load_hyperparams("ppo", path=HYPERPARAMS_DIR / lever)
        assert hp["rsi_prob"] == 0.0 and key in hp
    assert 0.995**4 == pytest.approx(0.98, abs=1e-3)
