"""Sweeps: grid expansion, config hashing and validation (no Ray needed), then the tiny grid on a
local Ray instance with 2 CPUs (skipped only if Ray is not installed)."""

from __future__ import annotations

import json

import pytest
import yaml

from train import sweep

TINY = sweep.GRID_DIR / "tiny.yaml"


def tiny() -> dict:
    return yaml.safe_load(TINY.read_text())


def plan_of(grid: dict, **kw) -> sweep.Plan:
    return sweep.expand(sweep.validate_grid(grid), **kw)


# ---------------------------------------------------------------------------- expansion

def test_tiny_grid_expands_to_its_cells_and_one_trial():
    plan = sweep.expand(sweep.load_grid("tiny"))
    pid = [(c.scenario, c.seed) for c in plan.cells if c.policy == "pid"]
    assert sorted(pid) == [("paper-pulse-floor", 0), ("paper-pulse-floor", 1),
                           ("paper-sawtooth-ceiling", 0), ("paper-sawtooth-ceiling", 1)]
    (trial,) = plan.trials.values()
    assert trial.key["algo"] == "ppo" and trial.key["timesteps"] == 256
    assert trial.key["hyperparams"]["n_steps"] == 128  # grid value over the default file's
    assert [(c.policy, c.scenario, c.seed, c.kind) for c in trial.cells] == [
        ("ppo", "paper-sawtooth-ceiling", 0, "train")]
    assert len(plan.cells) == 5


def test_axes_multiply_and_set_env_kwargs():
    g = {"scenarios": ["wall-sawtooth", {"paper-pulse-floor": {"area_length": 0.5}}],
         "inclinations": [None, 135], "area_yaws": [0, 90], "tethers": ["lumped", "chain"],
         "seeds": {"start": 10, "count": 3}, "env_kwargs": {"noise": False},
         "algorithms": ["pid", "pid-paper"]}
    plan = plan_of(g, check_envs=False)
    assert len(plan.cells) == 2 * 2 * 2 * 2 * 3 * 2
    assert {c.seed for c in plan.cells} == {10, 11, 12}
    c = next(c for c in plan.cells if c.scenario == "paper-pulse-floor"
             and c.info["inclination_deg"] == 135 and c.info["tether"] == "chain")
    assert c.env_kwargs["area_length"] == 0.5 and c.env_kwargs["noise"] is False
    assert c.env_kwargs["inclination_deg"] == 135 and c.env_kwargs["tether"] == "chain"
    preset = next(c for c in plan.cells if c.info["inclination_deg"] is None)
    assert "inclination_deg" not in preset.env_kwargs  # null: the preset's own value
    assert len({c.hash for c in plan.cells}) == len(plan.cells)


def test_hyperparameter_grid_and_samples_expand_deterministically():
    g = {"scenarios": ["wall-sawtooth"], "algorithms": [
        {"algo": "ppo", "train": {"timesteps": 1000, "seeds": [0, 1],
                                  "hyperparams": {"learning_rate": {"grid": ["1e-4", 3e-4]}}}},
        {"algo": "residual", "train": {"timesteps": 1000, "num_samples": 3, "hyperparams": {
            "clip_range": {"uniform": [0.1, 0.3]}, "n_epochs": {"choice": [5, 10]}}}}]}
    plan = plan_of(g, check_envs=False)
    ppo = [t for t in plan.trials.values() if t.key["algo"] == "ppo"]
    res = [t for t in plan.trials.values() if t.key["algo"] == "residual"]
    assert len(ppo) == 4 and len(res) == 3
    assert sorted({t.hyperparams["learning_rate"] for t in ppo}) == [1e-4, 3e-4]
    assert all(0.1 <= t.hyperparams["clip_range"] <= 0.3 for t in res)
    assert len({t.label for t in res}) == 3  # a label per sampled point
    again = plan_of(g, check_envs=False)
    assert [t.hash for t in again.trials.values()] == [t.hash for t in plan.trials.values()]


# ---------------------------------------------------------------------------- hashing

def test_config_hash_is_stable_and_canonical():
    cfg = {"scenario": "wall-pulse", "env_kwargs": {"inclination_deg": 135, "tether": "chain"},
           "seed": 3, "net_arch": (64, 64)}
    assert sweep.config_hash(cfg) == "eda9aa4cb2fedc40"  # a change here re-runs stored sweeps
    same = {"seed": 3, "net_arch": [64, 64], "scenario": "wall-pulse",
            "env_kwargs": {"tether": "chain", "inclination_deg": 135.0}}
    assert sweep.config_hash(same) == sweep.config_hash(cfg)
    assert sweep.config_hash({**cfg, "seed": 4}) != sweep.config_hash(cfg)


