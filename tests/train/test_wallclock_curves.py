"""``train.plots.wallclock_curves``: learning curves against wall-clock time from run folders'
evaluation and monitor logs, one line per algorithm with its seed band and the PID dashed."""

import json

import numpy as np
import pytest

from train.plots import run_curve, wallclock_curves


def _run(folder, returns, episodes=None, wall=60.0):
    """A run folder with evaluations at 1000, 2000, 3000 steps (2 episodes each); monitor
    episodes ``(length, end time [s])`` if given, else only the record's wall time."""
    folder.mkdir(parents=True)
    np.savez(folder / "evaluations.npz", timesteps=np.array([1000, 2000, 3000]),
             results=np.array(returns, dtype=float), ep_lengths=np.ones((3, 2)))
    (folder / "model.json").write_text(json.dumps({"timesteps": 3000, "wall_time_s": wall}))
    if episodes is not None:
        mon = folder / "monitor" / "session0"
        mon.mkdir(parents=True)
        rows = "".join(f"-1.0,{n},{t}\n" for n, t in episodes)
        (mon / "0.monitor.csv").write_text('#{"t_start": 0, "env_id": "x"}\nr,l,t\n' + rows)
    return folder


def test_times_come_from_the_monitor_logs_or_the_mean_fps(tmp_path):
    eps = [(500, 10.0), (500, 20.0), (1000, 30.0), (1000, 50.0)]  # 500, 1000, 2000, 3000 steps
    t, y = run_curve(_run(tmp_path / "a", [[1, 3], [2, 4], [5, 5]], eps))
    np.testing.assert_allclose(t, [20.0, 30.0, 50.0])
    np.testing.assert_allclose(y, [2.0, 3.0, 5.0])  # mean over the evaluation's episodes
    t, _ = run_curve(_run(tmp_path / "b", [[1, 3], [2, 4], [5, 5]], wall=60.0))
    np.testing.assert_allclose(t, [20.0, 40.0, 60.0])  # 3000 steps in 60 s: 50 fps


def test_one_line_per_algorithm_with_its_seed_band_and_the_pid_dashed(tmp_path):
    ppo = [_run(tmp_path / "p0", [[0, 0], [2, 2], [4, 4]]),
           _run(tmp_path / "p1", [[2, 2], [4, 4], [6, 6]])]
    tqc = [_run(tmp_path / "t0", [[1, 1], [1, 1], [1, 1]], wall=120.0)]
    fig = wallclock_curves({"ppo": ppo, "tqc": tqc}, pid_level=-3.0)
    ax = fig.axes[0]
    solid = [line for line in ax.lines if line.get_linestyle() == "-"]
    dashed = [line for line in ax.lines if line.get_linestyle() == "--"]
    assert [line.get_label() for line in solid] == ["ppo (2 seeds)", "tqc (1 seed)"]
    assert len(dashed) == 1 and set(dashed[0].get_ydata()) == {-3.0}
    assert len(ax.collections) == 2  # a band per algorithm
    x, y = solid[0].get_data()
    assert x[-1] == pytest.approx(1.0)  # 3000 steps in 60 s: the ppo runs end at 1 min
    # at 40 s (2000 steps) the seeds read 2 and 4: the line is their mean
    assert np.interp(40 / 60, x, y) == pytest.approx(3.0, abs=0.05)
    band = ax.collections[0].get_paths()[0].vertices
    assert band[:, 1].min() == pytest.approx(0.0) and band[:, 1].max() == pytest.approx(6.0)
    assert solid[1].get_data()[0][-1] == pytest.approx(2.0)  # tqc: 120 s
    assert ax.get_xlabel() == "wall-clock time [min]"
    import matplotlib.pyplot as plt

    plt.close(fig)
    path = wallclock_curves({"ppo": ppo}, None, tmp_path / "curve.png")
    assert path.is_file() and path.stat().st_size > 1000


def test_curves_command_draws_the_recipes_named_on_its_command_line(tmp_path, capsys):
    from train.__main__ import main

    a = _run(tmp_path / "a", [[0, 0], [2, 2], [4, 4]])
    b = _run(tmp_path / "b", [[1, 1], [1, 1], [1, 1]])
    out = tmp_path / "img" / "c.png"
    main(["curves", "--runs", f"ppo={a},{a}", f"tqc={b}", "--out", str(out), "--no-pid"])
    assert out.is_file() and out.stat().st_size > 1000
    assert f"wrote {out}" in capsys.readouterr().out


@pytest.mark.parametrize("spec", ["ppo", "ppo=", "=x"])
def test_curves_command_refuses_a_malformed_recipe(spec, capsys):
    from train.__main__ import main

    with pytest.raises(SystemExit):
        main(["curves", "--runs", spec])
    assert "expected NAME=RUN_DIR" in capsys.readouterr().err


def test_curves_command_refuses_a_folder_without_evaluations(tmp_path, capsys):
    from train.__main__ import main

    with pytest.raises(SystemExit):
        main(["curves", "--runs", f"ppo={tmp_path}"])
    assert "no evaluations.npz" in capsys.readouterr().err
