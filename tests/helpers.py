"""Plain constants and functions the test modules share, imported as ``from ..helpers import X``
(a test module never imports another test module; fixtures live in ``conftest.py``)."""
from __future__ import annotations

from fractions import Fraction
from pathlib import Path

from rpr3alg.core.artifacts import write_poly
from rpr3alg.core.geometry import Geometry

ROOT = Path(__file__).resolve().parents[1]          # the repository (the workflow's folder)
DATA = Path(__file__).resolve().parent / "data"     # the paper's reference data

PAPER = {"A2x": "15.91", "A3x": "0", "A3y": "10", "d1": "17.04", "d2": "16.54", "d3": "20.84"}
SECOND = {"A2x": "3", "A3x": "1.1", "A3y": "2.7", "d1": "1.3", "d2": "0.9", "d3": "0.4"}

TOL = 0.05      # the tolerance of the traced curves (the ``traced`` fixture)


def scaled_geometry(g: Geometry, s: str) -> Geometry:
    """``g`` with every length multiplied by the decimal ``s`` (e.g. ``"1e-30"``)."""
    from rpr3alg.core.exact import canonical_decimal
    return Geometry.from_text(f"{g.name}_x{s}", {k: canonical_decimal(v * Fraction(s))
                                                 for k, v in g.values().items()})


def poly_file(tmp_path: Path, p, name: str = "Q.poly") -> Path:
    """``p`` written as the artifact ``tmp_path / name`` (no sidecar)."""
    path = tmp_path / name
    write_poly(path, name.split(".")[0], p, "test")
    return path


def workflow_artifacts(w: Path) -> dict[str, bytes]:
    """Every file under ``w/results`` except ``logs/`` and ``benchmarks/`` (they hold timings),
    for byte-for-byte comparisons of workflow runs."""
    out = {}
    for p in sorted((w / "results").rglob("*")):
        rel = p.relative_to(w)
        if p.is_file() and "logs" not in rel.parts and "benchmarks" not in rel.parts:
            out[str(rel)] = p.read_bytes()
    return out


def stage_outputs(stage: str, folder, **wildcards) -> dict[str, str]:
    """The outputs of ``stage`` (named as its run() keywords) as files of ``folder``, with the
    registry's file names (``wildcards`` fill names such as ``trajectory_{cusp}.csv``)."""
    from pathlib import Path

    from rpr3alg.workflow.stages import STAGES
    return {name: str(Path(folder) / Path(pattern).name.format(**wildcards))
            for name, pattern in STAGES[stage].outputs.items()}


def stage_command(stage: str, folder, *limits: str, **values) -> list[str]:
    """``python -m rpr3alg [limits] <stage> ...``: ``values`` for its inputs and parameters
    (lists for the ones that take several), its outputs as files of ``folder``."""
    import sys
    argv = [sys.executable, "-m", "rpr3alg", *limits, stage]
    for name, value in {**values, **stage_outputs(stage, folder)}.items():
        argv.append("--" + name.replace("_", "-"))
        argv += [str(v) for v in value] if isinstance(value, list) else [str(value)]
    return argv


# --- an independent check of planned motions and of the aspects ----------------------

def pose_determinant_balls(g: Geometry, r, a, t):
    """``(det d(f2/2, f3/2)/d(alpha, theta1), rho1^2, rho2^2, rho3^2)`` from the platform pose
    built vertex by vertex (balls), not from the closed form the planner uses."""
    import flint
    from rpr3alg.core.balls import arb_q, h_ball
    d1, p, h = arb_q(g.d1), arb_q(g.p), h_ball(g.h2)
    A2, A3 = (arb_q(g.A2x), flint.arb(0)), (arb_q(g.A3x), arb_q(g.A3y))
    B1 = (r * t.cos(), r * t.sin())
    e = (-r * t.sin(), r * t.cos())                      # dB1/dtheta1 = dB2 = dB3
    B2 = (B1[0] + d1 * a.cos(), B1[1] + d1 * a.sin())
    dB2 = (-d1 * a.sin(), d1 * a.cos())                  # d/dalpha
    B3 = (B1[0] + p * a.cos() - h * a.sin(), B1[1] + p * a.sin() + h * a.cos())
    dB3 = (-p * a.sin() - h * a.cos(), p * a.cos() - h * a.sin())
    u = (B2[0] - A2[0], B2[1] - A2[1])
    v = (B3[0] - A3[0], B3[1] - A3[1])

    def dot(x, y):
        return x[0] * y[0] + x[1] * y[1]
    det = dot(u, dB2) * dot(v, e) - dot(u, e) * dot(v, dB3)
    return det, dot(B1, B1), dot(u, u), dot(v, v)


