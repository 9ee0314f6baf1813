"""Artifacts: polynomial text round trip, atomic writes, sidecars, inputs checked against them."""
import json
import os
import subprocess
import sys

import pytest

from rpr3alg.core.artifacts import read_poly, read_polys, write_atomic, write_poly, write_polys, write_sidecar
from rpr3alg.core.errors import ArtifactError
from rpr3alg.core.polys import DK, SLICE, from_text, to_text

from ..helpers import ROOT, file_size_limit, poly_file


def test_polynomial_text_round_trip(paper_derived, tmp_path):
    for p, ctx in ((paper_derived.E1, SLICE), (paper_derived.DK, DK)):
        assert from_text(to_text(p), ctx) == p
    path = tmp_path / "E1.poly"
    write_poly(path, "E1", paper_derived.E1, "McAree")
    assert read_poly(path, SLICE) == paper_derived.E1
    text = path.read_text()
    assert "# degrees: a 12, t 12, h 6" in text and "# terms: 5841" in text


def test_atomic_write_leaves_no_partial_file(tmp_path):
    target = tmp_path / "x.txt"
    write_atomic(target, "first")
    with pytest.raises(TypeError):
        write_atomic(target, 12345)  # not text: fails inside, before the rename
    assert target.read_text() == "first"
    assert [p.name for p in tmp_path.iterdir()] == ["x.txt"]


def test_sidecar_records_parameters_versions_and_checksums(tmp_path):
    out = tmp_path / "a.txt"
    write_atomic(out, "x")
    write_sidecar(tmp_path / "a.json", "demo", {"rho1": "17"}, outputs=[out])
    doc = json.loads((tmp_path / "a.json").read_text())
    assert doc["parameters"] == {"rho1": "17"}
    assert {"python", "sympy", "python-flint", "rpr3alg"} <= set(doc["versions"])
    assert len(doc["outputs"][str(out)]) == 64


