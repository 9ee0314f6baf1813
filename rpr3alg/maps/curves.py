"""Stage ``curves``: the whole singular curve ``F1 = 0`` of a slice, traced by continuation.

``F1(a, t)`` with ``a = tan(alpha/2)``, ``t = tan(theta1/2)`` becomes, multiplied by
``cos^4(alpha/2) cos^4(theta1/2)``, a smooth doubly periodic function of ``(alpha, theta1)``: the
curve is traced on the torus, so crossing ``alpha = 180`` or ``theta1 = 180`` degrees is no event
at all. Seeds come from the roots of ``F1`` on a grid of ``theta1`` values *and* on a grid of
``alpha`` values (so vertical and horizontal tangents are both covered); from each seed not yet
on a traced branch, a predictor-corrector continuation follows the curve in both directions until
it closes up or meets a singular point of ``F1`` (a node or tangency, where the gradient
vanishes). Through a node the gradient of ``F1`` reverses along the branch; elsewhere a reversed
gradient means the corrector landed on another piece of the curve (near a node that is not one:
an avoided crossing, as for a sliver platform), so a reversal is accepted only at a step as small
as a node's and the branch keeps to its own piece. The step is controlled so that consecutive points are closer than the tolerance both
in ``(alpha, theta1)`` and in the joint plane ``(rho2, rho3)`` of equation (9).

The float work is done in units of the slice's length scale (:func:`rpr3alg.core.scale.length_scale`,
an exact power of ten), so the traced curve in ``(alpha, theta1)`` does not depend on the unit of
length. The default tolerance follows the slice (:func:`default_tolerance`), and so does the cap
on the steps of a branch: a branch that reaches it raises :class:`rpr3alg.core.errors.LimitError`
instead of being returned as if it ended at a singular point.

The curve points are display geometry (floats); the certified results are the cusps.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import flint
import numpy as np
import pandas as pd

from ..core.artifacts import read_poly, write_sidecar, write_table
from ..core.errors import LimitError
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry, congruent_turn
from ..core.polys import SLICE, fmpq
from ..core.scale import decimals_for, default_box, length_scale, one_significant, slice_reach, sqrt_bounds

TWO_PI = 2 * math.pi
COS_MAX_TURN = math.cos(math.radians(8))  # largest turn of the tangent per step
TOLERANCE_DEFAULT = "default (1/1000 of the default box width)"
# Bounds on the curve, from its degrees (4 in tan(alpha/2), 4 in tan(theta1/2)): a line
# theta1 = const or alpha = const meets it at most 4 times, so its length on the torus is at
# most 16 pi; a level line rho2 = const or rho3 = const (degree 2 and 2) at most
# 4 * 2 + 4 * 2 = 16 times, so its length in the joint plane is at most 16 (w2 + w3) for the
# widths w2, w3 of the reach of the slice.
CROSSINGS = 16
STEP_CAP_FACTOR = 4          # accepted steps are shorter than the largest allowed ones
STEP_CAP_CEILING = 2_000_000  # points per branch direction (about 200 MB): never more


def default_tolerance(g: Geometry, rho1: Fraction) -> Fraction:
    """The tracer's largest gap in the joint plane by default: a thousandth of the larger
    width of :func:`rpr3alg.core.scale.default_box`, to one significant digit (it scales with the
    slice).

    >>> from rpr3alg.core.geometry import Geometry
    >>> g = Geometry.from_text("paper", {"A2x": "15.91", "A3x": "0", "A3y": "10",
    ...                                  "d1": "17.04", "d2": "16.54", "d3": "20.84"})
    >>> str(default_tolerance(g, Fraction("14.98"))), str(default_tolerance(g, Fraction(17)))
    ('1/20', '1/20')
    """
    lo2, hi2, lo3, hi3 = default_box(g, Fraction(rho1))
    return one_significant(max(hi2 - lo2, hi3 - lo3) / 1000)


def step_cap(g: Geometry, rho1: Fraction, tol, max_angle_step: float = 0.02) -> int:
    """Most steps a branch may take in one direction: a few times the steps the longest
    possible curve needs (its length bounds in the joint plane over the tolerance, and on the
    torus over the largest angle step), at most :data:`STEP_CAP_CEILING`."""
    lo2, hi2, lo3, hi3 = slice_reach(g, Fraction(rho1))
    joint = CROSSINGS * float((hi2 - lo2 + hi3 - lo3) / Fraction(tol))
    torus = CROSSINGS * math.pi / max_angle_step
    return min(STEP_CAP_CEILING, int(STEP_CAP_FACTOR * (joint / 0.9 + torus)) + 1000)


def _float_coefficients(F1: flint.fmpq_mpoly, h2: Fraction, rho1: Fraction,
                        unit: Fraction = Fraction(1)) -> np.ndarray:
    """``C[i, j]`` with ``F1(a, t) = sum C[i, j] a^i t^j`` at the slice, divided by a positive
    constant (floats of order one). ``h = unit * hh`` is substituted and the coefficients are
    normalised by their largest magnitude exactly, before any float is made."""
    F = F1.subs({"r": fmpq(rho1)})
    ia, it, ih = (SLICE.variable_to_index(v) for v in "ath")
    degs = F.degrees()
    u = fmpq(unit)
    hq = sqrt_bounds(Fraction(h2) / Fraction(unit) ** 2)[1]   # rational bound of h / unit
    hqf = fmpq(hq)
    terms = [(int(e[ia]), int(e[it]), int(e[ih]), c * u ** int(e[ih])) for e, c in F.terms()]
    M = max((abs(v) * hqf ** kh for _, _, kh, v in terms), default=flint.fmpq(0))
    C = np.zeros((int(degs[ia]) + 1, int(degs[it]) + 1))
    if M == 0:
        return C
    ratio = math.sqrt(float(Fraction(h2) / Fraction(unit) ** 2 / hq ** 2)) if hq else 0.0
    for i, j, kh, v in terms:
        if kh and not hq:
            continue
        w = v * hqf ** kh / M                   # of order one at most
        C[i, j] += float(Fraction(int(w.p), int(w.q))) * ratio ** kh
    return C / np.abs(C).max()


@dataclass
class TrigCurve:
    """``F(alpha, theta1) = sum C[i, j] s_a^i c_a^(m-i) s_t^j c_t^(n-j)`` with ``s = sin(x/2)``,
    ``c = cos(x/2)``: ``F1`` times ``cos^m(alpha/2) cos^n(theta1/2)``, periodic and smooth."""

    C: np.ndarray

    @property
    def m(self) -> int:
        return self.C.shape[0] - 1

    @property
    def n(self) -> int:
        return self.C.shape[1] - 1

    def __post_init__(self):
        self._rows = [list(map(float, row)) for row in self.C]

    @staticmethod
    def _basis(x: float, d: int) -> tuple[list[float], list[float]]:
        """``s^k c^(d-k)`` and their derivatives in ``x`` (pure Python: tiny and hot)."""
        s, c = math.sin(x / 2), math.cos(x / 2)
        sp_ = [1.0] * (d + 2)
        cp = [1.0] * (d + 2)
        for k in range(1, d + 2):
            sp_[k] = sp_[k - 1] * s
            cp[k] = cp[k - 1] * c
        v = [sp_[k] * cp[d - k] for k in range(d + 1)]
        # d/dx of s^k c^(d-k) = (k s^(k-1) c^(d-k+1) - (d-k) s^(k+1) c^(d-k-1)) / 2
        dv = [0.5 * ((k * sp_[k - 1] * cp[d - k + 1] if k else 0.0)
                     - ((d - k) * sp_[k + 1] * cp[d - k - 1] if d - k else 0.0))
              for k in range(d + 1)]
        return v, dv

    def value_grad(self, alpha: float, theta: float) -> tuple[float, float, float]:
        va, dva = self._basis(alpha, self.m)
        vt, dvt = self._basis(theta, self.n)
        F = Fa = Ft = 0.0
        for i, row in enumerate(self._rows):
            rv = sum(c * x for c, x in zip(row, vt))
            F += va[i] * rv
            Fa += dva[i] * rv
            Ft += va[i] * sum(c * x for c, x in zip(row, dvt))
        return F, Fa, Ft

    def alphas_at(self, theta: float) -> list[float]:
        """Real roots ``alpha`` of ``F(., theta)`` (via the polynomial in ``tan(alpha/2)``)."""
        vt, _ = self._basis(theta, self.n)
        return _angles_from(self.C @ np.array(vt))   # coefficients of s_a^i c_a^(m-i)

    def thetas_at(self, alpha: float) -> list[float]:
        va, _ = self._basis(alpha, self.m)
        return _angles_from(np.array(va) @ self.C)


def _angles_from(coeffs: np.ndarray) -> list[float]:
    """Angles x with ``sum coeffs[i] sin^i(x/2) cos^(d-i)(x/2) = 0``."""
    scale = np.abs(coeffs).max()
    if scale == 0:
        return []
    out = []
    if abs(coeffs[-1]) < 1e-12 * scale:       # x = 180 degrees (tan(x/2) infinite)
        out.append(math.pi)
    c = np.trim_zeros(coeffs[::-1] / scale, "f")
    if len(c) > 1:
        for z in np.roots(c):
            if abs(z.imag) < 1e-7 * max(1.0, abs(z)):
                out.append(2 * math.atan(z.real))
    return out


def _scaled_geometry(g: Geometry, rho1: Fraction, unit: Fraction) -> tuple[float, ...]:
    """``(rho1, d1, A2x, p, h, A3x, A3y)`` in units of ``unit`` (floats)."""
    h = math.sqrt(float(g.h2 / unit ** 2))
    return tuple(float(Fraction(x) / unit) for x in (rho1, g.d1, g.A2x, g.p)) + (h,) + \
        tuple(float(x / unit) for x in (g.A3x, g.A3y))


def joint_coordinates(g: Geometry, rho1, alpha, theta, unit: Fraction = Fraction(1)):
    """Equation (9): ``(rho2, rho3)`` of configurations ``(alpha, theta1)`` (floats, arrays ok),
    in multiples of ``unit``; computed in units of the slice's length scale."""
    rho1 = Fraction(rho1)
    s = length_scale(g, rho1)
    r, d1, a2x, p, h, a3x, a3y = _scaled_geometry(g, rho1, s)
    c1, s1, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    x2 = r * c1 + d1 * ca - a2x
    y2 = r * s1 + d1 * sa
    x3 = r * c1 + p * ca - h * sa - a3x
    y3 = r * s1 + p * sa + h * ca - a3y
    back = float(s / Fraction(unit))
    return np.hypot(x2, y2) * back, np.hypot(x3, y3) * back


