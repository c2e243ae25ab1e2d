"""The memory levers (``train.memory``): previous actions, the leaky cross-track integral and the
frame stack, against hand-worked values; the policy side rebuilds exactly what the training
wrapper showed; a model trained with them loads and acts on the env's own observations."""

import json

import numpy as np
import pytest
from gymnasium import spaces

from train.__main__ import main
from train.evaluate import make_env, rollout
from train.memory import MemoryFeatures, MemoryObservation, MemoryPolicy, MemorySpec
from train.policies import load_model
from train.recipes import load_hyperparams
from vortex_env.envs import observation as O

DT = 0.02  # control period [s]


def test_features_by_hand():
    space = spaces.Box(-5.0, 5.0, (28,), np.float32)
    f = MemoryFeatures(MemorySpec(prev_actions=2, ct_integral_s=0.5, frame_stack=2), space, 2, DT)
    assert f.space.shape == (2 * 28 + 2 * 2 + 1,)
    o0 = np.arange(28, dtype=np.float32) / 10  # cross-track entry (10): 1.0 m
    o1 = -o0
    f.reset(o0)
    x = f.observation()[0]
    np.testing.assert_array_equal(x[:28], 0.0)  # the frame before the reset: zeros
    np.testing.assert_array_equal(x[28:56], o0)
    np.testing.assert_array_equal(x[56:60], 0.0)  # no action yet
    i0 = DT * 1.0  # I = 0 + dt (ct - 0 / tau)
    assert x[60] == pytest.approx(i0, rel=1e-6)
    f.step(np.array([[0.5, 3.0]]), o1)  # clipped to [0.5, 1.0]
    x = f.observation()[0]
    np.testing.assert_array_equal(x[:28], o0)  # oldest first
    np.testing.assert_array_equal(x[28:56], o1)
    np.testing.assert_array_equal(x[56:60], [0.5, 1.0, 0.0, 0.0])  # newest first
    i1 = i0 + DT * (-1.0 - i0 / 0.5)
    assert x[60] == pytest.approx(i1, rel=1e-6)
    f.step(np.array([[-0.2, 0.1]]), o0)
    np.testing.assert_allclose(f.observation()[0][56:60], [-0.2, 0.1, 0.5, 1.0], rtol=1e-6)


def test_fine_entries_by_hand():
    space = spaces.Box(-1.0, 1.0, (28,), np.float32)
    spec = MemorySpec(ct_integral_s=1.0, fine_cross_track_m=0.001, fine_heading_rad=0.01)
    f = MemoryFeatures(spec, space, 2, DT)
    assert f.space.shape == (28 + 1 + 3,)
    # bounds: asinh(1 m / 1 mm) (the cross-track and the integral's mean), asinh(1 / 0.01)
    np.testing.assert_allclose(f.space.high[-3:], [7.6009, 7.6009, 5.2983], atol=1e-4)
    o = np.zeros(28, dtype=np.float32)
    o[O.CROSS_TRACK] = -0.002  # 2 mm right of the line
    o[27] = 0.005  # sin of the heading to the segment
    f.reset(o)
    x = f.observation()[0]
    assert x[28] == pytest.approx(DT * -0.002, rel=1e-6)  # the integral stays before them
    assert x[29] == pytest.approx(-1.4436355, rel=1e-6)  # asinh(-2)
    # the integral's mean I / tau = -0.04 mm: asinh(-0.04 mm / 1 mm)
    assert x[30] == pytest.approx(-0.0399893, rel=1e-5)
    assert x[31] == pytest.approx(0.4812118, rel=1e-6)  # asinh(0.5)
    o[O.CROSS_TRACK] = 0.0
    f.step(np.zeros((1, 2)), o)
    assert f.observation()[0][29] == 0.0  # the newest observation's, not a memory


