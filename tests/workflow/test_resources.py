"""A job stays inside the memory and the runtime it declares: beyond them it stops with a message
naming the limit, instead of taking the machine."""
import json
import subprocess
import time

from ..helpers import PAPER, ROOT, stage_command

GEOMETRY = json.dumps({"name": "paper", **PAPER})


def _derive(tmp_path, *limits):
    (tmp_path / "derive").mkdir(exist_ok=True)
    return subprocess.run(stage_command("derive", tmp_path / "derive", *limits, geometry=GEOMETRY),
                          capture_output=True, text=True, cwd=ROOT, timeout=300)


def test_memory_beyond_the_declared_limit_is_a_clear_error(tmp_path):
    p = _derive(tmp_path, "--mem-mb", "60")
    assert p.returncode == 2
    assert "needs more memory than it declares (60 MB, the rule's resources.mem_mb)" in p.stderr
    assert "Traceback" not in p.stderr and not (tmp_path / "derive" / "derive.json").exists()


def test_runtime_beyond_the_declared_limit_stops_the_job(tmp_path):
    t0 = time.monotonic()
    p = _derive(tmp_path, "--runtime", "0.005")          # 0.3 s: derive takes longer
    assert p.returncode == -9 and time.monotonic() - t0 < 30
    assert "ran longer than the runtime it declares (0.005 min" in p.stderr
    assert not (tmp_path / "derive" / "derive.json").exists()


def test_a_job_inside_its_limits_is_unaffected(tmp_path):
    p = _derive(tmp_path, "--mem-mb", "1000", "--runtime", "10")
    assert p.returncode == 0, p.stderr
    assert "started (limits: 1000 MB, 10 min)" in p.stderr
    assert (tmp_path / "derive" / "derive.json").exists()


def test_a_failure_at_the_address_space_cap_is_the_memory_limits():
    """``at_memory_cap`` (a C extension out of memory may raise no MemoryError): False without a
    cap, far below it, or after one large allocation refused (a MemoryError says it anyway);
    True once the address space was filled up to the cap."""
    import sys
    code = ("from rpr3alg.workflow.resources import at_memory_cap, limit_memory\n"
            "print(at_memory_cap())\nlimit_memory(2000)\nprint(at_memory_cap())\n"
            "limit_memory(300)\ntry:\n    b = bytearray(600 << 20)\nexcept MemoryError:\n"
            "    print(at_memory_cap())\nchunks = []\ntry:\n    while True:\n"
            "        chunks.append(bytearray(1 << 20))\nexcept MemoryError:\n"
            "    chunks = None\n    print(at_memory_cap())\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                       timeout=60)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == ["False", "False", "False", "True"]