def test_write_atomic_removes_the_temporary_file_of_a_killed_write(tmp_path):
    from rpr3alg.core.artifacts import write_atomic
    (tmp_path / ".cusps.csv.abc123.tmp").write_text("half a file")   # as SIGKILL leaves it
    (tmp_path / ".other.csv.abc123.tmp").write_text("another artifact's")
    write_atomic(tmp_path / "cusps.csv", "cusp\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == [".other.csv.abc123.tmp", "cusps.csv"]


def test_several_polynomials_round_trip(tmp_path):
    from rpr3alg.core.artifacts import read_polys, write_polys
    from rpr3alg.core.polys import SLICE
    a, t, h, r = SLICE.gens()
    ps = [t**2 * r - 3 * h / 7 + 1, t + 1, 806560000 * h**2 + 141310583569]
    write_polys(tmp_path / "c.poly", "cofactor", ps, "test")
    assert read_polys(tmp_path / "c.poly", SLICE) == ps
    write_polys(tmp_path / "none.poly", "cofactor", [], "test")
    assert read_polys(tmp_path / "none.poly", SLICE) == []
    write_poly(tmp_path / "zero.poly", "zero", SLICE.from_dict({}), "test")
    assert read_poly(tmp_path / "zero.poly", SLICE) == 0


def test_read_poly_rejects_a_truncated_file(paper_derived, tmp_path):
    path = poly_file(tmp_path, paper_derived.F1, "F1.poly")
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:len(lines) // 2]))           # cut at a line end
    with pytest.raises(ArtifactError, match=r"F1.poly: truncated .* says 50 term\(s\) but it "
                                            r"holds 2[0-9] term line"):
        read_poly(path, SLICE)
    text = "".join(lines)
    path.write_text(text[:len(text) - 5])                          # cut inside the last term
    with pytest.raises(ArtifactError, match="F1.poly: truncated: its last line is cut short"):
        read_poly(path, SLICE)
    path.write_text(text.replace("# terms: 50\n", ""))            # no term count to check
    with pytest.raises(ArtifactError, match="F1.poly: no '# terms: N' header line"):
        read_poly(path, SLICE)
    path.write_text(text)
    with pytest.raises(ArtifactError, match=r"F1.poly: a polynomial in \(a, t, h, r\), not in "
                                            r"\(a, h, R1, R2, R3\)"):
        read_poly(path, DK)


def test_read_poly_names_the_line_that_does_not_parse(paper_derived, tmp_path):
    path = poly_file(tmp_path, paper_derived.F1, "F1.poly")
    lines = path.read_text().splitlines(keepends=True)
    lines[9] = "+ 3*a^2*q\n"
    path.write_text("".join(lines))
    with pytest.raises(ArtifactError, match=r"F1.poly, line 10: not a term .*'\+ 3\*a\^2\*q'"):
        read_poly(path, SLICE)


def test_read_polys_rejects_a_truncated_file(tmp_path):
    a, t, h, r = SLICE.gens()
    ps = [t**2 * r - 3 * h / 7 + 1, t + 1, 806560000 * h**2 + 141310583569]
    path = tmp_path / "c.poly"
    write_polys(path, "cofactor", ps, "test")
    text = path.read_text()
    path.write_text(text[:text.index("# --- polynomial 3")])      # a whole polynomial lost
    with pytest.raises(ArtifactError, match=r"c.poly: truncated .* says 3 polynomial\(s\) but it "
                                            "holds 2"):
        read_polys(path, SLICE)
    path.write_text(text[:text.rindex("+ 141310583569")])          # a term of the last lost
    with pytest.raises(ArtifactError, match=r"c.poly: truncated .* says 2 term\(s\) but it "
                                            r"holds 1 term line"):
        read_polys(path, SLICE)


UMASK_PROBE = """
import os, stat, sys
os.umask(int(sys.argv[1], 8))
from rpr3alg.core import artifacts
if sys.argv[2] == "fallback":
    artifacts._PROC_STATUS = "/nonexistent/status"
artifacts.write_atomic(sys.argv[3] + "/a.txt", "text")
artifacts.write_atomic(sys.argv[3] + "/b.bin", b"bytes")
print(oct(os.umask(0)), *(oct(stat.S_IMODE(os.stat(sys.argv[3] + n).st_mode)) for n in ("/a.txt", "/b.bin")))
"""


@pytest.mark.parametrize("umask, mode", [("022", "0o644"), ("077", "0o600"), ("002", "0o664")])
@pytest.mark.parametrize("source", ["proc", "fallback"])
def test_write_atomic_respects_the_umask(tmp_path, umask, mode, source):
    # before: every artifact 0o600 (mkstemp's mode), whatever the umask
    if source == "proc" and not os.path.exists("/proc/self/status"):
        pytest.skip("no /proc/self/status on this system")
    p = subprocess.run([sys.executable, "-c", UMASK_PROBE, umask, source, str(tmp_path)],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    # the umask is left as it was, and the files have the mode open() would give
    assert p.stdout.split() == [oct(int(umask, 8)), mode, mode]


def test_stage_inputs_are_checked_against_their_sidecars(tmp_path):
    """A stage refuses an input that is missing, has no sidecar, or was changed after its stage
    made it (one digit, modification time kept), naming the file and what to do."""
    from rpr3alg.core.artifacts import check_input
    a, t, h, r = SLICE.gens()
    path = tmp_path / "Q.poly"
    write_poly(path, "Q", 3 * t**2 - 17 * h + 1, "test")
    write_sidecar(tmp_path / "factors.json", "factor", {}, outputs=[path])
    assert check_input(path) == path
    stat = path.stat()
    path.write_text(path.read_text().replace("17", "18"))
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))         # mtime kept
    with pytest.raises(ArtifactError, match=rf"input {path} does not match its sidecar "
                                            rf"{tmp_path / 'factors.json'} \(stage factor\)"):
        check_input(path)
    (tmp_path / "factors.json").unlink()
    with pytest.raises(ArtifactError, match="has no sidecar"):
        check_input(path)
    with pytest.raises(ArtifactError, match="is missing"):
        check_input(tmp_path / "roots.csv")