def test_lookahead_direction_by_hand():
    space = spaces.Box(-1.0, 1.0, (28,), np.float32)
    f = MemoryFeatures(MemorySpec(fine_cross_track_m=0.001, lookahead_direction_m=0.01),
                       space, 2, DT)
    assert f.space.shape == (28 + 1 + 2,)  # after the fine cross-track
    np.testing.assert_array_equal(f.space.high[-2:], [1.0, 1.0])
    o = np.zeros(28, dtype=np.float32)
    o[2:4] = [0.03, 0.04]  # the first look-ahead point 50 mm away: its direction (0.6, 0.8)
    f.reset(o)
    np.testing.assert_allclose(f.observation()[0][-2:], [0.6, 0.8], rtol=1e-6)
    o[2:4] = [-0.003, 0.004]  # 5 mm away, inside r0 = 10 mm: its position / 10 mm
    f.step(np.zeros((1, 2)), o)
    np.testing.assert_allclose(f.observation()[0][-2:], [-0.3, 0.4], rtol=1e-5)
    o[2:4] = [-0.05, 1e-4]  # behind the robot (driving backwards), 0.1 mm left: no wrap
    f.step(np.zeros((1, 2)), o)
    np.testing.assert_allclose(f.observation()[0][-2:], [-1.0, 0.002], rtol=1e-3)


def test_wrapper_observation_holds_the_actions_taken_and_the_integral():
    env = MemoryObservation(make_env("paper-sawtooth-ceiling"),
                            MemorySpec(prev_actions=1, ct_integral_s=2.0))
    assert env.observation_space.shape == (28 + 2 + 1,)
    obs, _ = env.reset(seed=0)
    integral = DT * float(obs[O.CROSS_TRACK])
    assert obs[-1] == pytest.approx(integral, rel=1e-5)
    for a in ([0.4, 0.3], [1.0, -0.5], [0.2, 0.25]):
        obs, *_ = env.step(np.array(a, dtype=np.float32))
        integral += DT * (float(obs[O.CROSS_TRACK]) - integral / 2.0)
        np.testing.assert_allclose(obs[28:30], a, rtol=1e-6)
        assert obs[-1] == pytest.approx(integral, rel=1e-5, abs=1e-12)
        assert env.observation_space.contains(obs)


class _Recorder:
    """An inner policy that plays fixed actions and keeps the observations it is given."""

    def __init__(self, actions):
        self.actions, self.seen, self.k = actions, [], 0

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        self.seen.append(np.array(obs))
        a = self.actions[self.k % len(self.actions)]
        self.k += 1
        return a, state


def test_hidden_entries_are_zero_in_every_frame_and_the_input_is_kept():
    space = spaces.Box(-1.0, 1.0, (28,), np.float32)
    spec = MemorySpec(frame_stack=2, ct_integral_s=1.0, fine_cross_track_m=0.001,
                      hide_entries=(O.HEADING_ERROR, 0))
    f = MemoryFeatures(spec, space, 2, DT)
    assert f.space.shape == (2 * 28 + 1 + 2,)  # the size without hiding: a mask, not a cut
    o = np.linspace(-0.5, 0.5, 28).astype(np.float32)
    o[O.CROSS_TRACK] = 0.002  # 2 mm left of the line: visible, its fine copy asinh(2)
    kept = o.copy()
    f.reset(o)
    f.step(np.zeros((1, 2)), o)
    x = f.observation()[0]
    np.testing.assert_array_equal(o, kept)  # the caller's observation is not changed
    for frame in (x[:28], x[28:56]):
        assert frame[O.HEADING_ERROR] == 0.0 and frame[0] == 0.0
        np.testing.assert_array_equal(np.delete(frame, [0, O.HEADING_ERROR]),
                                      np.delete(o, [0, O.HEADING_ERROR]))
    assert x[56] == pytest.approx(2 * DT * 0.002 - DT * DT * 0.002, rel=1e-6)  # 2 steps of I
    assert x[57] == pytest.approx(1.4436355, rel=1e-6)  # asinh(2)
    assert MemorySpec(hide_entries=(8,)).active and not MemorySpec().active
    assert MemorySpec.from_mapping({"hide_entries": [8]}).record()["hide_entries"] == [8]
    assert "hide_entries" not in MemorySpec().record()  # records without it are as before


