"""A saved model's algorithm comes from its record (the ``.json`` beside it); the file name is
only the fallback for a model without one."""

from pathlib import Path

import pytest

from train.policies import model_algorithm


def test_the_records_algorithm_wins_over_the_file_name():
    assert model_algorithm(Path("sac_residual.zip"), {"algo": "tqc", "residual": False}) == (
        "tqc", False)


def test_a_residual_record_is_a_residual_policy_whatever_the_file_is_called():
    assert model_algorithm(Path("model.zip"), {"algo": "residual"}) == ("residual", True)


@pytest.mark.parametrize("name, expected", [("model.zip", ("ppo", False)),
                                            ("sac_run.zip", ("sac", False)),
                                            ("residual_x.zip", ("ppo", True))])
def test_without_a_record_the_file_name_decides(name, expected):
    assert model_algorithm(Path(name), {}) == expected


def test_an_unknown_algorithm_in_a_record_names_the_record():
    with pytest.raises(ValueError, match=r"run record '.*m\.json'.*'a2c'"):
        model_algorithm(Path("runs/m.zip"), {"algo": "a2c"})


@pytest.mark.parametrize("name", ["ppo_default", "ppo_staged_ideal",
                                  "residual_default", "distilled_pid_ppo"])
def test_every_shipped_model_has_its_algorithm_in_its_record(name):
    from train.policies import read_record, shipped_models, sidecars

    record = read_record(sidecars(shipped_models()[name])[1])
    assert record["algo"] in ("ppo", "residual")
    assert model_algorithm(Path("x.zip"), record)[1] is (record["algo"] == "residual")
