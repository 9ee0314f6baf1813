"""Benchmark: ``python -m rpr3alg.bench`` prints the figures of the speed targets.

For the paper's manipulator: the time of each stage for one slice (median of several runs), the
same resultant by PARI/GP's ``polresultant`` on the same input in the same run (when ``gp`` is
installed; Debian package ``pari-gp``), the time of a whole certified slice by each route, the
throughput of a certified sweep, and the peak memory.
"""
from __future__ import annotations

import argparse
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from fractions import Fraction
from pathlib import Path

import flint
import pandas as pd

from .algebra.resultants import cheapest_parameter
from .core.checks import DEFAULT_DIGITS
from .core.exact import canonical_decimal
from .workflow.config import CONTRACT
from .workflow.provenance import CHECKOUT, copy_workflow
from .core.artifacts import write_poly
from .core.balls import arb_q, h_ball, working_digits
from .core.geometry import Geometry
from .core.polys import degrees
from .maps import curves, figures, modes
from .maps.aspects import aspects
from .maps.connect import connectivity
from .steps.backsub import backsubstitute, test_pair
from .steps.cusps import cusp_label
from .steps.direct_kinematics import triple_solution_check
from .steps.derive import clear_caches, derive
from .steps.factor import factorisation, find_Q
from .steps.pipeline import analyse_slice
from .steps.resultant import at_slice, resultant, resultant_direct
from .steps.roots import real_roots_of_Q
from .studies.conjecture import examine_pair, study_cases
from .sweeps.completeness import range_completeness
from .sweeps.critical import critical_values
from .sweeps.sweep import symbolic_factors, symbolic_Q, sweep_counts

PAPER = {"A2x": "15.91", "A3x": "0", "A3y": "10", "d1": "17.04", "d2": "16.54", "d3": "20.84"}
TARGETS = {"slice_kernel_s": 0.3, "slice_paper_s": 1.5, "sweep_slices_per_s": 200.0,
           "peak_memory_mb": 1024.0, "pari_ratio": 2.0, "pictures_s": 10.0,
           "connect_slice_s": 5.0, "connect_joint_s": 60.0, "thin_case_s": 10.0,
           "joint_limits_s": 10.0,
           # what studies wait for
           "workflow_ratio": 1.2, "small_job_s": 0.25, "resultant_job_pari_ratio": 0.25,
           "trajectory_job_s": 3.0, "max_cusps_hours": 1.0}

CONNECT_POINT = ("20", "20", ["10", "30"])      # (rho2, rho3, strokes) at the bench's rho1

# thin components, walls and passages that a uniform grid leaves open: (what, geometry, rho1,
# point (rho2, rho3) or None for the count alone, strokes)
NARROW = {"A2x": "14.11", "A3x": "3.03", "A3y": "5.95", "d1": "19.99", "d2": "13.35",
          "d3": "8.4"}
THIN_CASES = (("count of aspects, two thin components", PAPER, "27", None, ["15", "35"]),
              ("a pair apart by a thin wall", PAPER, "27", ("16", "19.6"), ["15", "35"]),
              ("a pair joined by a 1.5-degree passage", NARROW, "16", ("18", "15"), ["8", "26"]))


# the default rasters of the config contract
RESOLUTION = int(CONTRACT["modes.resolution"].default)
C_RESOLUTION = int(CONTRACT["modes.cspace_resolution"].default)