@pytest.mark.parametrize("observer_s", [0.0, 0.5])  # the observer's state across episodes too
def test_policy_side_rebuilds_what_the_wrapper_showed_across_episodes(observer_s):
    spec = MemorySpec(prev_actions=2, ct_integral_s=1.0, frame_stack=3,
                      fine_cross_track_m=0.0005, fine_heading_rad=0.005,
                      lookahead_direction_m=0.01, cross_track_observer_s=observer_s,
                      hide_entries=(8,))
    rng = np.random.default_rng(0)
    actions = [rng.uniform(-1, 1, 2).astype(np.float32) for _ in range(25)]
    wrapped = MemoryObservation(make_env("paper-sawtooth-ceiling"), spec)
    raw = make_env("paper-sawtooth-ceiling")
    policy = MemoryPolicy(_Recorder(actions), spec, raw)
    shown = []
    for seed in (0, 1):  # two episodes: the second starts from scratch
        w_obs, _ = wrapped.reset(seed=seed)
        r_obs, _ = raw.reset(seed=seed)
        start = np.array([True])
        for a in actions[:12]:
            shown.append(w_obs)
            policy.predict(r_obs, episode_start=start)
            start = np.array([False])
            w_obs, *_ = wrapped.step(a)
            r_obs, *_ = raw.step(a)
        policy.inner.k = 0
    np.testing.assert_array_equal(np.array(policy.inner.seen), np.array(shown))


def test_memory_over_repeat_sees_in_evaluation_what_it_saw_in_training():
    from train.action_repeat import ActionRepeat, RepeatPolicy

    spec = MemorySpec(prev_actions=1, ct_integral_s=1.0, fine_cross_track_m=0.001)
    rng = np.random.default_rng(1)
    actions = [rng.uniform(-1, 1, 2).astype(np.float32) for _ in range(6)]
    trained = MemoryObservation(ActionRepeat(make_env("paper-sawtooth-ceiling"), 3), spec)
    obs, _ = trained.reset(seed=2)
    shown = []
    for a in actions:
        shown.append(obs)
        obs, *_ = trained.step(a)
    raw = make_env("paper-sawtooth-ceiling")
    inner = _Recorder(actions)
    policy = RepeatPolicy(MemoryPolicy(inner, spec, raw, repeat=3), 3)
    obs, _ = raw.reset(seed=2)
    for k in range(3 * len(actions)):
        action, _ = policy.predict(obs, episode_start=np.array([k == 0]))
        obs, *_ = raw.step(action)
    # the same observations, the integral stepped by one decision (0.06 s) at a time
    np.testing.assert_allclose(np.array(inner.seen), np.array(shown), rtol=1e-6, atol=1e-9)
    assert trained.features.dt == policy.inner.features.dt == pytest.approx(0.06)


def test_memory_keys_are_checked(tmp_path):
    f = tmp_path / "hp.yaml"
    for text, match in (("memory_prev_actions: 9", r"memory_prev_actions=9 is out of range"),
                        ("memory_prev_actions: 1.5", "memory_prev_actions=1.5 must be an int"),
                        ("frame_stack: 0", "frame_stack=0 must be an integer >= 1"),
                        ("memory_ct_integral_s: -1.0", "memory_ct_integral_s=-1.0 is out of"),
                        ("fine_cross_track_m: 0.5",
                         r"fine_cross_track_m=0.5 is out of range; allowed \[0, 0.1\]"),
                        ("fine_heading_rad: 1.0", r"fine_heading_rad=1.0 is out of range"),
                        ("lookahead_direction_m: 0.2",
                         r"lookahead_direction_m=0.2 is out of range; allowed \[0, 0.1\]"),
                        ("hide_entries: [28]", r"hide_entries=\(28,\) is out of range; "
                         r"allowed a list of distinct entry indices in \[0, 27\]"),
                        ("hide_entries: [8, 8]", r"hide_entries=\(8, 8\) is out of range"),
                        ("hide_entries: 8", r"hide_entries=8 is out of range"),
                        ("hide_entries: [true]", r"hide_entries=\(True,\) is out of range"),
                        ("rsi_prob: 1.5", r"rsi_prob=1.5 is out of range; allowed \[0, 1\]"),
                        ("rsi_start: anywhere", "rsi_start='anywhere'; allowed one of")):
        f.write_text(f"default:\n  {text}\n")
        with pytest.raises(ValueError, match=match):
            load_hyperparams("ppo", path=f)
    f.write_text("default:\n  memory_prev_actions: 2\n")
    with pytest.raises(ValueError, match="not for residual"):
        load_hyperparams("residual", path=f)


