"""Property-based: the notebook API called as a user calls it, with names, numbers of
every Python type, ranges, and workdirs shared by several manipulators and reused from call to
call, gives a right answer or a refusal that names the argument at fault; nothing is written
outside the workdir, and every file in it is vouched for by its sidecar.

Most drawn calls are refusals or cheap (a slice named, not computed); the ones that compute a
slice are capped (:data:`NEW_FOLDERS`), the others reuse what the workdir holds."""
from __future__ import annotations

import json
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings as hsettings, strategies as st

import rpr3alg
from rpr3alg.core.artifacts import check_input
from rpr3alg.core.errors import ArtifactError, ConfigError
from rpr3alg.core.geometry import Geometry
from rpr3alg.steps.pipeline import analyse_slice

from .helpers import SECOND

GEOMETRIES = {"A": SECOND, "B": {**SECOND, "A2x": "3.1"}}   # B: A's name given to another
NAMES = ("second", "g-2")
BAD_NAMES = ("../../escape", "a/b", "..", "", "studies", "-x", "x" * 65, "é", "a b",
             "ab" + "c" * 20, 5, None)
NEW_FOLDERS = 2          # slices computed in a folder that holds none yet (each ~8 s)
RHO1 = Fraction(5, 2)    # the slice computed (others are named only)
_reference: dict = {}    # geometry -> number of cusps at RHO1, by the in-memory pipeline
_budget = {"new": 0}


def spellings(x: Fraction):
    """``(value, x)``: ``x`` written in every exact Python type."""
    text = str(x.numerator) if x.denominator == 1 else str(float(x))  # 2.5, 3.1: exact here
    padded = text + "0" if "." in text else text + ".0"
    ways = [text, padded, f" {text} ", Decimal(text), Decimal(padded), Fraction(x), np.str_(text),
            f"{x * 10}e-1"]
    if x.denominator == 1:
        n = x.numerator
        ways += [n, np.int64(n), np.int32(n), np.uint16(n), Decimal(n)]
    return st.sampled_from(ways).map(lambda v: (v, x))


# (value, its exact value, or None when it is no valid number for the argument)
BAD_NUMBERS = st.sampled_from([2.5, np.float32(2.5), np.float64(3.0), "abc", True, np.bool_(False),
                               None, Fraction(1, 3), "1e5000", [], "nan", Decimal("NaN"),
                               complex(2.5), "2,5", "1/2"]).map(lambda v: (v, None))
NON_POSITIVE = st.sampled_from([0, "-2", Decimal("-0.5"), np.int64(-1)]).map(
    lambda v: (v, Fraction(str(v))))
numbers = st.one_of(spellings(RHO1), spellings(Fraction(3)), spellings(Fraction(17, 10)),
                    BAD_NUMBERS, NON_POSITIVE)
DIGITS = [(30, 30), (np.int64(30), 30), ("30", 30), (Decimal(30), 30), (40, 40),    # valid
          ("1e2", None), (30.0, None), (5, None), (3000, None), (True, None), ("x", None),
          (None, None)]
ROUTES = st.sampled_from([("fast", None), (None, None), ("PAPER", None)])
A2X = {"A": spellings(Fraction(3)), "B": spellings(Fraction(31, 10))}
BAD_A2X = st.sampled_from([3.0, True, "abc", None, np.float32(3)]).map(lambda v: (v, None))


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    """Two workdirs (``w0/inner``, ``w1/inner``), reused by every drawn call, and a file."""
    b = tmp_path_factory.mktemp("notebook")
    for k in range(2):
        (b / f"w{k}" / "inner").mkdir(parents=True)
    (b / "afile").write_text("not a folder")
    return b


@st.composite
def calls(draw):
    """One call of the API: the manipulator (name, geometry, workdir) and what is asked; at
    most one kind of fault drawn (the oracle :func:`_wrong` still judges every argument)."""
    fault = draw(st.sampled_from([None] * 5 + ["name", "A2x", "workdir", "number", "range"]))
    name = draw(st.sampled_from(BAD_NAMES if fault == "name" else NAMES))
    geometry = draw(st.sampled_from(sorted(GEOMETRIES)))
    a2x = draw(BAD_A2X) if fault == "A2x" else (
        draw(A2X[geometry]) if draw(st.integers(0, 2)) == 0 else None)
    workdir = "afile" if fault == "workdir" else draw(st.sampled_from(["w0", "w1"]))
    action = draw(st.sampled_from(["critical", "sweep"] if fault == "range" else
                                  ["cusps", "cusps", "cusps", "slice", "slice", "explorer"]))
    args = {}
    if action in ("cusps", "slice"):
        args = {"rho1": draw(st.one_of(spellings(RHO1), spellings(Fraction(3)),
                                       spellings(Fraction(17, 10)))),
                "route": ("paper", "paper"), "digits": draw(st.sampled_from(DIGITS[:5]))}
        if fault == "number":
            k = draw(st.sampled_from(["rho1", "rho1", "digits", "route"]))
            args[k] = draw({"rho1": st.one_of(BAD_NUMBERS, NON_POSITIVE),
                            "digits": st.sampled_from(DIGITS[5:]), "route": ROUTES}[k])
        elif action == "cusps":
            args["rho1"] = draw(spellings(RHO1))
    elif action in ("critical", "sweep"):
        args = {"start": draw(numbers), "stop": draw(numbers)}
        if action == "sweep":
            args["step"] = draw(st.one_of(spellings(Fraction(1, 2)), BAD_NUMBERS, NON_POSITIVE))
        if not _wrong(name, a2x, workdir, action, args):
            # a valid range is a proof of seconds (tests/test_notebook.py has them): reversed
            args["start"], args["stop"] = args["stop"], args["start"]
    return name, geometry, a2x, workdir, action, args


