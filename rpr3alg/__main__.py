"""Command line: ``python -m rpr3alg <stage> ...`` runs one stage (the Snakemake rules call
these), ``python -m rpr3alg inspect PATH`` summarises any artifact."""
from __future__ import annotations

import argparse
import sys
import time
from fractions import Fraction

from .core.errors import Rpr3algError


def _geometry(text: str):
    from .workflow.config import geometry_from_json
    return geometry_from_json(text)


def _geometries(text: str) -> list:
    """Geometries given as a JSON list of geometry JSON texts."""
    import json
    return [_geometry(json.dumps(d)) for d in json.loads(text)]


def _rho1(text: str) -> Fraction:
    from .core.exact import parse_decimal
    return parse_decimal(text, "rho1")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m rpr3alg", description=__doc__)
    ap.add_argument("--mem-mb", type=int, help="memory the job declares (MB): a hard limit")
    ap.add_argument("--runtime", type=float, help="runtime the job declares (minutes): the "
                    "job is stopped after it")
    sub = ap.add_subparsers(dest="stage", required=True)

    p = sub.add_parser("derive", help="derive F1, E1, J, K and the direct kinematics")
    p.add_argument("--geometry", required=True, help="geometry as JSON of decimal text")
    p.add_argument("--outdir", required=True)

    p = sub.add_parser("resultant", help="Res_a of the route's pair at rho1")
    p.add_argument("--derive-dir", required=True)
    p.add_argument("--rho1", required=True)
    p.add_argument("--method", choices=("paper", "kernel"), default="paper")
    p.add_argument("--out", required=True)

    p = sub.add_parser("factor", help="factorisation (18) and Q")
    p.add_argument("--resultant", required=True)
    p.add_argument("--out-table", required=True)
    p.add_argument("--out-Q", required=True)
    p.add_argument("--method", choices=("paper", "kernel"), default="paper")

    p = sub.add_parser("roots", help="certified real roots of Q at the exact h")
    p.add_argument("--Q", required=True)
    p.add_argument("--geometry", required=True)
    p.add_argument("--digits", type=int, default=90)
    p.add_argument("--method", choices=("paper", "kernel"), default="paper")
    p.add_argument("--out", required=True)

    p = sub.add_parser("backsub", help="alpha for each root, E1 test (steps 5'-6')")
    p.add_argument("--derive-dir", required=True)
    p.add_argument("--roots", required=True)
    p.add_argument("--geometry", required=True)
    p.add_argument("--rho1", required=True)
    p.add_argument("--digits", type=int, default=90)
    p.add_argument("--method", choices=("paper", "kernel"), default="paper")
    p.add_argument("--out", required=True)

    p = sub.add_parser("cusps", help="triple-solution check (step 7)")
    p.add_argument("--couples", required=True)
    p.add_argument("--roots", required=True)
    p.add_argument("--dk", required=True)
    p.add_argument("--geometry", required=True)
    p.add_argument("--rho1", required=True)
    p.add_argument("--digits", type=int, default=90)
    p.add_argument("--out", required=True)
    p.add_argument("--out-rejected", required=True)
    p.add_argument("--method", choices=("paper", "kernel"), default="paper")

    p = sub.add_parser("curves", help="trace the whole singular curve of a slice")
    p.add_argument("--derive-dir", required=True)
    p.add_argument("--geometry", required=True)
    p.add_argument("--rho1", required=True)
    p.add_argument("--tolerance", default="auto",
                   help="largest gap along the curve (joint plane), or auto (the slice's size)")
    p.add_argument("--out", required=True)

    p = sub.add_parser("modes", help="assembly modes over the slice, per region and raster")
    p.add_argument("--dk", required=True)
    p.add_argument("--curves", required=True)
    p.add_argument("--geometry", required=True)
    p.add_argument("--rho1", required=True)
    p.add_argument("--raster", required=True, help="JSON: box, resolution, config_resolution")
    p.add_argument("--out", required=True)
    p.add_argument("--out-regions", required=True)
    p.add_argument("--out-config", required=True)
    p.add_argument("--out-config-modes", required=True)

    p = sub.add_parser("figures", help="joint and config figures of a slice")
    p.add_argument("--geometry", required=True)
    p.add_argument("--rho1", required=True)
    p.add_argument("--modes", required=True)
    p.add_argument("--config-regions", required=True)
    p.add_argument("--config-modes", required=True)
    p.add_argument("--curves", required=True)
    p.add_argument("--cusps", required=True)
    p.add_argument("--dk", required=True)
    p.add_argument("--outdir", required=True)

    p = sub.add_parser("sweep-Q", help="Q(t, h, rho1) with rho1 symbolic, once per geometry")
    p.add_argument("--geometry", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--out-cofactors", required=True)

    p = sub.add_parser("sweep-batch", help="one batch of certified slices of a sweep")
    p.add_argument("--geometry", required=True)
    p.add_argument("--Q", required=True)
    p.add_argument("--range", required=True, help="from:to:step as decimal text")
    p.add_argument("--batch", type=int, required=True)
    p.add_argument("--batches", type=int, required=True)
    p.add_argument("--digits", type=int, default=30)
    p.add_argument("--out", required=True)
    p.add_argument("--out-cusps", required=True)

    p = sub.add_parser("sweep-merge", help="merge the batches of a sweep, draw the counts")
    p.add_argument("--batches", nargs="+", required=True)
    p.add_argument("--cusps", nargs="+", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--out-cusps", required=True)
    p.add_argument("--critical")

    p = sub.add_parser("surface", help="the joint-space singularity surface as a mesh (Fig. 6)")
    p.add_argument("--derive-dir", required=True)
    p.add_argument("--sweep-cusps", required=True)
    p.add_argument("--geometry", required=True)
    p.add_argument("--range", required=True, help="from:to:step as decimal text")
    p.add_argument("--out", required=True)

    p = sub.add_parser("critical", help="exact critical values of rho1 (cusp count changes)")
    p.add_argument("--geometry", required=True)
    p.add_argument("--Q", required=True)
    p.add_argument("--cofactors", required=True)
    p.add_argument("--range", required=True, help="from:to as decimal text")
    p.add_argument("--digits", type=int, default=30)
    p.add_argument("--out", required=True)

    p = sub.add_parser("conjecture-batch",
                       help="the paper's conjecture on every factor of the resultant, one batch")
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--geometries", type=int, required=True)
    p.add_argument("--slices", type=int, required=True)
    p.add_argument("--batch", type=int, required=True)
    p.add_argument("--batches", type=int, required=True)
    p.add_argument("--digits", type=int, default=30)
    p.add_argument("--out", required=True)

    p = sub.add_parser("conjecture-merge", help="merge a conjecture study, print its verdict")
    p.add_argument("--batches", nargs="+", required=True)
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--out-exceptions", required=True)
    p.add_argument("--out-verdict", required=True)

    p = sub.add_parser("max-cusps-batch", help="the maximum cusp count of geometries, one batch")
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--geometries", type=int, required=True)
    p.add_argument("--include", default="[]", help="named geometries as a JSON list")
    p.add_argument("--range", required=True, help="from:to as decimal text")
    p.add_argument("--batch", type=int, required=True)
    p.add_argument("--batches", type=int, required=True)
    p.add_argument("--digits", type=int, default=30)
    p.add_argument("--out", required=True)

    p = sub.add_parser("max-cusps-merge",
                       help="merge a maximum-cusp study, prove and draw its maxima")
    p.add_argument("--batches", nargs="+", required=True)
    p.add_argument("--include", default="[]", help="named geometries as a JSON list")
    p.add_argument("--digits", type=int, default=60)
    p.add_argument("--out", required=True)
    p.add_argument("--out-cusps", required=True)
    p.add_argument("--out-verdict", required=True)
    p.add_argument("--figure-dir", required=True)

    p = sub.add_parser("trajectory", help="loop around a cusp: a non-singular mode change")
    p.add_argument("--geometry", required=True)
    p.add_argument("--rho1", required=True)
    p.add_argument("--cusp", required=True)
    p.add_argument("--radius", default="0.5")
    p.add_argument("--contrast", action="store_true")
    p.add_argument("--curves", required=True)
    p.add_argument("--cusps", required=True)
    p.add_argument("--dk", required=True)
    p.add_argument("--out", required=True)

    p = sub.add_parser("panel", help="small multiples of slices (the paper's Fig. 5)")
    p.add_argument("--rho1", nargs="+", required=True)
    p.add_argument("--modes", nargs="+", required=True)
    p.add_argument("--curves", nargs="+", required=True)
    p.add_argument("--cusps", nargs="+", required=True)
    p.add_argument("--title", required=True)
    p.add_argument("--stem", required=True)

    p = sub.add_parser("check-config", help="check config files as a run would, naming the "
                       "file, the line and the key at fault")
    p.add_argument("files", nargs="*", help="the files given to --configfile")
    p.add_argument("--workflow-config", default="config/config.yaml",
                   help="the workflow's own config, read first (default: %(default)s)")

    p = sub.add_parser("inspect", help="print a short summary of an artifact")
    p.add_argument("path")
    return ap


# Arguments that name input artifacts (files, lists of files, or the derive directory): each is
# checked against the sidecar that made it before the stage reads it.
INPUT_ARGS = ("derive_dir", "resultant", "Q", "roots", "couples", "dk", "curves", "cusps",
              "modes", "config_regions", "config_modes", "batches", "cofactors", "critical",
              "sweep_cusps")


def check_stage_inputs(args: argparse.Namespace) -> None:
    """Refuse a missing, damaged or changed input (see :func:`rpr3alg.core.artifacts.check_input`)."""
    from .core.artifacts import check_input
    for name in INPUT_ARGS:
        v = getattr(args, name, None)
        for path in (v if isinstance(v, list) else [v]):
            if isinstance(path, str):
                check_input(path)


def run(args: argparse.Namespace) -> object:
    s = args.stage
    if s not in ("inspect", "check-config"):
        # the values first (a wrong rho1 is said as such), then the artifacts
        for r in (args.rho1 if isinstance(getattr(args, "rho1", None), list)
                  else [getattr(args, "rho1", None)]):
            if r is not None:
                _rho1(r)
        if isinstance(getattr(args, "geometry", None), str):
            _geometry(args.geometry)
        check_stage_inputs(args)
    if s == "derive":
        from .steps import derive
        return derive.run(_geometry(args.geometry), args.outdir)
    if s == "resultant":
        from .steps import resultant
        return resultant.run(args.derive_dir, _rho1(args.rho1), args.method, args.out)
    if s == "factor":
        from .steps import factor
        return factor.run(args.resultant, args.out_table, args.out_Q, args.method)
    if s == "roots":
        from .steps import roots
        return roots.run(args.Q, _geometry(args.geometry).h2, args.digits, args.out, args.method)
    if s == "backsub":
        from .steps import backsub
        return backsub.run(args.derive_dir, args.roots, _rho1(args.rho1),
                           _geometry(args.geometry).h2, args.digits, args.method, args.out)
    if s == "cusps":
        from .steps import cusps
        return cusps.run(_geometry(args.geometry), _rho1(args.rho1), args.digits, args.couples,
                         args.roots, args.dk, args.out, args.out_rejected, args.method)
    if s == "curves":
        from .maps import curves
        return curves.run(args.derive_dir, _geometry(args.geometry), _rho1(args.rho1),
                          None if args.tolerance == "auto" else Fraction(args.tolerance),
                          args.out)
    if s == "modes":
        import json

        from .maps import modes
        raster = json.loads(args.raster)
        box = None if raster["box"] == "auto" else tuple(Fraction(x) for x in raster["box"])
        return modes.run(args.dk, args.curves, _geometry(args.geometry), _rho1(args.rho1),
                         box, int(raster["resolution"]),
                         int(raster["config_resolution"]), args.out, args.out_regions,
                         args.out_config, args.out_config_modes)
    if s == "figures":
        from .maps import figures
        return figures.run(_geometry(args.geometry), _rho1(args.rho1), args.modes,
                           args.config_regions, args.config_modes, args.curves, args.cusps,
                           args.dk, args.outdir)
    if s == "sweep-Q":
        from .sweeps import sweep
        return sweep.run_symbolic_Q(_geometry(args.geometry), args.out, args.out_cofactors)
    if s == "sweep-batch":
        from .sweeps import sweep
        start, stop, step = (Fraction(x) for x in args.range.split(":"))
        return sweep.run_batch(_geometry(args.geometry), args.Q, start, stop, step, args.batch,
                               args.batches, args.digits, args.out, args.out_cusps)
    if s == "sweep-merge":
        from .sweeps import sweep
        return sweep.run_merge(args.batches, args.cusps, args.out, args.out_cusps, args.critical)
    if s == "surface":
        from .maps import surface
        start, stop, step = (Fraction(x) for x in args.range.split(":"))
        return surface.run(args.derive_dir, args.sweep_cusps, _geometry(args.geometry), start,
                           stop, step, args.out)
    if s == "critical":
        from .sweeps import critical
        start, stop = (Fraction(x) for x in args.range.split(":"))
        return critical.run(_geometry(args.geometry), args.Q, args.cofactors, start, stop,
                            args.digits, args.out)
    if s == "conjecture-batch":
        from .studies import conjecture
        return conjecture.run_batch(args.seed, args.geometries, args.slices, args.batch,
                                    args.batches, args.digits, args.out)
    if s == "conjecture-merge":
        from .studies import conjecture
        line = conjecture.run_merge(args.batches, args.seed, args.out, args.out_exceptions,
                                    args.out_verdict)
        print(line, flush=True)  # the verdict, on the terminal of the run
        return None
    if s == "max-cusps-batch":
        from .studies import max_cusps
        start, stop = (Fraction(x) for x in args.range.split(":"))
        return max_cusps.run_batch(args.seed, args.geometries, _geometries(args.include), start,
                                   stop, args.batch, args.batches, args.digits, args.out)
    if s == "max-cusps-merge":
        from .studies import max_cusps
        named = {g.name: g for g in _geometries(args.include)}
        line = max_cusps.run_merge(args.batches, named, args.digits, args.out, args.out_cusps,
                                   args.out_verdict, args.figure_dir)
        print(line, flush=True)
        return None
    if s == "trajectory":
        from .maps import trajectory
        return trajectory.run(_geometry(args.geometry), _rho1(args.rho1), args.cusp,
                              float(Fraction(args.radius)), args.contrast, args.curves,
                              args.cusps, args.dk, args.out)
    if s == "panel":
        from .maps import figures
        return figures.run_panel([_rho1(r) for r in args.rho1], args.modes, args.curves,
                                 args.cusps, args.title, args.stem)
    if s == "check-config":
        from .workflow.config import check_config_files
        st = check_config_files(args.files, args.workflow_config)
        print(f"config OK: {len(st.geometries)} geometr{'y' if len(st.geometries) == 1 else 'ies'}"
              f" ({', '.join(sorted(st.geometries))}), {len(st.slices)} slice(s), "
              f"{len(st.sweeps)} sweep(s), {len(st.trajectories)} trajectory(ies), "
              f"{len(st.panels)} panel(s), method {st.method}, {st.precision_digits} digits")
        return None
    if s == "inspect":
        from .workflow import inspection
        print(inspection.summary(args.path))
        return None
    raise AssertionError(s)


def main(argv: list[str] | None = None) -> int:
    from .workflow import limits
    args = build_parser().parse_args(argv)
    t0 = time.perf_counter()
    watchdog = None
    quiet = args.stage in ("inspect", "check-config")
    if not quiet:
        declared = ", ".join(x for x in (f"{args.mem_mb} MB" if args.mem_mb else "",
                                         f"{args.runtime:g} min" if args.runtime else "") if x)
        print(f"rpr3alg {args.stage}: started" + (f" (limits: {declared})" if declared else ""),
              file=sys.stderr, flush=True)
    try:
        if args.runtime:
            watchdog = limits.start_watchdog(args.stage, args.runtime)
        if args.mem_mb:
            limits.limit_memory(args.mem_mb)
        try:
            result = run(args)
        except MemoryError:
            raise limits.memory_error(args.stage, args.mem_mb) from None
    except Rpr3algError as exc:
        print(f"rpr3alg {args.stage}: error: {exc}", file=sys.stderr)
        return 2
    finally:
        limits.stop_watchdog(watchdog)
    if not quiet:
        print(f"rpr3alg {args.stage}: done in {time.perf_counter() - t0:.2f} s: {result}",
              file=sys.stderr, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
