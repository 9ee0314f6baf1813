"""The README's commands, run as a user would: a copy of the repository, a fresh virtual
environment with the package and its workflow extra (the quick start's own
``pip install -e ".[workflow]"``: Snakemake, no test extra), then
every command of the README's code blocks that runs a ``.venv/bin/...`` program, in README order.

A command is skipped only through ``SKIPPED`` below, with its reason printed; a command the README
gains is run by this test unless it is listed there, and a listed command the README no longer
has fails the test (the list is kept honest). The quick start's install takes a minute or two
(pip's normal cache is used; nothing is kept between runs).
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ..helpers import ROOT

pytestmark = pytest.mark.readme

README = ROOT / "README.md"

SKIPPED = {
    'python3 -m venv .venv && .venv/bin/pip install -q -e ".[test]" && .venv/bin/python -m pytest -n 2':
        "runs the whole test suite, of which this test is a part (it is what .ci/run runs)",
    ".venv/bin/snakemake --cores 2 --configfile config/design/d2d3_coarse.yaml":
        "a design map of 121 designs (about 20 minutes of CPU); tests/workflow/test_workflow.py "
        "runs a design map through the workflow, tests/design/test_design_map.py its designs",
}

# what each command run must leave behind, beyond its exit status 0
EXPECTED_OUTPUT = {
    ".venv/bin/snakemake --cores 2": ("results/paper/rho1_14.98/cusps.csv", "results/paper/rho1_17/joint.png"),
    ".venv/bin/snakemake --report report.html": ("report.html",),
}


def readme_commands(text: str) -> list[str]:
    """Every command line of the fenced code blocks that runs a ``.venv/bin/...`` program
    (backslash continuations joined, trailing comments and extra blanks dropped)."""
    commands: list[str] = []
    block: list[str] | None = None
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            if block is None:
                block = []          # a block opens
            else:
                commands += _logical_lines(block)
                block = None        # and closes
        elif block is not None:
            block.append(line)
    return [c for c in commands if ".venv/bin/" in c]


def _logical_lines(lines: list[str]) -> list[str]:
    out, cur = [], ""
    for line in lines:
        cur += line.rstrip()
        if cur.endswith("\\"):
            cur = cur[:-1] + " "
            continue
        cur = re.sub(r"(^|\s)#.*$", "", cur)  # a shell comment
        if cur.strip():
            out.append(" ".join(cur.split()))
        cur = ""
    return out


def test_readme_commands_are_extracted():
    text = ("Run `.venv/bin/inline`:\n```\nA=1 .venv/bin/x --a \\\n    --b   # note\nls\n```\n"
            "```sh\n.venv/bin/y && .venv/bin/z\n```\n")
    assert readme_commands(text) == ["A=1 .venv/bin/x --a --b", ".venv/bin/y && .venv/bin/z"]


def _copy_repository(dest: Path) -> None:
    """The files a clone has (git's tracked files as they are in the work tree), without a
    .venv, results or Snakemake state of the developer's."""
    listed = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z"], capture_output=True)
    if listed.returncode == 0 and listed.stdout:
        for rel in listed.stdout.decode().split("\0"):
            if rel and (ROOT / rel).is_file():
                (dest / rel).parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(ROOT / rel, dest / rel)
        return
    shutil.copytree(ROOT, dest, dirs_exist_ok=True, ignore=shutil.ignore_patterns(
        ".git", ".venv", ".snakemake", "__pycache__", "*.egg-info", ".pytest_cache", "build",
        "report.html"))
    for p in (dest / "results").iterdir():
        if p.name != "README.md":
            shutil.rmtree(p) if p.is_dir() else p.unlink()


def _user_environment() -> dict[str, str]:
    """This process's environment less what the test run put there (an activated venv, the
    test suite's sympy ground types), so the commands see what a user's shell would."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("VIRTUAL_ENV", "PYTHONPATH", "PYTHONHOME", "SYMPY_GROUND_TYPES",
                        "PYTEST_XDIST_WORKER", "PYTEST_XDIST_WORKER_COUNT", "PYTEST_CURRENT_TEST")}
    venv_bin = str(Path(sys.prefix) / "bin")
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep)
                                  if p != venv_bin)
    return env


def test_readme_commands_run_in_a_package_only_venv(tmp_path, capsys):
    commands = readme_commands(README.read_text(encoding="utf-8"))
    stale = [c for c in SKIPPED if c not in commands]
    assert not stale, f"SKIPPED lists commands the README no longer has: {stale}"
    assert commands and commands[0].startswith(
        'python3 -m venv .venv && .venv/bin/pip install -e ".[workflow]" '), \
        "the README's first command should make the venv with the package and its workflow extra"
    assert any(c.endswith("--report report.html") for c in commands), "no report command"
    repo = tmp_path / "repo"
    repo.mkdir()
    _copy_repository(repo)
    env = _user_environment()
    ran = []
    for command in commands:
        if command in SKIPPED:
            with capsys.disabled():
                print(f"\n  README command skipped: {command}\n    reason: {SKIPPED[command]}")
            continue
        t0 = time.perf_counter()
        p = subprocess.run(["bash", "-c", command], cwd=repo, env=env, capture_output=True,
                           text=True, timeout=1500)
        took = time.perf_counter() - t0
        assert p.returncode == 0, (f"README command failed (exit {p.returncode}): {command}\n"
                                   f"--- stdout:\n{p.stdout[-3000:]}\n--- stderr:\n{p.stderr[-3000:]}")
        if " -m rpr3alg inspect " in command:
            assert "checksum: matches its sidecar" in p.stdout, p.stdout
        for part in command.split("&&"):
            for out in EXPECTED_OUTPUT.get(part.strip(), ()):
                assert (repo / out).is_file(), f"{command}: no {out}"
        ran.append(f"{took:6.1f} s  {command}")
    with capsys.disabled():
        print("\n  README commands run:\n" + "\n".join("    " + r for r in ran))
    # the venv holds the package and its workflow extra alone: no test extra came in
    freeze = subprocess.run([str(repo / ".venv/bin/python"), "-m", "pip", "list", "--format=freeze"],
                            capture_output=True, text=True, env=env).stdout
    installed = {line.split("==")[0].lower() for line in freeze.splitlines()}
    assert "rpr3alg" in installed and "snakemake" in installed
    assert not installed & {"pytest", "snakemake-executor-plugin-slurm"}
    assert "<html" in (repo / "report.html").read_text(encoding="utf-8", errors="replace")[:2000].lower()
