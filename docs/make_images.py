"""Regenerate the pictures in docs/img/ (README, DESIGN.md):  python docs/make_images.py

* frame_sawtooth_ceiling.png, frame_pulse_floor.png: rendered frames (``render_mode="rgb_array"``)
  mid-episode, on the second scan line, with the PID policy (``baselines.PIDPolicy``), seed 0;
* fig7_sawtooth_ceiling.png, fig8_pulse_floor.png: the paper's Fig. 7 / Fig. 8 layout
  (``train.plots.paper_figure``) of one PID episode each, seed 0;
* paths_preview.png: ``CoveragePath.plot`` of the paper's sawtooth and pulse paths and of a
  sawtooth with an obstacle (Bug2 detours);
* tether_wall.png: a frame of ``wall-sawtooth`` with ``tether="chain"``, the cable's links hanging;
* wall_pulse_paths.png: the robot's path on ``wall-pulse`` (seed 1000) with the shipped SAC from
  reward (``sac_wall_pulse``), pursuit and the main job's PPO (``ppo_default``), and p_ref's
  (docs/WALL_PULSE.md).

Deterministic (seeded); takes about half a minute. Each PNG is kept under 300 KB.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("MPLBACKEND", "Agg")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from baselines import PIDPolicy  # noqa: E402
from train.evaluate import make_env, rollout  # noqa: E402
from train.plots import paper_figure  # noqa: E402
from train.policies import load_policy  # noqa: E402
from vortex_env import paths  # noqa: E402

OUT = Path(__file__).resolve().parent / "img"
SEED = 0
#: render every k-th step before the snapshot (the robot's trail is made of rendered positions)
RENDER_EVERY = 4
#: snapshot times [s]: on the second scan line of each path; the chain a while after the start
FRAMES = {
    "frame_sawtooth_ceiling.png": ("paper-sawtooth-ceiling", {}, 67.0),
    "frame_pulse_floor.png": ("paper-pulse-floor", {}, 68.0),
    "tether_wall.png": ("wall-sawtooth", {"tether": "chain"}, 26.0),
}
FIGURES = {
    "fig7_sawtooth_ceiling.png": "paper-sawtooth-ceiling",
    "fig8_pulse_floor.png": "paper-pulse-floor",
}
#: wall_pulse_paths.png: the policies drawn (name, colour) and the evaluation seed
WALL_PULSE_POLICIES = (("sac_wall_pulse", "tab:red"), ("pursuit", "tab:blue"),
                       ("ppo_default", "tab:green"))
WALL_PULSE_SEED = 1000
#: size limit of each picture [bytes]
MAX_BYTES = 300_000


def frame_at(scenario: str, kwargs: dict, t_snap: float) -> np.ndarray:
    """The rgb_array frame of a PID episode at simulated time ``t_snap`` [s]."""
    env = make_env(scenario, render_mode="rgb_array", **kwargs)
    obs, info = env.reset(seed=SEED)
    policy = PIDPolicy(env)
    policy.reset()
    frame = env.render()
    k = 0
    while info["time"] < t_snap:
        action, _ = policy.predict(obs, deterministic=True)
        obs, _, terminated, truncated, info = env.step(action)
        k += 1
        if k % RENDER_EVERY == 0 or terminated or truncated:
            frame = env.render()
        if terminated or truncated:
            print(f"  {scenario}: episode ended at {info['time']:.1f} s "
                  f"({info['termination_reason']})", file=sys.stderr)
            break
    frame = env.render()
    env.close()
    return frame


def save_frame(name: str, frame: np.ndarray) -> Path:
    path = OUT / name
    plt.imsave(path, frame, pil_kwargs={"optimize": True})
    return path


def make_figures() -> list[Path]:
    out = []
    for name, scenario in FIGURES.items():
        env = make_env(scenario)
        metrics, trace = rollout(env, PIDPolicy(env), SEED)
        env.close()
        print(f"  {scenario}: {metrics['termination_reason']}, max cross-track on scan "
              f"{metrics['max_cross_track_scan_mm']:.2f} mm", file=sys.stderr)
        out.append(paper_figure({"pid": trace}, scenario, OUT / name, dpi=100))
    return out


def make_paths_preview() -> Path:
    fig, axes = plt.subplots(3, 1, figsize=(9.0, 9.0), layout="constrained",
                             height_ratios=(0.8, 1.6, 1.6))
    ts, v = 0.02, 0.06
    saw = paths.sawtooth(0.6, 0.1, 0.05, p_offset=0.15, s_offset=0.30)
    saw.plot(ax=axes[0], trajectory=saw.trajectory(ts, v_scan=v, v_transit=v, pause=1.0))
    pulse = paths.pulse(2.0, 0.9, 0.3, p_offset=0.25)
    pulse.plot(ax=axes[1], trajectory=pulse.trajectory(ts, v_scan=v, v_transit=v, pause=0.0))
    obst = paths.sawtooth(0.6, 0.1, 0.05, p_offset=0.15, s_offset=0.30, obstacles=[
        {"type": "circle", "center": (0.3, 0.025), "radius": 0.03}])
    obst.plot(ax=axes[2], trajectory=obst.trajectory(ts, v_scan=v, v_transit=v, pause=1.0))
    axes[0].set_title("Fig. 7 sawtooth: 0.6 × 0.1 m, ζ = 0.05 m", fontsize=10)
    axes[1].set_title("Fig. 8 pulse: 2 × 0.9 m, ζ = 0.3 m", fontsize=10)
    axes[2].set_title("sawtooth around a circular obstacle (solid; dashed: inflated by the "
                      "robot's half-diagonal), Bug2 detours dotted", fontsize=10)
    path = OUT / "paths_preview.png"
    fig.savefig(path, dpi=90, pil_kwargs={"optimize": True})
    plt.close(fig)
    return path


def make_wall_pulse_paths() -> Path:
    fig, ax = plt.subplots(figsize=(9.0, 4.2), layout="constrained")
    trace = None
    for name, colour in WALL_PULSE_POLICIES:
        env = make_env("wall-pulse")
        metrics, run = rollout(env, load_policy(name, env), WALL_PULSE_SEED)
        env.close()
        if trace is None or len(run.data["time"]) > len(trace.data["time"]):
            trace = run  # p_ref drawn from the longest episode: the whole path
        end = metrics["termination_reason"]
        print(f"  wall-pulse {name}: {end}", file=sys.stderr)
        ax.plot(run.array("x"), run.array("y"), color=colour, lw=1.2,
                label=f"{name}: {end} at {metrics['episode_time_s']:.1f} s")
    ax.plot(trace.array("ref_x"), trace.array("ref_y"), "k:", lw=1.0, label="p_ref")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y, up the wall [m]")
    ax.set_title(f"wall-pulse, seed {WALL_PULSE_SEED}", fontsize=10)
    ax.legend(fontsize=8, loc="center")
    path = OUT / "wall_pulse_paths.png"
    fig.savefig(path, dpi=90, pil_kwargs={"optimize": True})
    plt.close(fig)
    return path


def main() -> int:
    OUT.mkdir(parents=True, exist_ok=True)
    written = []
    for name, (scenario, kwargs, t_snap) in FRAMES.items():
        print(f"{name}: {scenario} {kwargs} at {t_snap:g} s", file=sys.stderr)
        written.append(save_frame(name, frame_at(scenario, kwargs, t_snap)))
    print("paper figures", file=sys.stderr)
    written += make_figures()
    written.append(make_paths_preview())
    written.append(make_wall_pulse_paths())
    too_big = []
    for p in written:
        size = p.stat().st_size
        print(f"wrote {p.relative_to(OUT.parent.parent)} ({size / 1000:.0f} KB)")
        if size > MAX_BYTES:
            too_big.append(p.name)
    if too_big:
        print(f"over {MAX_BYTES / 1000:.0f} KB: {too_big}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
