"""DrakeCatchEnv: the catching cell as a Gymnasium environment, on Drake's DrakeGymEnv.

One episode is one throw, reproduced exactly by `reset(seed=s)` (the throw of seed s,
from the distance the CLI gives it). Each step holds the action for `time_step_s` of
simulated time. The episode ends when the catch judge decides (caught, floor, left
the basket, or its timeout). Reward: +1 on the step the judge decides "caught"; with
`shaped_reward_weight` w > 0, also -w times the basket's distance to Piglet's crossing
of the plane [m] times the step's duration [s] (the crossing from Piglet's true state
and drag: ground truth, for shaping only). Actions and observations: drake_catch.agent.

The scenario (a YAML path or a Scenario) defaults to the package's with the sensors'
pipeline (colour filter, radar, EKF). `info` has the judge's outcome once decided, the
throw's seed, and the estimate of the scenario's own predictor, so a policy can follow it.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
from pydrake.gym import DrakeGymEnv

from drake_catch.agent import ACTIONS, OBSERVATIONS, STATE_SIZE, TRACK_COLUMNS, AgentConfig
from drake_catch.cell import build_cell
from drake_catch.contracts import InterceptEstimate
from drake_catch.frames import INTERCEPTION_PLANE_Z_M, world_to_paper_point, world_to_paper_vector
from drake_catch.scenario import Scenario, load_scenario
from drake_catch.seeds import distance_for_seed
from drake_catch.world.aerodynamics import propagate_to_plane
from drake_catch.world.models import BASKET_CENTER_FRAME

_MAX_SEED = 2**31 - 1


def _choice(name: str, value: str, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise ValueError(f"DrakeCatch-v0: {name}={value!r}, expected one of "
                         f"{', '.join(allowed)}")
    return value


class DrakeCatchEnv(DrakeGymEnv):
    """The cell with an agent's action in place of the goal or the velocity law."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, scenario: str | Path | Scenario | None = None,
                 observation: str = "track", action: str = "goal",
                 shaped_reward_weight: float = 0.0, track_length: int = 32,
                 image_size_hw: tuple[int, int] = (120, 160), time_step_s: float = 0.01,
                 render_mode: str | None = None):
        _choice("observation", observation, OBSERVATIONS)
        _choice("action", action, ACTIONS)
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"DrakeCatch-v0: render_mode={render_mode!r}, expected None or "
                             "'rgb_array'")
        if not (math.isfinite(shaped_reward_weight) and shaped_reward_weight >= 0):
            raise ValueError(f"DrakeCatch-v0: shaped_reward_weight={shaped_reward_weight}, "
                             "expected a finite number >= 0")
        if not (math.isfinite(time_step_s) and time_step_s > 0):
            raise ValueError(f"DrakeCatch-v0: time_step_s={time_step_s}, expected > 0")
        if scenario is None:
            scenario = Scenario()
            scenario.predictor.name = "ekf"  # the sensors' pipeline: colour + radar + EKF
        scenario = (copy.deepcopy(scenario) if isinstance(scenario, Scenario)
                    else load_scenario(scenario))
        if observation == "image":
            scenario.camera.render_every_frame = True
        self.cell = build_cell(scenario, agent=AgentConfig(action, observation, track_length,
                                                           tuple(image_size_hw)))
        config = scenario.controller
        home = np.asarray(scenario.robot.home_xy_m, dtype=float)
        if action == "goal":
            extent = np.asarray(config.workspace_half_extent_m, dtype=float)
            action_space = gym.spaces.Box(home - extent, home + extent, dtype=np.float64)
            self._idle_action = home
        else:
            limit = config.max_speed_m_s
            action_space = gym.spaces.Box(-limit, limit, shape=(2,), dtype=np.float64)
            self._idle_action = np.zeros(2)
        if observation == "track":
            observation_space = gym.spaces.Box(-np.inf, np.inf, (track_length * TRACK_COLUMNS,),
                                               dtype=np.float64)
        elif observation == "state":
            observation_space = gym.spaces.Box(-np.inf, np.inf, (STATE_SIZE,), dtype=np.float64)
        else:
            observation_space = gym.spaces.Box(0, 255, (*image_size_hw, 3), dtype=np.uint8)
        self._shaping = float(shaped_reward_weight)
        self._seed = None
        self.metadata = dict(DrakeCatchEnv.metadata)  # DrakeGymEnv writes into it
        super().__init__(self.cell.simulator(), time_step_s, action_space, observation_space,
                         reward=self._reward, action_port_id="action",
                         observation_port_id="observation",
                         reset_handler=self._reset_throw)
        # DrakeGymEnv ignores its info_handler argument and writes its own render modes
        # into `metadata` (drake 1.51); set both here.
        self.info_handler = self._info
        self.metadata = {"render_modes": ["rgb_array"], "render_fps": 30}
        self.render_mode = render_mode
        self.action_port.FixValue(self.simulator.get_mutable_context(), self._idle_action)

    def _reset_throw(self, simulator, context, seed: int | None) -> None:
        if seed is None:
            seed = int(self.np_random.integers(0, _MAX_SEED))
        self._seed = seed
        cell = self.cell
        cell.reset(cell.sample_throw(distance_for_seed(seed, cell.scenario.throw.distances_m),
                                     seed))
        self.action_port.FixValue(context, self._idle_action)
        simulator.Initialize()

    def _judge_state(self, context):
        judge = self.cell.judge
        return judge.judge_state(judge.GetMyContextFromRoot(context))

    def _reward(self, system, context) -> float:
        state = self._judge_state(context)
        reward = 1.0 if state.outcome == "caught" else 0.0
        if self._shaping > 0:
            reward -= self._shaping * self._crossing_distance_m(context) * self.time_step
        return reward

    def _crossing_distance_m(self, context) -> float:
        """The basket's distance to where Piglet crosses (or crossed) the plane [m]."""
        state = self._judge_state(context)
        plant = self.cell.plant
        plant_context = plant.GetMyContextFromRoot(context)
        basket = world_to_paper_point(
            plant.CalcRelativeTransform(plant_context, plant.world_frame(),
                                        plant.GetFrameByName(BASKET_CENTER_FRAME)).translation())
        if state.crossing_piglet_xy_m is not None:
            crossing = np.asarray(state.crossing_piglet_xy_m)
        else:
            piglet = self.cell.piglet
            pose = plant.EvalBodyPoseInWorld(plant_context, piglet)
            velocity = plant.EvalBodySpatialVelocityInWorld(plant_context, piglet)
            flight = propagate_to_plane(world_to_paper_point(pose.translation()),
                                        world_to_paper_vector(velocity.translational()),
                                        self.cell.drag_constant_per_m, INTERCEPTION_PLANE_Z_M)
            if flight is None:
                return 0.0
            crossing = flight.position_m[:2]
        return float(np.linalg.norm(basket[:2] - crossing))

    def _info(self, simulator) -> dict:
        context = simulator.get_context()
        state = self._judge_state(context)
        estimate = self.cell.final_estimate(context)
        return {"throw_seed": self._seed, "outcome": state.outcome,
                "time_s": context.get_time(),
                "predictor_estimate": (tuple(estimate.point_m)
                                       if isinstance(estimate, InterceptEstimate) else None)}

    def render(self):
        """rgb_array: the camera's latest colour frame (blank before the first)."""
        if self.render_mode != "rgb_array":
            return None
        camera = self.cell.camera_model
        if camera is None:
            return None
        frame = camera.GetOutputPort("frame").Eval(
            camera.GetMyContextFromRoot(self.simulator.get_context()))
        colour = getattr(frame, "colour", None)
        if colour is None:
            camera_config = self.cell.scenario.camera
            return np.zeros((camera_config.height, camera_config.width, 3), np.uint8)
        return np.array(colour)
