"""The inlined fast paths against the reference functions they copy "for speed".

Each hot-path function below claims to perform the same float operations as a documented
reference function (or a composition of them). Each test drives both with many seeded random
inputs and edge cases and compares them: bit for bit (``==``, NaN matched with NaN) where the code
claims the same operations, else to a stated tolerance.

fast path (module.function)                        reference it inlines
------------------------------------------------   ---------------------------------------------
observation.observation_list                       CoverageTask.reference, .segment_heading,
                                                   .line_offset; observation.to_body, .wrap
CoverageTask.cross_track                           CoverageTask._segment_distance
Sensors.read                                       surface.imu_angles,
                                                   adhesion.load_cell_reading, .g2_calibration
AdhesionController.__call__ (feed-forward)         adhesion.steady_throttle
EDF.step (throttle clamp, steady-state curve)      EDF.steady_force (inverse: steady_throttle)
tether_lumped.catenary_parameter (Newton loop)     tether_lumped._log_sinhc, .langevin
episode.heading_error                              observation.wrap
episode.step_info ("speed")                        Robot.forward_speed
reward.step_reward (the reward)                    reward.weighted_sum of its terms
"""

from __future__ import annotations

import math
from collections import deque
from types import SimpleNamespace

import mpmath
import numpy as np
import pytest

from vortex_env import paths
from vortex_env.config import (
    AdhesionControlConfig,
    EDFConfig,
    G,
    PhysicsConfig,
    RobotConfig,
    SensorConfig,
    TaskConfig,
)
from vortex_env.control.adhesion import AdhesionController
from vortex_env.envs import observation as O
from vortex_env.envs.episode import heading_error, step_info
from vortex_env.envs.step_state import StepState
from vortex_env.envs.task import PAUSE, SCAN, TRANSIT, CoverageTask
from vortex_env.physics import tether_lumped as TL
from vortex_env.physics.adhesion import (
    EDF,
    g2_calibration,
    load_cell_reading,
    steady_throttle,
)
from vortex_env.physics.sensors import Reading, Sensors
from vortex_env.physics.surface import Surface, imu_angles
from vortex_env.physics.world import World

PI = math.pi
#: angles that sit on the branch cuts and special values of atan2 / wrap / asin [rad]
EDGE_ANGLES = (0.0, -0.0, PI, -PI, 0.5 * PI, -0.5 * PI, 2 * PI, -2 * PI, 3 * PI, -3 * PI,
               math.nextafter(PI, 0.0), math.nextafter(-PI, 0.0), math.nextafter(PI, 4.0),
               math.nextafter(-PI, -4.0), 1e-300, -1e-300, 1e3, -1e3, 12.5, -7.0)
#: inclinations: floor, wall, ceiling, in between and next to them [rad]
EDGE_ALPHAS = (0.0, 1e-12, 1e-6, 0.3, PI / 4, math.radians(60), 0.5 * PI,
               math.nextafter(0.5 * PI, 0.0), math.nextafter(0.5 * PI, 4.0), 2.0,
               math.radians(135), PI - 1e-9, math.nextafter(PI, 0.0), PI)


def same(a: float, b: float) -> bool:
    """Bit-for-bit equal as values: ``==``, or both NaN."""
    return a == b or (math.isnan(a) and math.isnan(b))


def first_mismatch(got, want) -> str | None:
    """``None`` if the sequences are equal element by element (:func:`same`), else a message."""
    if len(got) != len(want):
        return f"lengths {len(got)} != {len(want)}"
    for i, (g, w) in enumerate(zip(got, want, strict=True)):
        if not same(g, w):
            return f"entry {i}: {g!r} != {w!r} (diff {g - w:.3g})"
    return None


# --------------------------------------------------------------------------- tasks
def _synthetic_task() -> CoverageTask:
    """A hand-made task with the awkward geometry the planners do not produce: zero-length
    segments (a repeated waypoint, also at the start and the end), a segment along -x (heading
    exactly +pi), one along -y, a diagonal, and pause, scan and transit points on each."""
    wps = np.array([(0.2, 0.2), (0.2, 0.2), (1.0, 0.2), (1.0, 0.2), (0.1, 0.2), (0.1, -0.7),
                    (0.9, 0.5), (0.9, 0.5)])
    pts, seg, scan, labels, v_ref = [], [], [], [], []
    for j in range(len(wps) - 1):
        a, b = wps[j], wps[j + 1]
        for t in np.linspace(0.0, 1.0, 7):
            pts.append(a + t * (b - a))
            seg.append(j)
            label = ("pause" if t == 0.0 and j % 2 else "scan" if j in (2, 4) else "transit")
            labels.append(label)
            scan.append(label == "scan")
            v_ref.append(0.0 if label == "pause" else 0.04 + 0.01 * j)
    traj = SimpleNamespace(points=np.array(pts), scan=np.array(scan), labels=np.array(labels),
                           v_ref=np.array(v_ref), segment_index=np.array(seg), ts=0.02)
    return CoverageTask(SimpleNamespace(waypoints=wps), traj, TaskConfig(), "time", 0.05)


