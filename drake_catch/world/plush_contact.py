"""Piglet's contact: a plush toy's stiffness and damping, from a stated physical model.

Stiffness. Piglet's stuffing is treated as a soft cushioning fill whose firmness is given
the way the foam industry states it: the 25 % indentation force deflection (IFD, ASTM
D3574 test B1: the force that indents a 100 mm thick sample by 25 % under a 323 cm^2
foot). The soft grades used for back cushions and comfort layers are under about 18-20
lbf (docs/sources.md); we take 15 lbf. That gives a secant compressive modulus E, and
over the toy's fill depth (its body's diameter) a Winkler (bed of springs) modulus
K = E / depth. A sphere of radius R pressed x into a flat rigid surface then feels
F = pi K R x^2. Drake's point contact is linear (F = k x (1 + d xdot)), so k is chosen to
give the same peak force as the Winkler sphere at the reference impact speed: the
judge's torque thresholds see the peak force, and a softer linear spring would
understate it.

Damping. No measured coefficient of restitution of a plush toy was found. A stuffed toy
dropped from 1 m onto a hard floor rises a couple of centimetres: we state e = 0.15 at
that drop's 4.43 m/s (an assumption; 2.2 cm). The Hunt-Crossley dissipation d is the one
whose rebound, integrated here with scipy's ODE solver (not Drake), has that
coefficient; Hunt-Crossley's rebound falls with speed, to about 0.1 at 7 m/s.

Hunt-Crossley damping raises the peak force above the spring's: at 7 m/s the pair's
peaks at about 210 N after 2.6 cm of compression (hunt_crossley_impact). A stiffness that
kept the damped peak at the Winkler sphere's 116 N (about 620 N/m) would compress the toy
4.7 cm, more than the head sphere's 3 cm radius: point contact would then pull the head
through the basket's 1.5 cm walls. So the peak is overstated rather than the geometry.

The contact pair's stiffness and dissipation are what Drake combines from both
geometries (k = k1 k2 / (k1 + k2), d = (k2 d1 + k1 d2) / (k1 + k2)), so Piglet's own
values are set so that the pair with the basket has the model's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from drake_catch.frames import GRAVITY_M_S2

LBF_N = 4.4482216
# ASTM D3574 test B1's indenter foot (50 in^2, 8 in diameter) and sample (4 in thick).
IFD_INDENTER_AREA_M2 = 0.0323
IFD_SAMPLE_THICKNESS_M = 0.100


def ifd_secant_modulus_pa(ifd_25_lbf: float) -> float:
    """A foam's secant compressive modulus at 25 % strain from its 25 % IFD [Pa]."""
    return ifd_25_lbf * LBF_N / IFD_INDENTER_AREA_M2 / 0.25


@dataclass(frozen=True)
class PlushContactModel:
    """The stated model of Piglet's contact; every number is in docs/sources.md."""

    ifd_25_lbf: float = 15.0
    radius_m: float = 0.052  # Piglet's body sphere (models/piglet.sdf)
    mass_kg: float = 0.15
    # Relative speed of a catch's impact: Piglet crosses the plane at 6-8 m/s.
    reference_speed_m_s: float = 7.0
    restitution: float = 0.15  # assumption (no measurement found) ...
    restitution_speed_m_s: float = math.sqrt(2.0 * GRAVITY_M_S2 * 1.0)  # ... a 1 m drop

    @property
    def modulus_pa(self) -> float:
        """Secant compressive modulus at 25 % strain [Pa]."""
        return ifd_secant_modulus_pa(self.ifd_25_lbf)

    @property
    def winkler_modulus_n_m3(self) -> float:
        """Pressure per unit compression of a fill as deep as the body [N/m^3]."""
        return self.modulus_pa / (2.0 * self.radius_m)

    def winkler_force_n(self, compression_m: float) -> float:
        """F = pi K R x^2: the sphere pressed `compression_m` into a flat surface."""
        return math.pi * self.winkler_modulus_n_m3 * self.radius_m * compression_m ** 2

    def winkler_peak_force_n(self, speed_m_s: float) -> float:
        """Peak force of an undamped impact at `speed_m_s` (energy: m v^2 / 2 = c x^3 / 3)."""
        c = math.pi * self.winkler_modulus_n_m3 * self.radius_m
        compression = (1.5 * self.mass_kg * speed_m_s ** 2 / c) ** (1.0 / 3.0)
        return self.winkler_force_n(compression)

    @property
    def stiffness_n_m(self) -> float:
        """Linear stiffness with the Winkler sphere's peak force at the reference speed."""
        peak = self.winkler_peak_force_n(self.reference_speed_m_s)
        return peak ** 2 / (self.mass_kg * self.reference_speed_m_s ** 2)

    @property
    def dissipation_s_m(self) -> float:
        """Hunt-Crossley d whose rebound at `restitution_speed_m_s` has `restitution`."""
        return dissipation_for_restitution(self.stiffness_n_m, self.mass_kg,
                                           self.restitution_speed_m_s, self.restitution)


