"""``train.stats``: the bootstrap interval and the IQM against hand computations, the recipe
syntax, and ``compare``'s interval tables over episodes and over training seeds."""

import contextlib
import io
import json

import numpy as np
import pytest

from train.__main__ import main
from train.stats import bootstrap_ci, expand_policies, iqm, iqm_ci, parse_recipe

SAMPLE = np.array([0.12, 0.31, 0.08, 0.95, 0.27, 0.44, 0.19])


def test_percentile_bootstrap_matches_the_numpy_computation_written_out():
    mean, lo, hi = bootstrap_ci(SAMPLE, n_boot=4000, seed=7)
    rng = np.random.default_rng(7)
    resampled = SAMPLE[rng.integers(0, 7, size=(4000, 7))].mean(axis=1)
    assert mean == pytest.approx(2.36 / 7)  # 0.12 + 0.31 + ... + 0.19 = 2.36
    assert (lo, hi) == (np.percentile(resampled, 2.5), np.percentile(resampled, 97.5))
    assert lo < mean < hi


def test_bootstrap_interval_of_a_large_normal_sample_is_the_textbook_one():
    x = np.random.default_rng(1).normal(3.0, 2.0, 4000)
    mean, lo, hi = bootstrap_ci(x)
    half = 1.96 * x.std(ddof=1) / np.sqrt(x.size)  # ~0.062
    assert hi - mean == pytest.approx(half, rel=0.1)
    assert mean - lo == pytest.approx(half, rel=0.1)


def test_bootstrap_edge_cases():
    assert bootstrap_ci([0.5]) == (0.5, 0.5, 0.5)
    assert bootstrap_ci([1.0, np.nan, 1.0]) == (1.0, 1.0, 1.0)  # NaN (no scan) dropped
    assert all(np.isnan(bootstrap_ci([np.nan])))
    with pytest.raises(ValueError, match=r"level=1.5 is out of range; allowed \(0, 1\)"):
        bootstrap_ci(SAMPLE, level=1.5)


def test_iqm_of_known_arrays():
    assert iqm(np.arange(8.0)) == pytest.approx(3.5)  # mean of 2, 3, 4, 5
    assert iqm(np.array([1, 2, 3, 4, 100, 5, 6, 7.0])) == pytest.approx(4.5)  # 3, 4, 5, 6
    assert iqm(np.array([[0, 10], [0, 10], [0, 10], [0, 10.0]])) == pytest.approx(5.0)


def test_stratified_bootstrap_resamples_runs_within_each_preset():
    """Each preset's column keeps its size: with a constant column per preset every resample
    is the same matrix, and the interval has zero width (pooled resampling would not)."""
    scores = np.array([[0.0, 10.0]] * 4)
    assert iqm_ci(scores, reps=500) == (5.0, 5.0, 5.0)
    varied = np.array([[0.1, 1.0], [0.3, 1.2], [0.2, 0.9], [0.6, 1.1]])
    point, lo, hi = iqm_ci(varied, reps=2000)
    assert point == pytest.approx(iqm(varied)) and lo < point < hi
    with pytest.raises(ValueError, match=r"expected \(runs >= 1, tasks >= 1\)"):
        iqm_ci(np.ones(3))


def test_a_recipe_is_name_equals_models():
    assert parse_recipe("models/ppo_default.zip") is None
    assert parse_recipe("ppo=runs/a/model.zip,runs/b/model.zip") == (
        "ppo", ["runs/a/model.zip", "runs/b/model.zip"])


def test_expand_policies_tags_each_model_with_its_recipe():
    assert expand_policies(["pid", "r=a.zip,b.zip"]) == [("pid", None), ("a.zip", "r"),
                                                         ("b.zip", "r")]


@pytest.mark.parametrize("bad", ["=a.zip", "name="])
def test_a_recipe_without_a_name_or_models_is_named(bad):
    with pytest.raises(ValueError, match="a recipe is NAME=MODEL1,MODEL2"):
        parse_recipe(bad)


@pytest.fixture(scope="module")
def recipe_compare(tmp_path_factory):
    """``compare --policies pid tiny=S0,S1`` with two tiny PPO models (training seeds 0, 1), 2
    episodes each: (model files, records, stdout)."""
    tmp = tmp_path_factory.mktemp("recipe")
    hp = tmp / "ppo.yaml"
    hp.write_text("default:\n  n_envs: 1\n  n_steps: 64\n  batch_size: 64\n  n_epochs: 1\n"
                  "  net_arch: [8]\n")
    models = []
    for seed in (0, 1):
        main(["train", "--algo", "ppo", "--timesteps", "64", "--hyperparams", str(hp), "--seed",
              str(seed), "--out", str(tmp), "--name", f"s{seed}", "--eval-freq", "0",
              "--checkpoint-freq", "0", "--no-progress", "--scenario", "paper-sawtooth-ceiling"])
        models.append(str(tmp / f"s{seed}" / "model.zip"))
    out = tmp / "cmp"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        main(["compare", "--policies", "pid", f"tiny={','.join(models)}", "--scenario",
              "paper-sawtooth-ceiling", "--episodes", "2", "--env", "area_length=0.05",
              "--out", str(out)])
    return models, json.loads((out / "results.json").read_text()), printed.getvalue()


@pytest.mark.slow
def test_a_recipes_records_say_which_model_they_are_of(recipe_compare):
    models, records, _ = recipe_compare
    tiny = [r for r in records if r["policy"] == "tiny"]
    assert len(tiny) == 4 and {r["model"] for r in tiny} == set(models)
    assert all("model" not in r for r in records if r["policy"] == "pid")


@pytest.mark.slow
def test_compare_prints_intervals_over_episodes(recipe_compare):
    _, records, text = recipe_compare
    lines = text.splitlines()
    s = np.mean([r["metrics"]["success"] for r in records if r["policy"] == "pid"])
    assert any(line.startswith(f"| pid | paper-sawtooth-ceiling | 2 | {s:.2f} [")
               for line in lines)
    assert any(line.startswith("| tiny | paper-sawtooth-ceiling | 4 | ") for line in lines)


@pytest.mark.slow
def test_compare_prints_a_recipes_interval_over_training_seeds(recipe_compare):
    models, records, text = recipe_compare
    tiny = [r for r in records if r["policy"] == "tiny"]
    # one score per model (its mean over 2 episodes); the IQM of two scores trims nothing:
    # their mean
    per_model = [np.mean([r["metrics"]["return"] for r in tiny if r["model"] == m])
                 for m in models]
    row = next(line for line in text.splitlines() if line.startswith("| tiny | 2 | 1 |"))
    assert row.rstrip().endswith(f"| {np.mean(per_model):.1f} [{min(per_model):.1f}, "
                                 f"{max(per_model):.1f}] |")  # resampling 2 runs: min to max
    assert "across training seeds" in text