def _planned_task(kind: str) -> CoverageTask:
    if kind == "sawtooth":
        path = paths.sawtooth(0.6, 0.1, 0.05, p_offset=0.15, s_offset=0.30)
    else:  # a rotated pulse: no axis-aligned segment, headings all over the circle
        path = paths.pulse(0.5, 0.15, 0.05, origin=(0.3, 0.2), yaw_deg=37.0, p_offset=0.15)
    traj = path.trajectory(0.02, v_scan=0.06, v_transit=0.08, pause=0.2)
    return CoverageTask(path, traj, TaskConfig(), "time", 0.05)


@pytest.fixture(scope="module", params=["synthetic", "sawtooth", "pulse"])
def task(request) -> CoverageTask:
    return _synthetic_task() if request.param == "synthetic" else _planned_task(request.param)


def _indices(task: CoverageTask) -> list[int]:
    """p_ref indices to test: the first, last, every segment change (both sides), and a spread."""
    seg = np.asarray(task.seg)
    change = np.flatnonzero(np.diff(seg)).tolist()
    idx = {0, task.n - 1, *change, *(c + 1 for c in change)}
    idx.update(np.linspace(0, task.n - 1, 60).astype(int).tolist())
    return sorted(idx)


# --------------------------------------------------------------------------- observation_list
def reference_observation(r: Reading, task: CoverageTask, lookahead: tuple[int, ...],
                          speed: float, f_ref: float, throttle: float,
                          tether_pull: tuple[float, float]) -> list[float]:
    """The observation table of :mod:`vortex_env.envs.observation` built from the reference
    functions (``task.reference``, ``.segment_heading``, ``.line_offset``, ``to_body``,
    ``wrap``) and the task's public numpy arrays, not the inlined code or the list mirrors."""
    x, y, yaw = r.x, r.y, r.yaw
    c, s = math.cos(yaw), math.sin(yaw)

    def relative(offset: int) -> tuple[float, float]:
        rx, ry = task.reference(offset)
        return O.to_body(rx - x, ry - y, c, s)

    bx, by = relative(0)
    obs = [bx, by]
    for off in lookahead:
        obs += relative(off)
    obs += [0.0, 0.0] * (O.N_LOOKAHEAD - len(lookahead))
    idx = task.idx
    j = int(task.seg[idx])
    ux, uy = (float(v) for v in task.seg_u[j])
    kind = int(task.kind[idx])
    ca = r.cos_phi * r.cos_theta
    sa = math.sqrt(max(0.0, 1.0 - ca * ca))  # sin(alpha) from cos(alpha)
    obs += [
        math.atan2(by, bx) if (bx, by) != (0.0, 0.0) else 0.0,  # no bearing on p_ref
        O.wrap(task.segment_heading() - yaw),
        task.line_offset((x, y)),
        speed,
        r.yaw_rate,
        float(kind == SCAN), float(kind == TRANSIT), float(kind == PAUSE),
        float(task.v_ref[idx]),
        r.f_va, f_ref, throttle,
        ca,
        *O.to_body(0.0, -sa, c, s),  # down-slope: -y in the surface frame, times sin(alpha)
        *O.to_body(tether_pull[0], tether_pull[1], c, s),
        idx / max(1, task.n - 1),
        *O.to_body(ux, uy, c, s),
    ]
    assert len(obs) == O.SIZE
    return obs


