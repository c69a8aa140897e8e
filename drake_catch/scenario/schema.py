"""The whole scenario: every section, the object it throws, and its validation.

Each section is its own dataclass in its own module and checks its own values
(`validate(where, key)`); what spans sections (an object's defaults, a pipeline's
names) is checked here.
"""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.
from dataclasses import dataclass, field

from drake_catch.registry import PREDICTORS, localizer_choices
from drake_catch.scenario.control import ControllerConfig, DiffIkConfig, JointControlConfig
from drake_catch.scenario.errors import ScenarioError, require, require_choice
from drake_catch.scenario.judge import JudgeConfig
from drake_catch.scenario.objects import OBJECTS
from drake_catch.scenario.perception import PerceptionConfig
from drake_catch.scenario.prediction import PredictorConfig
from drake_catch.scenario.robot import RobotConfig
from drake_catch.scenario.sensors import DepthCameraConfig, RadarConfig, _side_camera
from drake_catch.scenario.simulation import PlaybackConfig, SimulationConfig
from drake_catch.scenario.throw import AerodynamicsConfig, ThrowConfig


@dataclass
class Scenario:
    """A whole catching experiment. An empty YAML file gives the paper's set-up."""

    @classmethod
    def for_object(cls, name: str) -> "Scenario":
        """The defaults with `name` thrown, and that object's drag, colour and size."""
        scenario = cls()
        apply_object(scenario, name)
        return scenario

    seed: int = 0
    throw: ThrowConfig = field(default_factory=ThrowConfig)
    aerodynamics: AerodynamicsConfig = field(default_factory=AerodynamicsConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    diff_ik: DiffIkConfig = field(default_factory=DiffIkConfig)
    joint_control: JointControlConfig = field(default_factory=JointControlConfig)
    predictor: PredictorConfig = field(default_factory=PredictorConfig)
    camera: DepthCameraConfig = field(default_factory=DepthCameraConfig)
    # Used when perception.side_camera is on.
    side_camera: DepthCameraConfig = field(default_factory=_side_camera)
    radar: RadarConfig = field(default_factory=RadarConfig)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    judge: JudgeConfig = field(default_factory=JudgeConfig)
    simulation: SimulationConfig = field(default_factory=SimulationConfig)
    playback: PlaybackConfig = field(default_factory=PlaybackConfig)





def resolve_localizer(scenario: "Scenario") -> str:
    """perception.localizer, with "auto" resolved: colour for track predictors."""
    if scenario.perception.localizer != "auto":
        return scenario.perception.localizer
    name = scenario.predictor.name
    return "colour" if name in PREDICTORS and PREDICTORS[name].needs_track else "none"


# The scenario keys an object sets, and the ThrownObject field each one takes.
OBJECT_DEPENDENT_KEYS = {
    "aerodynamics.drag_coefficient": "drag_coefficient",
    "aerodynamics.reference_area_m2": "reference_area_m2",
    "perception.hsv_lower": "hsv_lower",
    "perception.hsv_upper": "hsv_upper",
    "predictor.ekf.camera_surface_offset_m": "camera_surface_offset_m",
}


def _section_and_key(scenario: Scenario, dotted: str):
    *path, key = dotted.split(".")
    section = scenario
    for part in path:
        section = getattr(section, part)
    return section, key


def apply_object(scenario: Scenario, name: str, where: str = "scenario") -> None:
    """Throws `name`, with its drag, colour range and surface offset (scenario/objects.py)."""
    require_choice(name, tuple(OBJECTS), where, "throw.object")
    thrown = OBJECTS[name]
    scenario.throw.object = name
    for dotted, field_name in OBJECT_DEPENDENT_KEYS.items():
        value = getattr(thrown, field_name)
        section, key = _section_and_key(scenario, dotted)
        setattr(section, key, list(value) if isinstance(value, tuple) else value)


def _object_values(s: Scenario) -> list:
    return [getattr(*_section_and_key(s, dotted)) for dotted in OBJECT_DEPENDENT_KEYS]



def validate_scenario(s: Scenario, where: str = "scenario") -> None:
    """Checks ranges the YAML types cannot express, section by section; ScenarioError."""
    require(s.seed >= 0, where, "seed", "a non-negative integer", s.seed)
    s.throw.validate(where, "throw")
    s.aerodynamics.validate(where, "aerodynamics")
    s.robot.validate(where, "robot")
    s.controller.validate(where, "controller")
    s.diff_ik.validate(where, "diff_ik")
    s.joint_control.validate(where, "joint_control")
    s.predictor.validate(where, "predictor", PREDICTORS.names())
    s.perception.validate(where, "perception", localizer_choices())
    s.camera.validate(where, "camera")
    s.side_camera.validate(where, "side_camera")
    s.radar.validate(where, "radar")
    s.judge.validate(where, "judge")
    s.simulation.validate(where, "simulation")
    s.playback.validate(where, "playback")
    require_choice(s.throw.object, tuple(OBJECTS), where, "throw.object")
    if s.throw.object != "piglet" and _object_values(s) == _object_values(Scenario()):
        raise ScenarioError(
            f"{where}: throw.object is {s.throw.object!r} but {', '.join(OBJECT_DEPENDENT_KEYS)} "
            "are still Piglet's; build it with Scenario.for_object or apply_object")
