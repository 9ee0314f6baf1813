"""Stage ``conjecture``: the paper's conjecture tested on every factor of the resultant.

The paper keeps only the degree-24 factor ``Q`` of ``Res_a(F1, E1)`` (18), conjecturing that
"all cusp points were determined by the 24th-order polynomial Q". This stage runs steps 5, 6 and 7
*before* that simplification, on every factor of the degree-96 resultant of each slice of seeded
random geometries: for each real root of the factor, the four roots of ``F1`` in ``alpha``, the
E1 test on each, and the triple-solution check (Pellet's test on the direct-kinematics sextic) on
every real root whose ``E1`` enclosure contains 0, whatever the E1 test could prove.

Why the verdicts are proofs: a root ``t_i`` of any factor of the resultant is a root of the
resultant, so ``F1(., t_i)`` and ``E1(., t_i)`` have a common root; the roots whose ``E1``
excludes 0 are proved not to be it. A candidate is a genuine cusp when Pellet's test proves three
direct-kinematic solutions in a tiny disk around it, and proved false when it proves another
count. A candidate whose count no disk decides is reported as undecided, never guessed.

>>> g, rho1 = study_cases(seed=1, geometries=1, slices=1)[0][1:]
>>> rows = examine_pair(g, rho1, digits=30)
>>> [(r["degree_t"], r["is_Q"]) for r in rows][:2]
[(24, True), (4, False)]
>>> sum(r["cusps"] for r in rows) == sum(r["cusps"] for r in rows if r["is_Q"])
True
"""
from __future__ import annotations

import random
import sys
from fractions import Fraction

import flint
import pandas as pd

from ..core.checks import SWEEP_DIGITS
from ..core.artifacts import write_atomic, write_sidecar, write_table
from ..core.balls import BivariateBalls, arb_q, chart_angle, h_ball, working_digits
from ..core.errors import CertificationError, DegenerateError
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..core.polys import degree
from ..core.verdicts import SliceCompleteness
from ..steps.backsub import candidates_at, lazy_slice_tables, subresultant_couple, test_pair
from ..steps.completeness import prove_slice
from ..steps.derive import derived
from ..steps.direct_kinematics import squared_leg_lengths, triple_solution_check
from ..steps.factor import factorisation, find_Q
from ..steps.resultant import resultant
from ..steps.roots import real_roots_of_Q
from .sampling import batch_pairs, random_geometry, random_rho1

COLUMNS = ["pair", "geometry", "A2x", "A3x", "A3y", "d1", "d2", "d3", "rho1", "factor",
           "degree_t", "degree_h", "multiplicity", "is_Q", "real_roots", "candidates",
           "certified_common", "zero_leg", "cusps", "not_cusps", "undecided", "shared_with_Q",
           "cusp_theta1_deg", "complete", "note"]


def study_cases(seed: int, geometries: int, slices: int) -> list[tuple[int, Geometry, Fraction]]:
    """The study's ``(pair, geometry, rho1)``: ``geometries`` random geometries, each with
    ``slices`` random slices, all from one seed (pairs numbered from 0).

    >>> [(p, g.name, str(r)) for p, g, r in study_cases(7, 2, 2)][:2]
    [(0, 'g7_0', '1401/50'), (1, 'g7_0', '1591/50')]
    """
    rng = random.Random(seed)
    out = []
    for i in range(geometries):
        g = random_geometry(rng, f"g{seed}_{i}")
        rhos: list[Fraction] = []
        while len(rhos) < slices:
            r = random_rho1(rng)
            if r not in rhos:
                rhos.append(r)
        out += [(i * slices + j, g, r) for j, r in enumerate(sorted(rhos))]
    return out


#: The counts of one factor before any root is examined.
EMPTY_RECORD = {"real_roots": 0, "candidates": 0, "certified_common": 0, "zero_leg": 0,
                "cusps": 0, "not_cusps": 0, "undecided": 0, "shared_with_Q": 0,
                "cusp_theta1_deg": "", "note": ""}