def _readings(rng: np.random.Generator, px: float, py: float, n: int) -> list[Reading]:
    """Sensor readings near ``(px, py)``: on it exactly, and random, with edge-case yaws and
    inclinations (cos(alpha) = +-1 gives sin(alpha) = 0, and 1 - ca^2 may round below 0)."""
    out = []
    for i in range(n):
        if i < len(EDGE_ANGLES):
            yaw = EDGE_ANGLES[i]
        else:
            yaw = float(rng.uniform(-3 * PI, 3 * PI))
        if i % 5 == 0:
            x, y = px, py  # the robot on p_ref: body offset (+-0, +-0), no bearing
        else:
            x, y = px + float(rng.normal(0, 0.05)), py + float(rng.normal(0, 0.05))
        phi, theta = (float(v) for v in rng.uniform(-PI, PI, 2))
        cp, ct = math.cos(phi), math.cos(theta)
        if i % 11 == 0:
            cp, ct = (1.0, 1.0) if i % 22 == 0 else (-1.0, 1.0)
        out.append(Reading(x, y, yaw, float(rng.normal(0, 1)), phi, theta,
                           float(rng.uniform(-10, 80)), float(rng.uniform(-10, 80)), cp, ct))
    return out


@pytest.mark.parametrize("lookahead", [(25, 50, 100), (1,), (3, 100_000), (0, 7, 7)])
def test_observation_list_is_the_composition_of_the_reference_functions(task, lookahead):
    """``observation_list`` inlines ``task.reference(k)``, ``.segment_heading()``,
    ``.line_offset()``, ``to_body`` and ``wrap``: bit for bit (``==`` on every entry) against
    the observation table built from those functions, at every segment change of three tasks
    (with zero-length segments and a heading of exactly pi), robot yaws at +-pi, +-pi/2 and
    many turns, the robot on p_ref, look-ahead past the end, fewer than 3 look-ahead points."""
    rng = np.random.default_rng(101)
    checked = 0
    for idx in _indices(task):
        task.idx = idx
        for r in _readings(rng, task.view.px[idx], task.view.py[idx], 30):
            speed, f_ref, throttle = (float(v) for v in rng.uniform(-1, 1, 3))
            tether = (float(rng.normal(0, 20)), float(rng.normal(0, 20)))
            got = O.observation_list(r, task, lookahead, speed, f_ref, throttle, tether)
            want = reference_observation(r, task, lookahead, speed, f_ref, throttle, tether)
            msg = first_mismatch(got, want)
            assert msg is None, f"idx {idx}, yaw {r.yaw!r}: {msg}"
            # the documented identity of entries 26-27: (cos, sin) of entry 9 (not inlined
            # code, so to a tolerance: the rounding of the wrap of yaw up to 3 pi)
            h = got[O.SEGMENT_HEADING]
            if task.seg_len[task.seg[idx]] > 0:
                assert got[26] == pytest.approx(math.cos(h), abs=1e-12)
                assert got[27] == pytest.approx(math.sin(h), abs=1e-12)
            checked += 1
    task.reset()
    assert checked > 1000


# --------------------------------------------------------------------------- cross_track
def reference_cross_track(task: CoverageTask, position: tuple[float, float]) -> float:
    """``cross_track`` as its docstring states it, from ``_segment_distance``: the signed
    distance of least magnitude to p_ref's segment and its two neighbours (the first of equals
    in the order j - 1, j, j + 1), the tracking error if there is no segment."""
    j = int(task.seg[task.idx])
    best, best_signed = math.inf, 0.0
    for k in (j - 1, j, j + 1):
        if 0 <= k < len(task.seg_len):
            d = task._segment_distance(position, k)
            if abs(d) < best:
                best, best_signed = abs(d), d
    return best_signed if best < math.inf else task.tracking_error(position)


def _segment_positions(task: CoverageTask, k: int, rng: np.random.Generator) -> list:
    """Positions around segment ``k``: exactly on its ends, on its line, at the projection's
    ends (s = 0, s = length), beyond them, far away and random."""
    a = task.seg_a[k]
    b = a + task.seg_u[k] * task.seg_len[k]
    u = task.seg_u[k]
    n = np.array([-u[1], u[0]])
    length = float(task.seg_len[k])
    out = [tuple(a), tuple(b), tuple(task.path.waypoints[k + 1]), tuple(0.5 * (a + b))]
    for s in (0.0, length, -1e-12, length + 1e-12, -0.3, length + 0.3):
        for h in (0.0, 1e-15, -1e-15, 0.004, -0.004, 0.2, -0.2):
            out.append(tuple(a + s * u + h * n))
    for _ in range(40):
        s = float(rng.uniform(-0.5, 1.5)) * max(length, 0.1)
        h = float(rng.normal(0, 0.05))
        out.append(tuple(a + s * u + h * n))
    out += [(1e6, -1e6), (-3.0, 7.0)]
    return [(float(px), float(py)) for px, py in out]