def _wrong(name, a2x, workdir, action, args) -> set[str]:
    """The arguments at fault (a refusal must name one of them)."""
    wrong = set()
    if not (isinstance(name, str) and name in NAMES):
        wrong.add("name")
    if a2x is not None and a2x[1] is None:
        wrong.add("A2x")
    if workdir == "afile":
        wrong.add("workdir")
    for k, (_v, x) in args.items():
        if x is None or (k in ("rho1", "start", "step") and x <= 0):
            wrong.add(k)
    if action in ("critical", "sweep") and not {"start", "stop"} & wrong:
        if args["start"][1] >= args["stop"][1]:
            wrong.add("start")
    return wrong


def _names(key: str, wrong: set[str]) -> bool:
    return any(key == w or key.endswith("." + w) for w in wrong)


def _reference_cusps(geometry: Geometry) -> int:
    """The number of cusps at ``RHO1`` by the in-memory pipeline (no files: a second route)."""
    if geometry.A2x not in _reference:
        _reference[geometry.A2x] = len(analyse_slice(geometry, RHO1, digits=30).cusps)
    return _reference[geometry.A2x]


def _check_folder(base: Path) -> None:
    """Nothing outside the workdirs; every file in them vouched for by its sidecar."""
    for p in base.rglob("*"):
        if not p.is_file():
            continue
        rel = p.relative_to(base)
        assert rel == Path("afile") or rel.parts[1:2] == ("inner",), f"written outside: {rel}"
        assert not p.name.endswith(".tmp"), p
        if p.suffix == ".json" and "stage" in json.loads(p.read_text()):
            for out in json.loads(p.read_text())["outputs"]:
                check_input(p.parent / Path(out).name)
        elif rel != Path("afile"):
            check_input(p)


@hsettings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(call=calls())
def test_drawn_calls_answer_right_or_name_the_argument(base, call):
    name, geometry, a2x, workdir, action, args = call
    wrong = _wrong(name, a2x, workdir, action, args)
    values = dict(GEOMETRIES[geometry])
    if a2x is not None:
        values["A2x"] = a2x[0]
    root = base / workdir / ("inner" if workdir != "afile" else "")
    folder = root / "results" / str(name)
    record = folder / "derive" / "derive.json"
    mine = Geometry.from_text("g", GEOMETRIES[geometry]).as_text()
    if not wrong and action == "cusps":
        if record.exists() and json.loads(record.read_text())["parameters"]["geometry"] != mine:
            wrong.add("name")                     # the folder is another geometry's
            event("the folder is another geometry's")
        elif not (folder / "rho1_2.5" / "cusps.json").exists() or args["rho1"][1] != RHO1:
            if _budget["new"] >= NEW_FOLDERS or args["rho1"][1] != RHO1:
                action = "slice"                  # capped: named, not computed
            else:
                _budget["new"] += 1
    try:
        m = rpr3alg.Manipulator.from_text(name, workdir=root, **values)
        assert m.geometry.as_text() == mine           # every exact spelling: one geometry
        if action == "explorer":
            with pytest.raises(ArtifactError, match=r"run sweep\(\) first"):
                m.explorer()
        elif action in ("slice", "cusps"):
            s = m.slice(args["rho1"][0], args["route"][0], args["digits"][0])
            assert (s.rho1, s.method, s.digits) == (args["rho1"][1], "paper", args["digits"][1])
            if action == "cusps":
                assert len(s.cusps) == _reference_cusps(m.geometry)
                side = json.loads((folder / "rho1_2.5" / "cusps.json").read_text())["parameters"]
                assert side == {"geometry": mine, "method": "paper", "rho1": "2.5",
                                "precision_digits": args["digits"][1]}
        elif action == "critical":
            m.critical_values(args["start"][0], args["stop"][0])
        else:
            m.sweep(args["start"][0], args["stop"][0], args["step"][0])
        assert not wrong, f"accepted, though {wrong} are wrong"
        event(f"answered: {action}")
    except ConfigError as exc:
        assert wrong and _names(exc.key, wrong), f"{exc} (at fault: {wrong})"
        event(f"refused: {exc.key.rsplit('.', 1)[-1] if exc.key.startswith('geometries.') else exc.key}")
    _check_folder(base)