def _median_time(fn, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def _verdict(value: float, target: float, larger_is_better: bool = False) -> str:
    ok = value >= target if larger_is_better else value <= target
    if ok:
        return "target met"
    factor = target / value if larger_is_better else value / target
    return f"TARGET MISSED by a factor {factor:.2f}"


def pari_resultant(f: flint.fmpq_mpoly, g: flint.fmpq_mpoly, repeat: int,
                   check_at: tuple[int, int]) -> tuple[float, str] | None:
    """Time of ``polresultant(f, g, a)`` inside gp (median over ``repeat``), and the value of the
    result at ``(t, h) = check_at`` (to compare with ours exactly). None without ``gp``."""
    gp = shutil.which("gp")
    if gp is None:
        return None
    t0, h0 = check_at
    script = "\n".join([
        "default(parisize, 1000000000);",
        "a; t; h; r;",  # variable priority: a first, as in flint's ring
        f"F = {f};",
        f"E = {g};",
        "T = vector(%d);" % repeat,
        "for(i = 1, %d, s = getabstime(); R = polresultant(F, E, a); T[i] = getabstime() - s);"
        % repeat,
        "print(vecsort(T)[(%d + 1) \\ 2]);" % repeat,
        f"print(substvec(R, [t, h], [{t0}, {h0}]));",
        "quit;",
    ])
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "res.gp"
        path.write_text(script)
        out = subprocess.run([gp, "-q", "-f", str(path)], capture_output=True, text=True,
                             timeout=3600)
    lines = [line for line in out.stdout.split("\n") if line.strip()]
    if out.returncode != 0 or len(lines) < 2:
        raise RuntimeError(f"gp failed: {out.stderr or out.stdout}")
    return int(lines[0]) / 1000.0, lines[1].strip()


def _value_at(R: flint.fmpq_mpoly, t0: int, h0: int) -> str:
    v = R.subs({"t": flint.fmpq(t0), "h": flint.fmpq(h0)})
    return str(v.coeffs()[0]) if not v.is_zero() else "0"


def _benchmark_seconds(path: Path) -> float:
    """The wall time ``s`` of a Snakemake benchmark file."""
    rows = [line.split("\t") for line in path.read_text().splitlines()]
    return float(rows[1][rows[0].index("s")])


def workflow_rows(g: Geometry, rho1: Fraction, slices: int, t_pari: float | None,
                  digits: int, repeat: int = 1) -> None:
    """The rows that need the workflow: ``slices`` slices by ``snakemake --cores 2``
    (cusps only) against the same slices by :func:`analyse_slice` in one process, the median
    job of a stage that works 0.02 s (roots), the resultant job against PARI/GP, and the
    trajectory job (the default loop around cusp B). The two sides of the ratio alternate
    ``repeat`` times (the machine's speed drifts between runs): the median ratio, its range."""
    if not (CHECKOUT / "Snakefile").exists():
        print("  workflow rows: skipped (no Snakefile next to the package: not a source checkout)")
        return
    rho1s = [rho1 + Fraction(k, 100) for k in range(slices)]
    texts = [canonical_decimal(r) for r in rho1s]
    with tempfile.TemporaryDirectory() as d:
        w = copy_workflow(d)
        geo = ", ".join(f"{k}: {v}" for k, v in PAPER.items())
        cfg = (f"geometries:\n  paper: {{{geo}}}\nprecision_digits: {digits}\nslices:\n" +
               "".join(f"  - {{geometry: paper, rho1: {t}}}\n" for t in texts) +
               "trajectories:\n  - {geometry: paper, rho1: " + texts[0] +
               ", cusp: B, radius: 0.5, contrast: true}\nconnect: []\n")
        (w / "bench.yaml").write_text(cfg)
        targets = [f"results/paper/rho1_{canonical_decimal(r)}/cusps.csv" for r in rho1s]
        def snake(*targets):            # the targets first: --configfile takes several files
            subprocess.run([sys.executable, "-m", "snakemake", *targets, "--cores", "2", "-q",
                            "--configfile", "bench.yaml"], cwd=w, check=True,
                           capture_output=True, timeout=3600)
        snake("results/paper/derive/derive.json")
        bench = w / "results/paper/benchmarks"
        runs, roots, res = [], [], []
        for k in range(repeat):
            t0 = time.perf_counter()
            snake(*targets, *(("--forcerun", "resultant") if k else ()))  # the default config
            t_wf = time.perf_counter() - t0
            roots += [_benchmark_seconds(p) for p in bench.glob("rho1_*/roots.tsv")]
            res += [_benchmark_seconds(p) for p in bench.glob("rho1_*/resultant.tsv")]
            t0 = time.perf_counter()
            results = [analyse_slice(g, r, "paper", digits) for r in rho1s]
            runs.append((t_wf, time.perf_counter() - t0))
        ratios = sorted(a / b for a, b in runs)
        ratio = statistics.median(ratios)
        t_wf = statistics.median(a for a, _ in runs)
        t_in = statistics.median(b for _, b in runs)
        roots, res = statistics.median(roots), statistics.median(res)
        spread = f", {ratios[0]:.2f}-{ratios[-1]:.2f} over {repeat} pairs" if repeat > 1 else ""
        print(f"  {slices} slices, snakemake --cores 2, cusps only {t_wf:7.2f} s; in one process "
              f"{t_in:.2f} s: ratio {ratio:.2f}{spread} (target <= {TARGETS['workflow_ratio']}: "
              f"{_verdict(ratio, TARGETS['workflow_ratio'])})")
        # the cusps job also proves each slice complete (no cusp outside Q); analyse_slice
        # does not: the same work on both sides is the workflow's own overhead
        t0 = time.perf_counter()
        for res_ in results:
            res_.completeness()
        t_same = t_in + time.perf_counter() - t0
        print(f"  the same, with the slice completeness proof the cusps job makes: in one "
              f"process {t_same:.2f} s: ratio {t_wf / t_same:.2f} (the workflow's overhead)")
        print(f"  a 0.02 s stage (roots) as a job, median {roots:8.3f} s   (target <= "
              f"{TARGETS['small_job_s']} s: {_verdict(roots, TARGETS['small_job_s'])})")
        if t_pari:
            ratio = res / t_pari
            print(f"  resultant job, median {res:.3f} s / PARI/GP {t_pari:.3f} s  {ratio:6.2f}   "
                  f"(target <= {TARGETS['resultant_job_pari_ratio']}: "
                  f"{_verdict(ratio, TARGETS['resultant_job_pari_ratio'])})")
        else:
            print(f"  resultant job, median {res:.3f} s (PARI/GP not measured: no ratio)")
        # the same jobs again, each in a process of its own (config job_server: false)
        t0 = time.perf_counter()
        snake(*targets, "--forcerun", "resultant", "--config", "job_server=false")
        t_own = time.perf_counter() - t0
        roots_own = statistics.median(_benchmark_seconds(p)
                                      for p in bench.glob("rho1_*/roots.tsv"))
        print(f"  the same {slices} slices without the job server (job_server: false) "
              f"{t_own:.2f} s: ratio {t_own / t_in:.2f}, {t_own / t_same:.2f} for the same work; "
              f"the roots job {roots_own:.3f} s")
        table = f"results/paper/rho1_{canonical_decimal(rho1s[0])}/trajectory_B.csv"
        snake(table)
        t_tr = _benchmark_seconds(next(bench.glob("rho1_*/trajectory_B.tsv")))
        print(f"  trajectory job (loop around cusp B)  {t_tr:8.2f} s   (target <= "
              f"{TARGETS['trajectory_job_s']} s: {_verdict(t_tr, TARGETS['trajectory_job_s'])})")


def max_cusps_estimate(geometries: int) -> None:
    """The maximum-cusp study's time per geometry (seeded random geometries over [0.05, 50],
    one process) and what 1000 geometries take on 2 cores."""
    from .studies.max_cusps import geometry_maximum, study_geometries
    t0 = time.perf_counter()
    for cg in study_geometries(1, geometries, []):
        geometry_maximum(cg, Fraction(1, 20), Fraction(50))
    per = (time.perf_counter() - t0) / geometries
    hours = per * 1000 / 2 / 3600
    print(f"  maximum-cusp study, per geometry      {per:8.2f} s   ({geometries} random; 1000 on "
          f"2 cores ~ {hours:.2f} h; target <= {TARGETS['max_cusps_hours']} h: "
          f"{_verdict(hours, TARGETS['max_cusps_hours'])})")


def sweep_throughput(g: Geometry, rho1s: list[Fraction], digits: int, workers: int) -> float:
    """Certified slices per second of :func:`rpr3alg.sweeps.sweep.sweep_counts` (symbolic ``Q``
    computed beforehand; every cusp through the triple-solution check)."""
    symbolic_Q(g)
    t0 = time.perf_counter()
    sweep_counts(g, rho1s, digits, workers)
    return len(rho1s) / (time.perf_counter() - t0)


def slice_pictures_time(g: Geometry, rho1: Fraction, d, roots_cusps) -> float:
    """Seconds for the stages curves, modes and figures of one slice (files in a temporary
    folder), default tolerance and rasters."""
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        t = Path(tmp)
        write_poly(t / "F1.poly", "F1", d.F1, "")
        write_poly(t / "DK.poly", "DK", d.DK, "")
        curves.run(F1=str(t / "F1.poly"), geometry=g, rho1=rho1, tolerance=None,
                   table=str(t / "curves.csv"), sidecar=str(t / "curves.json"))
        modes.run(DK=str(t / "DK.poly"), curves=str(t / "curves.csv"), geometry=g, rho1=rho1,
                  raster={"box": None, "resolution": RESOLUTION, "config_resolution": C_RESOLUTION},
                  modes=str(t / "modes.csv"), regions=str(t / "regions.csv"),
                  config_regions=str(t / "config_regions.csv"),
                  config_modes=str(t / "config_modes.csv"), sidecar=str(t / "modes.json"))
        rows = [{"cusp": cusp_label(i), "alpha_deg": float(c.alpha_deg.mid()),
                 "theta1_deg": float(c.theta1_deg.mid()), "rho2": float(c.rho2.mid()),
                 "rho3": float(c.rho3.mid())}
                for i, c in enumerate(sorted((c for c in roots_cusps if c.is_cusp),
                                             key=lambda c: float(c.theta1_deg.mid())))]
        pd.DataFrame(rows).to_csv(t / "cusps.csv", index=False)
        figures.run(modes=str(t / "modes.csv"), config_regions=str(t / "config_regions.csv"),
                    config_modes=str(t / "config_modes.csv"), curves=str(t / "curves.csv"),
                    cusps=str(t / "cusps.csv"), DK=str(t / "DK.poly"), geometry=g, rho1=rho1,
                    joint_png=str(t / "joint.png"), joint_svg=str(t / "joint.svg"),
                    config_png=str(t / "config.png"), config_svg=str(t / "config.svg"),
                    sidecar=str(t / "figures.json"))
    return time.perf_counter() - t0


def thin_rows(rep: int) -> None:
    """The cases a uniform grid leaves open (:data:`THIN_CASES`), each settled by proof."""
    for what, text, r1, point, lim in THIN_CASES:
        geo = Geometry.from_text("bench", text)
        if point is None:
            t, amap = _median_time(lambda: aspects(geo, r1, lim), rep)
            got = amap.count_text()
        else:
            t, c = _median_time(lambda: connectivity(geo, r1, *point, lim), rep)
            got = ", ".join(f"{p.i}-{p.j} {p.connected}" for p in c.pairs
                            if c.modes[p.i - 1].sign == c.modes[p.j - 1].sign)
        print(f"  {what:<40} {t:6.2f} s   {got} (target <= {TARGETS['thin_case_s']:.0f} s: "
              f"{_verdict(t, TARGETS['thin_case_s'])})")


def joint_limits_rows(g: Geometry, rep: int) -> None:
    """The design of joint limits: the largest singularity-free cube about a point and the
    widest common stroke of the three legs, each proved from both sides."""
    from .design.joint_limits import common_stroke, singularity_free_cube
    from .steps.derive import direct_kinematics
    sextic = direct_kinematics(g)
    for what, fn in (("singularity-free cube at (20, 20, 20)",
                      lambda: singularity_free_cube(g, ("20", "20", "20"), sextic=sextic)),
                     ("widest common stroke", lambda: common_stroke(g, sextic=sextic))):
        t, res = _median_time(fn, rep)
        got = (f"[{float(res.lower[0]):.6f}, {float(res.upper[0]):.6f}]^3"
               if res.shape == "stroke" else f"half-width {float(res.r_lo):.6f}")
        print(f"  {what:<40} {t:6.2f} s   {got}, r_hi/r_lo - 1 = "
              f"{float(res.r_hi / res.r_lo - 1):.1e}, {res.modes} modes (target <= "
              f"{TARGETS['joint_limits_s']:.0f} s: {_verdict(t, TARGETS['joint_limits_s'])})")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m rpr3alg.bench", description=__doc__)
    ap.add_argument("--rho1", default="14.98")
    ap.add_argument("--repeat", type=int, default=3, help="runs per figure (median)")
    ap.add_argument("--digits", type=int, default=DEFAULT_DIGITS)
    ap.add_argument("--sweep", type=int, default=1000, help="slices in the throughput sweep")
    ap.add_argument("--no-pari", action="store_true")
    ap.add_argument("--no-critical", action="store_true", help="skip the critical-value stage")
    ap.add_argument("--no-connect", action="store_true", help="skip the aspects and the planner")
    ap.add_argument("--no-joint-limits", action="store_true",
                    help="skip the design of joint limits")
    ap.add_argument("--workflow-slices", type=int, default=20,
                    help="slices of the workflow rows (0: skip them)")
    ap.add_argument("--max-cusps-geometries", type=int, default=4,
                    help="random geometries timed through the maximum-cusp study (0: skip)")
    ap.add_argument("--conjecture-pairs", type=int, default=20,
                    help="random geometry-slice pairs timed through the conjecture study")
    args = ap.parse_args(argv)
    rho1 = Fraction(args.rho1)
    g = Geometry.from_text("paper", PAPER)
    rep = max(1, args.repeat)
    print(f"rpr3alg benchmark: paper manipulator, rho1 = {args.rho1}, {args.digits} digits, "
          f"median of {rep} run(s); python-flint {flint.__version__}")

    t_derive, d = _median_time(lambda: (clear_caches(), derive(g))[1], rep)
    print(f"  derive (once per geometry)            {t_derive:8.3f} s")
    f, e = at_slice(d.F1, rho1), at_slice(d.E1, rho1)
    t_res, R = _median_time(lambda: resultant(d.F1, d.E1, rho1), rep)
    param = cheapest_parameter(f, e, ("h", "t"))
    print(f"  resultant (paper, interpolation in {param}) {t_res:8.3f} s   degree {degrees(R)['t']} "
          f"in t, {degrees(R)['h']} in h")
    t_direct, Rd = _median_time(lambda: resultant_direct(f, e), rep)
    same = "identical" if Rd == R else "DIFFERENT"
    print(f"  resultant (flint fmpq_mpoly, direct)  {t_direct:8.3f} s   {same} result")
    t_fac, (c, factors) = _median_time(lambda: factorisation(R), rep)
    Q = factors[find_Q(factors)].poly
    print(f"  factor                                {t_fac:8.3f} s   Q of degree {degrees(Q)['t']}")
    t_roots, roots = _median_time(lambda: real_roots_of_Q(Q, g.h2, args.digits), rep)
    print(f"  roots                                 {t_roots:8.3f} s   {len(roots)} real roots")
    fn, gn, _ = test_pair("paper", g.is_flat)

    def _backsub():
        with working_digits(args.digits):
            return backsubstitute(getattr(d, fn), getattr(d, gn), [x.t for x in roots],
                                  h_ball(g.h2), arb_q(rho1), args.digits)
    t_back, bs = _median_time(_backsub, rep)
    print(f"  backsub                               {t_back:8.3f} s   {len(bs.couples)} couples")

    def _cusps():
        with working_digits(args.digits):
            return [triple_solution_check(g, rho1, cc.a.real, roots[cc.root].t, args.digits, d.DK,
                                          cc.chart) for cc in bs.couples]
    t_cusps, checks = _median_time(_cusps, rep)
    print(f"  cusps                                 {t_cusps:8.3f} s   "
          f"{sum(ch.is_cusp for ch in checks)} cusps")

    t_pari = None
    if not args.no_pari:
        pari = pari_resultant(f, e, rep, (2, 3))
        if pari is None:
            print("  PARI/GP: gp not found (install Debian's pari-gp to compare); skipped")
        else:
            t_pari, val = pari
            agree = "same value at (t, h) = (2, 3)" if val == _value_at(R, 2, 3) else "VALUES DIFFER"
            ratio = t_pari / t_res
            print(f"  PARI/GP polresultant, same input      {t_pari:8.3f} s   {agree}")
            print(f"  speed-up over PARI/GP                 {ratio:8.2f} x   "
                  f"(target >= {TARGETS['pari_ratio']}: {_verdict(ratio, TARGETS['pari_ratio'], True)})")

    for route, key in (("kernel", "slice_kernel_s"), ("paper", "slice_paper_s")):
        t, res = _median_time(lambda: analyse_slice(g, rho1, route, args.digits), rep)
        print(f"  whole certified slice, {route:6s} route  {t:8.3f} s   {len(res.cusps)} cusps "
              f"(target <= {TARGETS[key]} s: {_verdict(t, TARGETS[key])})")

        if route == "paper":
            t_paper = t
    res = analyse_slice(g, rho1, "kernel", args.digits)
    t_proof, comp = _median_time(res.completeness, rep)
    print(f"  completeness proof of the slice       {t_proof:8.3f} s   "
          f"{'proved' if comp.proved else 'not proved'} (target <= the paper-route slice, "
          f"{t_paper:.3f} s: {_verdict(t_proof, t_paper)})")

    t_sym, _ = _median_time(lambda: (symbolic_factors.cache_clear(), symbolic_Q(g)), 1)
    print(f"  symbolic Q(t, h, rho1), once per geometry {t_sym:6.3f} s")
    Q_sym, cofactors = symbolic_factors(g)
    t_range, (verdict, table) = _median_time(
        lambda: range_completeness(g, Fraction(1, 20), Fraction(50), Q_sym, list(cofactors)), 1)
    print(f"  completeness over rho1 in [0.05, 50]  {t_range:8.3f} s   {verdict} "
          f"({table['rho1'].nunique()} exceptional values, each decided)")
    rho1s = [Fraction(k, 20) for k in range(1, args.sweep + 1)]  # 0.05, 0.10, ..., 50
    sweep_time = None
    for workers in (1, 2):
        rate = sweep_throughput(g, rho1s, 30, workers)
        if workers == 1:
            sweep_time = len(rho1s) / rate
        verdict = ("" if workers == 1 else f" (target >= {TARGETS['sweep_slices_per_s']:.0f} on "
                   f"2 cores: {_verdict(rate, TARGETS['sweep_slices_per_s'], True)})")
        print(f"  certified sweep, {workers} process(es), 30 digits {rate:7.1f} slices/s over "
              f"{len(rho1s)} slices{verdict}")
    if not args.no_critical:
        t0 = time.perf_counter()
        crit, _, cands, primes = critical_values(g, Fraction(1, 20), Fraction(50))
        t_crit = time.perf_counter() - t0
        print(f"  critical values of rho1 in [0.05, 50]   {t_crit:6.2f} s   "
              f"{len(crit)} critical values from {len(cands)} candidates ({primes} primes)")
        ratio = t_crit / sweep_time
        print(f"  critical values / the {len(rho1s)}-slice sweep on one process {ratio:6.2f}   "
              f"(target <= 1: {_verdict(ratio, 1.0)})")
    if args.conjecture_pairs:
        cases = study_cases(1, args.conjecture_pairs, 1)
        t0 = time.perf_counter()
        factors = sum(len(examine_pair(cg, cr, 30)) for _, cg, cr in cases)
        per = (time.perf_counter() - t0) / len(cases)
        print(f"  conjecture study, every factor        {per:8.3f} s per geometry-slice pair "
              f"({len(cases)} pairs, {factors} factors; 1000 pairs on 2 cores ~ "
              f"{per * 1000 / 2 / 60:.1f} min)")
    t_fig = slice_pictures_time(g, rho1, d, roots_cusps=checks)
    print(f"  curves + modes + figures (default raster) {t_fig:5.2f} s (target <= "
          f"{TARGETS['pictures_s']} s: {_verdict(t_fig, TARGETS['pictures_s'])})")
    if not args.no_connect:
        r2, r3, lim = CONNECT_POINT
        for motion, key in (("slice", "connect_slice_s"), ("joint", "connect_joint_s")):
            def _plan():
                amap = aspects(g, rho1, lim) if motion == "slice" else None
                return amap, connectivity(g, rho1, r2, r3, lim, motion)
            t, (amap, c) = _median_time(_plan, 1 if motion == "joint" else rep)
            yes = sum(p.connected == "yes" for p in c.pairs)
            what = (f"{amap.count_text()} + " if amap else "") + \
                f"{len(c.pairs)} pairs ({yes} joined; {c.amap.count_text()})"
            print(f"  {'aspects and pairs of a point, slice' if motion == 'slice' else 'pairs of a point, legs all moving'}"
                  f" {t:6.2f} s   {what}, strokes [{lim[0]}, {lim[1]}] (target <= "
                  f"{TARGETS[key]:.0f} s: {_verdict(t, TARGETS[key])})")
        thin_rows(rep)
    if not args.no_joint_limits:
        joint_limits_rows(g, rep)
    if args.workflow_slices:
        workflow_rows(g, rho1, args.workflow_slices, t_pari, args.digits, rep)
    if args.max_cusps_geometries:
        max_cusps_estimate(args.max_cusps_geometries)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"  peak memory of this process           {peak:8.1f} MB  "
          f"(target < {TARGETS['peak_memory_mb']:.0f} MB: {_verdict(peak, TARGETS['peak_memory_mb'])})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
