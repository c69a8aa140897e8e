"""OraclePredictor: the true interception point, from the true state of Piglet.

At each update it reads Piglet's true position and velocity, integrates them forward
with the same drag model as the plant (RK4), and publishes where the flight crosses
Z = -0.4 m. Once Piglet touches anything its flight is no longer free, and the oracle
keeps its last estimate. Each estimate becomes available `latency_s` after it was computed. At
1 kHz and zero latency it is the physical limit every other pipeline is compared to.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem

from drake_catch.contracts import InterceptEstimate, InterceptPortValue, NoEstimate
from drake_catch.frames import INTERCEPTION_PLANE_Z_M, world_to_paper_point, world_to_paper_vector
from drake_catch.scenario import PredictorConfig
from drake_catch.world.aerodynamics import propagate_to_plane
from drake_catch.world.contact import body_in_contact

NAME = "oracle"


@dataclass(frozen=True)
class _PredictorState:
    """Estimates computed but maybe not yet available, newest last (bounded)."""

    pending: tuple[InterceptEstimate, ...] = ()
    flight_ended: bool = False

    def __deepcopy__(self, memo) -> _PredictorState:
        # Frozen and made of immutable values: Drake's state copies can share it.
        return self


def latest_available(pending: tuple[InterceptEstimate, ...], time_s: float) -> InterceptPortValue:
    """The newest estimate whose available_time_s has passed, else NoEstimate."""
    for estimate in reversed(pending):
        if estimate.available_time_s <= time_s:
            return estimate
    return NoEstimate()


class OraclePredictor(LeafSystem):
    """Plant body poses and velocities in; `intercept` out."""

    def __init__(self, config: PredictorConfig, piglet_body_index, drag_constant_per_m: float):
        super().__init__()
        self._config = config
        self._body = int(piglet_body_index)
        self._k = drag_constant_per_m
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()]))
        self._contacts = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self._state = self.DeclareAbstractState(AbstractValue.Make(_PredictorState()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / config.rate_hz, 0.0, self._update)
        self.DeclareAbstractOutputPort(
            "intercept", lambda: AbstractValue.Make(NoEstimate()), self._calc_intercept)

    def predict(self, p_P: np.ndarray, v_P: np.ndarray, time_s: float) -> InterceptEstimate | None:
        """The estimate from a true state at `time_s`; None if the flight never crosses."""
        crossing = propagate_to_plane(p_P, v_P, self._k, INTERCEPTION_PLANE_Z_M)
        if crossing is None:
            return None
        return InterceptEstimate(
            predictor=NAME,
            computed_time_s=time_s,
            available_time_s=time_s + self._config.latency_s,
            point_m=(float(crossing.position_m[0] + self._config.bias_xy_m[0]),
                     float(crossing.position_m[1] + self._config.bias_xy_m[1])),
            arrival_time_s=time_s + crossing.time_to_cross_s,
        )

    def _update(self, context, state) -> None:
        previous = context.get_abstract_state(self._state).get_value()
        if previous.flight_ended:
            return
        if body_in_contact(self._contacts.Eval(context), self._body):
            state.get_mutable_abstract_state(self._state).set_value(
                replace(previous, flight_ended=True))
            return
        time_s = context.get_time()
        X_WB = self._poses.Eval(context)[self._body]
        V_WB = self._velocities.Eval(context)[self._body]
        p_P = world_to_paper_point(X_WB.translation())
        v_P = world_to_paper_vector(V_WB.translational())
        if p_P[2] <= INTERCEPTION_PLANE_Z_M or v_P[2] >= 0.0:
            return  # Crossed already, or not flying toward the robot: nothing new.
        estimate = self.predict(p_P, v_P, time_s)
        if estimate is None:
            return
        # Keep the estimates still in flight plus the newest available one.
        kept = tuple(e for e in previous.pending if e.available_time_s > time_s)
        current = latest_available(previous.pending, time_s)
        if isinstance(current, InterceptEstimate):
            kept = (current, *kept)
        state.get_mutable_abstract_state(self._state).set_value(
            replace(previous, pending=(*kept, estimate)))

    def _calc_intercept(self, context, output) -> None:
        pending = context.get_abstract_state(self._state).get_value().pending
        output.set_value(latest_available(pending, context.get_time()))
