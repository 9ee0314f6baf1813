"""Stage ``cusps``: step 7 of the paper, the triple-solution check.

A couple ``(alpha, theta1)`` of ``backsub`` is a cusp point when three assembly modes coincide
there. Its joint values ``(rho1, rho2, rho3)`` are known as balls (equation (9)), so the direct
kinematics sextic is known as a ball polynomial; Pellet's test then proves that exactly three of
its roots (counted with multiplicity) lie in a tiny disk around the couple's ``tan(alpha/2)``,
and the other three outside it.
"""
from __future__ import annotations

from dataclasses import dataclass

import flint

from .balls import arb_q, h_ball
from .direct_kinematics import leg_lengths, pellet_count, sextic_at
from .geometry import Geometry

DEG = 180 / flint.arb.pi()


@dataclass
class CuspCheck:
    """The verdict of the triple-solution check on one couple."""

    a: flint.arb
    t: flint.arb
    alpha_deg: flint.arb
    theta1_deg: flint.arb
    rho2: flint.arb
    rho3: flint.arb
    multiplicity: int | None     # roots of the sextic in the disk (3 for a cusp)
    disk_radius: flint.arb

    @property
    def is_cusp(self) -> bool:
        return self.multiplicity == 3


def disk_radius(digits: int) -> flint.arb:
    """Radius of the inclusion disk: far above the cluster radius ``~10^(-digits/3)`` of a
    triple root known to ``10^-digits``, far below the distance to the other roots."""
    return flint.arb(10) ** (-max(digits // 6, 4))


def triple_solution_check(g: Geometry, rho1, a: flint.arb, t: flint.arb,
                          digits: int) -> CuspCheck:
    """Run Pellet's test on the sextic at the joint values of the couple ``(a, t)``."""
    h = h_ball(g.h2)
    alpha = 2 * a.atan()
    theta1 = 2 * t.atan()
    rho2, rho3 = leg_lengths(g, rho1, alpha, theta1)
    r1 = arb_q(rho1)
    f = sextic_at(g, h, r1 * r1, rho2 * rho2, rho3 * rho3)
    radius = disk_radius(digits)
    k = pellet_count(f, flint.acb(a), radius)
    return CuspCheck(a=a, t=t, alpha_deg=alpha * DEG, theta1_deg=theta1 * DEG, rho2=rho2,
                     rho3=rho3, multiplicity=k, disk_radius=radius)
