"""The objects a scenario can throw (`throw.object`), with their sources.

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

from drake_catch.world.models import MODELS_DIR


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

    @property
    def sdf(self):
        return MODELS_DIR / f"{self.name}.sdf"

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
}