def test_cross_track_is_the_minimum_of_the_segment_distances(task):
    """``cross_track`` inlines ``_segment_distance`` for the three segments around p_ref: bit
    for bit against the loop that calls it, on every segment of three tasks (zero-length ones
    included), at the segments' ends, on their lines and beyond their ends."""
    rng = np.random.default_rng(202)
    first = {}
    for i, j in enumerate(task.view.seg):
        first.setdefault(j, i)
    checked = 0
    for j, idx in first.items():
        task.idx = idx
        for k in (j - 1, j, j + 1):
            if not 0 <= k < len(task.seg_len):
                continue
            for pos in _segment_positions(task, k, rng):
                got, want = task.cross_track(pos), reference_cross_track(task, pos)
                assert same(got, want), f"segment {j}, position {pos}: {got!r} != {want!r}"
                checked += 1
    task.reset()
    assert checked > 500


def test_cross_track_without_segments_is_the_tracking_error():
    """A one-waypoint path has no segment: both give the distance to p_ref."""
    traj = SimpleNamespace(points=np.array([(0.3, 0.4)]), scan=np.array([False]),
                           labels=np.array(["transit"]), v_ref=np.array([0.05]),
                           segment_index=np.array([0]), ts=0.02)
    task = CoverageTask(SimpleNamespace(waypoints=np.array([(0.3, 0.4)])), traj, TaskConfig(),
                        "time", 0.05)
    for pos in ((0.0, 0.0), (0.3, 0.4), (-1.0, 2.5)):
        assert task.cross_track(pos) == reference_cross_track(task, pos)
        assert task.cross_track(pos) == math.hypot(pos[0] - 0.3, pos[1] - 0.4)


# --------------------------------------------------------------------------- Sensors.read
def _sensor_cases(rng: np.random.Generator) -> list[tuple[float, float, float, float]]:
    """``(alpha, yaw, f_va, g)``: every edge inclination with every edge yaw, then random
    ones; the inclination and gravity change from call to call (Sensors caches per alpha, g)."""
    cases = [(a, y, 36.5, G) for a in EDGE_ALPHAS for y in EDGE_ANGLES]
    # NaN in: asin's argument is clamped as max(-1, min(1, t)), which maps NaN to 1
    cases += [(a, math.nan, 36.5, G) for a in (0.0, 0.5 * PI, PI)]
    cases += [(math.nan, y, 36.5, G) for y in (0.0, 0.5 * PI, -PI)]
    for _ in range(3000):
        alpha = float(rng.uniform(0.0, PI))
        yaw = float(rng.uniform(-4 * PI, 4 * PI))
        f_va = float(rng.choice([0.0, -3.0, float(rng.uniform(0, 120))]))
        g = float(rng.choice([G, 1.62, 0.0, float(rng.uniform(1, 30))]))
        cases.append((alpha, yaw, f_va, g))
    rng.shuffle(cases)
    return cases