def verify_motion_table(g: Geometry, table, rho: tuple, limits, sign: int, joint: bool) -> float:
    """Re-verify a planned motion from its CSV alone (the exact vertex columns): the same joint
    point at both ends, two different configurations, each segment's box with ``sign * det >
    0`` and every leg inside the strokes. Returns the smallest ``|det|`` bound over the boxes
    (of ``det d(rho2, rho3)/d(alpha, theta1)``). A box too wide for this formula's naive
    interval evaluation is halved (exact midpoints), as the planner does."""
    import math

    import flint
    from rpr3alg.core.balls import arb_q, working_digits
    pts = [tuple(Fraction(str(x)) for x in row) for row in
           table[["rho1_exact", "alpha_exact", "theta1_exact"]].itertuples(index=False)]
    assert len(pts) >= 2
    lowest = math.inf
    with working_digits(40):
        for k in (0, -1):                       # the ends: the joint point, to the balls' width
            _, R1, R2, R3 = pose_determinant_balls(g, *(arb_q(x) for x in pts[k]))
            for Rb, x in zip((R1, R2, R3), rho):
                assert abs(float((Rb - arb_q(x) ** 2).mid())) < 1e-15 * float(x) ** 2
        da = abs(math.remainder(float(pts[0][1] - pts[-1][1]), 2 * math.pi))
        dt = abs(math.remainder(float(pts[0][2] - pts[-1][2]), 2 * math.pi))
        assert max(da, dt) > 1e-6, "the motion ends where it starts"
        if not joint:
            assert all(p[0] == pts[0][0] for p in pts)
        for p, q in zip(pts[:-1], pts[1:]):
            stack = [(p, q, 0)]                 # the segment, halved where the box is too wide
            while stack:
                a, b, depth = stack.pop()
                box = tuple(arb_q(x).union(arb_q(y)) for x, y in zip(a, b))
                det, R1, R2, R3 = pose_determinant_balls(g, *box)
                ok = det * sign > 0
                if ok and limits is not None:
                    lo2, hi2 = arb_q(limits.lo) ** 2, arb_q(limits.hi) ** 2
                    ok = all(Rb >= lo2 and Rb <= hi2
                             for Rb in ((R1, R2, R3) if joint else (R2, R3)))
                if not ok:
                    assert depth < 12, ("a segment of the motion is not free", p, q)
                    m = tuple((x + y) / 2 for x, y in zip(a, b))
                    stack += [(a, m, depth + 1), (m, b, depth + 1)]
                    continue
                bound = (det * sign).lower() / (flint.arb(R2.upper()) *
                                                flint.arb(R3.upper())).sqrt()
                lowest = min(lowest, float(bound.lower()))
    return lowest


