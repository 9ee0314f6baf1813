"""Stage ``resultant``: step 4, eliminate ``a = tan(alpha/2)`` from the pair of the route.

Route ``paper``: ``Res_a(F1, E1)`` (degree 96 in ``t`` for a generic geometry); route
``kernel``: ``Res_a(J, K)`` (degree 46, the same degree-24 factor ``Q``). ``rho1`` is set to the
slice's exact value, ``h`` stays symbolic (the factor form needs it, step 3).
"""
from __future__ import annotations

from fractions import Fraction

import flint

from ..algebra.resultants import cheapest_parameter, resultant_interpolated
from ..core.artifacts import read_poly, write_poly, write_sidecar
from ..core.errors import DegenerateError
from ..core.exact import canonical_decimal
from ..core.polys import SLICE, degree, degrees, fmpq, normalize

ROUTES = {"paper": ("F1", "E1"), "kernel": ("J", "K")}


def at_slice(p: flint.fmpq_mpoly, rho1: Fraction) -> flint.fmpq_mpoly:
    """``p`` with ``rho1`` set to its exact value."""
    return p.subs({"r": fmpq(rho1)})


def resultant_direct(f: flint.fmpq_mpoly, g: flint.fmpq_mpoly) -> flint.fmpq_mpoly:
    """``Res_a(f, g)`` by python-flint's multivariate resultant (the straightforward route)."""
    return f.resultant(g, "a")


def resultant(f: flint.fmpq_mpoly, g: flint.fmpq_mpoly, rho1: Fraction,
              algorithm: str = "interpolate") -> flint.fmpq_mpoly:
    """``Res_a(f, g)`` at ``rho1``: a polynomial in ``t`` and ``h``."""
    fs, gs = at_slice(f, rho1), at_slice(g, rho1)
    R = (resultant_interpolated(fs, gs, cheapest_parameter(fs, gs, ("h", "t")))
         if algorithm == "interpolate" else resultant_direct(fs, gs))
    if R.is_zero():
        raise DegenerateError(f"the resultant vanishes identically at rho1 = {rho1}: the two "
                              "polynomials share a factor (a non-generic geometry)")
    return R


def run(F1: str, E1: str, J: str, K: str, rho1: Fraction, method: str, poly: str,
        sidecar: str) -> dict:
    """The stage: the resultant of the route's pair (F1, E1 or J, K) at ``rho1``."""
    f_name, g_name = ROUTES[method]
    paths = {"F1": F1, "E1": E1, "J": J, "K": K}
    f = read_poly(paths[f_name], SLICE)
    note = ""
    if degree(f, "h") == 0:
        # a degenerate design: the derivation set h and reduced the curves
        # (rpr3alg.steps.derive.degenerate_design); the paper's E1 gives Q squared, so Q is
        # taken from the kernel pair
        f_name, g_name = ROUTES["kernel"]
        note = "degenerate design (h set, curves reduced): Q from the kernel pair"
    ins = [paths[n] for n in (f_name, g_name)]
    f, g = (read_poly(p, SLICE) for p in ins)
    R = normalize(resultant(f, g, rho1))
    write_poly(poly, "resultant", R, f"Res_a({f_name}, {g_name}) at rho1 = "
               f"{canonical_decimal(rho1)} (route {method})")
    summary = {"degrees": degrees(R), "terms": len(R), **({"degenerate": note} if note else {})}
    write_sidecar(sidecar, "resultant",
                  {"rho1": canonical_decimal(rho1), "method": method}, inputs=ins,
                  outputs=[poly], summary=summary)
    return summary