@pytest.mark.slow
def test_ppo_with_memory_trains_saves_and_acts_on_the_envs_observation(tmp_path):
    hp = tmp_path / "ppo.yaml"
    hp.write_text("default:\n  n_envs: 1\n  n_steps: 64\n  batch_size: 64\n  n_epochs: 1\n"
                  "  net_arch: [16, 16]\n  memory_prev_actions: 2\n"
                  "  memory_ct_integral_s: 1.0\n  frame_stack: 2\n"
                  "  fine_cross_track_m: 0.001\n  hide_entries: [8]\n")
    main(["train", "--algo", "ppo", "--timesteps", "128", "--hyperparams", str(hp), "--out",
          str(tmp_path), "--name", "mem", "--eval-freq", "64", "--checkpoint-freq", "0",
          "--no-progress", "--scenario", "paper-sawtooth-ceiling"])
    run = tmp_path / "mem"
    record = json.loads((run / "model.json").read_text())
    assert record["memory"] == {"memory_prev_actions": 2, "memory_ct_integral_s": 1.0,
                                "frame_stack": 2, "fine_cross_track_m": 0.001,
                                "hide_entries": [8]}
    env = make_env("paper-sawtooth-ceiling", area_length=0.05)
    policy = load_model(run / "model.zip", env)
    assert isinstance(policy, MemoryPolicy)
    assert policy.inner.model.observation_space.shape == (2 * 28 + 2 * 2 + 1 + 2,)
    m1, _ = rollout(env, policy, seed=0)
    m2, _ = rollout(env, load_model(run / "model.zip", env), seed=0)
    assert m1 == m2 and m1["steps"] > 0


@pytest.mark.parametrize("hide", [(), (O.SPEED,)])  # the speed hidden from the network only
def test_cross_track_observer_by_hand(hide):
    space = spaces.Box(-1.0, 1.0, (28,), np.float32)
    tau, s = 0.5, 1e-3
    f = MemoryFeatures(MemorySpec(fine_cross_track_m=s, cross_track_observer_s=tau,
                                  hide_entries=hide), space, 2, DT)
    assert f.space.shape == (28 + 1,)  # the fine cross-track entry, now the estimate's
    o = np.zeros(28, dtype=np.float32)
    o[O.CROSS_TRACK], o[O.SPEED], o[O.SEGMENT_DIR.stop - 1] = 1e-3, 0.05, 0.02
    f.reset(o)
    assert f.estimate[0] == pytest.approx(1e-3) and f.drift[0] == 0.0  # starts at the reading
    a = 1 - np.exp(-DT / tau)  # 0.0392
    b = a * a / (2 - a)
    # heading 0.02 rad to the right of the line at 50 mm/s: the offset falls by 20 um a step
    predicted = 1e-3 - DT * 0.05 * 0.02
    o2 = o.copy()
    o2[O.CROSS_TRACK] = 1.3e-3  # a reading 0.32 mm above the prediction (noise)
    f.step(np.zeros((1, 2)), o2)
    e = 1.3e-3 - predicted
    assert f.estimate[0] == pytest.approx(predicted + a * e, rel=1e-6)  # 0.9925 mm
    assert f.drift[0] == pytest.approx(b * e / DT, rel=1e-6)
    assert f.observation()[0][-1] == pytest.approx(np.arcsinh(f.estimate[0] / s), rel=1e-6)
    assert f.observation()[0][O.SPEED] == (0.0 if hide else np.float32(0.05))
    # the next prediction moves by the drift too
    c, d = f.estimate[0], f.drift[0]
    f.step(np.zeros((1, 2)), o2)
    predicted = c + DT * (d - 0.05 * 0.02)
    assert f.estimate[0] == pytest.approx(predicted + a * (1.3e-3 - predicted), rel=1e-6)
    o3 = o2.copy()
    o3[O.CROSS_TRACK] = -0.02  # a new segment's line, 2 cm away: restart there
    f.step(np.zeros((1, 2)), o3)
    assert f.estimate[0] == pytest.approx(-0.02) and f.drift[0] == 0.0