def flood_fill_labels(g: Geometry, rho1, limits, n: int = 600, window=None):
    """An independent labelling of the torus: the pixel centres of an ``n x n`` grid, free of
    each sign by floats (the pose-built determinant, legs in the strokes), joined by a
    breadth-first search over the 4 neighbours with the seam wrapped. Returns ``(labels,
    sign_of_pixel, angles)``, labels -1 where no sign is free. With ``window = ((a0, a1), (t0,
    t1))`` (radians) the grid covers that rectangle only, nothing wrapped, and ``angles`` is
    the pair of pixel-centre arrays."""
    import math
    from collections import deque

    import numpy as np
    if window is None:
        ang = -math.pi + (np.arange(n) + 0.5) * 2 * math.pi / n
        axes = (ang, ang)
    else:
        axes = tuple(lo + (np.arange(n) + 0.5) * (hi - lo) / n for lo, hi in window)
    A, T = np.meshgrid(*axes, indexing="ij")
    r = float(rho1)
    d1, p, h = float(g.d1), float(g.p), math.sqrt(float(g.h2))
    B1 = (r * np.cos(T), r * np.sin(T))
    e = (-r * np.sin(T), r * np.cos(T))
    u = (B1[0] + d1 * np.cos(A) - float(g.A2x), B1[1] + d1 * np.sin(A))
    du = (-d1 * np.sin(A), d1 * np.cos(A))
    v = (B1[0] + p * np.cos(A) - h * np.sin(A) - float(g.A3x),
         B1[1] + p * np.sin(A) + h * np.cos(A) - float(g.A3y))
    dv = (-p * np.sin(A) - h * np.cos(A), p * np.cos(A) - h * np.sin(A))
    det = ((u[0] * du[0] + u[1] * du[1]) * (v[0] * e[0] + v[1] * e[1])
           - (u[0] * e[0] + u[1] * e[1]) * (v[0] * dv[0] + v[1] * dv[1]))
    ok = np.ones_like(det, bool)
    if limits is not None:
        lo2, hi2 = float(limits.lo) ** 2, float(limits.hi) ** 2
        for R in (u[0] ** 2 + u[1] ** 2, v[0] ** 2 + v[1] ** 2):
            ok &= (R >= lo2) & (R <= hi2)
    sign = np.where(ok, np.sign(det), 0).astype(int)
    labels = -np.ones((n, n), int)
    wrap = window is None
    current = 0
    for i0 in range(n):
        for j0 in range(n):
            if sign[i0, j0] == 0 or labels[i0, j0] >= 0:
                continue
            s = sign[i0, j0]
            labels[i0, j0] = current
            queue = deque([(i0, j0)])
            while queue:
                i, j = queue.popleft()
                for a, b in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
                    if wrap:
                        a, b = a % n, b % n
                    elif not (0 <= a < n and 0 <= b < n):
                        continue
                    if labels[a, b] < 0 and sign[a, b] == s:
                        labels[a, b] = current
                        queue.append((a, b))
            current += 1
    return labels, sign, (axes[0] if wrap else axes)