@pytest.mark.parametrize("enabled", [False, True])
def test_sensor_read_is_the_composition_of_imu_angles_load_cells_and_g2(enabled):
    """``Sensors.read`` inlines ``imu_angles``, ``load_cell_reading`` and ``g2_calibration``
    (claimed: the same float operations in the same order): bit for bit against their
    composition, the load cells seeing the true angles recovered as ``measured - noise`` (what
    the code computes). Without noise that is the true angles exactly; with noise they are the
    true angles to an ulp, so the load-cell force against the truly true angles is checked to
    1e-12 of the forces involved. Complements
    ``tests/physics/test_adhesion.py::test_sensor_reading_is_the_composition_of_the_documented_functions``
    (5 inclinations x 6 yaws) with ~5,000 cases incl. alpha = 0, pi/2, pi and their neighbours,
    yaw at +-pi, g = 0, NaN alpha or yaw, and alpha/g changing between calls."""
    robot = RobotConfig()
    m_edf = robot.edf_mass
    # the white-noise core: no latency, no vibration (tests/physics/test_fidelity.py has them)
    white = SensorConfig(mocap_latency=0.0, imu_vibration=0.0, gyro_vibration=0.0,
                         load_cell_vibration=0.0, tether_bias=0.0)
    sensors = Sensors(white, robot, np.random.default_rng(7), enabled=enabled)
    twin = np.random.default_rng(7)
    sigma = sensors.sigma.tolist()
    worst = 0.0
    for alpha, yaw, f_va, g in _sensor_cases(np.random.default_rng(303)):
        r = sensors.read(0.25, -0.4, yaw, 0.07, alpha, f_va, g)
        n = ([float(v) * s for v, s in zip(twin.standard_normal(7).tolist(), sigma, strict=True)]
             if enabled else [0.0] * 7)
        true_phi, true_theta = imu_angles(alpha, yaw)
        phi, theta = true_phi + n[4], true_theta + n[5]
        f_s = load_cell_reading(f_va, m_edf, phi - n[4], theta - n[5], n[6], g)
        got = (r.phi, r.theta, r.load_cells, r.f_va, r.cos_phi, r.cos_theta)
        want = (phi, theta, f_s, g2_calibration(f_s, m_edf, phi, theta, g),
                math.cos(phi), math.cos(theta))
        assert first_mismatch(got, want) is None, (alpha, yaw, f_va, g, first_mismatch(got, want))
        assert (r.x, r.y, r.yaw_rate) == (0.25 + n[0], -0.4 + n[1], 0.07 + n[3])
        assert same(r.yaw, math.remainder(yaw + n[2], 2 * PI))
        f_s_true = load_cell_reading(f_va, m_edf, true_phi, true_theta, n[6], g)
        if not enabled:
            assert same(r.load_cells, f_s_true)
        if math.isfinite(f_s_true):
            scale = abs(f_va) + m_edf * abs(g) + abs(n[6]) + 1e-300
            worst = max(worst, abs(r.load_cells - f_s_true) / scale)
    assert worst <= 1e-12, worst


# --------------------------------------------------------------------------- steady_throttle
EDF_CONFIGS = [EDFConfig(), EDFConfig(f_max=1e-3, exponent=0.1), EDFConfig(f_max=5e5, exponent=5.0),
               EDFConfig(f_max=33.3, exponent=1.0), EDFConfig(f_max=70.0, exponent=2.7)]


def _forces(rng: np.random.Generator, f_max: float) -> list[float]:
    """Forces around [0, f_max]: 0, -0, the ends and their neighbours, tiny, infinite, NaN, and
    random ones from -0.2 f_max to 1.2 f_max [N]."""
    edge = [0.0, -0.0, 5e-324, 1e-300, -1e-300, f_max, math.nextafter(f_max, 0.0),
            math.nextafter(f_max, math.inf), 2 * f_max, -f_max, math.inf, -math.inf, math.nan]
    return edge + [float(v) for v in rng.uniform(-0.2 * f_max, 1.2 * f_max, 400)]


@pytest.mark.parametrize("edf", EDF_CONFIGS, ids=lambda c: f"fmax{c.f_max:g}-exp{c.exponent:g}")
def test_adhesion_feedforward_is_steady_throttle(edf):
    """``AdhesionController.__call__`` inlines ``steady_throttle(f_ref, edf)`` for its
    feed-forward (claimed: the same operations, NaN included): the PI limits it sets,
    ``[-ff, 1 - ff]``, are bit for bit those of ``steady_throttle``; with zero PI gains the
    output is the feed-forward itself (finite f_ref). Without feed-forward, ff = 0."""
    rng = np.random.default_rng(404)
    dt = 0.02
    ctrl = AdhesionController(AdhesionControlConfig(feedforward=True), edf, dt)
    bare = AdhesionController(AdhesionControlConfig(kp=0.0, ki=0.0, feedforward=True), edf, dt)
    off = AdhesionController(AdhesionControlConfig(feedforward=False), edf, dt)
    for f_ref in _forces(rng, edf.f_max):
        ff = steady_throttle(f_ref, edf)
        assert ctrl.feedforward(f_ref) == ff
        ctrl(float(rng.uniform(0, edf.f_max)), f_ref)
        assert same(-ctrl.pi.u_min, ff) and same(ctrl.pi.u_max, 1.0 - ff), (f_ref, ff)
        if math.isfinite(f_ref):
            assert bare(f_ref, f_ref) == ff, f_ref  # e_F = 0, no PI contribution
        off(20.0, f_ref)
        assert (off.pi.u_min, off.pi.u_max) == (0.0, 1.0)