def test_cross_track_observer_follows_the_true_offset_through_the_noise():
    """With the PID on the ceiling sawtooth, the estimate is nearer the true offset than the
    reading (the motion capture's 0.3 mm), and not biased by the robot's crab angle."""
    from baselines.tracking import PIDPolicy

    env = make_env("paper-sawtooth-ceiling")
    u, policy = env.unwrapped, PIDPolicy(env)
    f = MemoryFeatures(MemorySpec(fine_cross_track_m=1e-3, cross_track_observer_s=0.5),
                       env.observation_space, 2, DT)
    obs, _ = env.reset(seed=1000)
    f.reset(obs)
    raw, est, true = [], [], []
    for _ in range(1500):
        a, _ = policy.predict(obs, deterministic=True)
        obs, *_ = env.step(a)
        f.step(a, obs)
        x, y, *_ = u.world.robot.state()
        view = u.task.view
        j = view.seg[u.task.idx]
        (ux, uy), (ax, ay) = view.seg_u[j], view.seg_a[j]
        if obs[O.IS_SCAN] > 0.5:
            true.append(ux * (y - ay) - uy * (x - ax))
            raw.append(float(obs[O.CROSS_TRACK]))
            est.append(f.estimate[0])
    raw, est, true = map(np.asarray, (raw, est, true))
    rms_raw, rms_est = np.sqrt(np.mean((raw - true) ** 2)), np.sqrt(np.mean((est - true) ** 2))
    assert 0.2e-3 < rms_raw < 0.4e-3  # the reading's error: the 0.3 mm noise
    assert rms_est < rms_raw / 3
    assert abs(np.mean(est - true)) < 0.03e-3


def test_cross_track_observer_needs_the_fine_entry(tmp_path):
    with pytest.raises(ValueError, match="cross_track_observer_s=0.5 needs fine_cross_track_m"):
        MemorySpec(cross_track_observer_s=0.5)
    with pytest.raises(ValueError, match=r"cross_track_observer_s=20.0 is out of range"):
        MemorySpec(fine_cross_track_m=1e-3, cross_track_observer_s=20.0)
    f = tmp_path / "hp.yaml"
    f.write_text("default:\n  cross_track_observer_s: 0.5\n")
    with pytest.raises(ValueError, match=r"hp.yaml: cross_track_observer_s=0.5 needs"):
        load_hyperparams("ppo", path=f)
    f.write_text("default:\n  cross_track_observer_s: 0.5\n  fine_cross_track_m: 0.0005\n")
    assert load_hyperparams("ppo", path=f)["cross_track_observer_s"] == 0.5