def joint_offsets(g: Geometry, rho1, alpha, theta, origin: tuple[Fraction, Fraction],
                  unit: Fraction = Fraction(1)):
    """Equation (9) as offsets ``(rho2 - o2, rho3 - o3)`` from an exact ``origin``, in
    multiples of ``unit`` (floats, arrays ok): accurate whatever the distance of the slice from
    0 (at ``rho1 = 1e20`` the leg lengths differ from each other in their 20th digit, beyond a
    double, their offsets from the box do not).

    With ``L = rho1 e(theta1) + v(alpha)``: ``|L| - o = N / (|L| + o)``,
    ``N = 2 rho1 (e0 + e.v) + |v|^2 - e0^2`` for ``e0 = rho1 - o`` (exact), free of the
    cancellation of ``|L| - o``."""
    rho1 = Fraction(rho1)
    u = Fraction(unit)
    r = float(rho1 / u)
    c1, s1, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    d1, a2x, p, a3x, a3y = (float(Fraction(x) / u) for x in (g.d1, g.A2x, g.p, g.A3x, g.A3y))
    h = math.sqrt(float(g.h2 / u ** 2))
    out = []
    for (vx, vy), o in (((d1 * ca - a2x, d1 * sa), origin[0]),
                        ((p * ca - h * sa - a3x, p * sa + h * ca - a3y), origin[1])):
        e0, ou = float((rho1 - Fraction(o)) / u), float(Fraction(o) / u)
        ev = c1 * vx + s1 * vy
        N = 2 * r * (e0 + ev) + vx * vx + vy * vy - e0 * e0
        length = np.sqrt(np.maximum(r * r + 2 * r * ev + vx * vx + vy * vy, 0.0))
        D = length + ou
        out.append(np.where(D > 0, N / np.where(D > 0, D, 1.0), length - ou))
    return out[0], out[1]