@dataclass(frozen=True)
class Impact:
    """A mass hitting a rigid floor through a Hunt-Crossley contact."""

    restitution: float  # rebound speed over impact speed (0: it never left)
    max_compression_m: float
    peak_force_n: float


def hunt_crossley_impact(stiffness_n_m: float, dissipation_s_m: float, mass_kg: float,
                         impact_speed_m_s: float, gravity_m_s2: float = GRAVITY_M_S2) -> Impact:
    """Integrates m x'' = m g - k x (1 + d x') (x the compression) until the contact opens."""

    def force(x: float, x_dot: float) -> float:
        return max(stiffness_n_m * x * (1.0 + dissipation_s_m * x_dot), 0.0)

    def flow(_, y):
        return [y[1], gravity_m_s2 - force(y[0], y[1]) / mass_kg]

    def opened(_, y):
        return y[0]
    opened.terminal, opened.direction = True, -1

    period_s = math.pi * math.sqrt(mass_kg / stiffness_n_m)
    solution = solve_ivp(flow, (0.0, 20.0 * period_s), [1e-12, impact_speed_m_s],
                         events=opened, rtol=1e-10, atol=1e-12, max_step=period_s / 400)
    forces = [force(x, v) for x, v in solution.y.T]
    restitution = (float(-solution.y_events[0][0][1] / impact_speed_m_s)
                   if solution.t_events[0].size else 0.0)  # else gravity holds it down
    return Impact(restitution, float(solution.y[0].max()), float(max(forces)))


def dissipation_for_restitution(stiffness_n_m: float, mass_kg: float, speed_m_s: float,
                                restitution: float) -> float:
    """The Hunt-Crossley dissipation d [s/m] that rebounds at `restitution`."""
    if not 0.0 < restitution < 1.0:
        raise ValueError(f"restitution = {restitution!r}, expected a number in (0, 1)")
    return float(brentq(lambda d: hunt_crossley_impact(stiffness_n_m, d, mass_kg, speed_m_s)
                        .restitution - restitution, 1e-6, 100.0, xtol=1e-9))


def own_values_for_pair(pair_stiffness_n_m: float, pair_dissipation_s_m: float,
                        other_stiffness_n_m: float, other_dissipation_s_m: float
                        ) -> tuple[float, float]:
    """One geometry's (k, d) such that Drake's combination with the other gives the pair's."""
    k_pair, k_other = pair_stiffness_n_m, other_stiffness_n_m
    if not k_pair < k_other:
        raise ValueError("the pair cannot be stiffer than one of its geometries")
    k_own = k_pair * k_other / (k_other - k_pair)
    # d_pair = (k_other d_own + k_own d_other) / (k_own + k_other)
    d_own = (pair_dissipation_s_m * (k_own + k_other) - k_own * other_dissipation_s_m) / k_other
    if d_own < 0:
        raise ValueError("the other geometry alone dissipates more than the pair")
    return k_own, d_own


def combined_pair(k1: float, d1: float, k2: float, d2: float) -> tuple[float, float]:
    """Drake's point-contact combination of two geometries' stiffness and dissipation."""
    return k1 * k2 / (k1 + k2), (k2 * d1 + k1 * d2) / (k1 + k2)
