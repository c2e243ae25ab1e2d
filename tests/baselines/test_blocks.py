"""Unit tests of the controller's pieces on hand-made inputs."""

import math

import numpy as np
import pytest

from baselines import ControllerConfig, LoopGains, PIDPolicy, TrackingController
from baselines.tracking import direction_filter, wrap
from vortex_env.config import PhysicsConfig
from vortex_env.control import PID
from vortex_env.envs import observation as O


def test_wrap_to_minus_pi_pi():
    assert wrap(1.5 * math.pi) == pytest.approx(-0.5 * math.pi)
    assert wrap(-1.5 * math.pi) == pytest.approx(0.5 * math.pi)
    assert wrap(0.3) == pytest.approx(0.3)
    assert -math.pi <= wrap(math.pi) < math.pi


def test_direction_filter_paper_and_hysteresis():
    half = math.pi / 2
    assert direction_filter(half + 0.01, False, "paper", 0.35) is True  # Eq. 5: backwards
    assert direction_filter(half - 0.01, True, "paper", 0.35) is False
    # hysteresis: forward holds up to pi/2 + 0.35; backward holds down to pi/2 - 0.35
    assert direction_filter(half + 0.30, False, "hysteresis", 0.35) is False
    assert direction_filter(half + 0.40, False, "hysteresis", 0.35) is True
    assert direction_filter(half - 0.30, True, "hysteresis", 0.35) is True
    assert direction_filter(half - 0.40, True, "hysteresis", 0.35) is False
    assert direction_filter(math.pi, False, "forward_only", 0.35) is False


def _obs(x, y, seg=0.0, v_ref=0.06, pause=False, cos_alpha=1.0, dtype=np.float32):
    obs = np.zeros(O.SIZE, dtype=dtype)
    obs[0], obs[1] = x, y
    obs[O.HEADING_ERROR] = math.atan2(y, x)
    obs[O.SEGMENT_HEADING] = seg
    obs[O.IS_PAUSE] = float(pause)
    obs[O.IS_SCAN] = float(not pause)
    obs[O.V_REF] = 0.0 if pause else v_ref
    obs[O.COS_ALPHA] = cos_alpha
    return obs


def _controller(**changes):
    cfg = ControllerConfig(**changes)
    return TrackingController(cfg, PhysicsConfig())


def test_velocity_gate_turns_in_place_beyond_e_delta_c():
    # p_ref 5 cm away at a bearing of 0.3 rad > e_delta_c = 0.1: no common speed, only a turn
    left, right, _ = _controller(los_guidance=False)(_obs(0.05 * math.cos(0.3),
                                                          0.05 * math.sin(0.3), seg=0.3))
    assert left == pytest.approx(-right) and right > 0
    # at 0.05 rad the gate is open: both wheels forward
    left, right, _ = _controller(los_guidance=False)(_obs(0.05, 0.05 * math.tan(0.05)))
    assert left > 0 and right > 0


def test_backward_branch_negates_velocity():
    # p_ref 4 cm behind on a segment pointing backwards (sawtooth return): both wheels reverse
    ctrl = _controller()
    left, right, _ = ctrl(_obs(-0.04, 0.0, seg=math.pi))
    assert ctrl.backward and left < 0 and right < 0
    # paper mode from the bearing alone: same decision
    ctrl = TrackingController(ControllerConfig.paper(), PhysicsConfig())
    left, right, _ = ctrl(_obs(-0.04, 0.0, seg=math.pi))
    assert ctrl.backward and left < 0 and right < 0


def test_pause_holds_still_near_p_ref():
    ctrl = _controller()
    left, right, _ = ctrl(_obs(0.005, 0.0, pause=True))  # within the 15 mm hold radius
    assert left == pytest.approx(0.0, abs=1e-9) and right == pytest.approx(0.0, abs=1e-9)


def test_anti_windup_integrator_stops_at_saturation():
    pid = PID(1.0, 10.0, 0.0, dt=0.02, u_min=-1.0, u_max=1.0)
    for _ in range(200):
        assert pid(5.0) == 1.0  # saturated
    assert pid.i_term <= 1.0 + 1e-9  # it only grew until the output saturated
    # the error reverses: the output leaves saturation at once instead of unwinding for seconds
    assert pid(-0.5) < 1.0