@dataclass
class Branch:
    alpha: np.ndarray    # unwrapped along the branch (radians)
    theta: np.ndarray
    closed: bool


class Tracer:
    """Predictor-corrector continuation of ``F = 0`` on the torus; the joint-plane distances
    are measured in units of the slice's length scale (``tol`` is given in length units)."""

    def __init__(self, curve: TrigCurve, g: Geometry, rho1, tol,
                 max_angle_step: float = 0.02, max_steps: int | None = None,
                 tol_source: str = "config"):
        rho1 = Fraction(rho1)
        self.f, self.g, self.rho1_exact = curve, g, rho1
        self.tol_source = tol_source      # "auto" (default_tolerance) or "config"
        self.scale = length_scale(g, rho1)
        self.tol_exact = _as_fraction(tol)
        self.tol = float(self.tol_exact / self.scale)       # in units of the scale
        self.hmax = max_angle_step
        self.hmin = 1e-7
        self.hnode = 4 * self.hmin     # the largest step through a node (reversing the gradient)
        self.max_steps = max_steps if max_steps is not None else \
            step_cap(g, rho1, self.tol_exact, max_angle_step)
        self.rho1, d1, a2x, p, h, a3x, a3y = _scaled_geometry(g, rho1, self.scale)
        self._geo = (d1, a2x, p, h, a3x, a3y)

    def correct(self, a: float, t: float, iters: int = 8) -> tuple[float, float, bool]:
        for _ in range(iters):
            F, Fa, Ft = self.f.value_grad(a, t)
            n2 = Fa * Fa + Ft * Ft
            if n2 < 1e-24:
                return a, t, False
            a, t = a - F * Fa / n2, t - F * Ft / n2
            if abs(F) < 1e-13:
                return a, t, True
        F, _, _ = self.f.value_grad(a, t)
        return a, t, abs(F) < 1e-10

    def joint(self, a: float, t: float) -> tuple[float, float]:
        """Equation (9) for one point, in units of the scale (the hot path of
        :func:`joint_coordinates`)."""
        d1, a2x, p, h, a3x, a3y = self._geo
        c1, s1, ca, sa = math.cos(t), math.sin(t), math.cos(a), math.sin(a)
        r = self.rho1
        return (math.hypot(r * c1 + d1 * ca - a2x, r * s1 + d1 * sa),
                math.hypot(r * c1 + p * ca - h * sa - a3x, r * s1 + p * sa + h * ca - a3y))

    def trace(self, a0: float, t0: float, direction: float, max_steps: int | None = None):
        """Points from ``(a0, t0)`` along ``direction * tangent``; returns (points, closed).
        Raises :class:`LimitError` if the branch neither ends nor closes within ``max_steps``
        (default: :func:`step_cap`)."""
        max_steps = self.max_steps if max_steps is None else max_steps
        pts = [(a0, t0)]
        j_prev = self.joint(a0, t0)
        h = self.hmax / 4
        F, Fa, Ft = self.f.value_grad(a0, t0)
        nrm0 = math.hypot(Fa, Ft)
        tan_prev = (-Ft * direction / nrm0, Fa * direction / nrm0)
        # the tangent is orient * rot(grad F) / |grad F|; along a smooth branch the gradient turns
        # continuously, so orient changes only through a node (where the gradient vanishes)
        orient = 1.0 if direction > 0 else -1.0
        travelled = 0.0
        for _ in range(max_steps):
            a, t = pts[-1]
            ok = False
            while h >= self.hmin:
                pa, pt = a + h * tan_prev[0], t + h * tan_prev[1]
                ca, ct, conv = self.correct(pa, pt)
                if conv and math.hypot(ca - pa, ct - pt) < 0.2 * h:
                    _, Fa, Ft = self.f.value_grad(ca, ct)
                    nrm = math.hypot(Fa, Ft)
                    if nrm > 0:
                        tan = (-Ft * orient / nrm, Fa * orient / nrm)
                        dot = tan[0] * tan_prev[0] + tan[1] * tan_prev[1]
                        # a reversed gradient at a step larger than a node's: the corrector
                        # landed on another piece of the curve (the other side of an avoided
                        # crossing, a sheet close by), not through a node: a smaller step
                        flip = dot < 0
                        if flip:
                            tan, dot = (-tan[0], -tan[1]), -dot
                        jn = self.joint(ca, ct)
                        if (dot > COS_MAX_TURN and math.dist(jn, j_prev) <= 0.9 * self.tol
                                and (not flip or h <= self.hnode)):
                            ok = True
                            break
                h /= 2
            if not ok:
                return np.array(pts), False      # a singular point of F: the branch ends here
            travelled += math.hypot(ca - a, ct - t)
            pts.append((ca, ct))
            j_prev, tan_prev = jn, tan
            if flip:
                orient = -orient
            h = min(self.hmax, h * 1.5)
            # closed up: back at the start (modulo 2 pi) after going some way
            da = (ca - a0 + math.pi) % TWO_PI - math.pi
            dt = (ct - t0 + math.pi) % TWO_PI - math.pi
            if travelled > 4 * self.hmax and math.hypot(da, dt) < 0.75 * h:
                if math.dist(self.joint(ca, ct), self.joint(a0, t0)) <= 0.9 * self.tol:
                    return np.array(pts), True
        raise self._limit(max_steps)

    def _limit(self, cap: int) -> LimitError:
        g, rho1 = self.g, self.rho1_exact
        lo2, hi2, lo3, hi3 = slice_reach(g, rho1)
        try:
            tol = canonical_decimal(self.tol_exact)
        except ValueError:
            tol = str(self.tol_exact)
        if self.tol_source == "auto":
            used = (f"the tolerance (largest gap in the joint plane) {tol} length units, set by "
                    f"curves.tolerance: auto ({TOLERANCE_DEFAULT})")
            advice = (f"Set curves.tolerance to a value above the {tol} used (a coarser curve "
                      "takes fewer steps)")
        else:
            used = (f"the tolerance (largest gap in the joint plane) {tol} length units, set by "
                    "curves.tolerance in the config")
            advice = (f"Raise curves.tolerance above {tol} (auto gives "
                      f"{float(default_tolerance(g, rho1)):g} for this slice)")
        return LimitError(
            f"curves: a branch of the singular curve of {g.name} at rho1 = {float(rho1):g} "
            f"neither closed nor ended within the step cap of {cap} steps, with {used}, where "
            f"the slice's reach is {float(hi2 - lo2):.4g} x {float(hi3 - lo3):.4g} length units "
            f"(scale {float(self.scale):g}); the branch is not complete, nothing was written. "
            f"{advice}.")


