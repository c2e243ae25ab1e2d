"""Print the measured value of each physical check (docs/SPEC.md §2-3) beside its target.

    python benchmarks/physics_checks.py
"""

from __future__ import annotations

import math

import numpy as np

from vortex_env.config import G, PhysicsConfig
from vortex_env.physics.adhesion import EDF, critical_force, g2_calibration, load_cell_reading
from vortex_env.physics.surface import Surface, imu_angles
from vortex_env.physics.world import World

CFG = PhysicsConfig()
R = CFG.robot
DT = CFG.sim.control_dt


def world(incl: float, force: float, yaw: float = 0.0):
    w = World(CFG, Surface.from_degrees(incl))
    thr = w.edf.throttle_for(force)
    w.reset((0.0, 0.0), yaw, thr)
    return w, thr


def main() -> None:
    rows = []
    m, mu = R.mass, R.mu_static
    rows.append(("F_c ceiling [N]", critical_force(m, mu, math.pi), f"m g = {m * G:.3f}"))
    wall = critical_force(m, mu, math.pi / 2)
    rows.append(("F_c wall [N]", wall, f"m g / mu = {m * G / mu:.3f}"))
    rows.append(("F_c floor [N]", critical_force(m, mu, 0.0), "0"))
    fc = critical_force(m, mu, math.pi / 2)
    w, thr = world(90, 1.2 * fc)
    for _ in range(int(10 / DT)):
        w.step(0, 0, thr)
    rows.append(("wall hold 1.2 F_c, drift over 10 s [mm]", 1000 * math.hypot(*w.robot.position),
                 "< 1"))
    w, thr = world(90, 0.8 * fc)
    ys = []
    for _ in range(25):
        w.step(0, 0, thr)
        ys.append(w.robot.position[1])
    t = DT * np.arange(1, 26)
    acc = -2 * np.polyfit(t[5:], np.array(ys)[5:], 2)[0]
    rows.append(("wall slide 0.8 F_c, acceleration [m/s^2]", acc,
                 f"g - mu_k N / m = {G - R.mu_kinetic * 0.8 * fc / m:.4f} (3 %)"))
    w, _ = world(180, 1.66 * critical_force(m, mu, math.pi))
    tt = 0.0
    while not w.detached and tt < 1.0:
        w.step(0, 0, 0.0)
        tt += DT
    rows.append(("ceiling throttle 0, time to detach [s]", tt, "< 1"))
    w, _ = world(0, 0.0)
    frac = 0.06 / R.max_wheel_speed
    for _ in range(int(1 / DT)):
        w.step(frac, frac, 0.0)
    rows.append(("floor 0.06 m/s after 1 s, speed [m/s]", w.robot.forward_speed(), "0.06 (2 %)"))
    rows.append(("floor straight, heading drift [mrad]", 1000 * abs(w.robot.yaw), "< 1"))
    w, _ = world(0, 0.0)
    for _ in range(int(1 / DT)):
        w.step(-frac, frac, 0.0)
    ratio = w.robot.body.angular_velocity / (0.12 / (2 * R.wheel_b))
    rows.append(("spin in place, yaw rate / kinematic [-]", ratio,
                 f"1 / (1 + (a/b)^2) = {1 / (1 + (R.wheel_a / R.wheel_b) ** 2):.4f} (5 %)"))
    edf = EDF(CFG.edf, CFG.sim.physics_dt)
    final = CFG.edf.f_max * 0.64**CFG.edf.exponent
    forces = [edf.step(0.64) for _ in range(int(1.0 / CFG.sim.physics_dt))]
    times = CFG.sim.physics_dt * np.arange(1, len(forces) + 1)
    t63 = times[np.argmax(np.array(forces) >= (1 - math.exp(-1)) * final)]
    rows.append(("EDF 0 -> 64 %, time to 63 % [s]", t63,
                 f"delay + tau = {CFG.edf.delay + CFG.edf.tau:.3f} (10 %)"))
    rows.append(("EDF 64 % final force [N]", forces[-1], "≈ 36"))
    rng = np.random.default_rng(0)
    errs = []
    for _ in range(1000):
        phi, theta = imu_angles(math.pi, rng.uniform(-math.pi, math.pi))
        f_s = load_cell_reading(36.0, R.edf_mass, phi, theta, rng.normal(0, 0.4))
        errs.append(abs(g2_calibration(f_s, R.edf_mass, phi, theta) - 36.0))
    rows.append(("G2 recovery, readings within 3 sigma (1.2 N) [-]",
                 float(np.mean(np.array(errs) < 3 * 0.4)), "0.997 for Gaussian noise"))
    width = max(len(r[0]) for r in rows)
    for name, value, target in rows:
        print(f"{name:<{width}}  {value:10.4f}   target {target}")


if __name__ == "__main__":
    main()