def flood_label_of(labels, sign, ang, alpha: float, theta1: float, s: int) -> int:
    """The flood-fill label of the pixel of sign ``s`` nearest a configuration."""
    import math
    n = len(ang)
    h = 2 * math.pi / n
    i0 = int((alpha + math.pi) // h) % n
    j0 = int((theta1 + math.pi) // h) % n
    for rad in range(4):
        for di in range(-rad, rad + 1):
            for dj in range(-rad, rad + 1):
                i, j = (i0 + di) % n, (j0 + dj) % n
                if sign[i, j] == s:
                    return int(labels[i, j])
    return -1


class Dual:
    """A value and its gradient, both balls: forward differentiation of any formula written
    with ``+ - *`` and ``.cos()``/``.sin()`` (e.g. :meth:`ConfigurationMap.balls` called with
    ``Dual`` arguments), a second route to the hand-derived gradients."""

    __slots__ = ("v", "d")

    def __init__(self, v, d):
        self.v, self.d = v, d

    def __add__(self, o):
        if isinstance(o, Dual):
            return Dual(self.v + o.v, [x + y for x, y in zip(self.d, o.d)])
        return Dual(self.v + o, self.d)

    __radd__ = __add__

    def __neg__(self):
        return Dual(-self.v, [-x for x in self.d])

    def __sub__(self, o):
        return self + (-o)

    def __rsub__(self, o):
        return (-self) + o

    def __mul__(self, o):
        if isinstance(o, Dual):
            return Dual(self.v * o.v, [self.v * y + o.v * x for x, y in zip(self.d, o.d)])
        return Dual(self.v * o, [x * o for x in self.d])

    __rmul__ = __mul__

    def cos(self):
        s = self.v.sin()
        return Dual(self.v.cos(), [-s * x for x in self.d])

    def sin(self):
        c = self.v.cos()
        return Dual(self.v.sin(), [c * x for x in self.d])


# --- a file-size limit, a folder a run cannot write ------------------------------------

def file_size_limit(limit: int):
    """A ``preexec_fn`` for a subprocess: files of at most ``limit`` bytes (as ``ulimit -f``),
    SIGXFSZ ignored so that a longer write fails with EFBIG instead of killing the process."""
    def cap():
        import resource
        import signal
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return cap



def read_only_folder(path: Path):
    """A context manager: ``path`` read-only while it lasts. For a user, its mode (0o555); for
    root, whom modes do not stop, a read-only bind mount of it over itself (the test is
    skipped where mounting is not allowed)."""
    import contextlib
    import os
    import subprocess

    import pytest

    @contextlib.contextmanager
    def folder():
        if os.geteuid() != 0:
            mode = path.stat().st_mode
            path.chmod(0o555)
            try:
                yield path
            finally:
                path.chmod(mode)
            return
        if subprocess.run(["mount", "--bind", "-o", "ro", str(path), str(path)],
                          capture_output=True).returncode != 0:
            pytest.skip("a read-only bind mount is not allowed here (and root ignores modes)")
        try:
            yield path
        finally:
            subprocess.run(["umount", str(path)], check=True)
    return folder()
# --- valid slices that get an answer ---------------------------------------------------

# a critical point of rho3^2 on the singular curve, where McAree's E1 vanishes at a second root
# of F1 over the root theta1 = 53.13 degrees of Q (a 3-4-5 platform: h = 348 rational)
CRITICAL_RHO3 = {"A2x": "1044", "A3x": "336", "A3y": "448", "d1": "913.5", "d2": "739.5",
                 "d3": "435"}
# a cusp at exactly (theta1, alpha) = (0, 0) at rho1 = 77, where J = K = 0 has two points
CUSP_AT_ORIGIN = {"A2x": "189", "A3x": "55", "A3y": "88", "d1": "115.5", "d2": "93.5",
                  "d3": "55"}


def slice_stages(root: Path, g: Geometry, rho1: str, method: str, last: str = "cusps",
                 digits: int = 90) -> dict:
    """The stages ``derive`` ... ``last`` of one slice run into ``root`` as the workflow runs
    them (the registry's paths, by :func:`rpr3alg.notebook.run_stage`): the outputs of
    ``last``."""
    from rpr3alg.notebook import run_stage
    values = {"geometry": g, "rho1": Fraction(rho1), "method": method, "digits": digits}
    for stage in ("derive", "resultant", "factor", "roots", "backsub", "cusps"):
        out = run_stage(stage, Path(root), values, geometry=g.name, rho1=rho1)
        if stage == last:
            return {k: Path(v) for k, v in out.items()}
    raise ValueError(last)


def ball_mid(text) -> str:
    """The midpoint of a ball's text ``[m +/- r]``, ``[+/- r]`` (midpoint 0) or a plain
    number, as decimal text."""
    body = str(text).strip().lstrip("[")
    return "0" if body.startswith("+/-") else body.split(" +/-")[0].rstrip("]")


def sextic_roots_near(g: Geometry, rho1, alpha_deg, rho2, rho3, radius: float = 1e-6,
                      dps: int = 80) -> int:
    """How many roots of the direct-kinematics sextic at the leg lengths ``(rho1, rho2,
    rho3)`` lie within ``radius`` of the orientation ``alpha_deg`` (decimal text or numbers):
    3 at a cusp. By mpmath alone (its own evaluation of the derived sextic and its own root
    finder, not the ball code), in ``tan(alpha/2)``, or ``cot(alpha/2)`` past 90 degrees."""
    import mpmath
    from rpr3alg.steps.derive import derived
    with mpmath.workdps(dps):
        q = lambda x: mpmath.mpf(Fraction(x).numerator) / Fraction(x).denominator  # noqa: E731
        h = mpmath.sqrt(q(g.h2))
        R1 = q(Fraction(rho1)) ** 2
        R2, R3 = (mpmath.mpf(ball_mid(x)) ** 2 for x in (rho2, rho3))
        c = [mpmath.mpf(0)] * 7
        for exps, v in derived(g).DK.terms():
            ka, kh, e1, e2, e3 = (int(e) for e in exps)
            c[ka] += q(Fraction(int(v.p), int(v.q))) * h ** kh * R1 ** e1 * R2 ** e2 * R3 ** e3
        alpha = mpmath.radians(mpmath.mpf(ball_mid(alpha_deg)))
        if abs(alpha) > mpmath.pi / 2:
            c, centre = c[::-1], mpmath.cot(alpha / 2)
        else:
            centre = mpmath.tan(alpha / 2)
        while c and c[-1] == 0:
            c = c[:-1]
        roots = mpmath.polyroots(c[::-1], maxsteps=500, extraprec=4 * dps)
        return sum(1 for z in roots if abs(z - centre) < radius)