@pytest.mark.parametrize("edf", EDF_CONFIGS, ids=lambda c: f"fmax{c.f_max:g}-exp{c.exponent:g}")
@pytest.mark.parametrize("dt", [0.002, 0.0007])
def test_edf_step_is_the_clamped_steady_force_through_delay_and_lag(edf, dt):
    """``EDF.step`` inlines the throttle clamp ``min(1, max(0, T))`` and the steady-state curve
    ``steady_force`` (the inverse of ``steady_throttle``): bit for bit against a reference
    stepper built from ``EDF.steady_force`` and the documented delay and exact first-order
    lag, over random, out-of-range, infinite and NaN throttle commands."""
    rng = np.random.default_rng(505)
    fan = EDF(edf, dt)
    n_delay = int(round(edf.delay / dt))
    lag = 1.0 - math.exp(-dt / edf.tau) if edf.tau > 0 else 1.0
    commands = [0.0, -0.0, 1.0, math.nextafter(1.0, 0.0), math.nextafter(1.0, 2.0), -1e-300,
                5e-324, 2.0, -3.0, math.inf, -math.inf, math.nan, 0.64]
    commands += [float(v) for v in rng.uniform(-0.3, 1.3, 2000)]
    for t0 in (0.0, 0.64, 1.0):
        fan.reset(t0)
        queue = deque([min(1.0, max(0.0, t0))] * (n_delay + 1), maxlen=n_delay + 1)
        force = fan.steady_force(t0)
        for cmd in commands:
            t = min(1.0, max(0.0, cmd))  # NaN -> 0.0, like the inlined clamp
            queue.append(t)
            force = force + (fan.steady_force(queue[0]) - force) * lag
            assert fan.step(cmd) == force, (t0, cmd)
            assert fan.throttle == t and fan.force == force


@pytest.mark.parametrize("edf", EDF_CONFIGS, ids=lambda c: f"fmax{c.f_max:g}-exp{c.exponent:g}")
def test_edf_holds_the_force_of_steady_throttle(edf):
    """The inverse pair: a fan without lag and delay, commanded ``steady_throttle(F)`` (=
    ``EDF.throttle_for``), produces F for F in [0, f_max] to 1e-12 relative (the round trip
    ``(F/f_max)**(1/e)**e`` rounds twice); beyond f_max it saturates at f_max exactly."""
    fan = EDF(EDFConfig(f_max=edf.f_max, exponent=edf.exponent, tau=0.0, delay=0.0), 0.002)
    rng = np.random.default_rng(606)
    forces = [0.0, 5e-324 * 2**60, 1e-9 * edf.f_max, edf.f_max, math.nextafter(edf.f_max, 0.0)]
    forces += [float(v) for v in rng.uniform(0.0, edf.f_max, 500)]
    for f in forces:
        assert fan.throttle_for(f) == steady_throttle(f, fan.cfg)
        fan.reset(0.0)  # from 0 N the lag-free step lands on the target exactly
        assert fan.step(fan.throttle_for(f)) == pytest.approx(f, rel=1e-12, abs=1e-300)
    for f in (math.nextafter(edf.f_max, math.inf), 2 * edf.f_max, math.inf):
        fan.reset(0.0)
        assert fan.step(fan.throttle_for(f)) == edf.f_max


# --------------------------------------------------------------------------- catenary Newton
def reference_catenary_parameter(h: float, v: float, length: float,
                                 u_start: float = 0.0) -> float:
    """``catenary_parameter`` with ``_log_sinhc`` and ``langevin`` called, not inlined (its
    start values and Newton safeguards as documented there)."""
    q = math.sqrt(max(0.0, length * length - v * v))
    rm1 = (length * length - v * v - h * h) / (h * (q + h))
    target = math.log1p(rm1)
    if u_start > 0.0:
        u = u_start
    elif rm1 < 1.0:
        u = math.sqrt(6.0 * rm1)
    else:
        u = target + math.log(2.0 * max(1.0, target))
        u = target + math.log(2.0 * u)
    for _ in range(TL.NEWTON_ITERATIONS):
        step = (TL._log_sinhc(u) - target) / TL.langevin(u)
        u_new = u - step
        if u_new <= 0.0:
            u_new = 0.5 * u
        if abs(u_new - u) <= TL.NEWTON_TOL * u:
            return u_new
        u = u_new
    return u


