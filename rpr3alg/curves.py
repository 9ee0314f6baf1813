"""Stage ``curves``: the whole singular curve ``F1 = 0`` of a slice, traced by continuation.

``F1(a, t)`` with ``a = tan(alpha/2)``, ``t = tan(theta1/2)`` becomes, multiplied by
``cos^4(alpha/2) cos^4(theta1/2)``, a smooth doubly periodic function of ``(alpha, theta1)``: the
curve is traced on the torus, so crossing ``alpha = 180`` or ``theta1 = 180`` degrees is no event
at all. Seeds come from the roots of ``F1`` on a grid of ``theta1`` values *and* on a grid of
``alpha`` values (so vertical and horizontal tangents are both covered); from each seed not yet
on a traced branch, a predictor-corrector continuation follows the curve in both directions until
it closes up or meets a singular point of ``F1`` (a node or tangency, where the gradient
vanishes). The step is controlled so that consecutive points are closer than the tolerance both
in ``(alpha, theta1)`` and in the joint plane ``(rho2, rho3)`` of equation (9).

The curve points are display geometry (floats); the certified results are the cusps.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import flint
import numpy as np

from .geometry import Geometry
from .polys import SLICE, fmpq

TWO_PI = 2 * math.pi
COS_MAX_TURN = math.cos(math.radians(8))  # largest turn of the tangent per step


def _float_coefficients(F1: flint.fmpq_mpoly, h: float, rho1: Fraction) -> np.ndarray:
    """``C[i, j]`` with ``F1(a, t) = sum C[i, j] a^i t^j`` at the slice (floats, scaled)."""
    F = F1.subs({"r": fmpq(rho1)})
    ia, it, ih = (SLICE.variable_to_index(v) for v in "ath")
    degs = F.degrees()
    C = np.zeros((int(degs[ia]) + 1, int(degs[it]) + 1))
    for exps, c in F.terms():
        C[exps[ia], exps[it]] += float(c) * h ** int(exps[ih])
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


def joint_coordinates(g: Geometry, rho1: float, alpha, theta):
    """Equation (9): ``(rho2, rho3)`` of configurations ``(alpha, theta1)`` (floats, arrays ok)."""
    h = math.sqrt(float(g.h2))
    p = float(g.p)
    c1, s1, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    x2 = rho1 * c1 + float(g.d1) * ca - float(g.A2x)
    y2 = rho1 * s1 + float(g.d1) * sa
    x3 = rho1 * c1 + p * ca - h * sa - float(g.A3x)
    y3 = rho1 * s1 + p * sa + h * ca - float(g.A3y)
    return np.hypot(x2, y2), np.hypot(x3, y3)


@dataclass
class Branch:
    alpha: np.ndarray    # unwrapped along the branch (radians)
    theta: np.ndarray
    closed: bool


class Tracer:
    """Predictor-corrector continuation of ``F = 0`` on the torus."""

    def __init__(self, curve: TrigCurve, g: Geometry, rho1: float, tol: float,
                 max_angle_step: float = 0.02):
        self.f, self.g, self.rho1, self.tol = curve, g, rho1, tol
        self.hmax = max_angle_step
        self.hmin = 1e-7
        self._geo = (float(g.d1), float(g.A2x), float(g.p), math.sqrt(float(g.h2)),
                     float(g.A3x), float(g.A3y))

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
        """Equation (9) for one point (the hot path of :func:`joint_coordinates`)."""
        d1, a2x, p, h, a3x, a3y = self._geo
        c1, s1, ca, sa = math.cos(t), math.sin(t), math.cos(a), math.sin(a)
        r = self.rho1
        return (math.hypot(r * c1 + d1 * ca - a2x, r * s1 + d1 * sa),
                math.hypot(r * c1 + p * ca - h * sa - a3x, r * s1 + p * sa + h * ca - a3y))

    def trace(self, a0: float, t0: float, direction: float, max_steps: int = 200000):
        """Points from ``(a0, t0)`` along ``direction * tangent``; returns (points, closed)."""
        pts = [(a0, t0)]
        j_prev = self.joint(a0, t0)
        h = self.hmax / 4
        F, Fa, Ft = self.f.value_grad(a0, t0)
        nrm0 = math.hypot(Fa, Ft)
        tan_prev = (-Ft * direction / nrm0, Fa * direction / nrm0)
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
                        tan = (-Ft / nrm, Fa / nrm)
                        dot = tan[0] * tan_prev[0] + tan[1] * tan_prev[1]
                        if dot < 0:
                            tan, dot = (-tan[0], -tan[1]), -dot
                        jn = self.joint(ca, ct)
                        if dot > COS_MAX_TURN and math.dist(jn, j_prev) <= 0.9 * self.tol:
                            ok = True
                            break
                h /= 2
            if not ok:
                return np.array(pts), False      # a singular point of F: the branch ends here
            travelled += math.hypot(ca - a, ct - t)
            pts.append((ca, ct))
            j_prev, tan_prev = jn, tan
            h = min(self.hmax, h * 1.5)
            # closed up: back at the start (modulo 2 pi) after going some way
            da = (ca - a0 + math.pi) % TWO_PI - math.pi
            dt = (ct - t0 + math.pi) % TWO_PI - math.pi
            if travelled > 4 * self.hmax and math.hypot(da, dt) < 0.75 * h:
                if math.dist(self.joint(ca, ct), self.joint(a0, t0)) <= 0.9 * self.tol:
                    return np.array(pts), True
        return np.array(pts), False


def _cell(a: float, t: float, size: float) -> tuple[int, int]:
    return (int(((a + math.pi) % TWO_PI) // size), int(((t + math.pi) % TWO_PI) // size))


def trace_singular_curve(F1: flint.fmpq_mpoly, g: Geometry, rho1: Fraction, tol: float = 0.05,
                         seeds_per_axis: int = 360) -> list[Branch]:
    """All branches of the singular curve of the slice ``rho1`` (see the module docstring)."""
    h = math.sqrt(float(g.h2))
    curve = TrigCurve(_float_coefficients(F1, h, rho1))
    tracer = Tracer(curve, g, float(rho1), tol)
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
    return branches


def wrap_degrees(x: np.ndarray) -> np.ndarray:
    """Radians to degrees in (-180, 180]."""
    d = np.degrees(x)
    return 180.0 - (180.0 - d) % 360.0


def curves_table(branches: list[Branch], g: Geometry, rho1: Fraction):
    import pandas as pd
    rows = []
    for b, br in enumerate(branches, 1):
        r2, r3 = joint_coordinates(g, float(rho1), br.alpha, br.theta)
        rows.append(pd.DataFrame({
            "branch": b, "point": np.arange(len(br.alpha)), "closed": br.closed,
            "alpha_deg": np.round(wrap_degrees(br.alpha), 12),
            "theta1_deg": np.round(wrap_degrees(br.theta), 12),
            "rho2": np.round(r2, 12), "rho3": np.round(r3, 12)}))
    cols = ["branch", "point", "closed", "alpha_deg", "theta1_deg", "rho2", "rho3"]
    return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame(columns=cols)


def run(derive_dir: str, g: Geometry, rho1: Fraction, tol: float, out: str) -> dict:
    from pathlib import Path

    from .artifacts import read_poly, write_sidecar, write_table
    from .exact import canonical_decimal
    F1_path = Path(derive_dir) / "F1.poly"
    branches = trace_singular_curve(read_poly(F1_path, SLICE), g, rho1, tol)
    table = curves_table(branches, g, rho1)
    write_table(out, table)
    summary = {"branches": len(branches), "closed": sum(b.closed for b in branches),
               "points": len(table)}
    write_sidecar(Path(out).with_suffix(".json"), "curves",
                  {"rho1": canonical_decimal(rho1), "tolerance": tol}, inputs=[F1_path],
                  outputs=[out], summary=summary)
    return summary