def _slice_artifacts(root, rho1: str, method: str = "kernel", geometry=None):
    """A slice folder as the stages leave it, paths recorded relative to ``root`` (the
    workflow's directory, as Snakemake runs the stages): ``Q.poly`` with a sidecar that records
    no rho1 (factors.json), ``cusps.csv`` with one that records the geometry, rho1 and route."""
    from rpr3alg.core.geometry import Geometry

    from ..helpers import PAPER
    g = geometry or Geometry.from_text("paper", PAPER)
    rel = f"results/paper/rho1_{rho1}"
    a, t, h, r = SLICE.gens()
    cwd = os.getcwd()
    os.chdir(root)
    try:
        write_poly(f"{rel}/Q.poly", "Q", 3 * t**2 - 17 * h + int(rho1.split(".")[0]), "test")
        write_sidecar(f"{rel}/factors.json", "factor", {"method": method},
                      outputs=[f"{rel}/Q.poly"])
        write_atomic(f"{rel}/cusps.csv", f"cusp,rho1\nA,{rho1}\n")
        write_sidecar(f"{rel}/cusps.json", "cusps", {"geometry": g.as_text(), "rho1": rho1,
                                                      "method": method},
                      inputs=[f"{rel}/Q.poly"], outputs=[f"{rel}/cusps.csv"])
    finally:
        os.chdir(cwd)
    return root / rel


def test_an_input_made_for_another_job_is_refused(tmp_path):
    """``cusps.csv``, ``cusps.json`` and the rest of rho1_17 copied into rho1_14.98
    were used by the 14.98 figures. The sidecar records the job's parameters (geometry, rho1,
    route), and the folder it was written in: an input made for another job is refused, naming
    the file and the parameter; the same files in their own folder, or a whole results folder
    copied elsewhere, are accepted."""
    import shutil
    from fractions import Fraction

    from rpr3alg.core.artifacts import check_input, job_parameters
    from rpr3alg.core.geometry import Geometry

    from ..helpers import PAPER
    g = Geometry.from_text("paper", PAPER)
    job = job_parameters({"geometry": g, "rho1": Fraction("14.98"), "method": "kernel"})
    assert job["rho1"] == "14.98" and job["method"] == "kernel" and job["geometry"] == g.as_text()
    own = _slice_artifacts(tmp_path, "14.98")
    other = _slice_artifacts(tmp_path, "17")
    for name in ("cusps.csv", "Q.poly"):
        assert check_input(own / name, job) == own / name
        assert check_input(other / name, {**job, "rho1": "17"}) == other / name
    for name in ("cusps.csv", "cusps.json", "Q.poly", "factors.json"):
        shutil.copy2(other / name, own / name)
    with pytest.raises(ArtifactError, match=rf"input {own / 'cusps.csv'} was made for another "
                       rf"job: its sidecar {own / 'cusps.json'} \(stage cusps\) records rho1 = 17 "
                       r"where this job has rho1 = 14.98\. .* rerun its stage with --forcerun "
                       "cusps"):
        check_input(own / "cusps.csv", job)
    # factors.json records no rho1: the folder it was written in says it, for a job with or
    # without a rho1 of its own (the roots stage has none)
    for params in (job, {k: v for k, v in job.items() if k != "rho1"}, None):
        with pytest.raises(ArtifactError, match=r"Q.poly was made for another job: .* records "
                                                r"rho1 = 17 where this job has rho1 = 14.98"):
            check_input(own / "Q.poly", params)
    # another route, another geometry: named by the parameter and the values that differ
    with pytest.raises(ArtifactError, match=r"records method = kernel where this job has method "
                                            r"= paper"):
        check_input(other / "cusps.csv", {**job, "rho1": "17", "method": "paper"})
    moved = Geometry.from_text("paper", {**PAPER, "d1": "17.05"})
    with pytest.raises(ArtifactError, match=r"records d1 = 17.04 where this job has d1 = 17.05"):
        check_input(other / "cusps.csv", job_parameters({"geometry": moved, "rho1": Fraction(17),
                                                         "method": "kernel"}))
    # a whole results folder moved elsewhere (the recorded paths are relative to where it ran)
    shutil.copytree(tmp_path / "results", tmp_path / "elsewhere" / "results")
    copy = tmp_path / "elsewhere/results/paper/rho1_17"
    assert check_input(copy / "cusps.csv", {**job, "rho1": "17"}) == copy / "cusps.csv"


