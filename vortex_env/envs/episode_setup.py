"""How ``reset`` builds an episode: the start pose, the episode's physics, a fresh world, the
sensors and the adhesion controller, and the constants of the episode's steps.

One function, :func:`new_episode`, called by
:meth:`~vortex_env.envs.climb_env.VortexClimbEnv.reset` after reseeding; every random draw comes
from the env's ``np_random``, in a fixed order (the start point, the physical parameters, the
start jitter, then the world's and the sensors' own draws), so that ``reset(seed=s)`` gives the
same episode bit for bit. SI units throughout.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from vortex_env.config import PhysicsConfig
from vortex_env.control.adhesion import AdhesionController
from vortex_env.envs.episode import speed_limit
from vortex_env.envs.randomize import sample_physics
from vortex_env.envs.reward import reward_weights
from vortex_env.envs.start import StartSpec, draw_start
from vortex_env.envs.step_state import EpisodeConstants
from vortex_env.envs.surfaces import LocalTiltSensors, make_surface
from vortex_env.physics.adhesion import critical_force, reference_force
from vortex_env.physics.sensors import Sensors
from vortex_env.physics.tether import make_tether
from vortex_env.physics.world import World

if TYPE_CHECKING:  # type hints only: the env imports this module
    from vortex_env.envs.climb_env import VortexClimbEnv


class NewEpisode(NamedTuple):
    """The parts of a new episode, as :func:`new_episode` made them."""

    physics: PhysicsConfig  # the episode's physics: the env's, randomised if asked
    randomized: dict[str, Any]  # the sampled values (empty without randomisation)
    start_index: int  # p_ref's first trajectory point [-]
    yaw0: float  # the robot's yaw at the start [rad]
    world: World  # a fresh world, reset (and held for the spin-up)
    sensors: Sensors | LocalTiltSensors  # the robot's sensors
    adhesion: AdhesionController  # the onboard adhesion PI, reset
    throttle0: float  # the throttle at the start [0-1]
    f_ref0: float  # F_ref at the start pose [N]
    constants: EpisodeConstants  # what the episode's steps need


def new_episode(env: VortexClimbEnv, start: StartSpec | None,
                rng: np.random.Generator) -> NewEpisode:
    """The next episode of ``env`` (its scenario, configs, task and layout), started at its
    first waypoint or at ``start`` (a reset's start option), with draws from ``rng``."""
    sc, nominal = env.scenario, env.physics_cfg
    cfg, randomized = nominal, {}
    x0, y0, yaw0 = env.start_pose
    k0 = 0  # p_ref's first index
    if start is not None:  # reference-state initialisation: part-way along the path
        k0, (x0, y0, yaw0) = draw_start(env.task, start, rng)
    if sc.randomize:
        cfg, randomized = sample_physics(cfg, env.randomization_cfg, rng)
        r = env.randomization_cfg
        x0 += float(rng.uniform(-r.start_position, r.start_position))
        y0 += float(rng.uniform(-r.start_position, r.start_position))
        yaw0 += float(rng.uniform(-r.start_yaw, r.start_yaw))
    surface = make_surface(sc, cfg.sim.gravity)  # the flat panel, or a cylinder
    tether = make_tether(sc.tether, cfg.tether, anchor=env.tether_anchor,
                         length=env.tether_length)
    # a fresh world each episode: no solver warm-start or contact state leaks between episodes
    world = World(cfg, surface, obstacles=sc.obstacles, tether=tether, rng=rng, panel=env.panel)
    f_ref0 = reference_force(
        critical_force(nominal.robot.mass, nominal.robot.mu_static,
                       surface.inclination_at(x0, y0), nominal.sim.gravity), env.k_comp)
    spinup = cfg.edf.spinup_hold
    # at rest, to be spun up while the robot is held; else spun up before the episode
    throttle0 = 0.0 if spinup > 0.0 else world.edf.throttle_for(f_ref0)
    world.reset((x0, y0), yaw0, throttle0)
    if spinup > 0.0:
        world.hold(spinup)
    sensors = Sensors(cfg.sensors, cfg.robot, rng, enabled=sc.noise,
                      control_dt=cfg.sim.control_dt)
    adhesion = AdhesionController(nominal.adhesion_control, nominal.edf, cfg.sim.control_dt)
    adhesion.reset(f_ref0, throttle0)
    constants = EpisodeConstants(
        agent_throttle=sc.adhesion == "agent", alpha=sc.alpha, gravity=cfg.sim.gravity,
        control_dt=cfg.sim.control_dt,
        f_ref_model=(nominal.robot.mass, nominal.robot.mu_static, nominal.sim.gravity,
                     env.k_comp),
        speed_limit=speed_limit(cfg.robot.max_wheel_speed, cfg.sim.gravity, env.panel),
        hold_steps=world.held_steps,
        # the EDF's electrical power ~ throttle**(curve exponent * power exponent)
        power_exponent=cfg.edf.exponent * cfg.edf.power_exponent,
        has_tether=world.tether.name != "none",
        progress_den=max(1, env.task.n - 1), reward_weights=reward_weights(env.reward_cfg),
        panel=env.panel, tether_cfg=cfg.tether, task_cfg=env.task_cfg)
    return NewEpisode(physics=cfg, randomized=randomized, start_index=k0, yaw0=yaw0,
                      world=world,
                      sensors=LocalTiltSensors.wrap(sensors, surface),  # a cylinder's tilt
                      adhesion=adhesion, throttle0=throttle0, f_ref0=f_ref0,
                      constants=constants)