def _cables(rng: np.random.Generator) -> list[tuple[float, float, float]]:
    """``(h, v, length)`` with ``h > 0`` and ``h^2 + v^2 < length^2``: nearly taut (u -> 0,
    the series branch), the vertical U-loop limit (h -> 0, u large), slack, uphill and
    downhill, and random cables of 1 cm to 30 m."""
    out = []
    for length in (0.01, 1.0, 3.0, 30.0):
        for frac_v in (0.0, 0.3, -0.7, 0.999):
            v = frac_v * length
            room = math.sqrt(length * length - v * v)
            for frac_h in (1e-12, 1e-9, 1e-6, 1e-3, 0.1, 0.5, 0.9, 0.99, 0.999, 0.999999,
                           1 - 1e-9, 1 - 1e-12):
                out.append((frac_h * room, v, length))
    for _ in range(1500):
        length = float(10 ** rng.uniform(-2, 1.5))
        v = float(rng.uniform(-0.99, 0.99)) * length
        room = math.sqrt(length * length - v * v)
        frac = float(rng.choice([rng.uniform(0.001, 0.999), 1 - 10 ** rng.uniform(-12, -2),
                                 10 ** rng.uniform(-9, -3)]))
        out.append((frac * room, v, length))
    return out


def test_catenary_newton_is_the_one_with_log_sinhc_and_langevin():
    """``catenary_parameter`` inlines ``_log_sinhc`` and ``langevin`` in its Newton loop
    (claimed: the same operations, in the same order): bit for bit against the loop that calls
    them, cold-started and warm-started (at the solution, 10 % off, far off), u from ~1e-6
    (nearly taut) to ~30 (U-loop), both sides of the series switch ``SERIES_U``."""
    rng = np.random.default_rng(707)
    us = []
    for h, v, length in _cables(rng):
        u0 = TL.catenary_parameter(h, v, length)
        assert same(u0, reference_catenary_parameter(h, v, length)), (h, v, length)
        for start in (u0, 1.1 * u0, 0.9 * u0, 1e-8, TL.SERIES_U, math.nextafter(TL.SERIES_U, 0),
                      50.0):
            got = TL.catenary_parameter(h, v, length, start)
            want = reference_catenary_parameter(h, v, length, start)
            assert same(got, want), (h, v, length, start, got, want)
        us.append(u0)
    assert min(us) < 1e-5 and max(us) > 20.0  # both extremes were reached
    assert any(u < TL.SERIES_U for u in us) and any(u > TL.SERIES_U for u in us)


def test_log_sinhc_and_langevin_are_the_maths_they_document():
    """The reference functions themselves against 50-digit ``mpmath``: ``_log_sinhc(u) =
    ln(sinh(u)/u)`` and ``langevin(u) = coth(u) - 1/u`` for u from 1e-10 to 700 and at the
    series switch. Relative error <= 5e-12 for ``_log_sinhc`` (its closed form just above
    ``SERIES_U`` = 0.05 cancels ~4 digits: measured 2.25e-12 there, <= 7e-16 below 0.05 and
    above 1) and <= 1e-12 for ``langevin`` (measured 2.5e-13 just above the switch);
    ``langevin(inf) = 1``."""
    mpmath.mp.dps = 50
    us = [1e-10, 1e-6, 1e-3, 0.01, 0.049, math.nextafter(TL.SERIES_U, 0.0), TL.SERIES_U,
          math.nextafter(TL.SERIES_U, 1.0), 0.051, 0.07, 0.1, 0.5, 1.0, 5.0, 18.0, 20.0, 40.0,
          300.0, 700.0]
    us += [float(v) for v in 10 ** np.random.default_rng(808).uniform(-10, 2.8, 400)]
    worst_log, worst_lang = 0.0, 0.0
    for u in us:
        mu = mpmath.mpf(u)
        exact_log = float(mpmath.log(mpmath.sinh(mu) / mu))
        exact_lang = float(mpmath.coth(mu) - 1 / mu)
        worst_log = max(worst_log, abs(TL._log_sinhc(u) - exact_log) / exact_log)
        worst_lang = max(worst_lang, abs(TL.langevin(u) - exact_lang) / exact_lang)
    assert worst_log <= 5e-12, worst_log
    assert worst_lang <= 1e-12, worst_lang
    assert TL.langevin(math.inf) == 1.0


# --------------------------------------------------------------------------- episode
def reference_heading_error(x, y, yaw, rx, ry, dist):
    """SPEC §6 Eq. 3-5 with :func:`observation.wrap`: the bearing error, shifted by pi when
    beyond pi/2 (driving backwards), 0 on p_ref."""
    if dist < 1e-9:
        return 0.0
    e = O.wrap(math.atan2(ry - y, rx - x) - yaw)
    if abs(e) > PI / 2:
        e -= math.copysign(PI, e)
    return e