FSIZE_PROBE = """
import os, sys
from rpr3alg.core import artifacts
from rpr3alg.core.errors import WriteError
try:
    artifacts.write_atomic(sys.argv[1], "x" * 100_000)
except WriteError as exc:
    print(exc)
"""


def test_a_write_over_the_file_size_limit_is_one_line_and_leaves_nothing(tmp_path):
    """Under ``ulimit -f`` a write ended in a raw ``OSError`` traceback. It is a
    ``WriteError`` naming the file, the cause and what to change, and neither the artifact nor
    its temporary file is left behind."""
    target = tmp_path / "Q.poly"
    p = subprocess.run([sys.executable, "-c", FSIZE_PROBE, str(target)], capture_output=True,
                       text=True, cwd=ROOT, preexec_fn=file_size_limit(10_000))
    assert p.returncode == 0 and "Traceback" not in p.stderr, p.stderr
    assert p.stdout == (f"file too large writing {target}: the file-size limit of this process "
                        "(ulimit -f) is below the file's size: raise it and rerun\n")
    assert list(tmp_path.iterdir()) == []
    p = subprocess.run([sys.executable, "-c", FSIZE_PROBE, str(target)], capture_output=True,
                       text=True, cwd=ROOT)
    assert p.stdout == "" and target.read_text() == "x" * 100_000


@pytest.mark.parametrize("name, message", [
    ("ENOSPC", "no space left on device writing {p}: free space and rerun"),
    ("EROFS", "read-only file system writing {p}: run from a writable copy"),
    ("EACCES", "permission denied writing {p}: make its folder writable and rerun"),
])
def test_write_errors_say_the_cause_and_what_to_change(tmp_path, name, message):
    import errno

    from rpr3alg.core.artifacts import write_error
    code = getattr(errno, name)
    p = tmp_path / "cusps.csv"
    assert str(write_error(OSError(code, os.strerror(code)), p)).startswith(message.format(p=p))


# --- tables without pandas: the same bytes as pandas' writer, the same text as its reader ---

from hypothesis import given, settings as hsettings, strategies as st  # noqa: E402

_TEXT = st.text(alphabet=st.sampled_from(list('ab,"\nx-+.[]/e01')), max_size=12)  # no bare \r, no space: a
# bare \r is quoted by neither writer, and pandas' reader drops a line of blanks; no stage writes either
# a column holds one kind of value, as the stages' tables do (pandas turns an int column with
# a gap into floats; the stages' rows have every key)
_COLUMN = st.one_of(st.lists(_TEXT, min_size=0, max_size=5).map(lambda v: ("text", v)),
                    st.lists(st.integers(-10**30, 10**30), max_size=5).map(lambda v: ("int", v)),
                    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=5)
                    .map(lambda v: ("float", v)),
                    st.lists(st.booleans(), max_size=5).map(lambda v: ("bool", v)),
                    st.lists(st.one_of(st.none(), _TEXT), max_size=5).map(lambda v: ("gaps", v)))


@hsettings(max_examples=200, deadline=None)
@given(st.lists(_COLUMN, min_size=1, max_size=4), st.integers(0, 5))
def test_rows_are_written_and_read_as_pandas_does(tmp_path_factory, columns, n):
    """``write_table`` of rows (the small stages, no pandas import) writes the bytes pandas'
    ``to_csv`` writes for the same table, and ``read_table`` reads back what
    ``pandas.read_csv(dtype=str, keep_default_na=False)`` reads."""
    import pandas as pd
    from rpr3alg.core.artifacts import read_table, write_table
    names = [f"c{i}" for i in range(len(columns))]
    rows = [{name: (vals[k] if k < len(vals) else None if kind == "gaps" else
                    {"text": "", "int": 0, "float": 0.5, "bool": False}[kind])
             for name, (kind, vals) in zip(names, columns)} for k in range(n)]
    d = tmp_path_factory.mktemp("rows")
    write_table(d / "rows.csv", rows, names)
    write_table(d / "pandas.csv", pd.DataFrame(rows, columns=names))
    assert (d / "rows.csv").read_bytes() == (d / "pandas.csv").read_bytes()
    theirs = pd.read_csv(d / "rows.csv", dtype=str, keep_default_na=False)
    assert read_table(d / "rows.csv") == theirs.to_dict("records")


