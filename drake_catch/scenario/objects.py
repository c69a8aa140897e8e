"""The objects a scenario can throw (`throw.object`): their catalogue, with sources.

Each has a model file (models/<name>.sdf) and here the properties a model file cannot
hold. Drag is quadratic, F = -1/2 rho Cd A |v| v, with the object's Cd and reference
area (the defaults of a scenario's `aerodynamics` for that object). The camera's colour
filter uses the object's HSV range and the EKF its surface offset (the median depth of
a sphere's visible pixels lies 0.71 r in front of its centre). The radar's echo is
Piglet's (`radar.piglet_snr_at_1m_db`, no measured value exists) scaled by a
physical-optics ratio: the normal-incidence Fresnel power reflectance of the object's
material, |(sqrt(eps) - 1) / (sqrt(eps) + 1)|^2, times its projected area, against
Piglet's (polyester plush, eps about 1.2, 0.015 m^2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from drake_catch.assets import shipped_file


@dataclass(frozen=True)
class ThrownObject:
    """One throwable object: its model and what perception and drag need to know."""

    name: str  # also its model file (models/<name>.sdf) and its link
    drag_coefficient: float
    reference_area_m2: float
    camera_surface_offset_m: float
    hsv_lower: tuple[int, int, int]
    hsv_upper: tuple[int, int, int]
    relative_permittivity: float  # of the material the radar sees
    source: str
    # An elongated body: its strips (z_start, z_end, radius) along the body's z axis
    # [m] and their cross-flow and axial drag coefficients (world/strip_drag.py); empty
    # for a round body, whose drag is the scenario's aerodynamics at its centre.
    strips: tuple[tuple[float, float, float], ...] = ()
    cross_drag_coefficient: float = 0.0
    axial_drag_coefficient: float = 0.0

    @property
    def sdf(self):
        return shipped_file(f"{self.name}.sdf")

    @property
    def radar_snr_offset_db(self) -> float:
        """Its radar echo against Piglet's [dB] (the physical-optics ratio above)."""
        def echo(eps: float, area_m2: float) -> float:
            return ((math.sqrt(eps) - 1) / (math.sqrt(eps) + 1)) ** 2 * area_m2
        piglet = OBJECTS["piglet"]
        return 10 * math.log10(echo(self.relative_permittivity, self.reference_area_m2)
                               / echo(piglet.relative_permittivity, piglet.reference_area_m2))


def _sphere_area_m2(radius_m: float) -> float:
    return math.pi * radius_m**2


# The bottle (models/bottle.sdf), in its body frame at the centre of mass: the body
# from 3.2 cm below it to 12.8 cm above, then the neck to 17.3 cm; 8 + 2 strips.
_BOTTLE_STRIPS = (*((-0.032 + 0.02 * i, -0.012 + 0.02 * i, 0.0325) for i in range(8)),
                  (0.128, 0.1505, 0.014), (0.1505, 0.173, 0.014))
_BOTTLE_CROSS_CD = 0.9
_BOTTLE_AXIAL_CD = 0.8
_BOTTLE_SIDE_AREA_M2 = sum(2 * r * (b - a) for a, b, r in _BOTTLE_STRIPS)
# Over attitudes drawn uniformly on the sphere the drag along the velocity averages
# Cd_cross A_side E[sin^3] + Cd_axial A_end E[|cos|^3] = (3 pi / 16) and 1/4 of them:
# the point-mass drag the thrower aims with and the EKF and the oracle predict with.
_BOTTLE_MEAN_CD_A_M2 = (_BOTTLE_CROSS_CD * _BOTTLE_SIDE_AREA_M2 * 3 * math.pi / 16
                        + _BOTTLE_AXIAL_CD * math.pi * 0.0325**2 / 4)


OBJECTS = {
    "piglet": ThrownObject(
        "piglet", drag_coefficient=1.0, reference_area_m2=0.015,
        camera_surface_offset_m=0.04, hsv_lower=(155, 80, 50), hsv_upper=(179, 255, 255),
        relative_permittivity=1.2,
        source="the paper's plush toy; Cd and area: docs/sources.md, 'A thrown plush toy'"),
    "tennis_ball": ThrownObject(
        "tennis_ball", drag_coefficient=0.55, reference_area_m2=_sphere_area_m2(0.0335),
        camera_surface_offset_m=0.71 * 0.0335, hsv_lower=(27, 100, 60),
        hsv_upper=(45, 255, 255), relative_permittivity=3.0,
        source="ITF Rules of Tennis, Appendix I (57 g, 6.7 cm); Cd 0.55 (Mehta and Pallis "
               "2001, new balls); rubber eps 2.4-3 (von Hippel 1954)"),
    "foam_ball": ThrownObject(
        "foam_ball", drag_coefficient=0.5, reference_area_m2=_sphere_area_m2(0.035),
        camera_surface_offset_m=0.71 * 0.035, hsv_lower=(52, 90, 50),
        hsv_upper=(80, 255, 255), relative_permittivity=1.05,
        source="a 7 cm, 35 kg/m^3 polyurethane foam sphere (6.3 g); Cd 0.5: a rough sphere "
               "below the drag crisis (smooth 0.47, White, Fluid Mechanics); PU foam eps "
               "1.03-1.1"),
    "bottle": ThrownObject(
        "bottle", drag_coefficient=_BOTTLE_MEAN_CD_A_M2 / _BOTTLE_SIDE_AREA_M2,
        reference_area_m2=_BOTTLE_SIDE_AREA_M2, camera_surface_offset_m=0.71 * 0.0325,
        hsv_lower=(124, 80, 50), hsv_upper=(148, 255, 255), relative_permittivity=3.0,
        source="a 0.5 L PET bottle with 150 ml of water (170 g); cross-flow Cd 0.9 of a "
               "cylinder of length 3 diameters, axial Cd 0.8 of a flat-faced one (Hoerner, "
               "Fluid-Dynamic Drag); PET eps about 3",
        strips=_BOTTLE_STRIPS, cross_drag_coefficient=_BOTTLE_CROSS_CD,
        axial_drag_coefficient=_BOTTLE_AXIAL_CD),
}