def test_heading_error_inlines_wrap():
    """``episode.heading_error`` inlines ``observation.wrap``: bit for bit against the
    function that calls it, for bearings of exactly +-pi (p_ref straight behind, with +0 and
    -0 offsets), +-pi/2, yaws at +-pi and many turns, and random poses; 0 on p_ref."""
    rng = np.random.default_rng(909)
    cases = []
    for yaw in EDGE_ANGLES:
        for rx, ry in ((1.0, 0.0), (-1.0, 0.0), (-1.0, -0.0), (0.0, 1.0), (0.0, -1.0),
                       (1.0, 1.0), (-1.0, 1e-300), (-1.0, -1e-300), (0.0, 0.0), (1e-10, 0.0)):
            cases.append((0.0, 0.0, yaw, rx, ry))
    for _ in range(5000):
        x, y, rx, ry = (float(v) for v in rng.normal(0, 1, 4))
        cases.append((x, y, float(rng.uniform(-5 * PI, 5 * PI)), rx, ry))
    for x, y, yaw, rx, ry in cases:
        dist = math.hypot(rx - x, ry - y)
        got = heading_error(x, y, yaw, rx, ry, dist)
        assert same(got, reference_heading_error(x, y, yaw, rx, ry, dist)), (x, y, yaw, rx, ry)
        assert -PI / 2 <= got <= PI / 2


def test_step_info_speed_is_forward_speed():
    """``step_info``'s ``"speed"`` inlines ``Robot.forward_speed()`` on the state read by
    ``Robot.state``: bit for bit, for headings at +-pi, +-pi/2, many turns and random, and
    velocities zero, along, across and random."""
    world = World(PhysicsConfig(), Surface(0.5 * PI))
    world.reset((0.0, 0.0), 0.0, 0.5)
    task = _synthetic_task()
    body = world.robot.body
    rng = np.random.default_rng(1010)
    velocities = [(0.0, 0.0), (-0.0, 0.0), (0.06, 0.0), (0.0, -0.06), (1e-300, -1e-300),
                  (3.0, 4.0)]
    velocities += [tuple(float(v) for v in rng.normal(0, 0.1, 2)) for _ in range(100)]
    angles = list(EDGE_ANGLES) + [float(v) for v in rng.uniform(-20, 20, 30)]
    for angle in angles:
        for vx, vy in velocities:
            body.angle = angle
            body.velocity = (vx, vy)
            state = world.robot.state()
            step = StepState(state, 0.2, 0.2, 0.0, 0.0, 0.0, 0.0, 0, 36.0, 40.0, 0.5)
            info = step_info(world, task, step, {})
            assert info["speed"] == world.robot.forward_speed(), (angle, vx, vy)


# --------------------------------------------------------------------------- step_reward
def test_step_reward_is_the_weighted_sum_of_its_terms():
    """``step_reward`` writes ``weighted_sum`` out (the weights unpacked in the order of
    ``TERMS``): bit for bit, for random errors, gains, actions, throttles, reasons and
    weights, with and without the weights passed in."""
    from vortex_env.config import RewardConfig
    from vortex_env.envs.reward import TERMS, reward_weights, step_reward, weighted_sum
    from vortex_env.envs.step_state import StepState

    rng = np.random.default_rng(1111)
    reasons = (None, "completed", "lost_path", "numerical", "detached")
    for i in range(2000):
        cfg = RewardConfig(**{k: float(rng.uniform(0, 100)) for k in TERMS})
        n = 3 if i % 3 == 0 else 2
        action = [float(v) for v in rng.uniform(-1, 1, n)]
        prev = [float(v) for v in rng.uniform(-1, 1, n)]
        errors = rng.exponential(0.05, 3).tolist()
        if i % 50 == 0:
            errors = [math.nan] * 3
        step = StepState((0.0,) * 6, 0.0, 0.0, errors[0], errors[1] * 30, errors[2], 0.0, i,
                         0.0, 0.0, float(rng.uniform(0, 1)), bool(i % 2),
                         float(rng.uniform(0, 0.01)), float(rng.uniform(0, 0.01)), action, prev,
                         reasons[i % len(reasons)])
        reward, terms = step_reward(step, cfg, 2.25)
        assert same(reward, weighted_sum(terms, cfg)), i
        again, _ = step_reward(step, cfg, 2.25, reward_weights(cfg))
        assert same(again, reward), i