def test_derivative_filter_first_order_response():
    dt, tau, kd = 0.02, 0.05, 0.1
    pid = PID(0.0, 0.0, kd, dt=dt, d_tau=tau)
    pid(0.0)
    u1 = pid(1.0)  # step of 1: raw derivative 1 / dt = 50; filtered by alpha = dt / (tau + dt)
    alpha = dt / (tau + dt)
    assert u1 == pytest.approx(alpha * kd / dt)
    u2 = pid(1.0)  # raw derivative now 0: the filtered term decays by (1 - alpha)
    assert u2 == pytest.approx((1 - alpha) * u1)


def test_policy_predict_batch_and_agent_throttle():
    pol = PIDPolicy(PhysicsConfig(), adhesion_agent=True)
    batch = np.stack([_obs(0.02, 0.0), _obs(0.02, 0.0)])
    batch[:, O.FORCE_REF] = 36.0
    batch[:, O.FORCE] = 36.0
    batch[:, O.THROTTLE] = (36.0 / 70.0) ** (2 / 3)
    actions, state = pol.predict(batch, episode_start=np.array([True, True]))
    assert actions.shape == (2, 3) and state is None
    # at F_VA = F_ref the adhesion PI holds the steady throttle, mapped to [-1, 1]
    assert actions[0, 2] == pytest.approx(2 * (36.0 / 70.0) ** (2 / 3) - 1, abs=1e-3)


def test_policy_state_is_per_episode_like_a_recurrent_model():
    pol = PIDPolicy(PhysicsConfig())
    ob = _obs(0.004, 0.0)  # p_ref 4 mm ahead: the speed target (0.1 m/s) is not saturated
    first, _ = pol.predict(ob)
    second, _ = pol.predict(ob)
    assert not np.array_equal(first, second)  # the integrators moved
    again, _ = pol.predict(ob, episode_start=True)  # a scalar flag, as for one env
    assert np.array_equal(again, first)
    batch = np.stack([ob, ob])
    pol.predict(batch)
    actions, _ = pol.predict(batch, episode_start=True)  # a scalar flag for the whole batch
    assert np.array_equal(actions, np.stack([first, first]))
    with pytest.raises(ValueError, match=r"episode_start of shape \(3,\)"):
        pol.predict(batch, episode_start=np.ones(3, dtype=bool))


def test_policy_from_a_scenario_config():
    from vortex_env import SCENARIOS
    from vortex_env.scenarios import resolve_scenario

    assert PIDPolicy(SCENARIOS["wall-pulse"]).adhesion_agent is False
    agent = resolve_scenario("wall-pulse", {"adhesion": "agent"})
    assert PIDPolicy(agent).predict(_obs(0.0, 0.0))[0].shape == (3,)