def test_cell_hashes_follow_the_config_only():
    a = plan_of(tiny(), check_envs=False)
    assert [c.hash for c in plan_of(tiny(), check_envs=False).cells] == [c.hash for c in a.cells]
    g = tiny()
    g["algorithms"][1]["train"]["timesteps"] = 512  # another training config
    b = plan_of(g, check_envs=False)
    pid = lambda p: [c.hash for c in p.cells if c.policy == "pid"]  # noqa: E731
    trained = lambda p: [c.hash for c in p.cells if c.kind == "train"]  # noqa: E731
    assert pid(a) == pid(b) and trained(a) != trained(b)


def test_model_cells_are_keyed_by_file_content(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "ppo_x.zip").write_bytes(b"one")
    g = {"scenarios": ["wall-sawtooth"], "algorithms": [{"algo": "ppo", "model": "ppo_x.zip"}]}
    h1 = [c.hash for c in plan_of(g, check_envs=False).cells]
    (tmp_path / "ppo_x.json").write_text("{}")  # a sidecar is part of the policy
    h2 = [c.hash for c in plan_of(g, check_envs=False).cells]
    (tmp_path / "ppo_x.zip").write_bytes(b"two")
    h3 = [c.hash for c in plan_of(g, check_envs=False).cells]
    assert len({h1[0], h2[0], h3[0]}) == 3
    (cell,) = plan_of(g, check_envs=False).cells
    assert cell.kind == "model" and cell.policy == "ppo"


def test_model_cells_use_the_env_kwargs_the_model_was_trained_with(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "agent.zip").write_bytes(b"weights")
    (tmp_path / "agent.json").write_text(json.dumps({"env_kwargs": {"adhesion": "agent",
                                                                    "noise": False}}))
    g = {"scenarios": ["wall-sawtooth"], "env_kwargs": {"noise": True},
         "algorithms": [{"algo": "ppo", "model": "agent.zip"}]}
    (cell,) = plan_of(g, check_envs=False).cells
    # the record's kwargs, under the cell's own (as `python -m train compare` applies them)
    assert cell.env_kwargs == {"adhesion": "agent", "noise": True}
    assert cell.key["env_kwargs"] == cell.env_kwargs


# ---------------------------------------------------------------------------- validation

def _with(**changes) -> dict:
    g = tiny()
    for path, value in changes.items():
        node = g
        *parents, last = path.split("__")
        for p in parents:
            node = node[int(p)] if p.isdigit() else node[p]
        node[last] = value
    return g


@pytest.mark.parametrize("grid, words", [
    ({**tiny(), "scenarioss": []}, ["'scenarioss'", "did you mean 'scenarios'"]),
    ({**tiny(), "inclination": [90]}, ["'inclination'", "did you mean 'inclinations'"]),
    (_with(algorithms__1__trian={}), ["'trian'", "did you mean 'train'"]),
    (_with(algorithms__1__train__timestep=3), ["'timestep'", "did you mean 'timesteps'"]),
    (_with(scenarios=["paper-sawtooth-cieling"]),
     ["'paper-sawtooth-cieling'", "did you mean 'paper-sawtooth-ceiling'"]),
    (_with(algorithms=["pid", "ppo2"]), ["algorithm", "'ppo2'", "did you mean 'ppo'"]),
    (_with(algorithms__1__train__hyperparams={"learning_rat": 1e-3}),
     ["'learning_rat'", "did you mean 'learning_rate'"]),
    (_with(algorithms__1__train__hyperparams={"gamma": {"unifrom": [0.9, 0.99]}}),
     ["'unifrom'", "did you mean 'uniform'"]),
    (_with(tethers=["chian"]), ["'chian'", "did you mean 'chain'"]),
    (_with(env_kwargs={"area_lenght": 0.2}), ["'area_lenght'", "did you mean 'area_length'"]),
    (_with(seeds=[0, 0]), ["repeated seeds"]),
    (_with(algorithms__1__train__timesteps=0), ["timesteps=0"]),
    (_with(metrics=["sucess"]), ["'sucess'", "did you mean 'success'"]),
    (_with(algorithms=["pid", "pid"]), ["appear twice"]),
    (_with(algorithms__1__evaluate={"seedz": [1]}), ["'seedz'", "did you mean 'seeds'"]),
    (_with(algorithms__1__train__hyperparams={"n_steps": -5}), ["n_steps=-5"]),
    (_with(algorithms__1__train__scenarios=[{"wall-pulse": {"area_length": 0.3}}]),
     ["no per-preset overrides", "env_kwargs"]),
    ({**tiny(), "name": ["a"]}, ["name=['a']", "string"]),
    (_with(algorithms__1__train__hyperparams={"learning_rate": "fast"}), ["learning_rate"]),
    (_with(algorithms__1__train__hyperparams={"gamma": {"choice": [0.9, 5]}}), ["gamma=5"]),
    (_with(algorithms__1__train__hyperparams={"learning_rate": {"uniform": [-1, 5]}}),
     ["learning_rate=-1"]),
    (_with(algorithms__1__evaluate=[1]), ["evaluate", "expected a mapping"]),
])
def test_bad_grids_are_named(grid, words):
    with pytest.raises(ValueError) as err:
        sweep.validate_grid(grid, "g.yaml")
    for w in words:
        assert w in str(err.value)


