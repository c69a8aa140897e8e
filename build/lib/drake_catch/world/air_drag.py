"""AirDrag: applies quadratic air drag to Piglet through ExternallyAppliedSpatialForce."""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce, SpatialVelocity
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import LeafSystem

from drake_catch.scenario import AerodynamicsConfig
from drake_catch.world.aerodynamics import drag_force_N


class AirDrag(LeafSystem):
    """Drag F = -1/2 rho Cd A |v| v on one body, applied at its centre of mass.

    Input `body_spatial_velocities` is the plant's output of the same name; output
    `spatial_forces` goes to the plant's applied_spatial_force input. Still air, no
    lift, no aerodynamic torque (a tumbling plush toy averages those out).
    """

    def __init__(self, body, config: AerodynamicsConfig):
        super().__init__()
        self._body_index = body.index()
        self._config = config
        if abs(body.default_com()).max() > 1e-9:
            raise ValueError(f"AirDrag: {body.name()} must have its frame at its centre of mass")
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity()]))
        self.DeclareAbstractOutputPort(
            "spatial_forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._calc_forces)

    def _calc_forces(self, context, output) -> None:
        V_WB = self._velocities.Eval(context)[int(self._body_index)]
        force = ExternallyAppliedSpatialForce()
        force.body_index = self._body_index
        # The body frame is at the centre of mass, so Bo's velocity is the COM's.
        force.p_BoBq_B = [0.0, 0.0, 0.0]
        force.F_Bq_W = SpatialForce(tau=[0.0, 0.0, 0.0],
                                    f=drag_force_N(V_WB.translational(), self._config))
        output.set_value([force])
