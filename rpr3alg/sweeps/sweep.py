"""Certified sweeps over ``rho1``: ``Q`` computed once per geometry with ``rho1`` symbolic.

The kernel route eliminates ``a`` from ``J`` and ``K`` with ``t``, ``h`` and ``r = rho1`` kept
symbolic (by evaluation at integer ``rho1`` and interpolation); its degree-24 factor
``Q(t, h, rho1)`` then serves every slice. A slice costs a few milliseconds:

1. ``Q(t, h, rho1)`` as a ball polynomial in ``t`` (a table of coefficient polynomials in
   ``rho1``, evaluated), its roots isolated by ``acb_poly.roots`` (each output ball provably
   holds exactly one root), the real ones recognised by the conjugate test;
2. for each real root, the common root of ``J`` and ``K`` in ``a`` (the argument of
   :mod:`rpr3alg.steps.backsub`: ``Q`` divides the resultant, so at a root ``t_i`` with the leading
   coefficient of ``J`` nonzero one root of ``J`` is a root of ``K``; all others are excluded);
3. Pellet's test of :mod:`rpr3alg.steps.cusps` on every couple.

Where a slice is too close to a critical ``rho1`` for the balls to decide (roots of ``Q``
clustering), it falls back to the exact pipeline of :func:`rpr3alg.steps.pipeline.analyse_slice`.
"""
from __future__ import annotations

import multiprocessing as mp
import sys
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

import flint
import numpy as np
import pandas as pd

from ..algebra.resultants import cached_resultant
from ..core.artifacts import read_poly, write_poly, write_polys, write_sidecar, write_table
from ..core.balls import (BivariateBalls, arb_q, display, h_ball, is_real_root, radius,
                          working_digits)
from ..core.checks import (PRECISION_RANGE, SWEEP_DIGITS, digits_setting, geometry_argument,
                           leg_length)
from ..core.errors import CertificationError, DegenerateError
from ..core.exact import canonical_decimal, fraction_text
from ..core.geometry import Geometry
from ..core.polys import SLICE, degree, degrees
from ..core.verdicts import RangeCompleteness
from ..plot import CURVE_COLOUR, CUSP_COLOUR, mpl, save, stem_of
from ..steps.backsub import backsubstitute
from ..steps.cusps import cusp_label
from ..steps.direct_kinematics import CuspCheck, triple_solution_check
from ..steps.derive import derived
from ..steps.factor import factorisation
from ..steps.pipeline import analyse_slice
from .completeness import range_verdict


@lru_cache(maxsize=16)
def rho1_text(rho1: Fraction) -> str:
    """``rho1`` as decimal text, or ``p/q`` when it has no finite decimal (a sample between two
    critical values) — for the log.

    >>> rho1_text(Fraction("14.98")), rho1_text(Fraction(1, 3))
    ('14.98', '1/3')
    """
    try:
        return canonical_decimal(rho1)
    except ValueError:
        return fraction_text(Fraction(rho1))


def symbolic_factors(g: Geometry) -> tuple[flint.fmpq_mpoly, tuple[flint.fmpq_mpoly, ...]]:
    """``Q(t, h, rho1)``, the factor of ``Res_a(J, K)`` of degree 24 in ``t`` that involves
    ``rho1``, and the other irreducible factors of that resultant, with ``h`` and ``rho1``
    symbolic."""
    d = derived(g)
    R = cached_resultant(d.J, d.K, param=("r", "h"))
    _, factors = factorisation(R)
    cands = [f for f in factors if degree(f.poly, "r") > 0 and (
        f.degree_t == 24 or (d.degenerate and f.degree_t > 0 and f.multiplicity == 1))]
    if len(cands) != 1 or cands[0].multiplicity != 1:
        raise DegenerateError(f"geometry {g.name}: the kernel resultant with rho1 symbolic has no "
                              "single simple factor of degree 24 in tan(theta1/2)")
    return cands[0].poly, tuple(f.poly for f in factors if f is not cands[0])


def symbolic_Q(g: Geometry) -> flint.fmpq_mpoly:
    """``Q(t, h, rho1)`` of :func:`symbolic_factors`."""
    return symbolic_factors(g)[0]


@dataclass
class SweepSlice:
    rho1: Fraction
    cusps: list[CuspCheck] | None      # None: undecided by every route (``technique`` says why)
    technique: str  # "symbolic Q", "exact pipeline" (fallback), "exact pipeline, paper route"
                    # or "undecided: ..."

    @property
    def count(self) -> int | None:
        """The number of certified cusps, None for an undecided slice."""
        return None if self.cusps is None else len(self.cusps)