def test_bad_override_values_fail_before_running():
    with pytest.raises(ValueError, match="inclination_deg"):
        sweep.expand(sweep.validate_grid(_with(inclinations=[200])))


def test_missing_model_file_is_named(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no models/ here
    data = yaml.safe_load((sweep.GRID_DIR / "paper_comparison.yaml").read_text())
    data["algorithms"][1]["model"] = "models/ppo_default.zip"  # a path, relative to the clone
    grid = sweep.validate_grid(data)
    with pytest.raises(ValueError, match=r"models/ppo_default\.zip.*does not exist.*nor is it "
                                         r"a shipped model's name \(distilled_pid_ppo, "):
        sweep.expand(grid)
    trained = sweep.expand(grid, "train", check_envs=False)  # or train them with the budget
    assert {t.key["algo"] for t in trained.trials.values()} == {"ppo", "residual"}
    assert len(trained.cells) == 3 * 4 * 5


def test_the_shipped_grid_names_the_shipped_models_and_works_from_any_folder(tmp_path,
                                                                            monkeypatch):
    from train.policies import shipped_models

    monkeypatch.chdir(tmp_path)
    cells = [c for c in sweep.expand(sweep.load_grid("paper_comparison"), check_envs=False).cells
             if c.kind == "model"]
    assert {c.info["model"] for c in cells} == {"ppo_default", "residual_default"}
    assert {c.spec for c in cells} == {str(shipped_models()[n])
                                       for n in ("ppo_default", "residual_default")}
    # keyed by file name and content, as a path to the same file is: earlier cells stay done
    monkeypatch.chdir(sweep.GRID_DIR.parents[1])
    data = yaml.safe_load((sweep.GRID_DIR / "paper_comparison.yaml").read_text())
    data["algorithms"][1]["model"] = "models/ppo_default.zip"
    by_path = {c.hash for c in sweep.expand(sweep.validate_grid(data), check_envs=False).cells}
    assert {c.hash for c in cells} <= by_path


def test_without_ray_the_error_says_how_to_install(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "ray", None)
    with pytest.raises(sweep.RayMissing, match=r'pip install -c constraints.txt -e "\.\[sweep\]"'):
        sweep.import_ray()


def test_cli_dry_run(tmp_path, capsys):
    from train.__main__ import main

    assert main(["sweep", "--grid", "tiny", "--out", str(tmp_path), "--dry-run"]) == 0
    assert "5 cells (0 done)" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["sweep", "--grid", "no-such-grid"])


def test_stats_interval():
    s = sweep.stats([1.0, 2.0, 3.0, None])
    assert s["n"] == 3 and s["mean"] == 2.0 and s["std"] == 1.0
    assert s["hi"] - s["mean"] == pytest.approx(4.303 / 3**0.5)


# ---------------------------------------------------------------------------- on Ray

