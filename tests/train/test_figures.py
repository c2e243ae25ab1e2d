"""`evaluate --plot` figures (pixel size = figsize x dpi) and `--video` MP4s, on a short episode."""

import json

import numpy as np
import pytest

from train import plots
from train.__main__ import main

#: a shortened paper-sawtooth-ceiling episode (one 0.2 m scan line, ~1100 steps)
SHORT = ["--env", "area_length=0.2", "--env", "area_width=0.05"]
SCENARIO = "paper-sawtooth-ceiling"


def _evaluate(tmp_path, *extra):
    out = tmp_path / "out"
    argv = ["evaluate", "--policy", "pid", "--scenario", SCENARIO, "--episodes", "1",
            "--out", str(out), *SHORT, *extra]
    assert main(argv) == 0
    return json.loads((out / "results.json").read_text())


def _png_size(path):
    import matplotlib.image as mpimg

    img = mpimg.imread(path)
    assert img.ndim == 3 and img.std() > 0.01  # not blank
    return img.shape[1], img.shape[0]


@pytest.mark.slow
def test_plot_command_writes_figures_of_figsize_times_dpi(tmp_path):
    fig_dir = tmp_path / "figs"
    records = _evaluate(tmp_path, "--plot", str(fig_dir), "--dpi", "50")
    assert records[0]["metrics"]["success"]
    files = sorted(fig_dir.glob("*.png"))
    assert [f.name for f in files] == [f"{SCENARIO}_pid.png"]
    assert files[0].stat().st_size > 10_000
    w, h = plots.PAPER_FIGSIZE
    assert _png_size(files[0]) == (round(w * 50), round(h * 50))


@pytest.mark.slow
def test_overlay_figures_are_figsize_times_dpi(tmp_path):
    from baselines import PIDPolicy
    from train.evaluate import make_env, rollout

    env = make_env(SCENARIO, area_length=0.2, area_width=0.05)
    _, trace = rollout(env, PIDPolicy(env), 0)
    env.close()
    files = plots.paper_figures({("pid", SCENARIO): [trace], ("other", SCENARIO): [trace]},
                                tmp_path, dpi=40)
    assert sorted(f.name for f in files) == sorted(
        [f"{SCENARIO}_pid.png", f"{SCENARIO}_other.png", f"{SCENARIO}_compare.png"])
    w, h = plots.PAPER_FIGSIZE
    for f in files:
        assert _png_size(f) == (round(w * 40), round(h * 40))


def test_the_learning_curve_is_figsize_times_dpi(tmp_path):
    lc = plots.learning_curve(np.array([0, 1000, 2000]), np.array([[1.0, 2.0], [2.0, 3.0],
                                                                   [4.0, 4.5]]),
                              3.0, tmp_path / "lc.png", dpi=70)
    lw, lh = plots.LEARNING_FIGSIZE
    assert _png_size(lc) == (round(lw * 70), round(lh * 70))


@pytest.mark.slow
def test_video_command_writes_an_mp4_of_the_episode(tmp_path):
    pytest.importorskip("moviepy")
    iio = pytest.importorskip("imageio.v3")
    from train.video import DEFAULT_FPS, DEFAULT_SPEEDUP, frame_stride

    video_dir = tmp_path / "video"
    records = _evaluate(tmp_path, "--video", str(video_dir))
    mp4 = video_dir / f"{SCENARIO}_seed0.mp4"
    assert sorted(p.name for p in video_dir.iterdir()) == [mp4.name]
    frames = list(iio.imiter(mp4, plugin="FFMPEG"))
    steps = records[0]["metrics"]["steps"]
    stride = frame_stride(50, DEFAULT_FPS, DEFAULT_SPEEDUP)
    assert stride == 4
    # the reset frame, every stride-th step, and the last step
    assert len(frames) == steps // stride + 1 + (steps % stride != 0) > 1
    assert frames[0].shape == (600, 600, 3)
    assert np.any(frames[0] != frames[-1])


def test_video_without_moviepy_says_which_extra_to_install(monkeypatch, tmp_path):
    import sys

    from train.video import record_video

    monkeypatch.setitem(sys.modules, "moviepy", None)
    with pytest.raises(ImportError, match=r"\.\[video\]"):
        record_video(lambda env: None, SCENARIO, 0, tmp_path)


def test_frame_stride():
    from train.video import frame_stride

    assert frame_stride(50, 25, 2.0) == 4
    assert frame_stride(50, 50, 1.0) == 1
    assert frame_stride(50, 25, 0.1) == 1
    with pytest.raises(ValueError):
        frame_stride(50, 0, 2.0)