def test_small_stages_import_neither_pandas_nor_sympy():
    """The stages a slice runs after derive (resultant, factor, roots, backsub, cusps) start
    without pandas, numpy or sympy: they were most of a job's time."""
    code = ("import sys, rpr3alg.workflow.cli\n"
            "for m in ('resultant', 'factor', 'roots', 'backsub', 'cusps'):\n"
            "    __import__('rpr3alg.steps.' + m)\n"
            "print(sorted(m for m in ('pandas', 'numpy', 'sympy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


# --- speed paths that must give what the plain ones gave ---------------------------

def _text_term_by_term(p) -> str:
    """The text form as it was printed before, term by term (the reference)."""
    names = p.context().names()
    lines = []
    for exps, c in p.terms():
        mono = "*".join(n if e == 1 else f"{n}^{e}" for n, e in zip(names, exps) if e)
        cs = str(c)
        sign, cs = ("-", cs[1:]) if cs.startswith("-") else ("+", cs)
        lines.append(f"{sign} {cs}*{mono}" if mono else f"{sign} {cs}")
    return "\n".join(lines) if lines else "0"


def test_text_form_from_flint_printing_is_the_term_by_term_one(paper_derived):
    import random

    import flint
    a, t, h, r = SLICE.gens()
    cases = [SLICE.from_dict({}), SLICE.constant(1), SLICE.constant(-1), -a, a * t - h + 5,
             -flint.fmpq(3, 4) * a**2 * t + 10**80 * h - flint.fmpq(1, 10**30), h**17 * r,
             paper_derived.E1, paper_derived.F1, paper_derived.DK]
    rng = random.Random(5)
    for ctx in (SLICE, DK):
        for _ in range(300):
            cases.append(ctx.from_dict({
                tuple(rng.choice((0, 0, 1, 2, 12)) for _ in ctx.names()):
                rng.choice((1, -1, 2, flint.fmpq(-3, 4), 10**60 + 1, flint.fmpq(1, 7)))
                for _ in range(rng.randint(0, 6))}))
    for p in cases:
        assert to_text(p) == _text_term_by_term(p)


def test_normalize_in_flint_integers_is_the_plain_one():
    import math
    import random

    import flint

    from rpr3alg.core.polys import normalize
    rng = random.Random(6)
    for _ in range(500):
        p = SLICE.from_dict({tuple(rng.randint(0, 3) for _ in range(4)): flint.fmpq(
            rng.choice((1, -1)) * rng.choice((1, 6, 35, 7**20, 10**50)),
            rng.choice((1, 4, 9, 10**5, 6**30))) for _ in range(rng.randint(1, 6))})
        c = p.coeffs()
        plain = p * flint.fmpq((-1 if c[0] < 0 else 1) * math.lcm(*(int(x.q) for x in c)),
                               math.gcd(*(int(x.p) for x in c)))
        assert normalize(p) == plain


def test_versions_are_those_importlib_metadata_reads():
    """The sidecars' versions, read by importlib.metadata or by the stage commands' quicker
    reader (tests/workflow/test_startup.py): the same."""
    from importlib import metadata

    from rpr3alg.core.artifacts import use_version_reader, versions
    from rpr3alg.workflow.startup import installed_version
    use_version_reader(None)
    plain = versions()
    use_version_reader(installed_version)
    assert versions() == plain
    assert plain["python-flint"] == metadata.version("python-flint") and plain["sympy"] != ""