def _as_fraction(x) -> Fraction:
    """A tolerance given as Fraction, int, decimal text or float (a float by its shortest
    decimal text, the one a user wrote)."""
    if isinstance(x, float):
        return Fraction(repr(float(x)))
    return Fraction(x)


def _cell(a: float, t: float, size: float) -> tuple[int, int]:
    return (int(((a + math.pi) % TWO_PI) // size), int(((t + math.pi) % TWO_PI) // size))


def trace_singular_curve(F1: flint.fmpq_mpoly, g: Geometry, rho1: Fraction, tol=None,
                         seeds_per_axis: int = 360, max_steps: int | None = None,
                         tol_source: str | None = None) -> list[Branch]:
    """All branches of the singular curve of the slice ``rho1`` (see the module docstring);
    ``tol`` in length units, None for :func:`default_tolerance`; ``max_steps`` per branch
    direction, None for :func:`step_cap`; ``tol_source`` (``"auto"`` or ``"config"``, by
    default from ``tol``) for the message at the step cap."""
    rho1 = Fraction(rho1)
    if tol_source is None:
        tol_source = "auto" if tol is None else "config"
    if tol is None:
        tol = default_tolerance(g, rho1)
    s = length_scale(g, rho1)
    curve = TrigCurve(_float_coefficients(F1, g.h2, rho1, s))
    tracer = Tracer(curve, g, rho1, tol, max_steps=max_steps, tol_source=tol_source)
    seeds = []
    grid = np.linspace(-math.pi, math.pi, seeds_per_axis, endpoint=False) + 1e-3
    for th in grid:
        seeds += [(a, th) for a in curve.alphas_at(th)]
    for al in grid:
        seeds += [(al, t) for t in curve.thetas_at(al)]
    cell = 0.03
    covered: set[tuple[int, int]] = set()
    branches: list[Branch] = []
    for a0, t0 in seeds:
        a0, t0, conv = tracer.correct(a0, t0)
        if not conv or _cell(a0, t0, cell) in covered:
            continue
        fwd, closed = tracer.trace(a0, t0, 1.0)
        if closed:
            pts = fwd
        else:
            bwd, _ = tracer.trace(a0, t0, -1.0)
            pts = np.vstack([bwd[::-1], fwd[1:]])
        if len(pts) < 2:
            continue
        for a, t in pts:
            ci, cj = _cell(a, t, cell)
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    covered.add((ci + di, cj + dj))
        branches.append(Branch(pts[:, 0], pts[:, 1], closed))
    turn = congruent_turn(g)
    if turn is not None:
        # a congruent design: the line alpha0 + 180 deg is singular all along but is not in its
        # reduced F1 (rpr3alg.steps.derive.degenerate_design); drawn as one closed branch, its
        # points no farther apart in the joint plane than tol (|d rho_k / d theta1| <= rho1)
        n = min(int(2 * math.pi * math.sqrt(2) * float(rho1 / Fraction(tol))) + 2,
                max_steps or step_cap(g, rho1, tol))
        th = np.linspace(-math.pi, math.pi, n, endpoint=False)
        branches.append(Branch(np.full(n, math.pi if turn == 0 else 0.0), th, True))
    return branches


def wrap_degrees(x: np.ndarray) -> np.ndarray:
    """Radians to degrees in (-180, 180]."""
    d = np.degrees(x)
    return 180.0 - (180.0 - d) % 360.0


def curves_table(branches: list[Branch], g: Geometry, rho1: Fraction):
    rows = []
    nd = decimals_for(length_scale(g, Fraction(rho1)))
    for b, br in enumerate(branches, 1):
        r2, r3 = joint_coordinates(g, rho1, br.alpha, br.theta)
        rows.append(pd.DataFrame({
            "branch": b, "point": np.arange(len(br.alpha)), "closed": br.closed,
            "alpha_deg": np.round(wrap_degrees(br.alpha), 12),
            "theta1_deg": np.round(wrap_degrees(br.theta), 12),
            "rho2": np.round(r2, nd), "rho3": np.round(r3, nd)}))
    cols = ["branch", "point", "closed", "alpha_deg", "theta1_deg", "rho2", "rho3"]
    return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame(columns=cols)


def cusp_clearance(cusp, curves, arc: float) -> float:
    """Distance from the cusp (``cusp.rho2``, ``cusp.rho3``) to the nearest point of the traced
    curve (a :func:`curves_table`) that is not on its own two arms (farther than ``arc`` along
    the curve, or on another branch)."""
    pts = curves[["rho2", "rho3"]].to_numpy()
    branch = curves["branch"].to_numpy()
    d = np.hypot(pts[:, 0] - cusp.rho2, pts[:, 1] - cusp.rho3)
    k = int(np.argmin(d))
    idx = np.where(branch == branch[k])[0]
    arm = pts[idx]
    pos = int(np.where(idx == k)[0][0])
    seg = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(arm, axis=0).T))])
    along = np.abs(seg - seg[pos])
    if bool(curves["closed"].to_numpy()[k]):
        along = np.minimum(along, seg[-1] - along)
    far = np.ones(len(pts), dtype=bool)
    far[idx] = along > arc
    return float(d[far].min()) if far.any() else math.inf


