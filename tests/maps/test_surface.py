"""The singularity surface mesh: a valid PLY whose vertices lie on the singular surface."""
from fractions import Fraction

import numpy as np
import pandas as pd

from rpr3alg.maps.modes import _sextic_coefficient_arrays
from rpr3alg.maps.surface import build_mesh, cusp_polylines, read_ply, write_ply


def test_mesh_is_valid_and_on_the_singular_surface(tmp_path, paper, paper_derived):
    rho1s = [Fraction(k, 2) for k in range(28, 35)]           # 14 .. 17
    verts, faces = build_mesh(paper_derived.F1, paper, rho1s, n=48)
    write_ply(tmp_path / "s.ply", verts, faces)
    v, f = read_ply(tmp_path / "s.ply")
    assert v.shape == verts.shape and len(f) == len(faces) > 100
    assert f.min() >= 0 and f.max() < len(v)
    rng = np.random.default_rng(1)
    for i in rng.choice(len(v), 40, replace=False):
        r1, r2, r3 = v[i]
        c = _sextic_coefficient_arrays(paper_derived.DK, paper.h2,
                                       Fraction(r1).limit_denominator(1000),
                                       np.array([r2 * r2]), np.array([r3 * r3]))[:, 0]
        z = np.roots(c[::-1])
        gaps = [abs(a - b) / max(1, abs(a)) for k, a in enumerate(z) for b in z[k + 1:]]
        assert min(gaps) < 1e-3, (r1, r2, r3)   # a double root: the kinematics is degenerate


def test_cusp_polylines_follow_the_sweep():
    rows = [{"rho1": str(r), "rho2": str(10 + r / 10), "rho3": str(5 - r / 20)}
            for r in (1, 2, 3)] + [{"rho1": "2", "rho2": "40", "rho3": "40"}]
    chains = cusp_polylines(pd.DataFrame(rows))
    assert len(chains) == 1 and len(chains[0]) == 3
