"""StripDrag: attitude-dependent air drag on an elongated body, by strip theory.

The body is a row of circular strips along its z axis, each (z_start, z_end, radius)
in the body frame, whose frame is at the centre of mass. Each strip feels the
cross-flow drag of its own velocity across the axis (the cross-flow principle of
slender bodies: Hoerner, "Fluid-Dynamic Drag", ch. 3), -1/2 rho Cd_cross (2 r L)
|v_c| v_c at its centre, so the force depends on the attitude, and its moment about
the centre of mass (the strips lie mostly on one side of it) makes the body weathervane
and tumble; the spin itself is damped, since each strip's velocity includes
omega x r. The flow along the axis meets the widest section:
-1/2 rho Cd_axial (pi r_max^2) |v_a| v_a, through the axis, so without moment.
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce, SpatialVelocity
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import LeafSystem


def strip_drag_W(R_WB: np.ndarray, v_W: np.ndarray, w_W: np.ndarray,
                 strips: tuple[tuple[float, float, float], ...], cross_cd: float,
                 axial_cd: float, air_density_kg_m3: float) -> tuple[np.ndarray, np.ndarray]:
    """(force [N], moment about the centre of mass [N m]), both in the world frame."""
    axis = R_WB[:, 2]
    force, moment = np.zeros(3), np.zeros(3)
    for z_start, z_end, radius in strips:
        r_W = axis * (0.5 * (z_start + z_end))
        v = v_W + np.cross(w_W, r_W)
        v_cross = v - (v @ axis) * axis
        f = -0.5 * air_density_kg_m3 * cross_cd * 2 * radius * abs(z_end - z_start) \
            * np.linalg.norm(v_cross) * v_cross
        force += f
        moment += np.cross(r_W, f)
    widest = max(radius for _, _, radius in strips)
    v_axial = (v_W @ axis) * axis
    force += (-0.5 * air_density_kg_m3 * axial_cd * np.pi * widest**2
              * np.linalg.norm(v_axial) * v_axial)
    return force, moment


class StripDrag(LeafSystem):
    """Inputs body_poses, body_spatial_velocities; output spatial_forces on one body."""

    def __init__(self, body, strips, cross_cd: float, axial_cd: float,
                 air_density_kg_m3: float):
        super().__init__()
        if abs(body.default_com()).max() > 1e-9:
            raise ValueError(f"StripDrag: {body.name()} must have its frame at its centre "
                             "of mass")
        self._body_index = body.index()
        self._strips = tuple(tuple(map(float, s)) for s in strips)
        self._cross_cd, self._axial_cd = float(cross_cd), float(axial_cd)
        self._rho = float(air_density_kg_m3)
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._velocities = self.DeclareAbstractInputPort(
            "body_spatial_velocities", AbstractValue.Make([SpatialVelocity.Zero()]))
        self.DeclareAbstractOutputPort(
            "spatial_forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._calc_forces)

    def _calc_forces(self, context, output) -> None:
        index = int(self._body_index)
        X_WB = self._poses.Eval(context)[index]
        V_WB = self._velocities.Eval(context)[index]
        force, moment = strip_drag_W(X_WB.rotation().matrix(), V_WB.translational(),
                                     V_WB.rotational(), self._strips, self._cross_cd,
                                     self._axial_cd, self._rho)
        applied = ExternallyAppliedSpatialForce()
        applied.body_index = self._body_index
        applied.p_BoBq_B = [0.0, 0.0, 0.0]
        applied.F_Bq_W = SpatialForce(tau=moment, f=force)
        output.set_value([applied])
