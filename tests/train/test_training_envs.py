"""The training envs: scenario mix, area curriculum, hyperparameter validation."""

import pytest

from train.algorithms import DEFAULT_MIX, ScenarioMix, make_env_fn, vec_env_class
from train.recipes import load_hyperparams
from vortex_env.scenarios import resolve_scenario


def test_area_scale_draws_line_lengths_within_the_range():
    env = make_env_fn(DEFAULT_MIX, residual=False, residual_scale=0.3, area_scale=(0.2, 0.5))()
    env.reset(seed=1)
    presets = [resolve_scenario(n).area_length for n in DEFAULT_MIX]
    seen = set()
    for _ in range(12):
        env.reset()
        sc = env.unwrapped.scenario
        seen.add(round(sc.area_length, 6))
        # every preset of the mix is 0.6-2.0 m long: 20-50 % of that is 0.12-1.0 m
        assert 0.12 - 1e-9 <= sc.area_length <= 1.0 + 1e-9, sc.area_length
        assert any(0.2 * f - 1e-9 <= sc.area_length <= 0.5 * f + 1e-9 for f in presets)
    assert len(seen) == 12  # drawn anew at each reset


def test_scenario_kwargs_are_kept_over_every_preset_the_mix_draws():
    env = make_env_fn(DEFAULT_MIX, residual=False, residual_scale=0.3,
                      env_kwargs={"noise": False, "adhesion": "agent", "tether": "none"},
                      area_scale=(0.5, 0.5))()
    full = [resolve_scenario(n).area_length for n in DEFAULT_MIX]
    env.reset(seed=3)
    for _ in range(8):
        env.reset()
        sc = env.unwrapped.scenario
        assert (sc.noise, sc.adhesion, sc.tether) == (False, "agent", "none")
        assert any(sc.area_length == pytest.approx(0.5 * f) for f in full)
    assert env.action_space.shape == (3,)  # adhesion="agent": the throttle is an action


def test_area_scale_out_of_range_is_an_error():
    env = make_env_fn(("paper-pulse-floor",), residual=False, residual_scale=0.3)()
    with pytest.raises(ValueError, match="area_scale"):
        ScenarioMix(env.env, ("paper-pulse-floor",), area_scale=(0.0, 1.0))
    with pytest.raises(ValueError, match="area_scale"):
        ScenarioMix(env.env, ("paper-pulse-floor",), area_scale=(0.8, 0.5))
    with pytest.raises(ValueError, match="pair"):
        ScenarioMix(env.env, ("paper-pulse-floor",), area_scale=0.5)


@pytest.mark.parametrize("text, key", [("vec_env: threads", "vec_env"),
                                       ("train_env: 3", "train_env")])
def test_a_bad_vec_env_or_train_env_is_named(tmp_path, text, key):
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"default:\n  {text}\n")
    with pytest.raises(ValueError, match=key):
        load_hyperparams("ppo", path=bad)


def test_vec_env_names_sb3s_vector_env_class():
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    assert vec_env_class({}) is DummyVecEnv
    assert vec_env_class({"vec_env": "subproc"}) is SubprocVecEnv


def test_the_residual_file_sets_a_train_env_reward():
    hp = load_hyperparams("residual")
    assert hp["train_env"]["reward"]["cross_track_scale"] > 0


def test_every_shipped_hyperparameter_file_is_valid_and_its_train_env_builds():
    import gymnasium as gym

    from train.recipes import ALGOS, HYPERPARAMS_DIR

    files = sorted(HYPERPARAMS_DIR.glob("*.yaml"))
    assert {f.stem for f in files} >= set(ALGOS) | {"ppo_precise"}
    for f in files:
        # ppo_precise.yaml: PPO hyperparameters; recurrent_ppo.yaml: recurrent_ppo's
        algo = max((a for a in ALGOS if f.stem == a or f.stem.startswith(a + "_")), key=len)
        hp = load_hyperparams(algo, "default", f)
        env = gym.make("vortex_env:VortexSawtooth-v0", **hp.get("train_env", {}))
        reward = env.unwrapped.reward_cfg
        for key, value in hp.get("train_env", {}).get("reward", {}).items():
            assert getattr(reward, key) == value, (f.name, key)
    precise = load_hyperparams("ppo", "default", HYPERPARAMS_DIR / "ppo_precise.yaml")
    assert precise["train_env"]["reward"]["cross_track_scale"] < 0.01  # sharper than the env's