@pytest.mark.slow
def test_tiny_sweep_on_local_ray(tmp_path, capsys):
    hint = 'pip install -c constraints.txt -e ".[sweep]"'
    pytest.importorskip("ray", reason=f"Ray is an optional extra: {hint}")
    pytest.importorskip("ray.tune", reason=f"Ray Tune is missing: {hint}")
    from train.evaluate import evaluate
    from train.policies import make_policy_factory

    out = tmp_path / "tiny"
    res = sweep.run_sweep(TINY, out, num_cpus=2, verbose=0)
    assert (res["executed"], res["failed"], res["cells"]) == (5, 0, 5)

    plan = sweep.expand(sweep.load_grid(TINY))
    records = json.loads((out / "results.json").read_text())
    assert sorted(r["cell"]["hash"] for r in records) == sorted(c.hash for c in plan.cells)
    for r in records:
        assert {"policy", "scenario", "seed", "metrics", "cell"} <= set(r)
    _, factory = make_policy_factory("pid")
    for c in (c for c in plan.cells if c.policy == "pid"):
        (rec,) = [r for r in records if r["cell"]["hash"] == c.hash]
        fresh, _ = evaluate("pid", factory, c.scenario, 1, c.seed, c.env_kwargs)
        assert rec["metrics"] == json.loads(json.dumps(fresh[0]["metrics"]))
        assert (rec["policy"], rec["scenario"], rec["seed"]) == ("pid", c.scenario, c.seed)
    (ppo,) = [r for r in records if r["policy"] == "ppo"]
    assert (out / "runs" / ppo["cell"]["trial"] / "model.zip").is_file()
    assert (out / "results.csv").is_file() and (out / "plots" / "success.png").is_file()
    assert "| pid | paper-pulse-floor |" in (out / "summary.md").read_text()

    cells = {p: p.stat().st_mtime_ns for p in (out / "cells").glob("*.json")}
    assert len(cells) == 5
    capsys.readouterr()
    again = sweep.run_sweep(TINY, out, num_cpus=2, verbose=0)
    assert again["executed"] == 0 and again["done_before"] == 5
    assert {p: p.stat().st_mtime_ns for p in (out / "cells").glob("*.json")} == cells
    assert "all 5 cells are done" in capsys.readouterr().err


def test_negative_seeds_and_cpus_are_refused_up_front():
    from train.sweep.grid import _seeds

    with pytest.raises(ValueError, match=r"start=-5 must be an integer >= 0"):
        _seeds({"start": -5, "count": 1}, "seeds")
    with pytest.raises(ValueError, match="seed -1 must be an integer >= 0"):
        _seeds([0, -1], "seeds")
    from train.sweep import _positive_int

    with pytest.raises(Exception, match=r"--num-cpus=-1 is out of range; allowed >= 1"):
        _positive_int("-1")


def test_an_unreachable_ray_address_is_an_error_not_a_hang():
    import socket
    import time

    from train.sweep.run import _check_reachable

    with socket.socket() as free:  # a port nobody listens on
        free.bind(("127.0.0.1", 0))
        port = free.getsockname()[1]
    t0 = time.time()
    with pytest.raises(ValueError, match=f"127.0.0.1:{port}.*no Ray head"):
        _check_reachable(f"127.0.0.1:{port}")
    assert time.time() - t0 < 10
    with pytest.raises(ValueError, match="HOST:PORT"):
        _check_reachable("nonsense")
    _check_reachable("auto")  # left to Ray


def test_a_trial_imports_the_drivers_copy_of_the_code():
    import os
    import subprocess
    import sys
    from pathlib import Path

    import train.sweep.run as run

    env = run.trial_environ()
    first = Path(env["PYTHONPATH"].split(os.pathsep)[0])
    assert first == Path(run.__file__).resolve().parents[2]  # the root, not train/
    out = subprocess.run([sys.executable, "-c", "import train; print(train.__file__)"],
                         env=env, cwd="/", capture_output=True, text=True, check=True)
    assert Path(out.stdout.strip()).resolve().parent.parent == first


def test_every_named_policy_can_be_a_grid_entry():
    g = {"scenarios": ["wall-pulse"], "algorithms": ["pid", "pid-paper", "pursuit", "pid+pursuit"]}
    plan = plan_of(g, check_envs=False)
    assert [c.policy for c in plan.cells] == ["pid", "pid-paper", "pursuit", "pid+pursuit"]
    assert all(c.kind == "builtin" for c in plan.cells)


def test_ctrl_c_keeps_the_finished_cells_and_exits_130(tmp_path, monkeypatch, capsys):
    import argparse

    import train.sweep.run as run

    monkeypatch.setattr(run, "import_ray", lambda tune=False: None)
    monkeypatch.setattr(run, "init_ray", lambda *a: False)

    def interrupted(ray, cells, cells_dir, log):
        raise KeyboardInterrupt

    monkeypatch.setattr(run, "_run_tasks", interrupted)
    a = argparse.Namespace(grid=str(TINY), out=str(tmp_path / "out"), address=None,
                           num_cpus=None, learned=None, working_dir=None, dry_run=False,
                           quiet=True)
    assert sweep.cli(a) == 130
    err = capsys.readouterr().err
    assert "interrupted" in err and "Traceback" not in err
    assert (tmp_path / "out" / "cells").is_dir()  # the cell store is kept for the rerun