def run(F1: str, geometry: Geometry, rho1: Fraction, tolerance, table: str,
        sidecar: str) -> dict:
    """The stage: ``tolerance`` (length units; Fraction, decimal text or float) None means
    :func:`default_tolerance`; the sidecar records the tolerance used and
    ``tolerance_source``. Raises :class:`LimitError` (and writes nothing) if a branch reaches
    the step cap."""
    g, tol, out, F1_path = geometry, tolerance, table, F1
    rho1 = Fraction(rho1)
    if tol is None:
        tol, source = default_tolerance(g, rho1), TOLERANCE_DEFAULT
    else:
        tol, source = _as_fraction(tol), "config"
    branches = trace_singular_curve(read_poly(F1_path, SLICE), g, rho1, tol,
                                    tol_source="config" if source == "config" else "auto")
    frame = curves_table(branches, g, rho1)
    write_table(out, frame)
    summary = {"branches": len(branches), "closed": sum(b.closed for b in branches),
               "points": len(frame), "step_cap": step_cap(g, rho1, tol)}
    try:
        tol_text = canonical_decimal(tol)
    except ValueError:
        tol_text = f"{tol.numerator}/{tol.denominator}"
    write_sidecar(sidecar, "curves",
                  {"rho1": canonical_decimal(rho1), "tolerance": tol_text,
                   "tolerance_source": source}, inputs=[F1_path],
                  outputs=[out], summary=summary)
    return summary