def test_hyperparams_read_1e_minus_3_as_a_number(tmp_path):
    f = tmp_path / "hp.yaml"
    f.write_text("default:\n  learning_rate: 1e-3\n  n_steps: 64\n")
    assert load_hyperparams("ppo", path=f)["learning_rate"] == 0.001  # a number, as written


@pytest.mark.parametrize("text, match", [
    ("default:\n  learning_rate: !!python/object/apply:os.system ['true']\n", "not plain YAML"),
    ("default:\n  learning_rate: true\n", "learning_rate=True must be a plain"),
    ("default:\n  n_steps: 2.5\n", "n_steps=2.5 must be an integer"),
    ("default:\n  net_arch: [lambda, 64]\n", "net_arch=.* must be a list of layer"),
    ("default:\n  learning_rate: [1, 2]\n", "learning_rate=.* must be a plain"),
    ("VortexSawtoth-v0:\n  n_steps: 64\n", "VortexSawtooth-v0"),  # a typo'd section
])
def test_hyperparams_are_plain_typed_values(tmp_path, text, match):
    f = tmp_path / "hp.yaml"
    f.write_text(text)
    with pytest.raises(ValueError, match=match):
        load_hyperparams("ppo", path=f)


def test_a_missing_hyperparameter_file_is_named(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        load_hyperparams("ppo", path=tmp_path / "missing.yaml")


def test_an_env_id_section_applies_to_a_mix_of_that_id(tmp_path):
    from train.recipes import hyperparams_section

    f = tmp_path / "hp.yaml"
    f.write_text("default:\n  n_steps: 64\nVortexPulse-v0:\n  n_steps: 32\n")
    assert hyperparams_section(("paper-pulse-floor", "wall-pulse")) == "VortexPulse-v0"
    assert hyperparams_section(DEFAULT_MIX) == "default"  # both ids: the default section alone
    assert load_hyperparams("ppo", hyperparams_section(("wall-pulse",)), f)["n_steps"] == 32
    assert load_hyperparams("ppo", hyperparams_section(DEFAULT_MIX), f)["n_steps"] == 64


def test_hyperparams_out_of_range_are_named(tmp_path):
    f = tmp_path / "hp.yaml"
    for text, match in (("gamma: 5", r"gamma=5 is out of range; allowed \(0, 1\]"),
                        ("clip_range: -3", "clip_range=-3 is out of range"),
                        ("learning_rate: -1.0", "learning_rate=-1.0 is out of range"),
                        ("n_steps: 1", r"n_steps=1 is out of range; allowed \[2, ")):
        f.write_text(f"default:\n  {text}\n")
        with pytest.raises(ValueError, match=match):
            load_hyperparams("ppo", path=f)


def test_training_envs_carry_the_id_their_presets_share():
    assert make_env_fn(("paper-pulse-floor", "wall-pulse"))().spec.id == "VortexPulse-v0"
    assert make_env_fn(("wall-sawtooth",))().spec.id == "VortexSawtooth-v0"
    assert make_env_fn(DEFAULT_MIX)().spec.id == "VortexSawtooth-v0"  # mixed: the first id


def test_a_residual_env_needs_its_scale():
    with pytest.raises(ValueError, match="residual_scale"):
        make_env_fn(DEFAULT_MIX, residual=True)


def test_evaluation_envs_carry_the_id_of_their_preset():
    from train.evaluate import make_env

    assert make_env("paper-pulse-floor").spec.id == "VortexPulse-v0"
    assert make_env("paper-sawtooth-ceiling").spec.id == "VortexSawtooth-v0"


def test_periodic_evaluation_replays_the_pid_levels_episodes():
    """With ``cycle`` and ``episode_seed`` (the periodic evaluation's env), every round of
    resets replays one fixed episode per preset: the one ``pid_level`` scores (main job)."""
    from baselines import PIDPolicy
    from train.evaluate import make_env, rollout

    short = {"area_length": 0.2}  # short scan lines
    presets = ("paper-sawtooth-ceiling", "paper-pulse-floor")
    mix = make_env_fn(presets, cycle=True, episode_seed=10_000, env_kwargs=short)()
    direct = {}
    for sc in presets:
        env = make_env(sc, **short)
        direct[sc] = rollout(env, PIDPolicy(env), 10_000)[0]["return"]
    for _ in range(2):  # two evaluation rounds
        for sc in presets:
            m, _ = rollout(mix, PIDPolicy(mix), seed=None)  # SB3's later resets pass no seed
            assert mix.unwrapped.scenario.path == ("pulse" if "pulse" in sc else "sawtooth")
            assert m["return"] == direct[sc]