def examine_factor(f, Q_tab, tables, F1, E1, h2: Fraction, g: Geometry, rho1: Fraction,
                   digits: int, dk) -> dict:
    """Steps 5, 6 and 7 on the real roots of one factor ``f`` of the resultant (``Q_tab``:
    ``Q`` as a ball table in ``t``, to tell a cusp shared with ``Q``; None for ``Q`` itself)."""
    rec = dict(EMPTY_RECORD)
    if degree(f, "t") <= 0:
        rec["note"] = "constant in tan(theta1/2)"
        return rec
    notes, thetas = [], []
    roots = real_roots_of_Q(f, h2, digits)
    rec["real_roots"] = len(roots)
    m, n = degree(F1, "a"), degree(E1, "a")
    for i, root in enumerate(roots):
        F_tab, E_tab = tables(root.t is None)
        tv = flint.arb(0) if root.t is None else root.t
        try:
            found = candidates_at(F_tab, E_tab, i, tv, m, n, digits)
        except CertificationError as exc:
            rec["undecided"] += 1
            notes.append(str(exc))
            continue
        if found is None:  # squareful F1(., t_i): the first subresultant, when it decides
            try:
                found = [subresultant_couple(F_tab, E_tab, i, tv, m, n)]
            except CertificationError as exc:
                rec["undecided"] += 1
                notes.append(f"F1 squareful at a root, first subresultant degenerate ({exc})")
                continue
        zero = [c for c in found if c.verdict != "E1 != 0"]
        rec["candidates"] += len(zero)
        if len(zero) == 1:
            rec["certified_common"] += 1
        for c in zero:
            if not c.real:
                continue
            alpha = chart_angle(c.a.real, c.chart)
            theta1 = flint.arb.pi() if root.t is None else 2 * root.t.atan()
            if any(x.contains(0) for x in squared_leg_lengths(g, rho1, alpha, theta1)):
                rec["zero_leg"] += 1  # rho2 or rho3 = 0: outside the joint space
                continue
            try:
                chk = triple_solution_check(g, rho1, c.a.real, root.t, digits, dk, c.chart)
            except CertificationError:
                rec["undecided"] += 1
                continue
            if not chk.is_cusp:
                rec["not_cusps"] += 1
                continue
            rec["cusps"] += 1
            thetas.append(f"{float(chk.theta1_deg.mid()):.10f}")
            if Q_tab is not None and root.t is not None and \
                    Q_tab.at(root.t)(h_ball(h2)).contains(0):
                rec["shared_with_Q"] += 1
    rec["cusp_theta1_deg"] = " ".join(thetas)
    rec["note"] = "; ".join(dict.fromkeys(notes))
    return rec


def examine_pair(g: Geometry, rho1: Fraction, digits: int = SWEEP_DIGITS) -> list[dict]:
    """One row per factor of ``Res_a(F1, E1)`` (paper route) of the slice ``rho1`` of ``g``;
    a pair with undecided candidates is examined again at three times the digits."""
    rows = _examine_pair(g, rho1, digits)
    if any(r["undecided"] for r in rows):
        rows = _examine_pair(g, rho1, 3 * digits)
        for r in rows:
            r["note"] = "; ".join(x for x in (f"examined at {3 * digits} digits", r["note"]) if x)
    if g.is_flat:
        for r in rows:
            r["note"] = "; ".join(x for x in ("flat platform (h = 0)", r["note"]) if x)
    return rows


def _examine_pair(g: Geometry, rho1: Fraction, digits: int) -> list[dict]:
    d = derived(g)
    R = resultant(d.F1, d.E1, rho1)
    _, factors = factorisation(R)
    base = {"geometry": g.name, **{k: canonical_decimal(v) for k, v in g.values().items()},
            "rho1": canonical_decimal(rho1)}
    try:
        iq = find_Q(factors)
    except DegenerateError as exc:
        return [{**base, "factor": 0, "degree_t": 0, "degree_h": 0, "multiplicity": 0,
                 "is_Q": False, **EMPTY_RECORD, "undecided": 1,
                 "complete": SliceCompleteness.NOT_PROVED,
                 "note": str(exc)}]
    f_name, e_name, _ = test_pair("paper", g.is_flat)
    F1, E1 = getattr(d, f_name), getattr(d, e_name)
    rows = []
    with working_digits(digits):
        tables = lazy_slice_tables(F1, E1, h_ball(g.h2), arb_q(rho1))
        Q_tab = BivariateBalls(factors[iq].poly, "t", "h", {})
        for k, fac in enumerate(factors):
            rec = examine_factor(fac.poly, None if k == iq else Q_tab, tables, F1, E1, g.h2, g,
                                 rho1, digits, d.DK)
            rows.append({**base, "factor": k + 1, "degree_t": fac.degree_t,
                         "degree_h": fac.degree_h, "multiplicity": fac.multiplicity,
                         "is_Q": k == iq, **rec})
        # the conjecture as a theorem for this pair: no cusp outside Q, by proof
        Q = factors[iq].poly
        comp = prove_slice(g, rho1, d.J, d.K, d.K2, d.DK, Q,
                           [x.t for x in real_roots_of_Q(Q, g.h2, digits)], digits)
    complete = SliceCompleteness.of(comp.proved and not comp.outside_Q)
    return [{**r, "complete": complete} for r in rows]


def exception_rows(frame):
    """Rows that contradict the conjecture: a factor other than Q with a genuine cusp that is
    not a root of Q, or Q with a false cusp (a couple whose triple-solution check fails)."""
    other = (~frame["is_Q"]) & (frame["cusps"] > frame["shared_with_Q"])
    false_Q = frame["is_Q"] & ((frame["not_cusps"] > 0) | (frame["real_roots"] > frame["cusps"]))
    return frame[other | false_Q]


