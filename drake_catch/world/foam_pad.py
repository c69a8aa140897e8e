"""The padded cup (ours): a memory-foam pad on the cup's bottom, for lively or hard objects.

The bare cup is a stiff shell that dissipates nothing, so the thrown object's own
dissipation sets the rebound: plush stays in, but a tennis ball leaves at 0.62 of its
impact speed and a bottle's hard hit reaches the arm at once. The padded cup lines the
bottom with a viscoelastic ("memory") polyurethane foam pad and raises the wall by the
pad's thickness, so the free depth above the pad stays the bare cup's.

Stiffness. Memory foams are rated from 10 lbf (super soft) to 16 lbf at 25 % indentation
force deflection (IFD, ASTM D3574 test B1, the test of plush_contact.py); we take 12 lbf.
Over the pad's thickness t the foam is a Winkler bed, K = E / t, and a sphere of radius
R pressed x into it feels F = pi K R x^2. Drake's point contact is linear, so k is the
one that stores the same energy as the Winkler bed when the sphere is pressed through
the whole pad: k t^2 / 2 = pi K R t^3 / 3, k = (2/3) pi E R. The reference sphere is the
tennis ball, the smallest object that needs the pad.

Damping. ASTM D3574 test H drops a 16 mm steel ball from 500 mm onto the foam and reports
the rebound height: below 20 % for viscoelastic foams, 50-60 % for conventional ones
(Polyurethane Foam Association, IN-TOUCH vol. 11 no. 1). We take 20 %, the liveliest
viscoelastic foam: a restitution of sqrt(0.20) = 0.447 at 3.13 m/s. A linear spring with
Hunt-Crossley damping, m x'' = -k x (1 + d x'), rebounds at a restitution that depends
on d v alone (scale x by v sqrt(m / k) and time by sqrt(m / k)), so the test fixes d
whatever the ball's mass and the pad's stiffness.

Point contact has no floor: the pad's collision cylinder reaches down through the shell
under it, so an object that compresses the whole pad meets the shell's own stiff contact
as well, as it would meet the cup's bottom.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

from drake_catch.frames import GRAVITY_M_S2
from drake_catch.scenario.robot import FoamPadSpec
from drake_catch.world.plush_contact import (
    dissipation_for_restitution,
    ifd_secant_modulus_pa,
)


@dataclass(frozen=True)
class FoamPadModel(FoamPadSpec):
    """The memory-foam pad's stated model: its size, density and contact physics.

    Every number is in docs/sources.md; the size and density are FoamPadSpec's.
    """

    ifd_25_lbf: float = 12.0  # memory foams: 10 (super soft) to 16 lbf
    reference_radius_m: float = 0.0335  # the tennis ball (models/tennis_ball.sdf)
    ball_rebound: float = 0.20  # ASTM D3574 test H: rebound height / drop height
    test_drop_height_m: float = 0.5  # test H's drop
    test_ball_mass_kg: float = 0.0167  # test H's 16 mm steel ball (7850 kg/m^3)

    @property
    def modulus_pa(self) -> float:
        """Secant compressive modulus at 25 % strain [Pa]."""
        return ifd_secant_modulus_pa(self.ifd_25_lbf)

    @property
    def stiffness_n_m(self) -> float:
        """Linear stiffness storing the Winkler bed's energy at full compression [N/m]."""
        return 2.0 / 3.0 * math.pi * self.modulus_pa * self.reference_radius_m

    @property
    def test_speed_m_s(self) -> float:
        return math.sqrt(2.0 * GRAVITY_M_S2 * self.test_drop_height_m)

    @property
    def restitution(self) -> float:
        """Test H's rebound speed over impact speed."""
        return math.sqrt(self.ball_rebound)

    @functools.cached_property  # a root search over integrated impacts: once
    def dissipation_s_m(self) -> float:
        """Hunt-Crossley d whose rebound in test H has the foam's restitution [s/m]."""
        return dissipation_for_restitution(self.stiffness_n_m, self.test_ball_mass_kg,
                                           self.test_speed_m_s, self.restitution)



# The pad `robot.basket_mount.pad: memory_foam` names: the model files' and the mount's.
MEMORY_FOAM = FoamPadModel()