@pytest.mark.parametrize("make, match", [
    (lambda: PIDPolicy(None, config="fast"), "config='fast' must be a baselines.ControllerConfig"),
    (lambda: PIDPolicy(None, adhesion_agent="no"), "adhesion_agent='no' must be True"),
    (lambda: ControllerConfig(los_guidance="off"), "los_guidance='off' must be True or False"),
    (lambda: ControllerConfig(floor_gains={"heading_kp": 2}), "floor_gains=.* must be a LoopGains"),
    (lambda: ControllerConfig(e_delta_c="0.1"), "e_delta_c must be a number"),
])
def test_bad_controller_arguments_are_named(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_predict_rejects_an_observation_of_the_wrong_shape():
    with pytest.raises(ValueError, match=r"shape \(5,\); expected \(28,\)"):
        PIDPolicy().predict(np.zeros(5))
    action, _ = PIDPolicy().predict(np.zeros(O.SIZE))  # the right shape still works
    assert action.shape == (2,)


def test_gain_schedule_does_not_chatter_on_imu_noise_at_its_threshold():
    cfg = ControllerConfig()  # switch at |cos alpha| = 0.8, band 0.02
    ctrl = TrackingController(cfg, PhysicsConfig())
    obs = np.zeros(O.SIZE)
    obs[O.IS_SCAN], obs[O.V_REF], obs[O.COS_ALPHA] = 1.0, 0.06, 0.79  # below: wall gains
    ctrl(obs)
    assert ctrl._gains is cfg.wall_gains
    loops = ctrl.heading
    for k in range(20):  # IMU noise of +-0.001 around the threshold (0.0012 at 37 deg)
        obs[O.COS_ALPHA] = 0.8 + (0.001 if k % 2 else -0.001)
        ctrl(obs)
    assert ctrl._gains is cfg.wall_gains and ctrl.heading is loops  # kept, loops not rebuilt
    obs[O.COS_ALPHA] = 0.83  # clearly past the band: floor gains
    ctrl(obs)
    assert ctrl._gains is cfg.floor_gains
    obs[O.COS_ALPHA] = 0.79  # inside the band on the other side: kept
    ctrl(obs)
    assert ctrl._gains is cfg.floor_gains


def test_a_non_finite_observation_is_refused_and_changes_nothing():
    pol, ob = PIDPolicy(PhysicsConfig()), _obs(0.02, 0.0)
    fresh, _ = PIDPolicy(PhysicsConfig()).predict(ob)
    bad = ob.copy()
    bad[O.SPEED] = np.nan
    with pytest.raises(ValueError, match=rf"non-finite entries \(indices \[{O.SPEED}\]\)"):
        pol.predict(bad)  # a NaN in the integrators would have stayed there for good
    assert np.array_equal(pol.predict(ob)[0], fresh)


def test_numpy_bools_are_switches_and_pursuit_checks_its_config():
    from baselines import PursuitPolicy

    cfg = ControllerConfig(los_guidance=np.False_)
    assert cfg.los_guidance is False
    assert PIDPolicy(PhysicsConfig(), adhesion_agent=np.True_).adhesion_agent is True
    with pytest.raises(ValueError, match="config='x' must be a baselines.PursuitConfig"):
        PursuitPolicy(None, config="x")


# ---------------------------------------------------------------------- by hand, default gains
# ControllerConfig() with its floor gains (cos alpha = 1): heading PID kp 1 /rad (ki = kd = 0),
# velocity PI kp 2 s/m, ki 10 /m, feed-forward v_target / v_max (v_max = 0.18 m/s), lag gain
# 1 /s about lag_set 0.02 m, T_s = 0.02 s. Observations in float64 so the numbers are exact.
KP_H, KP_V, KI_V, V_MAX, TS, LAG_SET = 1.0, 2.0, 10.0, 0.18, 0.02, 0.02


def test_the_default_gains_are_the_ones_the_hand_numbers_use():
    cfg, phys = ControllerConfig(), PhysicsConfig()
    g = cfg.floor_gains
    assert (g.heading_kp, g.heading_ki, g.heading_kd) == (KP_H, 0.0, 0.0)
    assert (g.velocity_kp, g.velocity_ki, g.lag_set) == (KP_V, KI_V, LAG_SET)
    assert (cfg.lag_gain, cfg.e_delta_c, cfg.hold_radius, cfg.heading_limit) == (1.0, 0.1,
                                                                                 0.015, 0.6)
    assert (cfg.speed_filter_tau, cfg.velocity_feedforward) == (0.1, True)
    assert (phys.robot.max_wheel_speed, phys.sim.control_dt) == (V_MAX, TS)


def test_eq5_backwards_shifts_the_heading_feedback_by_pi():
    # p_ref 4 cm behind, 4 mm to the left, on a segment pointing backwards (seg heading pi):
    # the bearing atan2(0.004, -0.04) = pi - atan(0.1) = pi - 0.099669 > pi/2 -> backwards;
    # shifted by pi the heading error is -atan(0.1) = -0.099669 rad: inside the 0.1 rad gate,
    # so the velocity command passes. Unshifted (3.042 rad) the gate would close.
    ctrl = TrackingController(ControllerConfig(los_guidance=False), PhysicsConfig())
    left, right, throttle = ctrl(_obs(-0.04, 0.004, seg=math.pi, dtype=np.float64))
    e = -math.atan(0.1)
    assert e == pytest.approx(-0.0996687, abs=1e-7)
    assert ctrl.backward and throttle is None
    # heading PID: u_w = kp e = -0.099669; wheels = sign u_v -+ u_w with sign = -1
    assert left - right == pytest.approx(-2 * KP_H * e, abs=1e-12)  # 2 * 0.099669 = 0.199337
    # velocity: along-track lead sign * x = 0.04 m, v_target = 0.06 + 1 * (0.04 - 0.02) = 0.08;
    # measured speed 0 -> PI: 2 * 0.08 + 10 * 0.08 * 0.02 = 0.176, plus 0.08 / 0.18 = 0.4444:
    # u_v = 0.6204 (below the room 1 - |u_w| = 0.9003)
    u_v = KP_V * 0.08 + KI_V * 0.08 * TS + 0.08 / V_MAX
    assert left == pytest.approx(-u_v - KP_H * e, abs=1e-12)  # -0.5208
    assert right == pytest.approx(-u_v + KP_H * e, abs=1e-12)  # -0.7201
    assert left < 0 and right < 0
    # without the direction filter (forward_only) the error stays 3.042 rad: gate closed, a
    # turn in place at kp * 3.042 clipped to heading_limit 0.6
    ctrl = TrackingController(ControllerConfig(los_guidance=False, direction_mode="forward_only"),
                              PhysicsConfig())
    assert ctrl(_obs(-0.04, 0.004, seg=math.pi, dtype=np.float64))[:2] == pytest.approx(
        (-0.6, 0.6), abs=1e-12)


def test_hold_radius_aims_along_the_segment():
    # p_ref at (5, 5) mm: 7.1 mm away, inside the 15 mm hold radius, on a scan segment (no
    # pause): the bearing pi/4 is ignored, the heading reference is the segment's (0 here), so
    # no turn, and the gate is open: along-track lead 0.005 m -> v_target = 0.06 + (0.005 - 0.02)
    # = 0.045 m/s; u_v = 2 * 0.045 + 10 * 0.045 * 0.02 + 0.045 / 0.18 = 0.349 on both wheels
    left, right, _ = _controller()(_obs(0.005, 0.005, dtype=np.float64))
    u_v = KP_V * 0.045 + KI_V * 0.045 * TS + 0.045 / V_MAX
    assert left == right == pytest.approx(u_v, abs=1e-12)
    # hold radius off: e = atan2(5, 5) = pi/4 > 0.1 rad, gate closed: turn in place to the left,
    # kp pi/4 = 0.785 clipped to heading_limit 0.6
    left, right, _ = _controller(hold_radius=0.0)(_obs(0.005, 0.005, dtype=np.float64))
    assert (left, right) == pytest.approx((-0.6, 0.6), abs=1e-12)


def test_speed_filter_is_a_first_order_low_pass():
    # one call with measured speed 0.06 m/s from rest: v_f += (v - v_f) T_s / (tau + T_s)
    # = 0.06 * 0.02 / (0.1 + 0.02) = 0.01 m/s
    obs = _obs(0.05, 0.0, dtype=np.float64)
    obs[O.SPEED] = 0.06
    ctrl = _controller()
    ctrl(obs)
    assert ctrl.v_filtered == pytest.approx(0.01, abs=1e-12)
    ctrl(obs)  # second sample: 0.01 + 0.05 * (1/6) = 0.018333
    assert ctrl.v_filtered == pytest.approx(0.01 + (0.06 - 0.01) / 6, abs=1e-12)
    # the velocity PI sees the filtered speed: error v_target - v_f with v_target = 0.06 +
    # (0.05 - 0.02) = 0.09; off, it would see 0.06 itself
    off = _controller(speed_filter_tau=0.0)
    off(obs)
    assert off.v_filtered == 0.0
    assert off.velocity.i_term == pytest.approx(KI_V * (0.09 - 0.06) * TS, abs=1e-12)


def test_integrator_is_reset_at_pauses():
    # wind up: p_ref 5 cm ahead, standing still: e_v = 0.06 + (0.05 - 0.02) = 0.09 m/s each step,
    # the integral grows by ki e_v T_s = 10 * 0.09 * 0.02 = 0.018 per step (output 2 * 0.09 +
    # 0.18 = 0.36 < 1 after 10 steps: not saturated)
    scan = _obs(0.05, 0.0, dtype=np.float64)
    pause = _obs(0.05, 0.0, pause=True, dtype=np.float64)
    for reset, after in ((True, 0.0), (False, None)):
        ctrl = _controller(reset_integrator_at_pause=reset)
        for _ in range(10):
            ctrl(scan)
        assert ctrl.velocity.i_term == pytest.approx(10 * KI_V * 0.09 * TS, abs=1e-12)  # 0.18
        left, right, _ = ctrl(pause)
        if after is not None:
            assert ctrl.velocity.i_term == after
            # and it only creeps to the pause point, 5 cm ahead (beyond the hold radius):
            # u_v = min(0.15, lag_gain * 0.05) / v_max = 0.05 / 0.18 = 0.2778 on both wheels
            assert left == right == pytest.approx(0.05 / V_MAX, abs=1e-12)
        else:
            # not reset: the pause's v_ref = 0 turns the lag correction off (it applies only
            # where v_ref > 0), so v_target = 0 = v, e_v = 0: the wound-up 0.18 stays
            assert ctrl.velocity.i_term == pytest.approx(10 * KI_V * 0.09 * TS, abs=1e-12)


@pytest.mark.parametrize(("kwargs", "name"), [({"kp": -1.0}, "kp"), ({"ki": math.nan}, "ki"),
                                              ({"kd": math.inf}, "kd"), ({"d_tau": -0.02}, "d_tau"),
                                              ({"i_limit": -1.0}, "i_limit"),
                                              ({"dt": 0.0}, "dt")])
def test_pid_block_rejects_bad_parameters_by_name(kwargs, name):
    from vortex_env.control import PID

    args = {"kp": 1.0, "ki": 0.0, "kd": 0.0, "dt": 0.02, **kwargs}
    kp, ki, kd = args.pop("kp"), args.pop("ki"), args.pop("kd")
    with pytest.raises(ValueError, match=rf"^{name}="):
        PID(kp, ki, kd, **args)


def _ilos_controller(los_ki=0.5, **changes):
    gains = LoopGains(heading_kp=1.0, heading_kd=0.0, lag_set=0.0045, los_distance=0.0,
                      los_lookahead=0.04, los_ki=los_ki)
    return _controller(floor_gains=gains, hold_radius=0.002, **changes)


def _ilos_obs(x, ct, seg=0.0):
    obs = _obs(x, 0.0, seg=seg, dtype=np.float64)
    obs[O.CROSS_TRACK] = ct
    return obs


def _turn_command(action):
    left, right, _ = action
    return 0.5 * (right - left)  # the heading PID's output u_w (no saturation here)


def test_integral_los_aims_further_in_as_the_cross_track_integral_grows():
    # robot 0.4 mm left of the line, p_ref 3 mm ahead (within 3 lag_set = 13.5 mm): after 50
    # steps the integral is 50 * 0.02 s * 0.4 mm = 0.4 mm s, so the aim is
    # atan(-(0.4 + 0.5 * 0.4) mm / 40 mm) = -0.014999 rad and u_w = kp e = -0.014999
    ctrl = _ilos_controller()
    for _ in range(50):
        u_w = _turn_command(ctrl(_ilos_obs(0.003, 0.0004)))
    assert ctrl.ct_integral == pytest.approx(50 * TS * 0.0004, rel=1e-12)
    assert u_w == pytest.approx(math.atan2(-(0.0004 + 0.5 * 0.0004), 0.04), rel=1e-9)
    # plain LOS (los_ki = 0): the aim stays atan(-0.4 / 40)
    plain = _ilos_controller(los_ki=0.0)
    for _ in range(50):
        u_w = _turn_command(plain(_ilos_obs(0.003, 0.0004)))
    assert u_w == pytest.approx(math.atan2(-0.0004, 0.04), rel=1e-9)


def test_integral_los_does_not_integrate_in_a_catch_up():
    # p_ref 5 cm ahead (a catch-up after a turn, beyond 3 lag_set): no integration
    ctrl = _ilos_controller()
    for _ in range(50):
        ctrl(_ilos_obs(0.05, 0.0004))
    assert ctrl.ct_integral == 0.0


def test_integral_los_restarts_on_the_next_segment():
    ctrl = _ilos_controller()
    for _ in range(50):
        ctrl(_ilos_obs(0.003, 0.0004))
    # the segment heading steps by 1 rad (a new segment): the integral starts again
    ctrl(_ilos_obs(0.003, 0.0004, seg=1.0))
    assert ctrl.ct_integral == pytest.approx(TS * 0.0004, rel=1e-12)


def test_integral_los_is_bounded_at_a_45_degree_aim():
    ctrl = _ilos_controller(los_integral_band=0.05)  # the band widened to 5 cm
    for _ in range(2000):  # 40 s at 10 mm: 0.4 m s, far past the bound 0.04 / 0.5 = 0.08 m s
        ctrl(_ilos_obs(0.003, 0.01))
    assert ctrl.ct_integral == pytest.approx(0.04 / 0.5, rel=1e-12)


def test_integral_los_does_not_integrate_an_approach_from_off_the_line():
    # 2 mm off the line (a start pose or a corner's approach, not a standing offset): beyond
    # los_integral_band = 1 mm, no integration even with p_ref 3 mm ahead
    ctrl = _ilos_controller()
    for _ in range(50):
        ctrl(_ilos_obs(0.003, 0.002))
    assert ctrl.ct_integral == 0.0