def test_integral_restarts_on_a_new_segment_by_hand(tmp_path):
    space = spaces.Box(-5.0, 5.0, (28,), np.float32)
    f = MemoryFeatures(MemorySpec(ct_integral_s=30.0, ct_integral_reset=True), space, 2, DT)
    o = np.zeros(28, dtype=np.float32)
    o[O.CROSS_TRACK], o[O.SEGMENT_HEADING] = 1e-3, 3.1
    f.reset(o)
    o2 = o.copy()
    o2[O.SEGMENT_HEADING] = -3.1  # 0.08 rad across the wrap at +-pi: the same segment
    f.step(np.zeros((1, 2)), o2)
    assert f.integral[0] == pytest.approx(DT * 1e-3 + DT * (1e-3 - DT * 1e-3 / 30), rel=1e-6)
    o3 = o2.copy()
    o3[O.SEGMENT_HEADING], o3[O.CROSS_TRACK] = -2.5, -2e-3  # 0.6 rad: a new segment
    f.step(np.zeros((1, 2)), o3)
    assert f.integral[0] == pytest.approx(DT * -2e-3, rel=1e-6)  # restarted, then this step's
    assert MemorySpec.from_mapping(
        {"memory_ct_integral_s": 3.0, "memory_ct_integral_reset": True}).record()[
        "memory_ct_integral_reset"] is True
    assert "memory_ct_integral_reset" not in MemorySpec(ct_integral_s=3.0).record()
    with pytest.raises(ValueError, match="memory_ct_integral_reset=True needs memory_ct_integ"):
        MemorySpec(ct_integral_reset=True)
    f = tmp_path / "hp.yaml"
    f.write_text("default:\n  memory_ct_integral_s: 3.0\n  memory_ct_integral_reset: 1\n")
    with pytest.raises(ValueError, match="memory_ct_integral_reset=1 must be true or false"):
        load_hyperparams("ppo", path=f)


def test_integral_band_and_fine_scale_by_hand(tmp_path):
    space = spaces.Box(-5.0, 5.0, (28,), np.float32)
    s, tau, scale, band = 5e-4, 30.0, 3.0, 1e-3
    spec = MemorySpec(ct_integral_s=tau, fine_cross_track_m=s, fine_integral_s=scale,
                      ct_integral_band_m=band)
    f = MemoryFeatures(spec, space, 2, DT)
    o = np.zeros(28, dtype=np.float32)
    o[O.CROSS_TRACK] = 2e-4  # inside the band: integrated
    f.reset(o)
    i0 = DT * 2e-4
    assert f.integral[0] == pytest.approx(i0, rel=1e-6)
    o2 = o.copy()
    o2[O.CROSS_TRACK] = 5e-3  # a corner's transient, outside the band: the integral is held
    f.step(np.zeros((1, 2)), o2)
    assert f.integral[0] == pytest.approx(i0, rel=1e-6)
    x = f.observation()[0]
    # entries after the 28 + integral: fine ct, then the fine integral I / (T s), not I / (tau s)
    assert x[29] == pytest.approx(np.arcsinh(5e-3 / s), rel=1e-6)
    assert x[30] == pytest.approx(np.arcsinh(i0 / (scale * s)), rel=1e-6)
    assert f.space.high[30] == pytest.approx(np.arcsinh(5.0 * tau / scale / s), rel=1e-6)
    # without the two keys: the mean I / tau, integrated at any offset
    g = MemoryFeatures(MemorySpec(ct_integral_s=tau, fine_cross_track_m=s), space, 2, DT)
    g.reset(o)
    g.step(np.zeros((1, 2)), o2)
    i1 = i0 + DT * (5e-3 - i0 / tau)
    assert g.integral[0] == pytest.approx(i1, rel=1e-6)
    assert g.observation()[0][30] == pytest.approx(np.arcsinh(i1 / (tau * s)), rel=1e-6)
    rec = spec.record()
    assert rec["fine_integral_s"] == scale and rec["memory_ct_integral_band_m"] == band
    assert MemorySpec.from_mapping(rec) == spec
    assert "fine_integral_s" not in MemorySpec(ct_integral_s=tau).record()
    with pytest.raises(ValueError, match="memory_ct_integral_band_m=0.001 needs memory_ct_int"):
        MemorySpec(ct_integral_band_m=1e-3)
    with pytest.raises(ValueError, match="fine_integral_s=3.0 needs memory_ct_integral_s > 0 "
                                         "and fine_cross_track_m"):
        MemorySpec(ct_integral_s=tau, fine_integral_s=3.0)
    f = tmp_path / "hp.yaml"
    f.write_text("default:\n  memory_ct_integral_s: 30.0\n  memory_ct_integral_band_m: 0.5\n")
    with pytest.raises(ValueError, match=r"memory_ct_integral_band_m=0.5 is out of range; "
                                         r"allowed \[0, 0.1\]"):
        load_hyperparams("ppo", path=f)
