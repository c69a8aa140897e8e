"""The scenario: every parameter of a catching experiment, as a dataclass tree.

Loaded from YAML with `pydrake.common.yaml.yaml_load_typed`; every key has a default,
so an empty file is the paper's set-up. Positions are in the paper frame
(drake_catch.frames), all units SI. Each default names its source (docs/sources.md).

One module per section (throw, robot, control, prediction, sensors, perception, judge,
simulation), each validating itself; `schema` holds the whole tree and what spans
sections, `loading` reads and writes YAML, `objects` is the catalogue of throwable
objects. This package is the base every other layer reads its configuration from.
"""

from drake_catch.scenario.control import (
    CONTROLLER_APPROACHES,
    MAX_CUSHION_DISTANCE_M,
    ControllerConfig,
    CushionConfig,
    DiffIkConfig,
    JointControlConfig,
)
from drake_catch.scenario.errors import ScenarioError
from drake_catch.scenario.hardware import PandaGuardConfig
from drake_catch.scenario.judge import CollisionBehaviorConfig, JudgeConfig
from drake_catch.scenario.loading import (
    check_schema,
    check_value,
    dump_scenario,
    load_guard_config,
    load_scenario,
    scenario_from_text,
)
from drake_catch.scenario.perception import PerceptionConfig
from drake_catch.scenario.prediction import (
    LATENCY_PRESETS,
    PUBLISH_POLICIES,
    EkfConfig,
    LatencyConfig,
    PredictorConfig,
)
from drake_catch.scenario.robot import (
    BASKET_MOUNTS,
    BASKET_PADS,
    FRANKA_MAX_ACCELERATION_M_S2,
    MEMORY_FOAM_PAD,
    POSTURES,
    SPRUNG_MOVING_MASS_KG,
    BasketMountConfig,
    FoamPadSpec,
    RobotConfig,
    min_mount_preload_n,
    sprung_moving_mass_kg,
)
from drake_catch.scenario.schema import (
    OBJECT_DEPENDENT_KEYS,
    Scenario,
    apply_object,
    resolve_localizer,
    validate_scenario,
)
from drake_catch.scenario.sensors import (
    MAX_CALIBRATION_ANGLE_DEG,
    MAX_CALIBRATION_OFFSET_M,
    CalibrationErrorConfig,
    DepthCameraConfig,
    RadarConfig,
)
from drake_catch.scenario.simulation import (
    CONTACT_APPROXIMATIONS,
    PlaybackConfig,
    SimulationConfig,
)
from drake_catch.scenario.throw import (
    MAX_DISTANCE_M,
    MIN_DISTANCE_M,
    AerodynamicsConfig,
    FlightTimeQuantiles,
    ThrowConfig,
    validate_distance,
)

__all__ = [
    "BASKET_MOUNTS", "BASKET_PADS", "CONTACT_APPROXIMATIONS",
    "CONTROLLER_APPROACHES", "FRANKA_MAX_ACCELERATION_M_S2", "LATENCY_PRESETS",
    "MAX_CALIBRATION_ANGLE_DEG", "MAX_CALIBRATION_OFFSET_M", "MAX_CUSHION_DISTANCE_M",
    "MAX_DISTANCE_M", "MEMORY_FOAM_PAD", "MIN_DISTANCE_M", "OBJECT_DEPENDENT_KEYS",
    "POSTURES", "PUBLISH_POLICIES", "SPRUNG_MOVING_MASS_KG",
    "AerodynamicsConfig", "BasketMountConfig", "CalibrationErrorConfig", "CollisionBehaviorConfig",
    "ControllerConfig", "CushionConfig", "DepthCameraConfig", "DiffIkConfig", "EkfConfig",
    "FlightTimeQuantiles", "FoamPadSpec", "JointControlConfig", "JudgeConfig", "LatencyConfig",
    "PandaGuardConfig",
    "PerceptionConfig", "PlaybackConfig", "PredictorConfig", "RadarConfig", "RobotConfig",
    "Scenario", "ScenarioError", "SimulationConfig", "ThrowConfig", "apply_object",
    "check_schema", "check_value", "dump_scenario", "load_guard_config", "load_scenario",
    "min_mount_preload_n",
    "resolve_localizer", "scenario_from_text", "sprung_moving_mass_kg", "validate_distance",
    "validate_scenario",
]
