"""OraclePredictor: the true interception point, from the true state of Piglet.

At each update it reads Piglet's true position and velocity, integrates them forward
with the same drag model as the plant (RK4), and publishes where the flight crosses
Z = -0.4 m. Once Piglet touches anything its flight is no longer free, and the oracle
keeps its last estimate. At 1 kHz with a fixed latency of 0 it is the physical limit
that every other pipeline is compared to; with the paper's latency preset it shows
what the latency alone costs.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity

from drake_catch.frames import INTERCEPTION_PLANE_Z_M, world_to_paper_point, world_to_paper_vector
from drake_catch.prediction.publisher import InterceptPublisher
from drake_catch.scenario import PredictorConfig
from drake_catch.world.aerodynamics import PlaneCrossing, propagate_to_plane


class OraclePredictor(InterceptPublisher):
    """Plant body poses, velocities and Piglet's contact in; `intercept` out."""

    def __init__(self, config: PredictorConfig, piglet_body_index, drag_constant_per_m: float):
        super().__init__("oracle", config.latency)
        self._config = config
        self._body = int(piglet_body_index)
        self._k = drag_constant_per_m
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()]))
        # 1.0 while Piglet touches anything (world.contact.ContactSensor).
        self._contact = self.DeclareVectorInputPort("piglet_contact", 1)
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / config.rate_hz, 0.0, self._update)

    def true_crossing(self, p_P: np.ndarray, v_P: np.ndarray) -> PlaneCrossing | None:
        """Where a free flight from (p, v) crosses the interception plane."""
        return propagate_to_plane(p_P, v_P, self._k, INTERCEPTION_PLANE_Z_M)

    def _update(self, context, state) -> None:
        if self.publisher_state(context).done:
            return
        if self._contact.Eval(context)[0] > 0.5:
            self.finish(context, state)
            return
        if self.busy(context):
            return
        X_WB = self._poses.Eval(context)[self._body]
        V_WB = self._velocities.Eval(context)[self._body]
        p_P = world_to_paper_point(X_WB.translation())
        v_P = world_to_paper_vector(V_WB.translational())
        if p_P[2] <= INTERCEPTION_PLANE_Z_M or v_P[2] >= 0.0:
            return  # Crossed already, or not flying toward the robot: nothing new.
        crossing = self.true_crossing(p_P, v_P)
        if crossing is None:
            return
        bias = self._config.bias_xy_m
        self.publish(context, state,
                     (crossing.position_m[0] + bias[0], crossing.position_m[1] + bias[1]),
                     context.get_time() + crossing.time_to_cross_s, crossing.velocity_m_s)


def make_oracle_predictor(context) -> OraclePredictor:
    """The registry's factory (drake_catch.registry): the oracle on the thrown body."""
    return OraclePredictor(context.scenario.predictor, context.thrown_body_index,
                           context.nominal_drag_per_m)
