"""Configs: validation names the field and the range; files load with the same validation."""

import json

import numpy as np
import pytest

from vortex_env.config import PhysicsConfig, RobotConfig, SimConfig, TaskConfig, TetherConfig
from vortex_env.scenarios import SCENARIOS, ScenarioConfig


@pytest.mark.parametrize("make, field", [
    (lambda: RobotConfig(mass=-1.0), "robot.mass"),
    (lambda: RobotConfig(mu_static=0.0), "robot.mu_static"),
    (lambda: RobotConfig(mu_kinetic=0.7), "robot.mu_kinetic"),  # above mu_static
    (lambda: SimConfig(physics_dt=0.003), "sim.physics_dt"),  # does not divide 0.02 s
    (lambda: SimConfig(physics_dt=0.01), "sim.physics_dt"),  # above 5 ms
    (lambda: TetherConfig(chain_links=5), "tether.chain_links"),
    (lambda: ScenarioConfig(inclination_deg=181.0), "inclination_deg"),
    (lambda: ScenarioConfig(zeta=0.2, area_width=0.1), "zeta"),
    (lambda: ScenarioConfig(tether="rope"), "tether"),
])
def test_bad_values_name_the_field_and_range(make, field):
    with pytest.raises(ValueError, match=field.replace(".", r"\.")) as err:
        make()
    assert "allowed" in str(err.value) or "choose" in str(err.value) or "divide" in str(err.value)


@pytest.mark.parametrize("make, field, what", [
    (lambda: RobotConfig(mass="2.2"), "robot.mass", "must be a number"),  # a string, not 2.2 kg
    (lambda: RobotConfig(mass=True), "robot.mass", "must be a number"),  # not 1 kg
    (lambda: ScenarioConfig(v_scan="0.06"), "v_scan", "must be a number"),
    (lambda: SimConfig(solver_iterations=10.5), "sim.solver_iterations", "must be an integer"),
    (lambda: TetherConfig(chain_links=20.5), "tether.chain_links", "must be an integer"),
    (lambda: TaskConfig(max_advance=2.5), "task.max_advance", "must be an integer"),
    (lambda: TaskConfig(lookahead_steps=(25.7,)), "task.lookahead_steps", "must be an integer"),
    (lambda: TaskConfig(lookahead_steps=(1, 2, 3, 4)), "task.lookahead_steps", "1 to 3"),
])
def test_wrong_types_are_named_not_coerced(make, field, what):
    with pytest.raises(ValueError, match=field.replace(".", r"\.").replace("[", r"\[")) as err:
        make()
    assert what in str(err.value)


def test_no_dead_fields():  # k_comp is the scenario's; the tether pulls in the plane
    with pytest.raises(ValueError, match="unknown adhesion_control field 'k_comp'"):
        PhysicsConfig.from_dict({"adhesion_control": {"k_comp": 0.0}})
    with pytest.raises(ValueError, match="unknown tether field 'attach_height'"):
        PhysicsConfig.from_dict({"tether": {"attach_height": 0.04}})


def test_numpy_scalars_are_numbers():
    assert RobotConfig(mass=np.float32(2.21)).mass == np.float32(2.21)
    assert SimConfig(solver_iterations=np.int64(12)).solver_iterations == 12


def test_nan_is_rejected():
    with pytest.raises(ValueError, match="robot.mass"):
        RobotConfig(mass=float("nan"))


def test_from_dict_rejects_unknown_keys_with_suggestion():
    with pytest.raises(ValueError, match="did you mean 'mass'"):
        PhysicsConfig.from_dict({"robot": {"mas": 2.0}})
    with pytest.raises(ValueError, match="did you mean 'robot'"):
        PhysicsConfig.from_dict({"robt": {}})
    cfg = PhysicsConfig.from_dict({"robot": {"mass": 2.5}, "sim": {"solver_iterations": 12}})
    assert cfg.robot.mass == 2.5 and cfg.sim.solver_iterations == 12


def test_files_load_with_the_same_validation(tmp_path):
    y = tmp_path / "phys.yaml"
    y.write_text("robot:\n  mass: 2.4\nedf:\n  f_max: 80\n")
    cfg = PhysicsConfig.from_file(y)
    assert cfg.robot.mass == 2.4 and cfg.edf.f_max == 80
    j = tmp_path / "bad.json"
    j.write_text(json.dumps({"edf": {"tau": -1}}))
    with pytest.raises(ValueError, match="edf.tau"):
        PhysicsConfig.from_file(j)
    s = tmp_path / "scenario.yaml"
    s.write_text("base: wall-sawtooth\ninclination_deg: 135\narea_origin: [1.0, 2.0]\n")
    sc = ScenarioConfig.from_file(s)
    assert sc.inclination_deg == 135 and sc.area_origin == (1.0, 2.0)
    assert sc.path == SCENARIOS["wall-sawtooth"].path
    txt = tmp_path / "x.txt"
    txt.write_text("robot: {}")
    with pytest.raises(ValueError, match="suffix"):
        PhysicsConfig.from_file(txt)


def test_nested_config_types_are_named():
    import gymnasium as gym

    from vortex_env.config import AdhesionControlConfig, PhysicsConfig, RobotConfig

    for kw, match in (({"physics": {"robot": 5}}, "robot"),
                      ({"physics": {"tether": {"anchor": ("a", "b")}}}, "tether.anchor entry"),
                      ({"physics": {"tether": {"anchor": {"x": 1}}}}, "tether.anchor=.* pair"),
                      ({"physics": {"tether": {"anchor": 5}}}, "tether.anchor=5 must be")):
        with pytest.raises(ValueError, match=match):
            gym.make("vortex_env:VortexSawtooth-v0", **kw)
    with pytest.raises(ValueError, match=r"physics.sim=.* must be a SimConfig"):
        PhysicsConfig(sim=RobotConfig())
    with pytest.raises(ValueError, match="feedforward='false' must be true or false"):
        AdhesionControlConfig(feedforward="false")
    sc = gym.make("vortex_env:VortexSawtooth-v0", area_origin=np.array([0, 0])).unwrapped.scenario
    assert sc.area_origin == (0.0, 0.0) and hash(sc)  # stored as a tuple of floats