def study_verdict(frame, seed: int) -> str:
    """The one-line verdict of a study."""
    pairs = frame["pair"].nunique()
    geos = frame["geometry"].nunique()
    ex = exception_rows(frame)
    q = frame[frame["is_Q"]]
    other = frame[~frame["is_Q"]]
    undecided = int(frame["undecided"].sum())
    head = (f"conjecture study (seed {seed}): {pairs} geometry-slice pairs over {geos} random "
            f"geometries, {len(frame)} factors of the degree-96 resultant examined; Q gave "
            f"{int(q['cusps'].sum())} certified cusps from {int(q['real_roots'].sum())} real "
            f"roots, the other factors {int(other['real_roots'].sum())} real roots, "
            f"{int(other['candidates'].sum())} candidate common roots with E1 "
            f"({int(other['zero_leg'].sum())} of them with a leg of length 0), "
            f"{int(other['cusps'].sum() - other['shared_with_Q'].sum())} genuine cusps; "
            f"undecided: {undecided}")
    pair_proofs = frame.groupby("pair")["complete"].first()
    proved = int((pair_proofs == SliceCompleteness.PROVED).sum())
    head += (f"; completeness (no cusp outside Q) proved on {proved} of {pairs} pairs"
             + ("" if proved == pairs else
                f", not proved on pairs {', '.join(str(p) for p in pair_proofs.index[pair_proofs != SliceCompleteness.PROVED])}"))
    if len(ex) == 0 and undecided == 0:
        return head + ". VERDICT: the conjecture holds on every pair (every cusp comes from Q, " \
                      "every real root of Q is a cusp)"
    if len(ex) == 0:
        und = frame[frame["undecided"] > 0]
        where = ", ".join(
            f"{name}{' (flat platform)' if grp['note'].str.contains('flat platform').any() else ''}"
            for name, grp in und.groupby("geometry", sort=True))
        return (head + f". VERDICT: no counterexample; {undecided} candidates undecided, in "
                f"{und['pair'].nunique()} pairs of {where} (see their note in factors.csv)")
    return head + f". VERDICT: {len(ex)} counterexample rows (see exceptions.csv)"


def run_conjecture_batch(seed: int, geometries: int, slices: int, batch: int, batches: int,
                         digits: int, table: str, sidecar: str) -> dict:
    """The stage ``conjecture_batch``: the pairs of batch ``batch``, every factor examined."""
    out = table
    cases = batch_pairs(study_cases(seed, geometries, slices), batch, batches)
    rows = []
    for n, (pair, g, rho1) in enumerate(cases, 1):
        for r in examine_pair(g, rho1, digits):
            rows.append({"pair": pair, **r})
        print(f"conjecture batch {batch}: pair {n}/{len(cases)} ({g.name}, "
              f"rho1 = {canonical_decimal(rho1)})", file=sys.stderr, flush=True)
    write_table(out, pd.DataFrame(rows, columns=COLUMNS))
    params = {"seed": seed, "geometries": geometries, "slices": slices, "batch": batch,
              "batches": batches, "digits": digits}
    write_sidecar(sidecar, "conjecture", params, inputs=[], outputs=[out],
                  summary={"pairs": len(cases), "factors": len(rows)})
    return {"pairs": len(cases)}


def run(batches: list[str], seed: int, table: str, exceptions: str, verdict: str,
        sidecar: str) -> str:
    """The stage ``conjecture``: the batches merged, the exceptions, the verdict (printed on
    the run's output too)."""
    batch_paths, out, out_exceptions, out_verdict = batches, table, exceptions, verdict
    frame = pd.concat([pd.read_csv(p, dtype={"rho1": str, "cusp_theta1_deg": str, "note": str},
                                   keep_default_na=False) for p in batch_paths])
    frame = frame.sort_values(["pair", "factor"], kind="stable").reset_index(drop=True)
    write_table(out, frame[COLUMNS])
    write_table(out_exceptions, exception_rows(frame)[COLUMNS])
    line = study_verdict(frame, seed)
    write_atomic(out_verdict, line + "\n")
    by_factor = (frame.groupby(["degree_t", "degree_h", "multiplicity", "is_Q"])
                 [["real_roots", "candidates", "zero_leg", "cusps", "not_cusps", "undecided"]].sum())
    write_sidecar(sidecar, "conjecture", {"seed": seed}, inputs=batch_paths,
                  outputs=[out, out_exceptions, out_verdict],
                  summary={"pairs": int(frame["pair"].nunique()),
                           "exceptions": int(len(exception_rows(frame))),
                           "by_factor_shape": {" ".join(str(x) for x in k): {c: int(v) for c, v in
                                                                                row.items()}
                                               for k, row in by_factor.iterrows()}})
    print(line, flush=True)             # the verdict, on the terminal of the run
    return line

