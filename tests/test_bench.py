"""The benchmark script runs and prints every figure (its timings are not asserted)."""
import subprocess
import sys

import pytest


@pytest.mark.slow            # three to four minutes: every figure of the bench, once
def test_benchmark_prints_all_figures():
    p = subprocess.run([sys.executable, "-m", "rpr3alg.bench", "--repeat", "1", "--sweep", "20",
                        "--no-pari", "--no-critical", "--conjecture-pairs", "2",
                        "--workflow-slices", "2", "--max-cusps-geometries", "1"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    for label in ("derive", "resultant (paper, interpolation in t)", "identical result",
                  "factor", "roots", "backsub", "cusps", "whole certified slice, kernel",
                  "whole certified slice, paper", "symbolic Q", "certified sweep, 2 process",
                  "curves + modes + figures", "conjecture study, every factor",
                  "aspects and pairs of a point, slice", "pairs of a point, legs all moving",
                  "count of aspects, two thin components", "a pair apart by a thin wall",
                  "a pair joined by a 1.5-degree passage",
                  "slices, snakemake --cores 2, cusps only", "with the slice completeness proof",
                  "a 0.02 s stage (roots) as a job", "without the job server (job_server: false)",
                  "resultant job, median", "trajectory job", "maximum-cusp study, per geometry",
                  "peak memory"):
        assert label in out, label
    assert "6 cusps" in out and "degree 96 in t" in out
