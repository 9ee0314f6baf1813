"""Stage ``factor``: the factorisation (18) of the resultant over ``Q[t, h]``, and ``Q``.

``Q`` is the factor of degree 24 in ``t`` (for a generic geometry it is unique and simple);
where no single such factor exists, the stage says so plainly rather than guessing.
"""
from __future__ import annotations

from dataclasses import dataclass

import flint

from ..core.artifacts import read_poly, write_poly, write_sidecar, write_table
from ..core.errors import DegenerateError
from ..core.polys import SLICE, degree, normalize

Q_DEGREE = 24


@dataclass
class Factor:
    poly: flint.fmpq_mpoly
    multiplicity: int

    @property
    def degree_t(self) -> int:
        return degree(self.poly, "t")

    @property
    def degree_h(self) -> int:
        return degree(self.poly, "h")


def factorisation(R: flint.fmpq_mpoly) -> tuple[flint.fmpq, list[Factor]]:
    """Irreducible factors of ``R``, normalised, in a deterministic order (by degree in ``t``,
    degree in ``h``, multiplicity, then text)."""
    c, fs = R.factor()
    out = []
    for f, m in fs:
        g = normalize(f)
        c = c * (f / g).coeffs()[0] ** m if len(f) else c
        out.append(Factor(g, int(m)))
    out.sort(key=lambda f: (-f.degree_t, -f.degree_h, f.multiplicity, str(f.poly)))
    return c, out


def find_Q(factors: list[Factor], degenerate: bool = False) -> int:
    """Index of ``Q``: the single factor of degree 24 in ``t``, of multiplicity 1.

    For a degenerate design (:func:`rpr3alg.steps.derive.degenerate_design`, its curves reduced)
    ``Q`` has a lower degree: the single simple factor in ``t`` other than ``1 + t^2`` (the
    others are squares: the points where the reduced curve meets the removed lines)."""
    if degenerate:
        cands = [i for i, f in enumerate(factors) if f.multiplicity == 1 and f.degree_t > 0
                 and f.poly != 1 + SLICE.gens()[1] ** 2]
        if len(cands) != 1:
            raise DegenerateError(
                "degenerate design: the reduced resultant has no single simple factor in "
                "tan(theta1/2) besides 1 + t^2; factors found: " + ", ".join(
                    f"(deg_t {f.degree_t}, mult {f.multiplicity})" for f in factors))
        return cands[0]
    cands = [i for i, f in enumerate(factors) if f.degree_t == Q_DEGREE]
    if len(cands) != 1 or factors[cands[0]].multiplicity != 1:
        found = ", ".join(f"(deg_t {f.degree_t}, deg_h {f.degree_h}, mult {f.multiplicity})"
                          for f in factors)
        raise DegenerateError(
            f"no single simple factor of degree {Q_DEGREE} in tan(theta1/2): the factorisation of "
            f"this geometry is not the paper's form (18); factors found: {found}")
    return cands[0]


def run(resultant: str, method: str, table: str, Q: str, sidecar: str) -> dict:
    """The stage: the factors of the resultant (18) and ``Q``."""
    R = read_poly(resultant, SLICE)
    c, factors = factorisation(R)
    # free of h: the resultant of a degenerate design, whose derivation set h
    iq = find_Q(factors, degenerate=degree(R, "h") == 0)
    rows = [{"factor": i + 1, "degree_t": f.degree_t, "degree_h": f.degree_h,
             "multiplicity": f.multiplicity, "terms": len(f.poly), "is_Q": i == iq,
             "polynomial": str(f.poly)} for i, f in enumerate(factors)]
    write_table(table, rows, ["factor", "degree_t", "degree_h", "multiplicity", "terms", "is_Q",
                              "polynomial"])
    summary = {"factors": len(factors), "content": str(c),
               "degree_check": sum(f.degree_t * f.multiplicity for f in factors),
               "Q": {"factor": iq + 1, "degree_t": factors[iq].degree_t,
                     "degree_h": factors[iq].degree_h}}
    write_poly(Q, "Q", factors[iq].poly, "the degree-24 factor Q of (18)")
    write_sidecar(sidecar, "factor", {"method": method}, inputs=[resultant],
                  outputs=[table, Q], summary=summary)
    return summary