#: the factors of the digits a sweep's slice is retried with when a check stays undecided
ESCALATION = (1, 2, 4, 8)
UNDECIDED = "undecided"     # the start of the route of a slice no route decided


class Sweeper:
    """Per-geometry precomputation for fast certified slices (``Q``: the symbolic ``Q`` if
    already at hand, e.g. read from its artifact)."""

    def __init__(self, g: Geometry, digits: int = SWEEP_DIGITS, Q: flint.fmpq_mpoly | None = None):
        self.g = g
        self.digits = digits
        self.d = derived(g)
        self.Q = symbolic_Q(g) if Q is None else Q
        with working_digits(digits):
            self.h = h_ball(g.h2)
            self.Q_table = BivariateBalls(self.Q, "t", "r", {"h": self.h})

    def slice(self, rho1: Fraction) -> SweepSlice:
        """The certified cusps of the slice ``rho1``: by the symbolic ``Q``, else by the exact
        pipeline, at the sweep's digits and, where a check stays undecided (a fourth
        direct-kinematic solution too close to a cusp to tell apart), at twice, four and eight
        times as many: a study of many random geometries meets such slices, and each has an
        answer at some precision. Where the kernel route stays undecided at every precision
        (its condition degenerate at the slice), the paper route decides; where neither does,
        the slice is returned undecided (``cusps`` None, the reasons in ``technique``): a sweep
        or a study never stops for one slice."""
        with working_digits(self.digits):
            try:
                return SweepSlice(rho1, self._fast(rho1), "symbolic Q")
            except (ValueError, CertificationError):
                pass
        # each precision once (the contract's cap may make two factors the same)
        ladder = sorted({min(self.digits * k, PRECISION_RANGE[1]) for k in ESCALATION})
        reasons = []
        for route in ("kernel", "paper"):
            for digits in ladder:
                try:
                    cusps = analyse_slice(self.g, rho1, route, digits).cusps
                except CertificationError as exc:
                    undecided = exc
                    continue
                except DegenerateError as exc:
                    undecided = exc
                    break
                name = "exact pipeline" + (", paper route" if route == "paper" else "")
                return SweepSlice(rho1, cusps, name if digits == self.digits else
                                  f"{name}, {digits} digits")
            reasons.append(f"{route} route up to {digits} digits: {undecided}")
        why = "; ".join(reasons)
        print(f"sweep: geometry {self.g.name}, rho1 = {rho1_text(rho1)} undecided "
              f"({why}); the sweep goes on", file=sys.stderr, flush=True)
        return SweepSlice(rho1, None, f"{UNDECIDED}: {why}")

    def _fast(self, rho1: Fraction) -> list[CuspCheck]:
        r = arb_q(rho1)
        q = self.Q_table.at(r)
        if q.coeffs()[-1].contains(0):
            raise CertificationError("leading coefficient of Q not decided")
        zs = q.roots(tol=flint.arb(10) ** (-self.digits), maxprec=4 * flint.ctx.prec)
        ts = [z.real for z in zs if is_real_root(z, zs)]
        bs = backsubstitute(self.d.J, self.d.K, ts, self.h, r, self.digits)
        checks = [triple_solution_check(self.g, rho1, c.a.real, ts[c.root], self.digits,
                                        self.d.DK, c.chart) for c in bs.couples]
        return sorted((c for c in checks if c.is_cusp), key=lambda c: float(c.theta1_deg.mid()))


_WORKER: Sweeper | None = None


def _init_worker(g: Geometry, digits: int, Q: flint.fmpq_mpoly | None = None) -> None:
    global _WORKER
    _WORKER = Sweeper(g, digits, Q)


def _count(rho1: Fraction) -> tuple[Fraction, int | None, str]:
    s = _WORKER.slice(rho1)
    return rho1, s.count, s.technique


def sweep_counts(g: Geometry, rho1s: list[Fraction], digits: int = SWEEP_DIGITS,
                 workers: int = 1) -> list[tuple[Fraction, int | None, str]]:
    """Certified number of cusps of every slice, in the order given (None for a slice no route
    decides, :meth:`Sweeper.slice`); ``workers`` processes."""
    g = geometry_argument(g)
    rho1s = [leg_length(r, f"rho1s[{k}]") for k, r in enumerate(rho1s)]
    digits = digits_setting(digits, "digits")
    if workers <= 1:
        _init_worker(g, digits)
        return [_count(r) for r in rho1s]
    symbolic_Q(g)  # computed once, inherited by the forked workers
    ctx = mp.get_context("fork")
    with ctx.Pool(workers, initializer=_init_worker, initargs=(g, digits)) as pool:
        return pool.map(_count, rho1s, chunksize=max(1, len(rho1s) // (4 * workers)))


# --- the stages ---------------------------------------------------------------------------------

def sweep_values(start: Fraction, stop: Fraction, step: Fraction) -> list[Fraction]:
    """``start, start + step, ..., <= stop``, exactly."""
    n = int((stop - start) // step)
    return [start + k * step for k in range(n + 1)]


def run_sweep_Q(J: str, K: str, geometry: Geometry, Q: str, cofactors: str,
                sidecar: str) -> dict:
    """The stage ``sweep_Q``: ``Q(t, h, rho1)`` and the other factors of ``Res_a(J, K)``, with
    ``rho1`` symbolic (computed from the geometry: ``J``, ``K`` are the derive stage's)."""
    g, out, out_cofactors = geometry, Q, cofactors
    Q, cofactors = symbolic_factors(g)
    write_poly(out, "Q(t, h, rho1)", Q, "the degree-24 factor of Res_a(J, K) with rho1 symbolic")
    write_polys(out_cofactors, "cofactor", cofactors,
                "another irreducible factor of Res_a(J, K) with rho1 symbolic")
    write_sidecar(sidecar, "symbolic_Q", {"geometry": g.as_text()},
                  outputs=[out, out_cofactors],
                  summary={"degrees": degrees(Q), "terms": len(Q), "cofactors": len(cofactors)})
    return {"degrees": degrees(Q)}


SWEEP_COLUMNS = ["rho1", "cusps", "route"]
CUSP_COLUMNS = ["rho1", "cusp", "alpha_deg", "theta1_deg", "rho2", "rho3", "radius"]


def run_sweep_batch(Q: str, geometry: Geometry, rho1_range: tuple[Fraction, ...], batch: int,
                    batches: int, digits: int, table: str, cusps: str, sidecar: str) -> dict:
    """The stage ``sweep_batch``: every ``batches``-th slice of ``rho1_range``
    (``from:to:step``), starting with the ``batch``-th."""
    g, Q_path, out, out_cusps = geometry, Q, table, cusps
    start, stop, step = rho1_range
    values = sweep_values(start, stop, step)[batch::batches]
    sw = Sweeper(g, digits, read_poly(Q_path, SLICE))
    rows, cusp_rows = [], []
    for k, r in enumerate(values):
        s = sw.slice(r)
        text = canonical_decimal(r)
        rows.append({"rho1": text, "cusps": "" if s.count is None else s.count,
                     "route": s.technique})
        with working_digits(digits):
            for i, c in enumerate(s.cusps or []):
                vals = (c.alpha_deg, c.theta1_deg, c.rho2, c.rho3)
                cusp_rows.append({"rho1": text, "cusp": cusp_label(i),
                                  "alpha_deg": display(c.alpha_deg),
                                  "theta1_deg": display(c.theta1_deg), "rho2": display(c.rho2),
                                  "rho3": display(c.rho3),
                                  "radius": f"{max(radius(v) for v in vals):.3e}"})
        if (k + 1) % 200 == 0:
            print(f"sweep batch {batch}: {k + 1}/{len(values)} slices", file=sys.stderr,
                  flush=True)
    write_table(out, pd.DataFrame(rows, columns=SWEEP_COLUMNS))
    write_table(out_cusps, pd.DataFrame(cusp_rows, columns=CUSP_COLUMNS))
    write_sidecar(sidecar, "sweep_batch",
                  {"geometry": g.as_text(), "from": str(start), "to": str(stop),
                   "step": str(step), "batch": batch, "batches": batches, "digits": digits},
                  inputs=[Q_path], outputs=[out, out_cusps],
                  summary={"slices": len(rows), "undecided": undecided_rho1(rows)})
    return {"slices": len(rows)}


def undecided_rho1(rows) -> list[str]:
    """The ``rho1`` of the slices no route decided (rows of a sweep table)."""
    return [r["rho1"] for r in rows if str(r["route"]).startswith(UNDECIDED)]


def run(batches: list[str], batch_cusps: list[str], critical: str, completeness: str,
        sweep: str, cusps: str, png: str, svg: str, pdf: str, sidecar: str) -> dict:
    """The stage ``sweep``: the batches concatenated in the order of ``rho1``, the counts drawn
    with the critical values marked; whether the counts are complete by proof (the
    ``completeness`` stage over the same range)."""
    batch_paths, cusp_paths, critical_path, out, out_cusps = (batches, batch_cusps, critical,
                                                              sweep, cusps)
    key = lambda col: col.map(Fraction)  # noqa: E731  exact order of the decimal text
    sweep = pd.concat([pd.read_csv(p, dtype=str) for p in batch_paths], ignore_index=True)
    sweep = sweep.sort_values("rho1", key=key, kind="stable").reset_index(drop=True)
    cusps = pd.concat([pd.read_csv(p, dtype=str) for p in cusp_paths], ignore_index=True)
    cusps = cusps.sort_values("rho1", key=key, kind="stable").reset_index(drop=True)
    write_table(out, sweep)
    write_table(out_cusps, cusps)
    counts = pd.to_numeric(sweep["cusps"], errors="coerce")     # NaN: undecided slices
    critical = pd.read_csv(critical_path, dtype=str) if critical_path else None
    proof = (pd.read_csv(completeness, dtype=str, keep_default_na=False) if completeness
             else None)
    complete = range_verdict(proof) if proof is not None else RangeCompleteness.NOT_CHECKED
    figure = sweep_figure(sweep, stem_of(png, svg, pdf), critical, proof)
    write_sidecar(sidecar, "sweep", {},
                  inputs=batch_paths + cusp_paths + [p for p in (critical_path, completeness) if p],
                  outputs=[out, out_cusps] + figure,
                  summary={"slices": len(sweep),
                           "max_cusps": None if counts.isna().all() else int(counts.max()),
                           "fallbacks": int((sweep["route"] != "symbolic Q").sum()),
                           "undecided": undecided_rho1(sweep.to_dict("records")),
                           "complete": complete})
    return {"slices": len(sweep)}


def sweep_figure(sweep, stem, critical=None, proof=None) -> list:
    """The certified number of cusps per slice as a step function of ``rho1`` (PNG and SVG),
    with the critical values (exact, from the discriminant) marked, and the completeness proof
    (``proof``: the table of the ``completeness`` stage): its verdict in the title, its
    exceptional values (each decided) as ticks under the axis."""
    plt = mpl()
    counts = pd.to_numeric(sweep["cusps"], errors="coerce")
    decided = counts.notna().to_numpy()
    r_all = sweep["rho1"].map(lambda x: float(Fraction(x))).to_numpy()
    r, n = r_all[decided], counts[decided].astype(int).to_numpy()
    if not len(n):
        n = np.zeros(1, dtype=int)          # every slice undecided: an empty frame of axes
    fig, ax = plt.subplots(figsize=(7.0, 3.2))
    ax.step(r, n[:len(r)], where="mid", color=CUSP_COLOUR, lw=1.2,
            label="sweep (certified slices)")
    if not decided.all():
        ax.plot(r_all[~decided], [-0.2] * int((~decided).sum()), "x", color=CURVE_COLOUR,
                label=f"undecided slices ({int((~decided).sum())})")
        ax.legend(fontsize=7, loc="upper left")
    if critical is not None and len(critical):
        xs = critical["rho1_lo"].map(lambda x: float(Fraction(x))).to_numpy()
        ax.vlines(xs, -0.5, int(n.max()) + 2, colors=CURVE_COLOUR, lw=0.6, alpha=0.7,
                  label=f"critical values ({len(xs)})")
        ax.legend(fontsize=7, loc="upper left")
    if proof is not None:
        values = [float(Fraction(x)) for x in proof["rho1"] if x != "every"]
        if values:
            ax.plot(values, [-0.35] * len(values), "|", color=CUSP_COLOUR, ms=6, alpha=0.8,
                    label=f"completeness: exceptional rho1, each decided ({len(set(values))})")
            ax.legend(fontsize=7, loc="upper left")
    ax.set_xlabel(r"$\rho_1$ (length units)")
    ax.set_ylabel("number of cusps")
    ax.set_yticks(range(0, int(n.max()) + 3, 2))
    verdict = "" if proof is None else f"\nno cusp outside Q: {range_verdict(proof)}"
    ax.set_title(f"Certified cusp count of {len(r)} slices; critical values from the "
                 f"discriminant of Q{verdict}", fontsize=9)
    ax.grid(alpha=0.3)
    return save(fig, stem)
